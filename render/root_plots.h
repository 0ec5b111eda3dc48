// The report's two root plots, from plain data (no dependence on linear/):
//  - speed plot, program VPLOT: frequency Im(lambda) and decay rate Re(lambda) of every root
//    against wind speed V, two panels on one V axis;
//  - root locus, program RTLOCUS: Im(lambda) against Re(lambda), V as the parameter along
//    each branch, with rays of constant damping ratio.
// As the report prints and plots only the roots with Im(lambda) >= 0 (a complex pair is
// represented by its member of positive frequency), only those points are drawn: the
// branch of a conjugate partner appears only where it is real. The points off scale are
// counted and the counts written on the plot, as VPLOT and RTLOCUS do ("2PT OFF").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/chart.h"

namespace kytoon::render {

// One tracked root over the sweep, in sweep order (V, re, im have the same length).
struct RootBranch {
  std::string mode;               // tracked identity, e.g. "long-1"; "long-1c" is the
                                  // conjugate partner of "long-1" (same colour, dashed)
  std::vector<double> V;          // wind speed, m/s
  std::vector<double> re, im;     // lambda, 1/s and rad/s
  // Physical names the branch carries along the sweep, in order (docs/modes.md); the
  // legend shows them after the identity. Empty: the identity alone.
  std::vector<std::string> names;
};

// The legend text of a branch: "long-2: pitch, swing-aperiodic" (at most three names, then
// "...").
std::string branch_label(const RootBranch& b);

// A critical speed: where a root crosses Re(lambda) = 0.
struct CriticalMark {
  std::string mode;               // branch that crosses ("" if unknown)
  double V = 0;                   // m/s
  double re = 0, im = 0;          // the root there, 1/s and rad/s
  std::string kind;               // "oscillatory" (complex pair) or "divergence" (real root)
};

struct RootPlotData {
  std::string title;              // case identification (the report's 80-column card)
  std::string axis;               // "longitudinal" or "lateral" (written after the title)
  std::vector<RootBranch> branches;
  std::vector<CriticalMark> critical;
};

struct RootPlotOptions {
  bool symbol_cycling = false;    // the report's symbols: NASA sequence at every tenth speed
                                  // of the sweep (10th circle, 20th square, ...), plus signs
                                  // at the others; otherwise small dots at every speed
  std::optional<std::pair<double, double>> v_range;   // m/s; speed plot axis, locus window
  std::optional<std::pair<double, double>> re_range;  // 1/s
  std::optional<std::pair<double, double>> im_range;  // rad/s
  int width = 1400, height = 1000;                    // px
};

struct PlotReport {
  // Speed plot: frequencies / decay rates (of points inside the V range) outside the Im / Re
  // range. Root locus: off_scale_re counts points with Re outside its range, off_scale_im
  // those with Re inside and Im outside. off_scale is their sum (the number written).
  int off_scale_im = 0, off_scale_re = 0, off_scale = 0;
  Range v, re, im;                // the ranges drawn (v: speed plot only)
  FigureReport figure;            // texts drawn, label and legend places
};

// Points drawn: Im(lambda) >= 0, where |Im| <= 1e-9 |lambda| counts as 0 (a real root whose
// imaginary part is roundoff).
bool is_drawn_root(double re, double im);

// The range holding the bulk of `values` (non-finite ones ignored): min and max, after
// leaving out isolated extremes. An extreme is isolated when it lies more than 1.5 times as
// far from the median as the next value inward; at most 5 % of the points are left out at
// each end. This keeps an automatic scale on the bulk (the LRC longitudinal case has one
// root at 94 rad/s at V = 1 m/s, 24 and 11 rad/s at 2 and 3 m/s, everything else below
// 8 rad/s), and the points left out are counted off scale as the report does.
// nullopt when there is no finite value.
std::optional<Range> bulk_range(std::vector<double> values);

// The distinct speeds of the sweep, in sweep order (the 10th of them gets the first symbol).
std::vector<double> sweep_speeds(const RootPlotData& data);

// Scene extraction (pure): the figures the writers draw.
// The two empty panels of a plot against wind speed: frequency Im(lambda) and decay rate
// Re(lambda) over V range `v`, with the unstable region (Re > 0) tinted and labelled and the
// zero rule drawn.
struct SpeedPanels {
  Panel frequency, decay;
};
SpeedPanels speed_panels(Range v, Range re, Range im);

Figure speed_plot_figure(const RootPlotData& data, const RootPlotOptions& options);
Figure root_locus_figure(const RootPlotData& data, const RootPlotOptions& options);

// Write stem.png and stem.svg. Throw std::invalid_argument for a range with lo >= hi or a
// branch whose vectors differ in length; std::runtime_error if a file cannot be written.
PlotReport write_speed_plot(const RootPlotData& data, const RootPlotOptions& options,
                            const std::filesystem::path& stem);
PlotReport write_root_locus(const RootPlotData& data, const RootPlotOptions& options,
                            const std::filesystem::path& stem);

}  // namespace kytoon::render
