// The report's two root plots, from plain data (no dependence on linear/):
//  - speed plot, program VPLOT: frequency Im(lambda) and growth rate Re(lambda) of every
//    root against wind speed V, two panels on one V axis, frequency above, Re below;
//  - root locus, program RTLOCUS: Im(lambda) against Re(lambda), V as the parameter along
//    each branch, with rays of constant damping ratio, speed labels at round speeds and,
//    where the least-stable roots are small on it, a zoom panel on them to its right.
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
  // Without symbol cycling: dots at round speeds (round_speeds with a step giving at most
  // this many along the sweep), at least marker_spacing px apart along a branch.
  int max_markers = 50;
  double marker_spacing = 9;                          // px of a 1400 x 1000 figure
  int max_speed_labels = 6;                           // root locus: round-speed labels, at most
  bool zoom = true;                                   // root locus: zoom panel (below)
};

struct PlotReport {
  // Speed plot: frequencies / growth rates (of points inside the V range) outside the Im / Re
  // range. Root locus: off_scale_re counts points with Re outside its range, off_scale_im
  // those with Re inside and Im outside. off_scale is their sum (the number written).
  int off_scale_im = 0, off_scale_re = 0, off_scale = 0;
  Range v, re, im;                // the ranges drawn (v: speed plot only)
  FigureReport figure;            // texts drawn, label and legend places
  // Root locus: the zoom panel on the least-stable roots, when drawn (figure.panels[1]).
  std::optional<Range> zoom_re, zoom_im;
  std::string zoom_mode;          // the least-stable branch the zoom is chosen for
};

// The root locus's zoom window: the least-stable branch (of the points drawn, the one whose
// median Re(lambda) is greatest, ties to the smaller median |lambda|) with the origin and a
// margin, when its extent is under a third of the main window's in both directions (else
// the main panel shows it well enough: nullopt). Ranges in 1/s and rad/s.
struct ZoomWindow {
  std::string mode;
  Range re, im;
};
std::optional<ZoomWindow> zoom_window(const RootPlotData& data, const RootPlotOptions& options,
                                      Range main_re, Range main_im);

// Points drawn: Im(lambda) >= 0, where |Im| <= 1e-9 |lambda| counts as 0 (a real root whose
// imaginary part is roundoff).
bool is_drawn_root(double re, double im);

// The range holding the bulk of grouped values (a group per root branch; non-finite values
// ignored): the min and max of the values inside a fence around the groups' cores. A
// group's core runs from its 10th to its 90th percentile (all of it under 10 values); the
// fence extends the hull C of the cores by half its span, kFenceReach |C|, at each end.
// A far tail, such as the heave root of the LRC longitudinal case that falls from 375 rad/s
// at 0.5 m/s to below 8 rad/s by 3 m/s while every other root stays under 8 rad/s, lies
// outside the fence however densely it is sampled, and is counted off scale as the report
// does; a branch spread evenly over its range keeps all of it, as its extremes lie within
// 1/8 of its core's span of the core. Under 20 values in all: their min and max (too few to
// call any an outlier). nullopt when there is no finite value.
inline constexpr double kFenceReach = 0.5;
std::optional<Range> bulk_range_of(const std::vector<std::vector<double>>& groups);
// The same for one group.
std::optional<Range> bulk_range(std::vector<double> values);

// The sweep speeds nearest to the multiples of `step` inside the sweep's range, each once,
// ascending (a multiple with no speed within step/2 is left out): the round speeds at
// which the plots put markers and speed labels. Empty for step <= 0.
std::vector<double> round_speeds(const std::vector<double>& speeds, double step);

// A speed as the shortest decimal text that reads back as it ("0.85", "22.361694").
std::string speed_decimal(double v);

// The distinct speeds of the sweep, in sweep order (the 10th of them gets the first symbol).
std::vector<double> sweep_speeds(const RootPlotData& data);

// Scene extraction (pure): the figures the writers draw.
// The two empty panels of a plot against wind speed: frequency Im(lambda) and growth rate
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
