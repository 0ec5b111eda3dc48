// The response plot of one mode of the linear-versus-nonlinear cross-check at one wind speed
// (render/chart.h): what the fit of sim/response_fit.h saw and what it found. One panel per
// coordinate of the axis (x, z, theta or y, phi, psi), stacked on one time axis, each with
//   - the nonlinear model's response to the perturbation along the linearized mode (solid),
//   - the fitted sum of damped exponentials and sinusoids (dashed, inside the fit window),
//   - +-envelope of the selected pole's term, exp(Re(lambda) t) times its amplitude (thin,
//     dotted, around zero: the other poles of the sum, harmonics and weakly excited modes,
//     are not in it),
//   - the fit window tinted.
// The title names the mode and the speed; the subtitle gives the linear module's, the
// linearized and the fitted roots.
// The subtitle is one line: keep `note` short (about 80 characters at 1400 px). Plain data only: render/ does not depend on sim/.
#pragma once

#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/chart.h"

namespace kytoon::render {

// One coordinate of the response, in the unit its label names.
struct ResponseChannel {
  std::string label;             // axis label with unit, e.g. "pitch theta (deg)"
  std::vector<double> response;  // at every time of ResponsePlotData::t (finite)
  // Inside the fit window (its first `window` times; empty without a fit): the fitted sum
  // and the envelope (>= 0) of the selected term.
  std::vector<double> fitted, envelope;
};

struct ResponsePlotData {
  std::string mode;                  // e.g. "long-1"
  std::string name;                  // its physical name ("swing"; "" none)
  double V = 0;                      // m/s
  std::vector<double> t;             // s, increasing
  std::size_t window = 0;            // the fit window is t[0] .. t[window - 1]; 0: no fit
  std::vector<ResponseChannel> channels;  // one panel each, top to bottom
  std::complex<double> report, linearized;     // 1/s + i rad/s
  std::optional<std::complex<double>> fitted;  // 1/s + i rad/s
  std::optional<double> spread_re, spread_im;  // of the fit (>= 0), 1/s, rad/s
  std::string note;                  // a second subtitle line (the case, the perturbation)
};

struct ResponsePlotOptions {
  int width = 1400, height = 1000;   // px, at least 200 x 150
};

// Scene extraction (pure). Per panel, in drawing order, the series "envelope" (+ and -
// halves separated by a NaN; with a fit), "response", "fitted" (with a fit); the window as a
// Shade over [t[0], t[window - 1]] with a label. Throws std::invalid_argument for no
// channel, an empty or non-increasing or non-finite t, a response of another length than t,
// fitted or envelope of another length than the window, a window longer than t, a
// non-finite value, or a figure smaller than 200 x 150 px.
Figure response_figure(const ResponsePlotData& data, const ResponsePlotOptions& o = {});

// Writes stem.png and stem.svg (write_figure; a trailing ".png" or ".svg" on `stem` is
// dropped first) and returns write_figure's report. Throws as response_figure and
// write_figure do.
FigureReport write_response_plot(const ResponsePlotData& data, const ResponsePlotOptions& o,
                                 std::filesystem::path stem);

}  // namespace kytoon::render
