// Scene extraction for the report's root plots (VPLOT, RTLOCUS); drawing is chart.cc's.
#include "render/root_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace kytoon::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Damping ratios of the rays on the root locus: the root lambda = -zeta w + i w sqrt(1-zeta^2)
// of a damped oscillator lies on the ray from the origin at angle acos(zeta) from the
// negative real axis.
constexpr double kZetas[] = {0.05, 0.1, 0.2, 0.3, 0.5, 0.7};

std::string speed_text(double v) { return fmt::format("{:.3f} m/s", v); }
// "V=10" for a label: the speed as its shortest decimal.
std::string short_speed(double v) { return "V=" + speed_decimal(v); }

void check_input(const RootPlotData& data, const RootPlotOptions& o) {
  for (const auto& b : data.branches)
    if (b.V.size() != b.re.size() || b.V.size() != b.im.size())
      throw std::invalid_argument(fmt::format("root plot: branch '{}' has {} speeds, {} real "
                                              "and {} imaginary parts", b.mode, b.V.size(),
                                              b.re.size(), b.im.size()));
  auto range_ok = [](const std::optional<std::pair<double, double>>& r, const char* what) {
    if (r && !(std::isfinite(r->first) && std::isfinite(r->second) && r->first < r->second &&
               std::isfinite(r->second - r->first)))
      throw std::invalid_argument(fmt::format("root plot: {} range [{}, {}] needs lo < hi",
                                              what, r->first, r->second));
  };
  range_ok(o.v_range, "V");
  range_ok(o.re_range, "Re");
  range_ok(o.im_range, "Im");
  if (o.width < 200 || o.height < 150)
    throw std::invalid_argument(fmt::format("root plot: {} x {} px is too small (at least 200 x 150)",
                                            o.width, o.height));
}

std::optional<Range> given(const std::optional<std::pair<double, double>>& r) {
  if (!r) return std::nullopt;
  return Range{r->first, r->second};
}

// "long-2" < "long-2c" < "long-10": digit runs compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// Branch indices in presentation order (legend, colours): by mode name, naturally; the
// table's order is by Im at each speed and says nothing about the modes.
std::vector<std::size_t> display_order(const RootPlotData& data) {
  std::vector<std::size_t> order(data.branches.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return natural_less(data.branches[a].mode, data.branches[b].mode);
  });
  return order;
}

// Style of each branch: a conjugate partner ("long-1c" next to "long-1") shares its
// partner's colour and is dashed; other branches take the colour cycle in name order.
struct BranchStyle {
  Colour colour;
  std::vector<double> dash;
};
std::vector<BranchStyle> branch_styles(const RootPlotData& data, const std::vector<bool>& shown) {
  std::map<std::string, std::size_t> colour_of;
  std::vector<BranchStyle> out(data.branches.size(), BranchStyle{kGrey, {}});
  auto is_mode = [&](const std::string& name) {
    return std::any_of(data.branches.begin(), data.branches.end(),
                       [&](const RootBranch& b) { return b.mode == name; });
  };
  for (std::size_t i : display_order(data)) {
    const auto& b = data.branches[i];
    std::string base = b.mode;
    bool partner = false;
    if (base.size() > 1 && base.back() == 'c' && is_mode(base.substr(0, base.size() - 1))) {
      base.pop_back();
      partner = true;
    }
    // Colours go to branches that are drawn, so the first (strongest) ones are used.
    auto it = colour_of.find(base);
    if (it == colour_of.end() && shown[i]) it = colour_of.emplace(base, colour_of.size()).first;
    if (it == colour_of.end()) continue;  // never drawn
    out[i] = {series_colour(it->second), partner ? std::vector<double>{9, 5} : std::vector<double>{}};
  }
  return out;
}

// 1-based index of V in the sweep, 0 if not found.
std::size_t sweep_index(const std::vector<double>& speeds, double v) {
  for (std::size_t i = 0; i < speeds.size(); ++i)
    if (speeds[i] == v) return i + 1;
  return 0;
}

// NASA symbol number of the i-th sweep speed (1-based), 0 for a plus sign: the listing's
// IK1 = IV/10, IK2 = 1 + MOD(IK1 - 1, 10) if IV = 10 IK1, else 11 (plus).
int symbol_number(std::size_t iv) { return iv > 0 && iv % 10 == 0 ? static_cast<int>(iv / 10) : 0; }

}  // namespace

std::string branch_label(const RootBranch& b) {
  constexpr std::size_t kMaxNames = 3;
  std::string s = b.mode;
  for (std::size_t i = 0; i < b.names.size() && i <= kMaxNames; ++i)
    s += i == kMaxNames ? ", ..." : (i == 0 ? ": " : ", ") + b.names[i];
  return s;
}

namespace {

std::vector<LegendEntry> legend_for(const RootPlotData& data, const std::vector<BranchStyle>& st,
                                    const RootPlotOptions& o, const std::vector<double>& speeds,
                                    const std::vector<bool>& shown) {
  std::vector<LegendEntry> out;
  for (std::size_t i : display_order(data)) {
    if (!shown[i]) continue;
    out.push_back({branch_label(data.branches[i]), st[i].colour, 2.0, st[i].dash,
                   o.symbol_cycling ? Marker::none : Marker::dot, 5, true});
  }
  bool osc = false, div = false;
  for (const auto& c : data.critical)
    if (!o.v_range || (c.V >= o.v_range->first && c.V <= o.v_range->second))
      (c.kind == "divergence" ? div : osc) = true;
  if (osc) out.push_back({"critical speed (oscillatory)", kBlack, 0, {}, Marker::star, 16, true});
  if (div) out.push_back({"critical speed (divergence)", kBlack, 0, {}, Marker::diamond, 14, true});
  if (o.symbol_cycling) {
    // One entry per symbol: the speeds it marks (the sequence repeats after ten symbols,
    // every 100th speed; a long sweep lists the first two and the step).
    const std::size_t tenth = speeds.size() / 10;
    for (std::size_t k = 1; k <= std::min<std::size_t>(tenth, 10); ++k) {
      std::vector<std::string> vs;
      for (std::size_t iv = 10 * k; iv <= speeds.size(); iv += 100) vs.push_back(speed_decimal(speeds[iv - 1]));
      std::string text = "V = " + vs[0];
      if (vs.size() >= 2) text += ", " + vs[1];
      text += vs.size() > 2 ? ", ... m/s (every 100th speed)" : " m/s";
      out.push_back({text, kDarkGrey, 0, {}, nasa_symbol(static_cast<int>(k)), 13, false});
    }
    out.push_back({"other speeds", kDarkGrey, 0, {}, Marker::plus, 8, false});
  }
  return out;
}

Marker critical_marker(const CriticalMark& c) {
  return c.kind == "divergence" ? Marker::diamond : Marker::star;
}

// Automatic decay-rate range: the bulk with 0, the lower end on a nice tick, the upper end
// 6 % of the span beyond max(Re, 0): the unstable side (Re > 0) always shows as a strip, and
// no mostly empty tick interval is added above the data.
Range decay_range(Range bulk, int target) {
  const double hi = std::max(bulk.hi, 0.0);
  Range r = padded_nice_range({std::min(bulk.lo, 0.0), hi}, target);
  r.hi = hi + 0.06 * (hi - r.lo);
  return r;
}

// Automatic frequency range: from 0 to the bulk's top, with room below 0 (`below` of the
// span) so roots on the real axis (Im = 0) and their symbols are not drawn on the frame.
Range frequency_range(Range bulk, int target, double below = 0.03) {
  Range r = padded_nice_range({0.0, std::max(bulk.hi, 0.0)}, target);
  r.lo = -below * (r.hi - r.lo);
  return r;
}

double quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return quantile(v, 0.5);
}

std::string title_of(const RootPlotData& d) {
  if (d.title.empty()) return d.axis;
  if (d.axis.empty()) return d.title;
  return d.title + ": " + d.axis;
}

}  // namespace

bool is_drawn_root(double re, double im) {
  if (!std::isfinite(re) || !std::isfinite(im)) return false;
  return im >= -1e-9 * std::hypot(re, im);
}

std::optional<Range> bulk_range_of(const std::vector<std::vector<double>>& groups) {
  std::vector<double> all;
  Range hull{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& g : groups) {
    std::vector<double> v;
    for (double x : g)
      if (std::isfinite(x)) v.push_back(x);
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const bool few = v.size() < 10;
    hull.lo = std::min(hull.lo, few ? v.front() : quantile(v, 0.1));
    hull.hi = std::max(hull.hi, few ? v.back() : quantile(v, 0.9));
    all.insert(all.end(), v.begin(), v.end());
  }
  if (all.empty()) return std::nullopt;
  const auto [mn, mx] = std::minmax_element(all.begin(), all.end());
  if (all.size() < 20) return Range{*mn, *mx};
  const double reach = kFenceReach * (hull.hi - hull.lo);
  const double lo_fence = hull.lo - reach, hi_fence = hull.hi + reach;
  Range r{hull.lo, hull.hi};
  for (double x : all)
    if (x >= lo_fence && x <= hi_fence) {
      r.lo = std::min(r.lo, x);
      r.hi = std::max(r.hi, x);
    }
  return r;
}

std::optional<Range> bulk_range(std::vector<double> values) {
  return bulk_range_of({std::move(values)});
}

std::vector<double> round_speeds(const std::vector<double>& speeds, double step) {
  std::vector<double> s;
  for (double v : speeds)
    if (std::isfinite(v)) s.push_back(v);
  if (!(step > 0) || !std::isfinite(step) || s.empty()) return {};
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  const double first = std::ceil(s.front() / step - 1e-9), last = std::floor(s.back() / step + 1e-9);
  if (!(last - first <= 10000)) return {};
  std::vector<double> out;
  for (double k = first; k <= last; k += 1) {
    const double m = k * step;
    auto it = std::lower_bound(s.begin(), s.end(), m);
    double nearest = it == s.end() ? s.back() : *it;
    if (it != s.begin() && (it == s.end() || m - *(it - 1) < *it - m)) nearest = *(it - 1);
    if (std::abs(nearest - m) <= 0.5 * step * (1 + 1e-9) && (out.empty() || out.back() != nearest))
      out.push_back(nearest);
  }
  return out;
}

std::string speed_decimal(double v) { return fmt::format("{}", v); }

std::vector<double> sweep_speeds(const RootPlotData& data) {
  std::vector<double> v;
  const RootBranch* longest = nullptr;
  for (const auto& b : data.branches) {
    v.insert(v.end(), b.V.begin(), b.V.end());
    if (!longest || b.V.size() > longest->V.size()) longest = &b;
  }
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  if (longest && longest->V.size() > 1 && longest->V.front() > longest->V.back())
    std::reverse(v.begin(), v.end());
  return v;
}

namespace {

// The Re and Im axes: the ranges given, else the bulk of the points drawn (one group per
// branch) with about `re_ticks` and `im_ticks` ticks; `below`: the room under Im = 0.
std::pair<Range, Range> root_axes(const RootPlotOptions& o, const std::vector<std::vector<double>>& res,
                                  const std::vector<std::vector<double>>& ims, int re_ticks,
                                  int im_ticks, double below = 0.03) {
  Range rr{-1, 1}, ir{0, 1};
  if (auto g = given(o.re_range)) {
    rr = *g;
  } else if (auto b = bulk_range_of(res)) {
    rr = decay_range(*b, re_ticks);
  }
  if (auto g = given(o.im_range)) {
    ir = *g;
  } else if (auto b = bulk_range_of(ims)) {
    ir = frequency_range(*b, im_ticks, below);
  }
  return {rr, ir};
}

// The sweep's speeds inside the V range given (all without one).
std::vector<double> windowed(std::vector<double> speeds, const RootPlotOptions& o) {
  if (o.v_range)
    std::erase_if(speeds, [&](double v) { return v < o.v_range->first || v > o.v_range->second; });
  return speeds;
}

// The speeds that get a dot: round speeds giving at most max_markers along the sweep (every
// speed of a sweep with no speed near a round value).
std::vector<double> marker_speeds(const std::vector<double>& speeds, const RootPlotOptions& o) {
  if (speeds.empty()) return {};
  const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
  auto r = round_speeds(speeds, nice_step(*hi - *lo, std::max(o.max_markers, 1)));
  if (r.size() < 2) r = speeds;
  std::sort(r.begin(), r.end());
  return r;
}

// The speeds labelled on the root locus: the report's every tenth speed with its symbols
// (on a sweep of up to 100 speeds, the report's own size; beyond, the symbols' legend names
// them and the labels are as without symbols), else round speeds at a nice step giving at most max_speed_labels along the sweep, and the
// first and last speeds where no round one lies within half a step (so a branch's ends are
// named: V=0.5 where the sweep starts at 0.5 m/s, V=17.5 at the end of 10, 12.5, 15, 17.5).
std::vector<double> label_speeds(const std::vector<double>& speeds, const RootPlotOptions& o) {
  std::vector<double> r;
  if (o.symbol_cycling && speeds.size() <= 100) {
    for (std::size_t iv = 10; iv <= speeds.size(); iv += 10) r.push_back(speeds[iv - 1]);
  } else if (!speeds.empty()) {
    const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
    const double step = nice_step(*hi - *lo, std::max(o.max_speed_labels, 1));
    r = round_speeds(speeds, step);
    for (double end : {*lo, *hi})
      if (std::none_of(r.begin(), r.end(), [&](double v) { return std::abs(v - end) < 0.5 * step; }))
        r.push_back(end);
  }
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end()), r.end());
  return r;
}

bool listed(const std::vector<double>& sorted, double v) {
  return std::binary_search(sorted.begin(), sorted.end(), v);
}

// A branch's dots: a series of the points at the marker speeds, no line, not counted off
// scale (its line series is).
Series dot_series(const Series& line, const std::vector<double>& V, const std::vector<double>& marked,
                  const RootPlotOptions& o) {
  Series d;
  d.colour = line.colour;
  d.line_width = 0;
  d.marker = Marker::dot;
  d.marker_size = 5;
  d.count_off_scale = false;
  d.marker_spacing = o.marker_spacing;
  for (std::size_t j = 0; j < V.size() && j < line.x.size(); ++j) {
    if (!listed(marked, V[j]) || !std::isfinite(line.x[j]) || !std::isfinite(line.y[j])) continue;
    d.x.push_back(line.x[j]);
    d.y.push_back(line.y[j]);
  }
  return d;
}

bool is_partner(const RootPlotData& data, const std::string& mode) {
  if (mode.size() < 2 || mode.back() != 'c') return false;
  const std::string base = mode.substr(0, mode.size() - 1);
  return std::any_of(data.branches.begin(), data.branches.end(),
                     [&](const RootBranch& b) { return b.mode == base; });
}

}  // namespace

SpeedPanels speed_panels(Range vr, Range rr, Range ir) {
  Panel freq, decay;
  freq.x = {"wind speed V (m/s)", vr, 10, false};
  decay.x = freq.x;
  freq.y = {"Im(\u03bb) (rad/s)", ir, 7, false};
  decay.y = {"Re(\u03bb) (1/s): > 0 grows", rr, 7, true};
  freq.off_scale = {"frequency", "frequencies", false};
  decay.off_scale = {"growth rate", "growth rates", false};

  if (rr.hi > 0) {
    decay.shades.push_back({vr, {0, rr.hi}, kUnstableTint, 0.07});
    Label lab;
    lab.text = "Re(\u03bb) > 0: unstable";
    for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) lab.at.push_back({vr.lo + f * (vr.hi - vr.lo), 0.5 * rr.hi});
    lab.around = false;
    lab.halo = false;  // on the tint, no backing needed
    lab.within = std::make_pair(Point{vr.lo, 0.0}, Point{vr.hi, rr.hi});
    lab.colour = {0.6, 0.25, 0.0};
    lab.size = 14;
    lab.priority = -1;
    decay.labels.push_back(lab);
  }
  decay.rules.push_back({false, 0.0, kBlack, 1.3, {}});
  return {std::move(freq), std::move(decay)};
}

Figure speed_plot_figure(const RootPlotData& data, const RootPlotOptions& o) {
  check_input(data, o);
  const auto speeds = sweep_speeds(data);
  const auto marked = marker_speeds(windowed(speeds, o), o);

  // Automatic scales from the drawn points (Im >= 0) inside the V window.
  std::vector<double> vs;
  std::vector<std::vector<double>> res(data.branches.size()), ims(data.branches.size());
  std::vector<bool> shown(data.branches.size(), false);
  for (std::size_t i = 0; i < data.branches.size(); ++i) {
    const auto& b = data.branches[i];
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      if (!is_drawn_root(b.re[j], b.im[j])) continue;
      shown[i] = true;
      vs.push_back(b.V[j]);
      if (o.v_range && (b.V[j] < o.v_range->first || b.V[j] > o.v_range->second)) continue;
      res[i].push_back(b.re[j]);
      ims[i].push_back(std::max(b.im[j], 0.0));
    }
  }
  const auto styles = branch_styles(data, shown);
  Range vr{0, 1};
  if (auto g = given(o.v_range)) {
    vr = *g;
  } else if (!vs.empty()) {
    const auto [lo, hi] = std::minmax_element(vs.begin(), vs.end());
    vr = padded_nice_range({*lo, *hi}, 10);
  }
  const auto [rr, ir] = root_axes(o, res, ims, 7, 7);

  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  fig.title = title_of(data);
  fig.subtitle = "Frequency (above) and growth rate (below) of each root against wind speed "
                 "(program VPLOT); roots with Im(\u03bb) \u2265 0";
  if (o.symbol_cycling) fig.subtitle += "; symbols at every tenth speed";
  fig.share_x = true;
  auto [freq, decay] = speed_panels(vr, rr, ir);

  for (std::size_t i = 0; i < data.branches.size(); ++i) {
    const auto& b = data.branches[i];
    Series f{b.mode, b.V, {}, styles[i].colour, 2.0, styles[i].dash, Marker::none, 5, true};
    Series d = f;
    f.y.resize(b.V.size());
    d.y.resize(b.V.size());
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      const bool drawn = is_drawn_root(b.re[j], b.im[j]);
      f.y[j] = drawn ? std::max(b.im[j], 0.0) : kNaN;
      d.y[j] = drawn ? b.re[j] : kNaN;
      if (drawn && o.symbol_cycling) {
        const int k = symbol_number(sweep_index(speeds, b.V[j]));
        const Marker m = k > 0 ? nasa_symbol(k) : Marker::plus;
        const double size = k > 0 ? 14 : 8;
        freq.marks.push_back({{b.V[j], f.y[j]}, m, styles[i].colour, size, false});
        decay.marks.push_back({{b.V[j], d.y[j]}, m, styles[i].colour, size, false});
      }
    }
    if (!o.symbol_cycling) {
      freq.series.push_back(dot_series(f, b.V, marked, o));
      decay.series.push_back(dot_series(d, b.V, marked, o));
    }
    freq.series.push_back(std::move(f));
    decay.series.push_back(std::move(d));
  }

  for (const auto& c : data.critical) {
    const Rule rule{true, c.V, kDarkGrey, 1.4, {7, 5}};
    freq.rules.push_back(rule);
    decay.rules.push_back(rule);
    const Marker m = critical_marker(c);
    freq.marks.push_back({{c.V, std::max(c.im, 0.0)}, m, kBlack, 17, true});
    decay.marks.push_back({{c.V, c.re}, m, kBlack, 17, true});
    Label lab;
    lab.text = speed_text(c.V);
    const double ytop = ir.hi - 0.06 * (ir.hi - ir.lo);
    lab.at = {{c.V, ytop}, {c.V, ir.lo + 0.5 * (ir.hi - ir.lo)}, {c.V, ir.lo + 0.3 * (ir.hi - ir.lo)}};
    lab.size = 15;
    lab.priority = 10;
    freq.labels.push_back(lab);
  }

  fig.legend = legend_for(data, styles, o, speeds, shown);
  if (fig.legend.empty()) fig.legend_place = LegendPlace::none;  // not the series fallback
  fig.panels = {std::move(freq), std::move(decay)};
  return fig;
}

std::optional<ZoomWindow> zoom_window(const RootPlotData& data, const RootPlotOptions& o,
                                      Range main_re, Range main_im) {
  if (!o.zoom) return std::nullopt;
  const RootBranch* best = nullptr;
  double best_re = 0, best_abs = 0;
  std::vector<double> best_res, best_ims;
  for (const auto& b : data.branches) {
    std::vector<double> res, ims, mags;
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      if (!is_drawn_root(b.re[j], b.im[j])) continue;
      if (o.v_range && (b.V[j] < o.v_range->first || b.V[j] > o.v_range->second)) continue;
      res.push_back(b.re[j]);
      ims.push_back(std::max(b.im[j], 0.0));
      mags.push_back(std::hypot(b.re[j], b.im[j]));
    }
    if (res.size() < 2) continue;
    const double mr = median_of(res), ma = median_of(mags);
    if (!best || mr > best_re || (mr == best_re && ma < best_abs)) {
      best = &b;
      best_re = mr;
      best_abs = ma;
      best_res = std::move(res);
      best_ims = std::move(ims);
    }
  }
  if (!best) return std::nullopt;
  const auto re_bulk = bulk_range(best_res), im_bulk = bulk_range(best_ims);
  ZoomWindow z{best->mode, decay_range({std::min(re_bulk->lo, 0.0), re_bulk->hi}, 6),
               frequency_range(*im_bulk, 6, 0.06)};
  // A margin left of the branch too, so its symbols and labels are not cut by the frame.
  z.re.lo -= 0.04 * (z.re.hi - z.re.lo);
  const bool small = z.re.hi - z.re.lo < (main_re.hi - main_re.lo) / 3 &&
                     z.im.hi - z.im.lo < (main_im.hi - main_im.lo) / 3;
  if (!small) return std::nullopt;
  return z;
}

namespace {

// Everything of the root locus that lies in the window re x im: shade, axes, rays, branches
// with dots and speed labels, critical speeds. `rays_labelled`: the rays carry their zeta.
Panel locus_panel(const RootPlotData& data, const RootPlotOptions& o,
                  const std::vector<BranchStyle>& styles, const std::vector<double>& speeds,
                  const std::vector<double>& marked, const std::vector<double>& labelled,
                  Range rr, Range ir, bool main) {
  auto in_window = [&](double v) {
    return !o.v_range || (v >= o.v_range->first && v <= o.v_range->second);
  };
  Panel p;
  p.x = {"Re(\u03bb) (1/s): > 0 grows", rr, main ? 10 : 6, true};
  p.y = {"Im(\u03bb) (rad/s)", ir, main ? 8 : 6, false};
  if (main) p.off_scale = {"root", "roots", true};

  if (rr.hi > 0) {
    p.shades.push_back({{0, rr.hi}, ir, kUnstableTint, 0.07});
    Label lab;
    lab.text = "unstable";
    for (double f : {0.95, 0.8, 0.6, 0.4}) lab.at.push_back({0.5 * rr.hi, ir.lo + f * (ir.hi - ir.lo)});
    lab.around = false;
    lab.halo = false;  // on the tint, no backing needed
    lab.within = std::make_pair(Point{0.0, ir.lo}, Point{rr.hi, ir.hi});
    lab.colour = {0.6, 0.25, 0.0};
    lab.size = 14;
    lab.priority = -1;
    p.labels.push_back(lab);
  }
  p.rules.push_back({false, 0.0, kDarkGrey, 1.0, {}});  // real axis
  p.rules.push_back({true, 0.0, kBlack, 1.3, {}});      // imaginary axis

  // Rays of constant damping ratio, from the origin to where they leave the panel.
  if (rr.lo < 0 && ir.hi > 0) {
    for (double z : kZetas) {
      const double dx = -z, dy = std::sqrt(1 - z * z);
      const double t = std::min(rr.lo / dx, ir.hi / dy);
      p.segments.push_back({{0, 0}, {t * dx, t * dy}, {0.6, 0.6, 0.6}, 1.1, {5, 4}});
      Label lab;
      lab.text = fmt::format("\u03b6 = {:g}", z);
      for (double f : {0.93, 0.86, 0.78, 0.7, 0.62, 0.54, 0.46})
        lab.at.push_back({f * t * dx, f * t * dy});
      lab.around = false;
      lab.colour = {0.35, 0.35, 0.35};
      lab.size = 13;
      lab.priority = main ? 5 : -2;
      p.labels.push_back(lab);
    }
  }

  const double im_span = ir.hi - ir.lo;
  for (std::size_t i = 0; i < data.branches.size(); ++i) {
    const auto& b = data.branches[i];
    const bool partner = is_partner(data, b.mode);
    Series se{main ? b.mode : std::string(), {}, {}, styles[i].colour, 2.0, styles[i].dash,
              Marker::none, 5, main};
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      const bool drawn = is_drawn_root(b.re[j], b.im[j]) && in_window(b.V[j]);
      se.x.push_back(drawn ? b.re[j] : kNaN);
      se.y.push_back(drawn ? std::max(b.im[j], 0.0) : kNaN);
      if (!drawn) continue;
      const Point at{se.x.back(), se.y.back()};
      if (o.symbol_cycling) {
        const int k = symbol_number(sweep_index(speeds, b.V[j]));
        p.marks.push_back({at, k > 0 ? nasa_symbol(k) : Marker::plus, styles[i].colour,
                           k > 0 ? 14.0 : 8.0, false});
      }
      if (!listed(labelled, b.V[j])) continue;
      Label lab;
      lab.text = short_speed(b.V[j]);
      lab.at = {at};
      lab.colour = styles[i].colour;
      lab.size = 14;
      lab.gap = o.symbol_cycling ? 10 : 7;
      lab.priority = 1;
      // On the real axis, where a pair's two real roots run side by side, a branch's labels
      // go above the axis and its conjugate partner's below, so the two rows do not mix.
      if (at.y <= 1e-9 * im_span) {
        lab.within = partner ? std::make_pair(Point{rr.lo, ir.lo}, Point{rr.hi, 0.0})
                             : std::make_pair(Point{rr.lo, 0.0}, Point{rr.hi, ir.hi});
      }
      p.labels.push_back(lab);
    }
    if (!o.symbol_cycling) p.series.push_back(dot_series(se, b.V, marked, o));
    p.series.push_back(std::move(se));
  }

  for (const auto& c : data.critical) {
    if (!in_window(c.V)) continue;
    p.marks.push_back({{c.re, std::max(c.im, 0.0)}, critical_marker(c), kBlack, 17, true});
    Label lab;
    lab.text = speed_text(c.V);
    lab.at = {{c.re, std::max(c.im, 0.0)}};
    lab.gap = 11;
    lab.priority = 10;
    p.labels.push_back(lab);
  }
  return p;
}

}  // namespace

Figure root_locus_figure(const RootPlotData& data, const RootPlotOptions& o) {
  check_input(data, o);
  const auto speeds = sweep_speeds(data);
  const auto marked = marker_speeds(windowed(speeds, o), o);
  const auto labelled = label_speeds(windowed(speeds, o), o);
  auto in_window = [&](double v) {
    return !o.v_range || (v >= o.v_range->first && v <= o.v_range->second);
  };

  std::vector<std::vector<double>> res(data.branches.size()), ims(data.branches.size());
  std::vector<bool> shown(data.branches.size(), false);
  bool partner_on_axis = false;  // a partner's labels go below the real axis: room for them
  for (std::size_t i = 0; i < data.branches.size(); ++i) {
    const auto& b = data.branches[i];
    const bool partner = is_partner(data, b.mode);
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      if (!is_drawn_root(b.re[j], b.im[j]) || !in_window(b.V[j])) continue;
      shown[i] = true;
      res[i].push_back(b.re[j]);
      ims[i].push_back(std::max(b.im[j], 0.0));
      partner_on_axis = partner_on_axis || (partner && listed(labelled, b.V[j]));
    }
  }
  const auto styles = branch_styles(data, shown);
  const auto [rr, ir] = root_axes(o, res, ims, 10, 8, partner_on_axis ? 0.06 : 0.03);
  const auto zoom = zoom_window(data, o, rr, ir);

  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  fig.title = title_of(data);
  fig.subtitle = "Root locus with wind speed V as parameter (program RTLOCUS); roots with "
                 "Im(\u03bb) \u2265 0; rays of constant damping ratio \u03b6";
  fig.share_x = false;
  Panel p = locus_panel(data, o, styles, speeds, marked, labelled, rr, ir, true);
  fig.panels.push_back(std::move(p));
  if (zoom) {
    // The zoom's window, outlined on the main panel.
    auto& main = fig.panels.front();
    const Colour edge{0.2, 0.2, 0.2};
    const Point c00{zoom->re.lo, zoom->im.lo}, c10{zoom->re.hi, zoom->im.lo},
        c11{zoom->re.hi, zoom->im.hi}, c01{zoom->re.lo, zoom->im.hi};
    for (const auto& [a, b] : {std::pair{c00, c10}, {c10, c11}, {c11, c01}, {c01, c00}})
      main.segments.push_back({a, b, edge, 1.2, {3, 3}});
    Panel z = locus_panel(data, o, styles, speeds, marked, labelled, zoom->re, zoom->im, false);
    // The box is a few pixels at the origin when the zoom is much smaller than the window.
    const bool tiny = zoom->re.hi - zoom->re.lo < 0.05 * (rr.hi - rr.lo) &&
                      zoom->im.hi - zoom->im.lo < 0.05 * (ir.hi - ir.lo);
    z.caption = fmt::format("Zoom on the least-stable roots ({}): {}",
                            tiny ? "at the origin at left" : "box at left", zoom->mode);
    z.weight = 0.55;
    fig.panels.push_back(std::move(z));
    fig.side_by_side = true;
    fig.legend_panel = 0;
  }
  fig.legend = legend_for(data, styles, o, speeds, shown);
  if (fig.legend.empty()) fig.legend_place = LegendPlace::none;  // not the series fallback
  return fig;
}
PlotReport write_speed_plot(const RootPlotData& data, const RootPlotOptions& options,
                            const std::filesystem::path& stem) {
  const Figure fig = speed_plot_figure(data, options);
  PlotReport r;
  r.figure = write_figure(fig, stem);
  r.v = r.figure.panels.at(0).x;
  r.im = r.figure.panels.at(0).y;
  r.re = r.figure.panels.at(1).y;
  r.off_scale_im = r.figure.panels[0].off_y;
  r.off_scale_re = r.figure.panels[1].off_y;
  r.off_scale = r.off_scale_im + r.off_scale_re;
  return r;
}

PlotReport write_root_locus(const RootPlotData& data, const RootPlotOptions& options,
                            const std::filesystem::path& stem) {
  const Figure fig = root_locus_figure(data, options);
  PlotReport r;
  r.figure = write_figure(fig, stem);
  r.re = r.figure.panels.at(0).x;
  r.im = r.figure.panels.at(0).y;
  r.off_scale_re = r.figure.panels[0].off_x;
  r.off_scale_im = r.figure.panels[0].off_y;
  r.off_scale = r.off_scale_re + r.off_scale_im;
  if (r.figure.panels.size() > 1) {
    r.zoom_re = r.figure.panels[1].x;
    r.zoom_im = r.figure.panels[1].y;
    const auto z = zoom_window(data, options, r.re, r.im);
    if (z) r.zoom_mode = z->mode;
  }
  return r;
}

}  // namespace kytoon::render
