// The linear-versus-nonlinear cross-check over wind speed as a chart (render/chart.h):
// for each mode, the root lambda of the linear module (the report's 1973 equations), the
// root of the nonlinear model linearized about its equilibrium, and the root fitted to the
// nonlinear model's response, against wind speed V. Two panels on one V axis, decay rate
// Re(lambda) above (the unstable side Re > 0 tinted, as the speed plot of
// render/root_plots.h does) and frequency Im(lambda) below.
//
// Styles: one colour per mode (series_colour, modes in order of first appearance); the
// report's root as a solid line with small plus signs, the linearized root as a dashed line
// with small crosses, the fitted root as open squares with vertical bars of +-spread. The
// symbols are drawn at every speed, so a single speed (no lines) still shows all three.
// Plain data only: render/ does not depend on sim/.
#pragma once

#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/chart.h"

namespace kytoon::render {

// One mode at one wind speed.
struct CrosscheckPlotRow {
  double V = 0;                                     // wind speed, m/s (finite)
  std::string mode;                                 // tracked mode, e.g. "long-1"
  std::complex<double> report;                      // linear module (the 1973 equations), 1/s + i rad/s
  std::complex<double> linearized;                  // nonlinear model linearized, 1/s + i rad/s
  std::optional<std::complex<double>> fitted;       // fitted to the nonlinear response, 1/s + i rad/s
  std::optional<double> fitted_spread_re, fitted_spread_im;  // uncertainty of the fit (>= 0),
                                                             // 1/s and rad/s; bar is +-spread
};

struct CrosscheckPlotOptions {
  std::string title;              // bold, top left (e.g. the case's identification)
  std::string subtitle;           // under the title
  int width = 1400, height = 1000;  // px, at least 200 x 150
};

// Scene extraction (pure). Panel 0: Re(lambda), panel 1: Im(lambda). Per mode and panel the
// series are, in drawing order: "<mode> fitted spread" (the bars with their caps, as
// NaN-separated pieces; only when a spread of that panel's part is given), "<mode> fitted"
// (only when a row has a fit), "<mode> report", "<mode> linearized" (so the plus signs and
// crosses show inside the open squares). With a single speed of a mode its series have no
// line (line_width 0), only symbols. A non-finite value leaves a gap in its line. The
// legend lists the modes in their colours, then a key of the sources. Ranges: V from the
// speeds (padded_nice_range); Re and Im from bulk_range (render/root_plots.h) of all values
// and bar ends; Re always with 0 and room above it for the unstable strip, Im with 0 (as
// the speed plot); 3 % of room beyond the nice limits where the two panels meet.
// Throws std::invalid_argument for a non-finite V, a negative or non-finite spread or a
// figure smaller than 200 x 150 px.
Figure crosscheck_figure(const std::vector<CrosscheckPlotRow>& rows, const CrosscheckPlotOptions& o);

// Writes stem.png and stem.svg through write_figure() (which always writes both); a
// trailing ".png" or ".svg" on `stem` is dropped first, so "a/b.png" gives a/b.png and
// a/b.svg. Returns write_figure's report. Throws as crosscheck_figure and write_figure do.
FigureReport write_crosscheck_plot(const std::vector<CrosscheckPlotRow>& rows,
                                   const CrosscheckPlotOptions& o, std::filesystem::path stem);

}  // namespace kytoon::render
