// Scene extraction for the time histories of a simulation; drawing is chart.cc's.
#include "render/time_history_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace kytoon::render {

namespace {

constexpr double kLineWidth = 1.8;  // px of a 1400 x 1000 figure

// One panel's quantity: its samples, axis label, colour and legend name ("" none).
struct Quantity {
  const std::vector<double>* values;
  std::string label;
  std::size_t colour;
  std::string name;
};

void check_input(const TimeHistory& h, const TimeHistoryOptions& o) {
  if (h.t.empty()) throw std::invalid_argument("time-history plot: the run has no samples");
  const std::pair<const std::vector<double>*, const char*> series[] = {
      {&h.pitch_deg, "pitch"}, {&h.yaw_deg, "yaw"},     {&h.roll_deg, "roll"},
      {&h.x, "x"},             {&h.y, "y"},             {&h.altitude, "altitude"},
      {&h.p, "p"},             {&h.q, "q"},             {&h.r, "r"},
      {&h.tension_winch, "tension at the winch"},       {&h.tension_top, "tension at the balloon"}};
  for (std::size_t i = 0; i < h.t.size(); ++i) {
    if (!std::isfinite(h.t[i]))
      throw std::invalid_argument(fmt::format("time-history plot: sample {} has time {}", i + 1, h.t[i]));
    if (i > 0 && h.t[i] < h.t[i - 1])
      throw std::invalid_argument(fmt::format("time-history plot: the time decreases at sample {} "
                                              "({} s after {} s)", i + 1, h.t[i], h.t[i - 1]));
  }
  for (const auto& [v, name] : series) {
    if (v->size() != h.t.size())
      throw std::invalid_argument(fmt::format("time-history plot: {} has {} samples for {} times",
                                              name, v->size(), h.t.size()));
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i]))
        throw std::invalid_argument(fmt::format("time-history plot: {} at t = {} s is {}", name,
                                                h.t[i], (*v)[i]));
  }
  if (o.width < 400 || o.height < 300)
    throw std::invalid_argument(fmt::format("time-history plot: {} x {} px is too small (at least "
                                            "400 x 300)", o.width, o.height));
}

// The automatic scale of values: padded_nice_range, at least `min_span` wide about the mean.
Range value_range(const std::vector<const std::vector<double>*>& values, double min_span) {
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  std::size_t n = 0;
  for (const auto* v : values)
    for (double x : *v) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      sum += x;
      ++n;
    }
  if (n == 0) return {0, 1};
  if (hi - lo < min_span) {
    // About the mean, but never so far off that data falls outside.
    const double mean = std::clamp(sum / static_cast<double>(n), lo, hi);
    const double half = 0.5 * min_span;
    double a = mean - half, b = mean + half;
    if (a > lo) {  // shift the window to hold the data
      b -= a - lo;
      a = lo;
    }
    if (b < hi) {
      a += hi - b;
      b = hi;
    }
    return nice_range({a, b}, 6);
  }
  return padded_nice_range({lo, hi}, 6);
}

Series line(const TimeHistory& h, const Quantity& q) {
  auto [t, v] = line_points(h.t, *q.values);
  Series s;
  s.name = q.name;
  s.x = std::move(t);
  s.y = std::move(v);
  s.colour = series_colour(q.colour);
  s.line_width = kLineWidth;
  return s;
}

std::string caption(TimeHistoryGroup g) {
  switch (g) {
    case TimeHistoryGroup::attitude: return "Attitude (Euler angles relative to facing the wind)";
    case TimeHistoryGroup::position: return "Position of the c.m. (earth axes from the winch)";
    case TimeHistoryGroup::rates: return "Body rates";
    case TimeHistoryGroup::tension: return "Tether tension";
  }
  return "";
}

// The number of characters (UTF-8 code points) of `s`.
std::size_t characters(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// `s` cut to at most `n` characters, the last an ellipsis when it was cut (at a code point).
std::string ellipsized(const std::string& s, std::size_t n) {
  if (characters(s) <= n) return s;
  std::string out;
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const bool starts = (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80;
    if (starts && ++count > n - 1) break;
    out += s[i];
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';' || out.back() == ','))
    out.pop_back();
  return out + "\u2026";
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string s;
  for (const auto& p : parts) {
    if (p.empty()) continue;
    if (!s.empty()) s += separator;
    s += p;
  }
  return s;
}

}  // namespace

std::pair<std::string, std::string> time_history_titles(TimeHistoryGroup group,
                                                        const TimeHistoryOptions& o) {
  const double scale = std::sqrt(o.width / 1400.0 * o.height / 1000.0);
  const double room = o.width - 2 * 16 * scale;  // the chart's padding either side
  const auto fits = [&](double char_width) {
    return static_cast<std::size_t>(std::max(1.0, room / (char_width * scale)));
  };
  const std::size_t title_room = fits(kTitleCharWidth), subtitle_room = fits(kSubtitleCharWidth);
  std::string title = o.case_title.empty() ? o.run : joined({o.case_title, o.run}, ": ");
  std::string run_line;  // the run, when it moves under the title
  if (characters(title) > title_room && !o.case_title.empty()) {
    title = o.case_title;
    run_line = o.run;
  }
  std::string subtitle = joined({run_line, caption(group), o.conditions}, "; ");
  if (characters(subtitle) > subtitle_room) subtitle = joined({run_line, o.conditions}, "; ");
  return {ellipsized(title, title_room), ellipsized(subtitle, subtitle_room)};
}

std::string time_history_stem(TimeHistoryGroup group) {
  switch (group) {
    case TimeHistoryGroup::attitude: return "time_history_attitude";
    case TimeHistoryGroup::position: return "time_history_position";
    case TimeHistoryGroup::rates: return "time_history_rates";
    case TimeHistoryGroup::tension: return "time_history_tension";
  }
  return "time_history";
}

std::pair<std::vector<double>, std::vector<double>> line_points(const std::vector<double>& t,
                                                                const std::vector<double>& v) {
  const std::size_t n = std::min(t.size(), v.size());
  if (n <= kMaxLinePoints)
    return {std::vector<double>(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n)),
            std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n))};
  std::vector<double> tx, vy;
  tx.reserve(2 * kLineBuckets + 2);
  vy.reserve(2 * kLineBuckets + 2);
  const auto keep = [&](std::size_t i) {
    if (!tx.empty() && tx.back() == t[i] && vy.back() == v[i]) return;
    tx.push_back(t[i]);
    vy.push_back(v[i]);
  };
  keep(0);
  for (std::size_t b = 0; b < kLineBuckets; ++b) {
    const std::size_t from = b * n / kLineBuckets, to = (b + 1) * n / kLineBuckets;
    if (from >= to) continue;
    std::size_t lo = from, hi = from;
    for (std::size_t i = from; i < to; ++i) {
      if (v[i] < v[lo]) lo = i;
      if (v[i] > v[hi]) hi = i;
    }
    keep(std::min(lo, hi));
    if (lo != hi) keep(std::max(lo, hi));
  }
  keep(n - 1);
  return {std::move(tx), std::move(vy)};
}

Figure time_history_figure(const TimeHistory& h, TimeHistoryGroup group,
                           const TimeHistoryOptions& o) {
  check_input(h, o);
  std::vector<std::vector<Quantity>> panels;
  double min_span = 1;
  switch (group) {
    case TimeHistoryGroup::attitude:
      panels = {{{&h.pitch_deg, "pitch \u03b8 (deg)", 0, ""}},
                {{&h.yaw_deg, "yaw \u03c8 (deg)", 1, ""}},
                {{&h.roll_deg, "roll \u03c6 (deg)", 2, ""}}};
      min_span = kMinimumSpan.angle_deg;
      break;
    case TimeHistoryGroup::position:
      panels = {{{&h.x, "x, downwind (m)", 3, ""}},
                {{&h.y, "y (m)", 4, ""}},
                {{&h.altitude, "altitude (m)", 5, ""}}};
      min_span = kMinimumSpan.position_m;
      break;
    case TimeHistoryGroup::rates:
      panels = {{{&h.q, "pitch rate q (deg/s)", 0, ""}},
                {{&h.r, "yaw rate r (deg/s)", 1, ""}},
                {{&h.p, "roll rate p (deg/s)", 2, ""}}};
      min_span = kMinimumSpan.rate_deg_s;
      break;
    case TimeHistoryGroup::tension:
      panels = {{{&h.tension_winch, "tension (N)", 0, "at the winch"},
                 {&h.tension_top, "tension (N)", 1, "at the balloon"}}};
      min_span = kMinimumSpan.tension_n;
      break;
  }

  Range tr{h.t.front(), h.t.back()};
  if (!(tr.hi > tr.lo)) tr = {tr.lo - 0.5, tr.lo + 0.5};

  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  std::tie(fig.title, fig.subtitle) = time_history_titles(group, o);
  fig.share_x = true;
  for (const auto& qs : panels) {
    Panel p;
    p.x = {"time t (s)", tr, 10, false};
    std::vector<const std::vector<double>*> values;
    for (const auto& q : qs) values.push_back(q.values);
    p.y = {qs.front().label, value_range(values, min_span), 6, false};
    if (p.y.range->lo < 0 && p.y.range->hi > 0) p.rules.push_back({false, 0.0, kGrey, 1.0, {}});
    for (const auto& q : qs) p.series.push_back(line(h, q));
    fig.panels.push_back(std::move(p));
  }
  // Where two panels meet, 3 % of room beyond the nice limits, so that the end tick labels of
  // the one do not run into those of the other across the narrow gap between them.
  for (std::size_t k = 0; k < fig.panels.size(); ++k) {
    Range& r = *fig.panels[k].y.range;
    const double span = r.hi - r.lo;
    if (k > 0) r.hi += 0.03 * span;
    if (k + 1 < fig.panels.size()) r.lo -= 0.03 * span;
  }
  if (group != TimeHistoryGroup::tension) fig.legend_place = LegendPlace::none;
  return fig;
}

std::vector<FigureReport> write_time_history_plots(const TimeHistory& h,
                                                   const TimeHistoryOptions& o,
                                                   const std::filesystem::path& dir) {
  std::vector<Figure> figures;  // every figure built (and checked) before any file is written
  for (const TimeHistoryGroup g : kTimeHistoryGroups) figures.push_back(time_history_figure(h, g, o));
  std::vector<FigureReport> reports;
  for (std::size_t k = 0; k < figures.size(); ++k)
    reports.push_back(write_figure(figures[k], dir / time_history_stem(kTimeHistoryGroups[k])));
  return reports;
}

}  // namespace kytoon::render
