// Time histories of a nonlinear simulation (`kytoon simulate`) as charts (render/chart.h):
// one figure per group of quantities, its panels stacked on one time axis.
//
//   attitude  pitch theta, yaw psi, roll phi (deg; Euler angles relative to facing the wind)
//   position  the c.m.'s x (downwind of the winch), y (earth axes) and altitude (m)
//   rates     the body rates q, r, p (deg/s), in the order of the attitude's panels
//   tension   the tether's tension at the winch and at the balloon (N), in one panel
//
// Each quantity has its own panel with its own scale (the c.m.'s metres of motion on tens of
// metres of position would be invisible on a shared one), one colour per attitude angle and
// the same colour for its rate (pitch and q, yaw and r, roll and p). A quantity that hardly
// moves (numerical noise about zero, a lateral angle of a longitudinal run) is drawn on a
// scale of at least kMinimumSpan of its unit about its mean, so that its flat line reads as
// flat instead of as magnified rounding.
//
// Long runs: a series of more than kMaxLinePoints samples is drawn from the least and the
// greatest value of each of kLineBuckets equal runs of samples, in time order, which keeps
// every peak of the line at the figure's resolution (PNG and SVG stay small).
// Plain data only: render/ does not depend on sim/.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "render/chart.h"

namespace kytoon::render {

// The samples of a run, all of the length of `t`.
struct TimeHistory {
  std::vector<double> t;                              // time, s, increasing
  std::vector<double> pitch_deg, yaw_deg, roll_deg;   // attitude, deg
  std::vector<double> x, y, altitude;                 // c.m. in earth axes, m (altitude = -z)
  std::vector<double> p, q, r;                        // body rates, deg/s
  std::vector<double> tension_winch, tension_top;     // tether tension at the winch and at
                                                      // the balloon (confluence point), N
};

enum class TimeHistoryGroup { attitude, position, rates, tension };
inline constexpr std::array<TimeHistoryGroup, 4> kTimeHistoryGroups = {
    TimeHistoryGroup::attitude, TimeHistoryGroup::position, TimeHistoryGroup::rates,
    TimeHistoryGroup::tension};

// The file stem of a group's figure: "time_history_attitude", ..._position, ..._rates,
// ..._tension.
std::string time_history_stem(TimeHistoryGroup group);

// The texts above the panels. The title is "<case>: <run>"; the subtitle the group's
// caption, then `conditions`. The chart writes each on one line, so texts that would not fit
// the figure's width (estimated from the font's average glyph width) are rearranged: the
// run moves to the start of the subtitle, the caption is left out (the panels' labels name
// the quantities), and what is still too long ends in an ellipsis.
struct TimeHistoryOptions {
  std::string case_title;  // the case, e.g. "LRC balloon - reference configuration"
  std::string run;         // the speed and tether model, e.g. "V = 20 m/s, dynamic tether"
  std::string conditions;  // the disturbance and the wind, e.g. "pitch +5 deg at t = 0"
  int width = 1400, height = 1000;  // px, at least 400 x 300
};

// Estimated widths of a character of the chart's title and subtitle (bold 26 px and regular
// 17 px at 1400 x 1000, DejaVu Sans), px: a little above the average glyph widths of text in
// these fonts (0.57 and 0.49 of the size, measured on the figures), so that an estimate that
// fits is drawn inside the figure.
inline constexpr double kTitleCharWidth = 26 * 0.59, kSubtitleCharWidth = 17 * 0.53;

// The title and subtitle of a group's figure, as described above.
std::pair<std::string, std::string> time_history_titles(TimeHistoryGroup group,
                                                        const TimeHistoryOptions& o);

// Above this many samples a series is reduced to the extremes of kLineBuckets runs.
inline constexpr std::size_t kMaxLinePoints = 20000;
inline constexpr std::size_t kLineBuckets = 5000;

// The smallest span of a panel's automatic scale, in the panel's unit.
struct MinimumSpan {
  double angle_deg = 0.1, position_m = 0.1, rate_deg_s = 0.1, tension_n = 1.0;
};
inline constexpr MinimumSpan kMinimumSpan{};

// The samples drawn for a series of `t` and `v` (equal lengths): all of them up to
// kMaxLinePoints, else the least and the greatest value of each of kLineBuckets runs of
// consecutive samples (the first and last sample kept), in time order.
std::pair<std::vector<double>, std::vector<double>> line_points(const std::vector<double>& t,
                                                                const std::vector<double>& v);

// Scene extraction (pure). Panels, top to bottom: attitude pitch, yaw, roll; position x, y,
// altitude; rates q, r, p; tension one panel with the series "winch" and "balloon". The time
// axis spans the samples exactly (a single sample: +-0.5 s about it). Each y scale is
// padded_nice_range of its values, widened to the group's kMinimumSpan about their mean, and
// by 3 % of its span at an end where it meets another panel.
// Throws std::invalid_argument for no samples, a series whose length differs from t's, a
// non-finite value, times that decrease, or a figure smaller than 400 x 300 px.
Figure time_history_figure(const TimeHistory& h, TimeHistoryGroup group,
                           const TimeHistoryOptions& o);

// Writes the four figures as dir/<time_history_stem>.png and .svg through write_figure();
// returns their reports in the order of kTimeHistoryGroups. Throws as time_history_figure and
// write_figure do.
std::vector<FigureReport> write_time_history_plots(const TimeHistory& h,
                                                   const TimeHistoryOptions& o,
                                                   const std::filesystem::path& dir);

}  // namespace kytoon::render
