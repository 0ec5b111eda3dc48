// The cairo backend of render/chart.h: layout (ranges, ticks, margins, legend and label
// places), computed once with a measuring context, then the same drawing code run on an
// image surface (PNG) and an SVG surface, so the two files show the same picture.
#include "render/chart.h"

#include "render/drawing_error.h"
#include "render/png_writer.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace kytoon::render {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Palette, symbols, ticks (no cairo)

Colour series_colour(std::size_t i) {
  static constexpr std::array<Colour, 7> kOkabeIto{{
      {0.000, 0.447, 0.698},  // blue #0072B2
      {0.835, 0.369, 0.000},  // vermillion #D55E00
      {0.000, 0.620, 0.451},  // bluish green #009E73
      {0.800, 0.475, 0.655},  // reddish purple #CC79A7
      {0.902, 0.624, 0.000},  // orange #E69F00
      {0.337, 0.706, 0.914},  // sky blue #56B4E9
      {0.000, 0.000, 0.000},  // black
  }};
  return kOkabeIto[i % kOkabeIto.size()];
}

Marker nasa_symbol(int k) {
  static constexpr std::array<Marker, 10> kSequence{
      Marker::circle,         Marker::square,   Marker::diamond,   Marker::triangle,
      Marker::right_triangle, Marker::quadrant, Marker::dog_house, Marker::fan,
      Marker::long_diamond,   Marker::house};
  const int i = ((k - 1) % 10 + 10) % 10;
  return kSequence[static_cast<std::size_t>(i)];
}

std::string marker_name(Marker m) {
  switch (m) {
    case Marker::none: return "";
    case Marker::plus: return "plus";
    case Marker::dot: return "dot";
    case Marker::cross: return "cross";
    case Marker::star: return "star";
    case Marker::circle: return "circle";
    case Marker::square: return "square";
    case Marker::diamond: return "diamond";
    case Marker::triangle: return "triangle";
    case Marker::right_triangle: return "rt trngl";
    case Marker::quadrant: return "quadrant";
    case Marker::dog_house: return "dog house";
    case Marker::fan: return "fan";
    case Marker::long_diamond: return "lng dmnd";
    case Marker::house: return "house";
  }
  return "";
}

// Ticks of one axis are at most this many, whatever the range.
constexpr int kMaxTicks = 64;

double nice_step(double span, int target) {
  if (!(span > 0) || !std::isfinite(span)) return 1;
  target = std::clamp(target, 1, kMaxTicks - 1);
  const double raw = span / target;
  double decade = std::pow(10.0, std::floor(std::log10(raw)));
  if (!(decade > 0) || !std::isfinite(decade)) return span;
  // Rounding in log10/pow can leave the decade a hair off; walk the 1-2-5 ladder from one
  // decade below so the smallest admissible step is found exactly.
  decade /= 10;
  for (int i = 0; i < 12; ++i) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double step = m * decade;
      if (span / step <= target * (1 + 1e-9)) return step;
    }
    decade *= 10;
  }
  return span;
}

// At most kMaxTicks ticks; none for a range that is not finite with lo < hi (its span too).
std::vector<double> nice_ticks(Range r, int target) {
  std::vector<double> ticks;
  if (!(r.hi > r.lo) || !std::isfinite(r.lo) || !std::isfinite(r.hi) ||
      !std::isfinite(r.hi - r.lo))
    return ticks;
  const double step = nice_step(r.hi - r.lo, target);
  const double first = std::ceil(r.lo / step - 1e-9);
  const double last = std::floor(r.hi / step + 1e-9);
  // k * step must be exact integers apart: refuse steps below the resolution of the bounds.
  if (!(last - first < kMaxTicks) || !(first + 1 > first) || !(last - 1 < last)) return ticks;
  for (double k = first; k <= last; k += 1) {
    double v = k * step;
    if (std::abs(v) < 1e-9 * step) v = 0;  // no -0 and no 1e-17 from k * step
    ticks.push_back(v);
  }
  return ticks;
}

Range nice_range(Range r, int target) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || !std::isfinite(r.hi - r.lo)) return {0, 1};
  if (r.lo > r.hi) std::swap(r.lo, r.hi);
  if (r.hi - r.lo <= 1e-12 * std::max(std::abs(r.lo), std::abs(r.hi))) {
    const double w = r.lo == 0 ? 1 : 0.1 * std::abs(r.lo);
    r = {r.lo - w, r.hi + w};
  }
  const double step = nice_step(r.hi - r.lo, target);
  Range out{step * std::floor(r.lo / step + 1e-9), step * std::ceil(r.hi / step - 1e-9)};
  if (std::abs(out.lo) < 1e-9 * step) out.lo = 0;
  if (std::abs(out.hi) < 1e-9 * step) out.hi = 0;
  return out;
}

Range padded_nice_range(Range data, int target) {
  Range r = nice_range(data, target);
  const double span = r.hi - r.lo;
  const double lo = std::min(data.lo, data.hi), hi = std::max(data.lo, data.hi);
  if (lo - r.lo < 0.01 * span) r.lo -= 0.02 * span;
  if (r.hi - hi < 0.01 * span) r.hi += 0.02 * span;
  return r;
}

std::string tick_label(double value, double step) {
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    // Decimals for the step's leading digit: 0.5 -> 1, 0.25 never occurs (1-2-5), 0.02 -> 2.
    decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  }
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0;
  std::string s = fmt::format("{:.{}f}", std::abs(value), decimals);
  if (value < 0) s = "\u2212" + s;  // U+2212 MINUS SIGN
  return s;
}

namespace {

// Exponents of the powers of ten that are positive finite doubles (10^-323 is subnormal).
constexpr int kMinExponent = -323, kMaxExponent = 308;

// The double nearest 10^e: strtod of "1e<e>" rounds correctly, where pow(10, e) may not.
double power_of_ten(int e) { return std::strtod(fmt::format("1e{}", e).c_str(), nullptr); }

}  // namespace

Range decade_range(Range data) {
  double lo = std::min(data.lo, data.hi), hi = std::max(data.lo, data.hi);
  if (!(hi > 0) || !std::isfinite(hi)) return {1, 10};
  if (!(lo > 0) || !std::isfinite(lo)) lo = hi;
  // log10 may land a hair off for a power of ten (and far off for subnormals): the
  // exponents are corrected by comparing the doubles themselves.
  int e0 = static_cast<int>(std::floor(std::log10(lo)));
  int e1 = static_cast<int>(std::ceil(std::log10(hi)));
  e0 = std::clamp(e0, kMinExponent, kMaxExponent);
  e1 = std::clamp(e1, kMinExponent, kMaxExponent);
  while (e0 > kMinExponent && power_of_ten(e0) > lo) --e0;
  while (e0 < kMaxExponent && power_of_ten(e0 + 1) <= lo) ++e0;
  while (e1 < kMaxExponent && power_of_ten(e1) < hi) ++e1;
  while (e1 > kMinExponent && power_of_ten(e1 - 1) >= hi) --e1;
  if (e0 == e1) {
    --e0;
    ++e1;
  }
  e0 = std::clamp(e0, kMinExponent, kMaxExponent - 1);
  e1 = std::clamp(e1, e0 + 1, kMaxExponent);
  return {power_of_ten(e0), power_of_ten(e1)};
}

std::string power_of_ten_label(int exponent) {
  static constexpr std::array<const char*, 10> kSuperscript{
      "\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
      "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string s = "10";
  if (exponent < 0) s += "\u207b";  // U+207B SUPERSCRIPT MINUS
  for (char c : std::to_string(std::abs(exponent))) s += kSuperscript[static_cast<std::size_t>(c - '0')];
  return s;
}

LogTicks log_ticks(Range r, int target) {
  LogTicks t;
  if (!(r.lo > 0) || !(r.hi > r.lo) || !std::isfinite(r.hi)) return t;
  target = std::clamp(target, 1, kMaxTicks - 1);
  const double l0 = std::log10(r.lo), l1 = std::log10(r.hi);
  const double tol = 1e-9 * std::max(1.0, l1 - l0);  // of a decade, for bounds at a power of ten
  auto in_range = [&](double v) {
    const double l = std::log10(v);
    return l >= l0 - tol && l <= l1 + tol;
  };
  const int e0 = static_cast<int>(std::ceil(l0 - tol)), e1 = static_cast<int>(std::floor(l1 + tol));
  if (e1 - e0 >= 1) {
    const int k = static_cast<int>(std::max(1.0, nice_step(e1 - e0, target)));
    for (int e = e0; e <= e1; ++e)
      if (e % k == 0) {
        t.major.push_back(power_of_ten(e));
        t.labels.push_back(power_of_ten_label(e));
      }
    if (k == 1) {
      for (int e = e0 - 1; e <= e1; ++e)
        for (int m = 2; m <= 9; ++m) {
          const double v = m * power_of_ten(e);
          if (std::isfinite(v) && in_range(v)) t.minor.push_back(v);
        }
      if (t.major.size() + t.minor.size() > static_cast<std::size_t>(kMaxTicks)) t.minor.clear();
    }
    return t;
  }
  // About a decade or less: mantissas 1, 2, 5 (else 1 ... 9) times the powers of ten.
  for (const std::vector<int>& mantissas : {std::vector<int>{1, 2, 5}, std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    std::vector<double> v;
    for (int e = e0 - 1; e <= e1; ++e)
      for (int m : mantissas) {
        const double x = m * power_of_ten(e);
        if (std::isfinite(x) && x > 0 && in_range(x)) v.push_back(x);
      }
    if (v.size() < 2) continue;
    if (v.size() > static_cast<std::size_t>(target) + 1) break;
    for (double x : v) {
      t.major.push_back(x);
      t.labels.push_back(tick_label(x, power_of_ten(static_cast<int>(std::floor(std::log10(x) + 1e-9)))));
    }
    return t;
  }
  const double step = nice_step(r.hi - r.lo, target);
  for (double x : nice_ticks(r, target))
    if (x > 0) {
      t.major.push_back(x);
      t.labels.push_back(tick_label(x, step));
    }
  return t;
}

// ---------------------------------------------------------------------------------------
// Geometry helpers

namespace {

bool overlaps(const Box& a, const Box& b, double margin = 0) {
  return a.x0 < b.x1 + margin && b.x0 < a.x1 + margin && a.y0 < b.y1 + margin &&
         b.y0 < a.y1 + margin;
}
bool contains(const Box& b, double x, double y) {
  return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
}
bool inside(const Box& inner, const Box& outer) {
  return inner.x0 >= outer.x0 && inner.x1 <= outer.x1 && inner.y0 >= outer.y0 &&
         inner.y1 <= outer.y1;
}
Box grown(const Box& b, double d) { return {b.x0 - d, b.y0 - d, b.x1 + d, b.y1 + d}; }

// Liang-Barsky: the part of segment a-b inside box r, if any.
std::optional<std::pair<Point, Point>> clip_segment(Point a, Point b, const Box& r) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const std::array<double, 4> p{-dx, dx, -dy, dy};
  const std::array<double, 4> q{a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (std::size_t i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return std::nullopt;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      if (t0 > t1) return std::nullopt;
    }
  }
  return std::make_pair(Point{a.x + t0 * dx, a.y + t0 * dy}, Point{a.x + t1 * dx, a.y + t1 * dy});
}

// A value on a linear axis, or its log10 on a logarithmic one (-inf for v <= 0).
double scaled(double v, bool log) {
  if (!log) return v;
  if (v > 0) return std::log10(v);
  return v <= 0 ? -std::numeric_limits<double>::infinity() : v;
}

// Pixel mapping of one panel.
struct Transform {
  Box area;
  Range x, y;
  bool logx = false, logy = false;
  double px(double v) const {
    const double a = scaled(x.lo, logx), b = scaled(x.hi, logx);
    return area.x0 + (scaled(v, logx) - a) / (b - a) * (area.x1 - area.x0);
  }
  double py(double v) const {
    const double a = scaled(y.lo, logy), b = scaled(y.hi, logy);
    return area.y1 - (scaled(v, logy) - a) / (b - a) * (area.y1 - area.y0);
  }
  // A data point that can be drawn: finite, and > 0 on a logarithmic axis.
  bool drawable(double vx, double vy) const {
    return std::isfinite(vx) && std::isfinite(vy) && (!logx || vx > 0) && (!logy || vy > 0);
  }
  // Pixels per decade of a logarithmic axis.
  double px_per_decade_x() const { return (area.x1 - area.x0) / (scaled(x.hi, true) - scaled(x.lo, true)); }
  double px_per_decade_y() const { return (area.y1 - area.y0) / (scaled(y.hi, true) - scaled(y.lo, true)); }
};

struct FontSpec {
  double size = 15;
  bool bold = false;
};

struct TextMetrics {
  double width = 0, ascent = 0, descent = 0;
  double height() const { return ascent + descent; }
};

// Shared by the measuring context and the drawing contexts, so text metrics (and thus the
// layout) do not depend on the surface: no hinting of outlines or metrics.
struct FontOptions {
  cairo_font_options_t* p = cairo_font_options_create();
  FontOptions() {
    cairo_font_options_set_hint_style(p, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(p, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_antialias(p, CAIRO_ANTIALIAS_GRAY);
  }
  ~FontOptions() { cairo_font_options_destroy(p); }
  FontOptions(const FontOptions&) = delete;
  FontOptions& operator=(const FontOptions&) = delete;
};

void set_font(cairo_t* cr, const FontSpec& f) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.size);
}

TextMetrics measure(cairo_t* cr, const std::string& s, const FontSpec& f) {
  set_font(cr, f);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  return {te.x_advance, fe.ascent, fe.descent};
}

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using CairoPtr = std::unique_ptr<cairo_t, CairoDeleter>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;

void check(cairo_status_t status, const char* /*function*/, const fs::path& file) {
  check_drawing(status, "the figure", file);
}

// ---------------------------------------------------------------------------------------
// Layout

struct PlacedText {
  std::string text;
  Box box;
  FontSpec font;
  Colour colour;
  double ascent = 0;
  bool halo = false;
};

struct PanelLayout {
  Transform t;
  std::vector<double> xticks, yticks;            // labelled ticks
  std::vector<std::string> xtick_labels, ytick_labels;
  std::vector<double> xminor, yminor;            // unlabelled ticks of logarithmic axes
  bool x_labels = true;           // tick labels and axis label under this panel
  std::vector<Point> data_points;  // px: series points and marks (for placement costs)
  std::vector<std::pair<Point, Point>> data_pieces;  // px: clipped line pieces and rules
  std::vector<PlacedText> labels;
  std::optional<PlacedText> note;
  std::optional<PlacedText> caption;
  std::vector<std::vector<Point>> markers;        // px: the symbols of each series
  double ylabel_x = 0;            // left edge of the rotated y label
  PanelReport report;
};

struct Layout {
  double s = 1;                   // scale of sizes: 1 at 1400 x 1000
  FontSpec title_font, subtitle_font, axis_font, tick_font, legend_font, note_font;
  double tick_len = 6, pad = 16;
  std::vector<PanelLayout> panels;
  std::vector<LegendEntry> legend;
  std::optional<Box> legend_box;
  double legend_row = 0;          // px per legend entry
  double legend_sample = 0;       // px length of the line sample
  TextMetrics title_m, subtitle_m, axis_m, tick_m;
  double title_y = 0;             // baseline of the title
  double subtitle_y = 0;          // baseline of the subtitle
  double ylabel_x = 0;            // left edge of the rotated y labels
  int labels_skipped = 0;
  int legend_covered = 0;
};

bool finite(double v) { return std::isfinite(v); }

// Series data range of a panel (finite points only), and whether there is any.
struct DataExtent {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void add(double v) {
    if (!finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

Range resolve(const Axis& axis, DataExtent e) {
  if (axis.range) {
    const Range& r = *axis.range;
    if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo < r.hi && std::isfinite(r.hi - r.lo)))
      throw std::invalid_argument(fmt::format("chart: the axis range [{}, {}] is not finite with "
                                              "lo < hi", r.lo, r.hi));
    if (axis.log && !(r.lo > 0))
      throw std::invalid_argument(fmt::format("chart: the logarithmic axis range [{}, {}] does "
                                              "not have lo > 0", r.lo, r.hi));
    return r;
  }
  if (axis.log) return e.empty() ? Range{1, 10} : decade_range({e.lo, e.hi});
  if (axis.include_zero) e.add(0);
  if (e.empty()) return {0, 1};
  return padded_nice_range({e.lo, e.hi}, axis.target_ticks);
}

std::vector<LegendEntry> legend_entries(const Figure& fig) {
  if (!fig.legend.empty()) return fig.legend;
  std::vector<LegendEntry> out;
  for (const auto& p : fig.panels)
    for (const auto& s : p.series) {
      if (s.name.empty()) continue;
      if (std::any_of(out.begin(), out.end(), [&](const LegendEntry& e) { return e.text == s.name; }))
        continue;
      out.push_back({s.name, s.colour, s.line_width, s.dash, s.marker, s.marker_size, false});
    }
  return out;
}

int covered(const PanelLayout& pl, const Box& b) {
  int n = 0;
  for (const auto& p : pl.data_points)
    if (contains(b, p.x, p.y)) ++n;
  for (const auto& [a, c] : pl.data_pieces)
    if (clip_segment(a, c, b)) ++n;
  return n;
}

// Coarsens a tick set until neighbouring labels keep `min_gap` px between them.
void fit_ticks(Range r, int target, double px_per_unit, double min_gap,
               const std::function<double(const std::string&)>& extent,
               std::vector<double>& ticks, double& step) {
  for (int tgt = target; tgt >= 1; --tgt) {
    step = nice_step(r.hi - r.lo, tgt);
    ticks = nice_ticks(r, tgt);
    double widest = 0;
    for (double v : ticks) widest = std::max(widest, extent(tick_label(v, step)));
    if (step * px_per_unit >= widest + min_gap) return;
  }
}

// The multiples of `step` inside r (to 1e-9 of a step), when they are at most kMaxTicks.
std::optional<std::vector<double>> step_ticks(Range r, double step) {
  if (!(step > 0) || !std::isfinite(step) || !(r.hi > r.lo)) return std::nullopt;
  const double first = std::ceil(r.lo / step - 1e-9), last = std::floor(r.hi / step + 1e-9);
  if (!(last - first < kMaxTicks) || !(last >= first)) return std::nullopt;
  std::vector<double> ticks;
  for (double k = first; k <= last; k += 1) ticks.push_back(k == 0 ? 0.0 : k * step);
  return ticks;
}

// The same for a logarithmic axis: the closest two labelled ticks keep `min_gap` px between
// their labels. Minor ticks are dropped where a decade is shorter than `min_decade` px.
LogTicks fit_log_ticks(Range r, int target, double px_per_decade, double min_gap, double min_decade,
                       const std::function<double(const std::string&)>& extent) {
  LogTicks ticks;
  for (int tgt = target; tgt >= 1; --tgt) {
    ticks = log_ticks(r, tgt);
    double widest = 0, closest = std::numeric_limits<double>::infinity();
    for (const auto& str : ticks.labels) widest = std::max(widest, extent(str));
    for (std::size_t i = 1; i < ticks.major.size(); ++i)
      closest = std::min(closest, (std::log10(ticks.major[i]) - std::log10(ticks.major[i - 1])) *
                                      px_per_decade);
    if (closest >= widest + min_gap) break;
  }
  if (px_per_decade < min_decade) ticks.minor.clear();
  return ticks;
}

// The 8 places of a text of size w x h around an anchor, `g` px away, in order of
// preference: right, above right, above, above left, left, below right, below, below left.
std::array<Box, 8> around(Point p, double w, double h, double g) {
  const double d = g * 0.7071;
  return {{{p.x + g, p.y - h / 2, p.x + g + w, p.y + h / 2},
           {p.x + d, p.y - d - h, p.x + d + w, p.y - d},
           {p.x - w / 2, p.y - g - h, p.x + w / 2, p.y - g},
           {p.x - d - w, p.y - d - h, p.x - d, p.y - d},
           {p.x - g - w, p.y - h / 2, p.x - g, p.y + h / 2},
           {p.x + d, p.y + d, p.x + d + w, p.y + d + h},
           {p.x - w / 2, p.y + g, p.x + w / 2, p.y + g + h},
           {p.x - d - w, p.y + d, p.x - d, p.y + d + h}}};
}

void place_labels(cairo_t* cr, const Panel& panel, Layout& L, PanelLayout& pl) {
  std::vector<std::size_t> order(panel.labels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return panel.labels[a].priority > panel.labels[b].priority;
  });
  for (std::size_t idx : order) {
    const Label& lab = panel.labels[idx];
    if (lab.text.empty() || lab.at.empty()) continue;
    Box area = grown(pl.t.area, -2 * L.s);
    if (lab.within) {
      const double xa = pl.t.px(lab.within->first.x), xb = pl.t.px(lab.within->second.x);
      const double ya = pl.t.py(lab.within->first.y), yb = pl.t.py(lab.within->second.y);
      area = {std::max(area.x0, std::min(xa, xb)), std::max(area.y0, std::min(ya, yb)),
              std::min(area.x1, std::max(xa, xb)), std::min(area.y1, std::max(ya, yb))};
    }
    const FontSpec font{lab.size * L.s, false};
    const TextMetrics m = measure(cr, lab.text, font);
    const double hp = lab.halo ? 2 * L.s : 0;  // halo padding, part of the box
    const double w = m.width + 2 * hp, h = m.height() + 2 * hp;
    // Candidates in rings around each anchor: beside it at the label's gap first; a label
    // that must show also one to four text heights further out, so that a crowded spot
    // pushes it a little away from its point rather than onto another label or off the plot
    // (an optional label that finds no place beside its point is left out instead).
    constexpr int kMaxRings = 5;
    const int rings_used = lab.optional ? 1 : kMaxRings;
    std::array<std::vector<Box>, kMaxRings> rings;
    for (const auto& a : lab.at) {
      if (!pl.t.drawable(a.x, a.y)) continue;
      const Point p{pl.t.px(a.x), pl.t.py(a.y)};
      if (lab.around) {
        for (int k = 0; k < rings_used; ++k)
          for (const auto& b : around(p, w, h, lab.gap * L.s + k * h)) rings[k].push_back(b);
      } else {
        rings[0].push_back({p.x - w / 2, p.y - h / 2, p.x + w / 2, p.y + h / 2});
      }
    }
    if (rings[0].empty()) continue;
    // The overlap with the labels placed so far and the legend, px^2 (0: free).
    const auto crowding = [&](const Box& b) {
      const auto common = [&](const Box& o) {
        const double margin = 2 * L.s;
        const double dx = std::min(b.x1, o.x1 + margin) - std::max(b.x0, o.x0 - margin);
        const double dy = std::min(b.y1, o.y1 + margin) - std::max(b.y0, o.y0 - margin);
        return dx > 0 && dy > 0 ? dx * dy : 0.0;
      };
      double sum = L.legend_box ? common(*L.legend_box) : 0.0;
      for (const auto& other : pl.labels) sum += common(other.box);
      return sum;
    };
    const auto free = [&](const Box& b) {
      if (L.legend_box && overlaps(b, *L.legend_box, 2 * L.s)) return false;
      for (const auto& other : pl.labels)
        if (overlaps(b, other.box, 2 * L.s)) return false;
      return true;
    };
    // The free place covering the fewest lines and points, the nearest ring on a tie.
    std::optional<Box> best;
    int best_cost = std::numeric_limits<int>::max();
    for (int k = 0; k < rings_used && best_cost > 0; ++k)
      for (const auto& b : rings[k]) {
        if (!inside(b, area) || !free(b)) continue;
        const int cost = covered(pl, b);
        if (cost < best_cost) {
          best_cost = cost;
          best = b;
        }
        if (cost == 0) break;
      }
    if (!best) {
      if (lab.optional) {
        ++L.labels_skipped;
        continue;
      }
      // A label that must show: inside the plot, where it covers the least of the others;
      // with no candidate inside, the first one moved into the plot.
      double least = std::numeric_limits<double>::infinity();
      for (const auto& ring : rings)
        for (const auto& b : ring)
          if (inside(b, area) && crowding(b) < least) {
            least = crowding(b);
            best = b;
          }
      if (!best) {
        Box b = rings[0].front();
        const double dx = b.x1 > area.x1 ? area.x1 - b.x1 : b.x0 < area.x0 ? area.x0 - b.x0 : 0.0;
        const double dy = b.y1 > area.y1 ? area.y1 - b.y1 : b.y0 < area.y0 ? area.y0 - b.y0 : 0.0;
        best = Box{b.x0 + dx, b.y0 + dy, b.x1 + dx, b.y1 + dy};
      }
    }
    pl.labels.push_back({lab.text, *best, font, lab.colour, m.ascent + hp, lab.halo});
  }
}

Layout make_layout(cairo_t* cr, const Figure& fig, bool legend_outside) {
  Layout L;
  // Sizes scale with the geometric mean of the figure's size ratios to 1400 x 1000 px.
  L.s = std::sqrt(fig.width / 1400.0 * (fig.height / 1000.0));
  const double s = L.s;
  L.title_font = {26 * s, true};
  L.subtitle_font = {17 * s, false};
  L.axis_font = {19 * s, false};
  L.tick_font = {16 * s, false};
  L.legend_font = {16 * s, false};
  L.note_font = {16 * s, false};
  L.tick_len = 6 * s;
  L.pad = 16 * s;
  const std::size_t n = fig.panels.size();
  L.panels.resize(n);

  // Ranges. Panels side by side never share their x axis.
  const bool share = fig.share_x && !fig.side_by_side;
  // On logarithmic axes only the drawable (positive) values count.
  const bool shared_logx = share && n > 0 && fig.panels[0].x.log;
  DataExtent shared_x;
  for (const auto& p : fig.panels)
    for (const auto& se : p.series)
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i)
        if (finite(se.y[i]) && (!p.y.log || se.y[i] > 0) && (!shared_logx || se.x[i] > 0))
          shared_x.add(se.x[i]);
  for (std::size_t k = 0; k < n; ++k) {
    const Panel& p = fig.panels[k];
    auto& t = L.panels[k].t;
    t.logx = share ? shared_logx : p.x.log;
    t.logy = p.y.log;
    DataExtent ex, ey;
    for (const auto& se : p.series)
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i)
        if (t.drawable(se.x[i], se.y[i])) {
          ex.add(se.x[i]);
          ey.add(se.y[i]);
        }
    t.x = share ? resolve(fig.panels[0].x, shared_x) : resolve(p.x, ex);
    t.y = resolve(p.y, ey);
    if (!(t.x.hi > t.x.lo)) t.x = nice_range(t.x, 1);
    if (!(t.y.hi > t.y.lo)) t.y = nice_range(t.y, 1);
    L.panels[k].x_labels = !share || k + 1 == n;
  }

  // Off-scale counts (they need only the ranges).
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    auto& rep = pl.report;
    rep.x = pl.t.x;
    rep.y = pl.t.y;
    // Compared on the drawn scale (log10 on a logarithmic axis, where values <= 0 map to
    // -inf and so are off), to 1e-12 of its span.
    const double x0 = scaled(pl.t.x.lo, pl.t.logx), x1 = scaled(pl.t.x.hi, pl.t.logx);
    const double y0 = scaled(pl.t.y.lo, pl.t.logy), y1 = scaled(pl.t.y.hi, pl.t.logy);
    const double tx = 1e-12 * (x1 - x0), ty = 1e-12 * (y1 - y0);
    for (const auto& se : fig.panels[k].series) {
      if (!se.count_off_scale) continue;
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
        if (!finite(se.x[i]) || !finite(se.y[i])) continue;
        const double x = scaled(se.x[i], pl.t.logx), y = scaled(se.y[i], pl.t.logy);
        if (x < x0 - tx || x > x1 + tx) {
          ++rep.off_x;
        } else if (y < y0 - ty || y > y1 + ty) {
          ++rep.off_y;
        }
      }
    }
  }

  // Margins. Tick labels are measured for the automatic ticks; crowded ticks are coarsened
  // below, which only makes them fewer.
  // A title or subtitle wider than the figure is set smaller until it fits (down to half
  // size), so it is not cut at the right edge.
  const auto fit_width = [&](const std::string& text, FontSpec& font) {
    const double room = fig.width - 2 * L.pad;
    const double w = measure(cr, text, font).width;
    if (w > room && w > 0) font.size *= std::max(0.5, room / w);
  };
  fit_width(fig.title, L.title_font);
  fit_width(fig.subtitle, L.subtitle_font);
  L.title_m = measure(cr, fig.title, L.title_font);
  L.subtitle_m = measure(cr, fig.subtitle, L.subtitle_font);
  L.axis_m = measure(cr, "Ag", L.axis_font);
  L.tick_m = measure(cr, "0", L.tick_font);
  const TextMetrics note_m = measure(cr, "0", L.note_font);
  double ytick_w = 0;
  bool any_ylabel = false;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& t = L.panels[k].t;
    const int tgt = fig.panels[k].y.target_ticks;
    any_ylabel = any_ylabel || !fig.panels[k].y.label.empty();
    if (t.logy) {
      for (const auto& str : log_ticks(t.y, tgt).labels)
        ytick_w = std::max(ytick_w, measure(cr, str, L.tick_font).width);
      continue;
    }
    if (const auto ticks = step_ticks(t.y, fig.panels[k].y.step)) {
      for (double v : *ticks)
        ytick_w = std::max(ytick_w, measure(cr, tick_label(v, fig.panels[k].y.step), L.tick_font).width);
      continue;
    }
    const double step = nice_step(t.y.hi - t.y.lo, tgt);
    for (double v : nice_ticks(t.y, tgt))
      ytick_w = std::max(ytick_w, measure(cr, tick_label(v, step), L.tick_font).width);
  }
  bool any_note = false;
  for (std::size_t k = 0; k < n; ++k)
    if (const auto& off = fig.panels[k].off_scale;
        (!off.one.empty() && (off.include_x ? L.panels[k].report.off_any() : L.panels[k].report.off_y) > 0) ||
        !fig.panels[k].caption.empty())
      any_note = true;

  double top = L.pad;
  if (!fig.title.empty()) {
    L.title_y = top + L.title_m.ascent;
    top += L.title_m.height() + 4 * s;
  }
  if (!fig.subtitle.empty()) {
    L.subtitle_y = top + L.subtitle_m.ascent;
    top += L.subtitle_m.height() + 4 * s;
  }
  top += 12 * s;
  const double note_band = any_note ? note_m.height() + 8 * s : 0;
  const double xband = L.tick_len + 6 * s + L.tick_m.height() + 10 * s + L.axis_m.height();
  L.ylabel_x = L.pad;
  const double left =
      L.pad + (any_ylabel ? L.axis_m.height() + 12 * s : 0) + ytick_w + 6 * s + L.tick_len;

  // Legend size.
  L.legend = legend_entries(fig);
  L.legend_row = std::max(measure(cr, "Ag", L.legend_font).height() * 1.35, 20 * s);
  L.legend_sample = 40 * s;
  double legend_w = 0, legend_h = 0;
  if (!L.legend.empty() && fig.legend_place != LegendPlace::none) {
    double tw = 0;
    for (const auto& e : L.legend) tw = std::max(tw, measure(cr, e.text, L.legend_font).width);
    legend_w = 10 * s + L.legend_sample + 10 * s + tw + 12 * s;
    legend_h = 8 * s + static_cast<double>(L.legend.size()) * L.legend_row + 6 * s;
  }
  const bool outside =
      legend_w > 0 && (legend_outside || fig.legend_place == LegendPlace::outside_right);
  const double right = 28 * s + (outside ? legend_w + 16 * s : 0);

  double wsum = 0;
  for (const auto& p : fig.panels) wsum += std::max(p.weight, 0.01);
  if (fig.side_by_side) {
    // Panel areas in a row; each panel's y tick labels and y label fill the gap left of it.
    const double y0 = top + note_band, y1 = fig.height - xband - L.pad;
    const double gap = left - L.pad + 24 * s;
    const double avail = fig.width - left - right - gap * static_cast<double>(n > 0 ? n - 1 : 0);
    double x = left;
    for (std::size_t k = 0; k < n; ++k) {
      const double w = avail * std::max(fig.panels[k].weight, 0.01) / wsum;
      L.panels[k].t.area = {x, y0, x + w, y1};
      L.panels[k].report.area = L.panels[k].t.area;
      L.panels[k].ylabel_x = x - left + L.pad;
      x += w + gap;
    }
  } else {
    // Panel areas, stacked.
    const double inter = share ? 14 * s : xband + 18 * s;
    const double avail = fig.height - top - xband - L.pad - note_band * static_cast<double>(n) -
                         inter * static_cast<double>(n > 0 ? n - 1 : 0);
    double y = top;
    for (std::size_t k = 0; k < n; ++k) {
      y += note_band;
      const double h = avail * std::max(fig.panels[k].weight, 0.01) / wsum;
      L.panels[k].t.area = {left, y, fig.width - right, y + h};
      L.panels[k].report.area = L.panels[k].t.area;
      L.panels[k].ylabel_x = L.ylabel_x;
      y += h + inter;
    }
  }

  // Ticks, coarsened where labels would crowd.
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    const auto& a = pl.t.area;
    const auto width = [&](const std::string& str) { return measure(cr, str, L.tick_font).width; };
    const auto height = [&](const std::string&) { return L.tick_m.height(); };
    // Ticks and labels of one axis: decades on a logarithmic one, else a fixed step or the
    // nicest step that fits.
    const auto axis_ticks = [&](Range r, const Axis& axis, bool log, double px_per_decade,
                                double px_per_unit, double min_gap, const auto& measure,
                                std::vector<double>& ticks, std::vector<std::string>& labels,
                                std::vector<double>& minor) {
      if (log) {
        LogTicks t = fit_log_ticks(r, axis.target_ticks, px_per_decade, min_gap, 36 * s, measure);
        ticks = std::move(t.major);
        labels = std::move(t.labels);
        minor = std::move(t.minor);
        return;
      }
      double step = axis.step;
      if (const auto fixed = step_ticks(r, step))
        ticks = *fixed;
      else
        fit_ticks(r, axis.target_ticks, px_per_unit, min_gap, measure, ticks, step);
      for (double v : ticks) labels.push_back(tick_label(v, step));
    };
    const Axis& xaxis = share ? fig.panels[0].x : fig.panels[k].x;
    axis_ticks(pl.t.x, xaxis, pl.t.logx, pl.t.logx ? pl.t.px_per_decade_x() : 0,
               (a.x1 - a.x0) / (pl.t.x.hi - pl.t.x.lo), 16 * s, width, pl.xticks,
               pl.xtick_labels, pl.xminor);
    axis_ticks(pl.t.y, fig.panels[k].y, pl.t.logy, pl.t.logy ? pl.t.px_per_decade_y() : 0,
               (a.y1 - a.y0) / (pl.t.y.hi - pl.t.y.lo), 12 * s, height, pl.yticks,
               pl.ytick_labels, pl.yminor);
  }

  // Data in pixels, for the placement costs.
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    const Box clip = pl.t.area;
    for (const auto& se : fig.panels[k].series) {
      for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
        if (!pl.t.drawable(se.x[i], se.y[i])) continue;
        const Point p{pl.t.px(se.x[i]), pl.t.py(se.y[i])};
        if (contains(clip, p.x, p.y)) pl.data_points.push_back(p);
        if (se.line_width > 0 && i + 1 < se.x.size() && i + 1 < se.y.size() &&
            pl.t.drawable(se.x[i + 1], se.y[i + 1])) {
          const Point q{pl.t.px(se.x[i + 1]), pl.t.py(se.y[i + 1])};
          if (auto c = clip_segment(p, q, clip)) pl.data_pieces.push_back(*c);
        }
      }
    }
    for (const auto& m : fig.panels[k].marks) {
      const Point p{pl.t.px(m.at.x), pl.t.py(m.at.y)};
      if (contains(clip, p.x, p.y)) pl.data_points.push_back(p);
    }
    // Rules (zero lines, axes, critical speeds) are kept clear too.
    for (const auto& r : fig.panels[k].rules) {
      if (r.vertical) {
        const double x = pl.t.px(r.at);
        if (x >= clip.x0 && x <= clip.x1) pl.data_pieces.push_back({{x, clip.y0}, {x, clip.y1}});
      } else {
        const double yr = pl.t.py(r.at);
        if (yr >= clip.y0 && yr <= clip.y1) pl.data_pieces.push_back({{clip.x0, yr}, {clip.x1, yr}});
      }
    }
  }

  // Symbols of the series, thinned to marker_spacing px along each polyline.
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    const Box marker_bounds = grown(pl.t.area, 20 * s);
    for (const auto& se : fig.panels[k].series) {
      std::vector<Point> pts;
      if (se.marker != Marker::none) {
        const double spacing = se.marker_spacing * s;
        std::optional<Point> last;
        for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
          if (!pl.t.drawable(se.x[i], se.y[i])) continue;
          const Point p{pl.t.px(se.x[i]), pl.t.py(se.y[i])};
          if (!contains(marker_bounds, p.x, p.y)) continue;
          if (spacing > 0 && last && std::hypot(p.x - last->x, p.y - last->y) < spacing) continue;
          pts.push_back(p);
          last = p;
        }
      }
      pl.report.markers.push_back(static_cast<int>(pts.size()));
      pl.markers.push_back(std::move(pts));
    }
  }

  // Legend place: a free corner (or top/bottom centre) of a panel, else outside right.
  if (legend_w > 0) {
    if (outside) {
      const auto& a = L.panels.front().t.area;
      const double x0 = L.panels.back().t.area.x1 + 16 * s;
      L.legend_box = Box{x0, a.y0, x0 + legend_w, a.y0 + legend_h};
    } else {
      const double in = 10 * s;
      for (std::size_t k = 0; k < n && !L.legend_box; ++k) {
        if (fig.legend_panel >= 0 && k != static_cast<std::size_t>(fig.legend_panel)) continue;
        const auto& a = L.panels[k].t.area;
        if (legend_w + 2 * in > a.x1 - a.x0 || legend_h + 2 * in > a.y1 - a.y0) continue;
        const double cx = 0.5 * (a.x0 + a.x1 - legend_w);
        const std::array<Point, 6> corners{{{a.x1 - in - legend_w, a.y0 + in},
                                            {a.x0 + in, a.y0 + in},
                                            {a.x1 - in - legend_w, a.y1 - in - legend_h},
                                            {a.x0 + in, a.y1 - in - legend_h},
                                            {cx, a.y0 + in},
                                            {cx, a.y1 - in - legend_h}}};
        for (const auto& c : corners) {
          const Box b{c.x, c.y, c.x + legend_w, c.y + legend_h};
          if (covered(L.panels[k], grown(b, 6 * s)) == 0) {
            L.legend_box = b;
            break;
          }
        }
      }
      if (!L.legend_box) return make_layout(cr, fig, true);
    }
    for (const auto& pl : L.panels) L.legend_covered += covered(pl, *L.legend_box);
  }

  // Labels, then the off-scale notes above each panel's top right corner.
  for (std::size_t k = 0; k < n; ++k) place_labels(cr, fig.panels[k], L, L.panels[k]);
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    const auto& off = fig.panels[k].off_scale;
    const int count = off.include_x ? pl.report.off_any() : pl.report.off_y;
    if (off.one.empty() || count == 0) continue;
    const std::string text = fmt::format("{} {} off scale", count, count == 1 ? off.one : off.many);
    const TextMetrics m = measure(cr, text, L.note_font);
    const double x1 = pl.t.area.x1, y1 = pl.t.area.y0 - 5 * s;
    pl.note = PlacedText{text, {x1 - m.width, y1 - m.height(), x1, y1}, L.note_font, kDarkGrey,
                         m.ascent, false};
  }
  for (std::size_t k = 0; k < n; ++k) {
    auto& pl = L.panels[k];
    const std::string& text = fig.panels[k].caption;
    if (text.empty()) continue;
    // Set smaller (down to 60 %) where it is wider than the panel, and clear of the note.
    FontSpec font = L.note_font;
    double room = pl.t.area.x1 - pl.t.area.x0;
    if (pl.note) room = std::min(room, pl.note->box.x0 - 12 * s - pl.t.area.x0);
    const double w = measure(cr, text, font).width;
    if (w > room && w > 0) font.size *= std::max(0.6, room / w);
    const TextMetrics m = measure(cr, text, font);
    const double x0 = pl.t.area.x0, y1 = pl.t.area.y0 - 5 * s;
    pl.caption = PlacedText{text, {x0, y1 - m.height(), x0 + m.width, y1}, font, kBlack,
                            m.ascent, false};
  }
  return L;
}

// ---------------------------------------------------------------------------------------
// Drawing

class Painter {
 public:
  Painter(cairo_t* cr, const Layout& L, std::vector<std::string>* texts, std::vector<Box>* boxes)
      : cr_(cr), L_(L), texts_(texts), boxes_(boxes) {}

  void colour(const Colour& c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  void dash(const std::vector<double>& d) {
    std::vector<double> scaled;
    for (double v : d) scaled.push_back(v * L_.s);
    cairo_set_dash(cr_, scaled.data(), static_cast<int>(scaled.size()), 0);
  }
  void width(double w) { cairo_set_line_width(cr_, w * L_.s); }

  // Text starting at x on the baseline; recorded for FigureReport::texts, and its box for
  // FigureReport::text_boxes unless `record_box` is false (rotated text records its own).
  void text(const std::string& s, const FontSpec& f, double x, double baseline,
            bool record_box = true) {
    if (s.empty()) return;
    const TextMetrics m = measure(cr_, s, f);
    set_font(cr_, f);
    cairo_move_to(cr_, x, baseline);
    cairo_show_text(cr_, s.c_str());
    cairo_new_path(cr_);
    if (texts_) texts_->push_back(s);
    if (record_box) box({x, baseline - m.ascent, x + m.width, baseline + m.descent});
  }
  void box(const Box& b) {
    if (boxes_) boxes_->push_back(b);
  }
  double advance(const std::string& s, const FontSpec& f) { return measure(cr_, s, f).width; }

  void placed(const PlacedText& t) {
    if (t.halo) {
      cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
      rounded(t.box, 3 * L_.s);
      cairo_fill(cr_);
    }
    colour(t.colour);
    const double hp = t.halo ? 2 * L_.s : 0;
    text(t.text, t.font, t.box.x0 + hp, t.box.y0 + t.ascent);
  }

  void rounded(const Box& b, double r) {
    const double pi = std::numbers::pi;
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, b.x1 - r, b.y0 + r, r, -pi / 2, 0);
    cairo_arc(cr_, b.x1 - r, b.y1 - r, r, 0, pi / 2);
    cairo_arc(cr_, b.x0 + r, b.y1 - r, r, pi / 2, pi);
    cairo_arc(cr_, b.x0 + r, b.y0 + r, r, pi, 3 * pi / 2);
    cairo_close_path(cr_);
  }

  // One symbol centred at (cx, cy), `size` px (unscaled) high.
  void marker(Marker m, double cx, double cy, double size, const Colour& c, bool filled) {
    if (m == Marker::none) return;
    const double r = 0.5 * size * L_.s;
    const double pi = std::numbers::pi;
    cairo_save(cr_);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
    cairo_set_line_width(cr_, std::max(1.2, 0.13 * size) * L_.s);
    cairo_new_path(cr_);
    auto poly = [&](std::initializer_list<Point> pts) {
      bool first = true;
      for (const auto& p : pts) {
        if (first) {
          cairo_move_to(cr_, cx + p.x * r, cy + p.y * r);
        } else {
          cairo_line_to(cr_, cx + p.x * r, cy + p.y * r);
        }
        first = false;
      }
      cairo_close_path(cr_);
    };
    bool closed = true;
    std::vector<std::pair<Point, Point>> extra;  // inner strokes drawn after the outline
    switch (m) {
      case Marker::none: break;
      case Marker::plus:
        cairo_move_to(cr_, cx - r, cy);
        cairo_line_to(cr_, cx + r, cy);
        cairo_move_to(cr_, cx, cy - r);
        cairo_line_to(cr_, cx, cy + r);
        closed = false;
        break;
      case Marker::cross:
        cairo_move_to(cr_, cx - 0.75 * r, cy - 0.75 * r);
        cairo_line_to(cr_, cx + 0.75 * r, cy + 0.75 * r);
        cairo_move_to(cr_, cx - 0.75 * r, cy + 0.75 * r);
        cairo_line_to(cr_, cx + 0.75 * r, cy - 0.75 * r);
        closed = false;
        break;
      case Marker::dot:
        cairo_arc(cr_, cx, cy, r, 0, 2 * pi);
        filled = true;
        break;
      case Marker::star: {
        for (int i = 0; i < 10; ++i) {
          const double a = -pi / 2 + i * pi / 5;
          const double rr = (i % 2 == 0 ? 1.15 : 0.47) * r;
          if (i == 0) {
            cairo_move_to(cr_, cx + rr * std::cos(a), cy + rr * std::sin(a));
          } else {
            cairo_line_to(cr_, cx + rr * std::cos(a), cy + rr * std::sin(a));
          }
        }
        cairo_close_path(cr_);
        break;
      }
      case Marker::circle: cairo_arc(cr_, cx, cy, 0.9 * r, 0, 2 * pi); break;
      case Marker::square: poly({{-0.8, -0.8}, {0.8, -0.8}, {0.8, 0.8}, {-0.8, 0.8}}); break;
      case Marker::diamond: poly({{0, -1.05}, {1.05, 0}, {0, 1.05}, {-1.05, 0}}); break;
      case Marker::triangle: poly({{0, -1.0}, {0.95, 0.72}, {-0.95, 0.72}}); break;
      case Marker::right_triangle: poly({{-0.85, -0.95}, {0.9, 0.8}, {-0.85, 0.8}}); break;
      case Marker::quadrant:
        // A quarter disc, its right angle at the lower left.
        cairo_move_to(cr_, cx - 0.8 * r, cy + 0.8 * r);
        cairo_line_to(cr_, cx - 0.8 * r, cy - 0.9 * r);
        cairo_arc(cr_, cx - 0.8 * r, cy + 0.8 * r, 1.7 * r, -pi / 2, 0);
        cairo_close_path(cr_);
        break;
      case Marker::dog_house:
        // Wide, low-roofed kennel with a door.
        poly({{-1.0, 0.8}, {1.0, 0.8}, {1.0, -0.15}, {0, -0.85}, {-1.0, -0.15}});
        extra = {{{-0.3, 0.8}, {-0.3, 0.2}}, {{-0.3, 0.2}, {0.3, 0.2}}, {{0.3, 0.2}, {0.3, 0.8}}};
        break;
      case Marker::fan:
        // A folding fan: a 90-degree sector opening upward from its pivot, with two ribs.
        cairo_move_to(cr_, cx, cy + 0.85 * r);
        cairo_arc(cr_, cx, cy + 0.85 * r, 1.85 * r, -3 * pi / 4, -pi / 4);
        cairo_close_path(cr_);
        for (double a : {-0.5 * pi - pi / 12, -0.5 * pi + pi / 12})
          extra.push_back({{0, 0.85}, {1.85 * std::cos(a), 0.85 + 1.85 * std::sin(a)}});
        break;
      case Marker::long_diamond: poly({{0, -1.35}, {0.62, 0}, {0, 1.35}, {-0.62, 0}}); break;
      case Marker::house:
        // Narrow, tall house with a steep roof.
        poly({{-0.7, 1.0}, {0.7, 1.0}, {0.7, 0.0}, {0, -1.1}, {-0.7, 0.0}});
        break;
    }
    if (closed) {
      if (filled) {
        colour(c);
        cairo_fill_preserve(cr_);
      } else {
        cairo_set_source_rgb(cr_, 1, 1, 1);
        cairo_fill_preserve(cr_);
      }
    }
    colour(c);
    cairo_stroke(cr_);
    for (const auto& [a, b] : extra) {
      cairo_move_to(cr_, cx + a.x * r, cy + a.y * r);
      cairo_line_to(cr_, cx + b.x * r, cy + b.y * r);
    }
    if (!extra.empty()) cairo_stroke(cr_);
    cairo_restore(cr_);
  }

  cairo_t* cr() { return cr_; }

 private:
  cairo_t* cr_;
  const Layout& L_;
  std::vector<std::string>* texts_;
  std::vector<Box>* boxes_;
};

// A polyline in pixels, broken at NaN (and at values <= 0 on a logarithmic axis), pre-clipped (so far-off points never reach cairo's
// fixed-point range) to the area grown by a margin; cairo's clip does the exact cut.
void polyline(cairo_t* cr, const Transform& t, const std::vector<double>& xs,
              const std::vector<double>& ys, const Box& bounds) {
  bool pen_at_prev = false;  // the current point is the previous data point
  for (std::size_t i = 0; i + 1 < xs.size() && i + 1 < ys.size(); ++i) {
    if (!t.drawable(xs[i], ys[i]) || !t.drawable(xs[i + 1], ys[i + 1])) {
      pen_at_prev = false;
      continue;
    }
    const Point a{t.px(xs[i]), t.py(ys[i])}, b{t.px(xs[i + 1]), t.py(ys[i + 1])};
    const auto c = clip_segment(a, b, bounds);
    if (!c) {
      pen_at_prev = false;
      continue;
    }
    const bool start_clipped = c->first.x != a.x || c->first.y != a.y;
    if (!pen_at_prev || start_clipped) cairo_move_to(cr, c->first.x, c->first.y);
    cairo_line_to(cr, c->second.x, c->second.y);
    pen_at_prev = c->second.x == b.x && c->second.y == b.y;
  }
}

void draw_panel(Painter& P, const Figure& fig, const Panel& panel, const PanelLayout& pl,
                const Layout& L) {
  cairo_t* cr = P.cr();
  const Transform& t = pl.t;
  const Box& a = t.area;
  const double s = L.s;
  const Box bounds = grown(a, 40 * s);

  cairo_save(cr);
  cairo_rectangle(cr, a.x0, a.y0, a.x1 - a.x0, a.y1 - a.y0);
  cairo_clip(cr);

  for (const auto& sh : panel.shades) {
    const double x0 = std::clamp(t.px(sh.x.lo), bounds.x0, bounds.x1);
    const double x1 = std::clamp(t.px(sh.x.hi), bounds.x0, bounds.x1);
    const double y0 = std::clamp(t.py(sh.y.hi), bounds.y0, bounds.y1);
    const double y1 = std::clamp(t.py(sh.y.lo), bounds.y0, bounds.y1);
    P.colour(sh.colour, sh.alpha);
    cairo_rectangle(cr, std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0), std::abs(y1 - y0));
    cairo_fill(cr);
  }

  // Grid at the labelled ticks, lighter at the minor ticks of logarithmic axes.
  P.dash({});
  const auto grid = [&](const std::vector<double>& xs, const std::vector<double>& ys,
                        double grey, double width) {
    cairo_set_source_rgb(cr, grey, grey, grey);
    P.width(width);
    for (double v : xs) {
      cairo_move_to(cr, t.px(v), a.y0);
      cairo_line_to(cr, t.px(v), a.y1);
    }
    for (double v : ys) {
      cairo_move_to(cr, a.x0, t.py(v));
      cairo_line_to(cr, a.x1, t.py(v));
    }
    cairo_stroke(cr);
  };
  if (!pl.xminor.empty() || !pl.yminor.empty()) grid(pl.xminor, pl.yminor, 0.95, 0.8);
  grid(pl.xticks, pl.yticks, 0.89, 1.0);

  for (const auto& r : panel.rules) {
    if (!finite(r.vertical ? t.px(r.at) : t.py(r.at))) continue;  // <= 0 on a logarithmic axis
    P.colour(r.colour);
    P.width(r.width);
    P.dash(r.dash);
    if (r.vertical) {
      cairo_move_to(cr, t.px(r.at), a.y0);
      cairo_line_to(cr, t.px(r.at), a.y1);
    } else {
      cairo_move_to(cr, a.x0, t.py(r.at));
      cairo_line_to(cr, a.x1, t.py(r.at));
    }
    cairo_stroke(cr);
  }
  for (const auto& sg : panel.segments) {
    if (!t.drawable(sg.from.x, sg.from.y) || !t.drawable(sg.to.x, sg.to.y)) continue;
    const auto c = clip_segment({t.px(sg.from.x), t.py(sg.from.y)}, {t.px(sg.to.x), t.py(sg.to.y)},
                                bounds);
    if (!c) continue;
    P.colour(sg.colour);
    P.width(sg.width);
    P.dash(sg.dash);
    cairo_move_to(cr, c->first.x, c->first.y);
    cairo_line_to(cr, c->second.x, c->second.y);
    cairo_stroke(cr);
  }

  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const auto& se : panel.series) {
    if (se.line_width <= 0) continue;
    P.colour(se.colour);
    P.width(se.line_width);
    P.dash(se.dash);
    polyline(cr, t, se.x, se.y, bounds);
    cairo_stroke(cr);
  }
  P.dash({});
  const Box marker_bounds = grown(a, 20 * s);
  for (std::size_t i = 0; i < panel.series.size() && i < pl.markers.size(); ++i) {
    const auto& se = panel.series[i];
    for (const auto& p : pl.markers[i]) P.marker(se.marker, p.x, p.y, se.marker_size, se.colour, false);
  }
  for (const auto& m : panel.marks) {
    const double px = t.px(m.at.x), py = t.py(m.at.y);
    if (finite(px) && finite(py) && contains(marker_bounds, px, py))
      P.marker(m.marker, px, py, m.size, m.colour, m.filled);
  }
  cairo_restore(cr);

  // Frame, ticks, tick labels.
  P.dash({});
  P.colour(kDarkGrey);
  P.width(1.2);
  cairo_rectangle(cr, a.x0, a.y0, a.x1 - a.x0, a.y1 - a.y0);
  cairo_stroke(cr);
  for (double v : pl.xticks) {
    cairo_move_to(cr, t.px(v), a.y1);
    cairo_line_to(cr, t.px(v), a.y1 + L.tick_len);
  }
  for (double v : pl.yticks) {
    cairo_move_to(cr, a.x0, t.py(v));
    cairo_line_to(cr, a.x0 - L.tick_len, t.py(v));
  }
  for (double v : pl.xminor) {
    cairo_move_to(cr, t.px(v), a.y1);
    cairo_line_to(cr, t.px(v), a.y1 + 0.6 * L.tick_len);
  }
  for (double v : pl.yminor) {
    cairo_move_to(cr, a.x0, t.py(v));
    cairo_line_to(cr, a.x0 - 0.6 * L.tick_len, t.py(v));
  }
  cairo_stroke(cr);
  P.colour(kBlack);
  if (pl.x_labels) {
    const double baseline = a.y1 + L.tick_len + 6 * s + L.tick_m.ascent;
    for (std::size_t i = 0; i < pl.xticks.size(); ++i) {
      const std::string& str = pl.xtick_labels[i];
      P.text(str, L.tick_font, t.px(pl.xticks[i]) - 0.5 * P.advance(str, L.tick_font), baseline);
    }
    const std::string& xl = panel.x.label.empty() ? fig.panels.back().x.label : panel.x.label;
    const double w = P.advance(xl, L.axis_font);
    P.text(xl, L.axis_font, 0.5 * (a.x0 + a.x1 - w),
           baseline + L.tick_m.descent + 10 * s + L.axis_m.ascent);
  }
  for (std::size_t i = 0; i < pl.yticks.size(); ++i) {
    const std::string& str = pl.ytick_labels[i];
    const double w = P.advance(str, L.tick_font);
    P.text(str, L.tick_font, a.x0 - L.tick_len - 6 * s - w,
           t.py(pl.yticks[i]) + 0.5 * (L.tick_m.ascent - L.tick_m.descent));
  }
  if (!panel.y.label.empty()) {
    const double w = P.advance(panel.y.label, L.axis_font);
    cairo_save(cr);
    cairo_translate(cr, pl.ylabel_x + L.axis_m.ascent, 0.5 * (a.y0 + a.y1) + 0.5 * w);
    cairo_rotate(cr, -std::numbers::pi / 2);
    P.text(panel.y.label, L.axis_font, 0, 0, false);
    cairo_restore(cr);
    P.box({pl.ylabel_x, 0.5 * (a.y0 + a.y1) - 0.5 * w, pl.ylabel_x + L.axis_m.height(),
           0.5 * (a.y0 + a.y1) + 0.5 * w});
  }

  for (const auto& lab : pl.labels) P.placed(lab);
  if (pl.note) P.placed(*pl.note);
  if (pl.caption) P.placed(*pl.caption);
}

void draw_legend(Painter& P, const Layout& L) {
  if (!L.legend_box) return;
  cairo_t* cr = P.cr();
  const double s = L.s;
  const Box& b = *L.legend_box;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  P.rounded(b, 4 * s);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  P.width(1.0);
  P.dash({});
  cairo_stroke(cr);
  const TextMetrics m = measure(cr, "Ag", L.legend_font);
  double y = b.y0 + 8 * s;
  for (const auto& e : L.legend) {
    const double cy = y + 0.5 * L.legend_row;
    const double x0 = b.x0 + 10 * s, x1 = x0 + L.legend_sample;
    if (e.line_width > 0) {
      P.colour(e.colour);
      P.width(e.line_width);
      P.dash(e.dash);
      cairo_move_to(cr, x0, cy);
      cairo_line_to(cr, x1, cy);
      cairo_stroke(cr);
      P.dash({});
    }
    P.marker(e.marker, 0.5 * (x0 + x1), cy, e.marker_size, e.colour, e.filled);
    P.colour(kBlack);
    P.text(e.text, L.legend_font, x1 + 10 * s, cy + 0.5 * (m.ascent - m.descent));
    y += L.legend_row;
  }
}

void draw(cairo_t* cr, const Figure& fig, const Layout& L, std::vector<std::string>* texts,
          std::vector<Box>* boxes) {
  Painter P(cr, L, texts, boxes);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  P.colour(kBlack);
  if (!fig.title.empty()) P.text(fig.title, L.title_font, L.pad, L.title_y);
  if (!fig.subtitle.empty()) {
    P.colour(kDarkGrey);
    P.text(fig.subtitle, L.subtitle_font, L.pad, L.subtitle_y);
  }
  for (std::size_t k = 0; k < fig.panels.size(); ++k) draw_panel(P, fig, fig.panels[k], L.panels[k], L);
  draw_legend(P, L);
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

fs::path with_suffix(const fs::path& stem, const char* suffix) {
  return fs::path(stem.string() + suffix);
}

void commit_file(const fs::path& tmp, const fs::path& final_path) {
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(final_path.string(), 0, "", fmt::format("cannot write: {}", ec.message()));
  }
}

}  // namespace

FigureReport write_figure(const Figure& figure, const fs::path& stem) {
  if (figure.width < 16 || figure.height < 16)
    throw std::runtime_error(fmt::format("{}: figure size {} x {} px is too small",
                                         stem.string(), figure.width, figure.height));
  const FontOptions fonts;
  const fs::path png = with_suffix(stem, ".png"), svg = with_suffix(stem, ".svg");

  // Layout once, with a measuring context of the same font options as the drawing ones.
  SurfacePtr measure_surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  CairoPtr measure_cr(cairo_create(measure_surface.get()));
  cairo_set_font_options(measure_cr.get(), fonts.p);
  const Layout L = make_layout(measure_cr.get(), figure, false);

  FigureReport report;
  for (const auto& pl : L.panels) {
    report.panels.push_back(pl.report);
    for (const auto& lab : pl.labels) report.label_boxes.push_back(lab.box);
  }
  report.labels_skipped = L.labels_skipped;
  report.legend_box = L.legend_box;
  report.legend_covered = L.legend_covered;

  {  // PNG
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, figure.width, figure.height));
    check(cairo_surface_status(surface.get()), "cairo_image_surface_create", png);
    CairoPtr cr(cairo_create(surface.get()));
    cairo_set_font_options(cr.get(), fonts.p);
    draw(cr.get(), figure, L, &report.texts, &report.text_boxes);
    check(cairo_status(cr.get()), "drawing", png);
    // Encoded by render/png_writer at level 2 (SUB filter, zlib level 2): on the cross-check's
    // charts 30 % larger files than libpng's defaults (level 6, adaptive filters), which
    // took 40 % of a one-speed cross-check's time; level 1 (Z_RLE) doubles the size, since
    // antialiased text breaks the runs.
    cairo_surface_flush(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    Image image;
    image.width = figure.width;
    image.height = figure.height;
    image.rgba.resize(4 * static_cast<std::size_t>(figure.width) *
                      static_cast<std::size_t>(figure.height));
    for (int y = 0; y < figure.height; ++y) {
      // RGB24: one native-endian 32-bit word per pixel, 0xXXRRGGBB.
      const auto* row = reinterpret_cast<const std::uint32_t*>(
          data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < figure.width; ++x) {
        std::uint8_t* px = image.pixel(x, y);
        px[0] = static_cast<std::uint8_t>(row[x] >> 16);
        px[1] = static_cast<std::uint8_t>(row[x] >> 8);
        px[2] = static_cast<std::uint8_t>(row[x]);
        px[3] = 255;
      }
    }
    try {
      write_png(png, image, 2);
    } catch (const std::runtime_error& e) {
      // write_png's message, "write_png: <file>: <why>", without the part this one names.
      std::string why = e.what();
      const std::string prefix = "write_png: " + png.string() + ": ";
      if (why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
      throw InputError(png.string(), 0, "", fmt::format("cannot write the figure: {}", why));
    }
  }
  {  // SVG, into memory first, so a title can be added and the file written whole.
    std::string doc;
    {
      SurfacePtr surface(cairo_svg_surface_create_for_stream(append_to_string, &doc, figure.width,
                                                             figure.height));
      check(cairo_surface_status(surface.get()), "cairo_svg_surface_create_for_stream", svg);
      cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
      CairoPtr cr(cairo_create(surface.get()));
      cairo_set_font_options(cr.get(), fonts.p);
      draw(cr.get(), figure, L, nullptr, nullptr);
      check(cairo_status(cr.get()), "drawing", svg);
      cr.reset();
      cairo_surface_finish(surface.get());
      check(cairo_surface_status(surface.get()), "cairo_surface_finish", svg);
    }
    // Cairo writes text as glyph outlines; a <title> keeps the figure findable by its name.
    const auto open = doc.find("<svg");
    const auto close = open == std::string::npos ? open : doc.find('>', open);
    if (close != std::string::npos && !figure.title.empty())
      doc.insert(close + 1, "\n<title>" + xml_escape(figure.title) + "</title>");
    const fs::path tmp = temporary_name(svg);
    {
      std::ofstream f(tmp, std::ios::binary);
      f << doc;
      f.close();
      if (!f) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw InputError(svg.string(), 0, "", "cannot write the figure");
      }
    }
    commit_file(tmp, svg);
  }
  return report;
}

PngInfo read_png_info(const fs::path& file) {
  SurfacePtr surface(cairo_image_surface_create_from_png(file.c_str()));
  check(cairo_surface_status(surface.get()), "cairo_image_surface_create_from_png", file);
  cairo_surface_flush(surface.get());
  PngInfo info;
  info.width = cairo_image_surface_get_width(surface.get());
  info.height = cairo_image_surface_get_height(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (data && (format == CAIRO_FORMAT_RGB24 || format == CAIRO_FORMAT_ARGB32)) {
    for (int y = 0; y < info.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < info.width; ++x)
        if ((row[x] & 0x00ffffffu) != 0x00ffffffu) ++info.non_white;
    }
  }
  return info;
}

Panel log_frequency_panel(const std::string& ylabel, double weight) {
  Panel p;
  p.x.log = true;
  p.x.label = "frequency (Hz)";
  p.y.log = true;
  p.y.label = ylabel;
  p.y.target_ticks = 6;
  p.weight = weight;
  p.off_scale = {"point", "points", true};
  return p;
}

Panel phase_panel(double weight) {
  Panel p;
  p.x.log = true;
  p.x.label = "frequency (Hz)";
  p.y.label = "phase (deg)";
  p.y.range = Range{-180, 180};
  p.y.step = 90;
  p.weight = weight;
  p.off_scale = {"point", "points", true};
  return p;
}

Series line_series(std::string name, const std::vector<double>& x, const std::vector<double>& y,
                   Colour colour, std::vector<double> dash, double width) {
  Series s;
  s.name = std::move(name);
  s.x = x;
  s.y = y;
  s.colour = colour;
  s.line_width = width;
  s.dash = std::move(dash);
  return s;
}

std::pair<std::vector<double>, std::vector<double>> phase_with_breaks(
    const std::vector<double>& hz, const std::vector<double>& deg) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x, y;
  x.reserve(hz.size() + 8);
  y.reserve(hz.size() + 8);
  for (std::size_t i = 0; i < hz.size() && i < deg.size(); ++i) {
    if (i > 0 && std::abs(deg[i] - deg[i - 1]) > 180) {
      x.push_back(nan);
      y.push_back(nan);
    }
    x.push_back(hz[i]);
    y.push_back(deg[i]);
  }
  return {std::move(x), std::move(y)};
}

}  // namespace kytoon::render
