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
  double size_inches = 11;             // SIZE: height of the figure, 100 px per inch, clamped
                                       // to 300 ... 3000 px; the width is 1.3 x the height
};

// Writes stem.png and stem.svg: one figure of stacked panels sharing a logarithmic frequency
// axis (the decades enclosing hz): the amplitude (logarithmic), the phase (-180 ... 180 deg,
// ticks every 90, a break in the line where it wraps), then the input and response PSD with
// the mean square written in the panel (random input), then the input and response
// amplitudes (sinusoidal input); one legend names input and response, in a free corner of the
// third panel (else right of the panels).
// The returned report's panels are in that order. Zero or negative amplitudes, PSD values or
// sine amplitudes (which a logarithmic axis cannot show) are left out of the line and counted
// in the panel's off-scale note ("N points off scale") and PanelReport::off_y.
// Throws std::invalid_argument when a vector's length differs from hz's (or hz is empty) or
// size_inches is not a positive number; std::runtime_error naming the file when it cannot be
// written.
FigureReport write_frf_plot(const FrfCurve& curve, const FrfPlotOptions& options,
                            const std::filesystem::path& stem);

}  // namespace kytoon::render
