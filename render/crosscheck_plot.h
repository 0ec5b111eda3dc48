// The linear-versus-nonlinear cross-check as a chart (render/chart.h): for each mode, the
// root lambda of the linear module (the report's 1973 equations), the root of the nonlinear
// model linearized about its equilibrium, and the root fitted to the nonlinear model's
// response.
//  - Several speeds: against wind speed V, two panels on one V axis in the order of the
//    speed plot (render/root_plots.h): frequency Im(lambda) above, growth rate Re(lambda)
//    below with the unstable side Re > 0 tinted.
//  - One speed: the roots in the complex plane, growth rate Re(lambda) across and frequency
//    Im(lambda) up (as the root locus), one panel per axis; each mode's symbols labelled
//    with the mode and its fitted, linearized and report roots.
//
// Styles: one colour per mode (series_colour, modes in order of first appearance); the
// report's root as plus signs (against V on a solid line), the linearized root as crosses
// (on a dashed line), the fitted root as open squares with bars of +-spread (vertical against
// V; in the complex plane a horizontal bar of the Re spread and a vertical one of the Im
// spread). Plain data only: render/ does not depend on sim/.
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
  std::string name;                                 // its physical name ("swing"; "": none)
  std::string axis;                                 // "longitudinal", "lateral" ("": one axis)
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

// A root as the charts write it: "0.0962 + 1.3918i", a real one "\u22121.0992", four
// decimals, true minus signs.
std::string root_label(std::complex<double> z);

// Scene extraction (pure). Several speeds: panel 0 Im(lambda), panel 1 Re(lambda) (the
// speed plot's order). Per mode and panel the series are, in drawing order: "<mode> fitted
// spread" (the bars with their caps, as NaN-separated pieces; only when a spread of that
// panel's part is given), "<mode> fitted" (only when a row has a fit), "<mode> report",
// "<mode> linearized" (so the plus signs and crosses show inside the open squares). A mode
// checked at one of the speeds only has no line (line_width 0), only symbols. A non-finite
// value leaves a gap in its line. The legend lists the modes in their colours, then a key of
// the sources. Ranges: V from the speeds (padded_nice_range); Re and Im from bulk_range
// (render/root_plots.h) of all values and bar ends; Re always with 0 and room above it for
// the unstable strip, Im with 0 (as the speed plot); 3 % of room beyond the nice limits at
// the figure's top and bottom.
// One speed (every row at the same V): one panel per distinct `axis`, in order of first
// appearance, x Re(lambda) and y Im(lambda), both from bulk_range with 0 and 5 % of room
// beyond the nice limits (6 % on the unstable and upper sides); the same series per mode,
// each of one point, the spread bars as a cross; a required label per mode ("long-1
// (swing): fitted ..., linearized ..., report ..."), in a darker shade of its colour; the
// legend is the key of the sources.
// Throws std::invalid_argument for a non-finite V, a negative or non-finite spread or a
// figure smaller than 200 x 150 px.
Figure crosscheck_figure(const std::vector<CrosscheckPlotRow>& rows, const CrosscheckPlotOptions& o);

// Writes stem.png and stem.svg through write_figure() (which always writes both); a
// trailing ".png" or ".svg" on `stem` is dropped first, so "a/b.png" gives a/b.png and
// a/b.svg. Returns write_figure's report. Throws as crosscheck_figure and write_figure do.
FigureReport write_crosscheck_plot(const std::vector<CrosscheckPlotRow>& rows,
                                   const CrosscheckPlotOptions& o, std::filesystem::path stem);

}  // namespace kytoon::render
