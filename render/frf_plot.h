// Frequency-response charts (DYNALIST II Segment 4 plots): for one observed coordinate, the
// amplitude and the phase of the response to a unit input against frequency in Hz, and,
// when a random or a sinusoidal input is given, the input and the response to it, all on
// logarithmic frequency axes (amplitude, PSD and sinusoidal amplitudes on logarithmic
// axes too). Written as PNG and SVG with the project's chart code.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "render/chart.h"

namespace kytoon::render {

struct FrfCurve {
  std::string coordinate;              // e.g. "u-coordinate 11"
  std::string response;                // "acceleration", "velocity" or "displacement"
  std::string unit;                    // unit of the amplitude per unit input, may be empty
  std::vector<double> hz;              // ascending, > 0
  std::vector<double> amplitude;       // |response| per unit input, >= 0
  std::vector<double> phase_deg;       // (-180, 180]
  // Random input (both empty when none): PSD of the input and of the response, per Hz.
  std::vector<double> psd_input, psd_response;
  // Sinusoidal input (both empty when none): amplitude of the input and of the response.
  std::vector<double> sine_input, sine_response;
  double mean_square = -1;             // of the response (random input), < 0 when none
};

struct FrfPlotOptions {
  std::string title;                   // e.g. the deck's title
  double size_inches = 11;             // SIZE: height of the figure; 100 px per inch
};

// Writes stem.png and stem.svg. Zero amplitudes or PSD values (which a logarithmic axis
// cannot show) are left out of the line, and counted in the figure's off-scale note.
// Throws std::runtime_error naming the file when it cannot be written.
FigureReport write_frf_plot(const FrfCurve& curve, const FrfPlotOptions& options,
                            const std::filesystem::path& stem);

}  // namespace kytoon::render
