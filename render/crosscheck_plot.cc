// Scene extraction for the linear-versus-nonlinear cross-check chart; drawing is chart.cc's.
#include "render/crosscheck_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "render/root_plots.h"

namespace kytoon::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Styles of the three sources (px of a 1400 x 1000 figure).
constexpr double kLineWidth = 2.0;
constexpr double kCrossSize = 11;     // report's plus signs, linearized crosses
constexpr double kSquareSize = 16;    // fitted open squares: larger, so a plus or cross fits inside
constexpr double kBarWidth = 1.4;
const std::vector<double> kDash{8, 5};

void check_input(const std::vector<CrosscheckPlotRow>& rows, const CrosscheckPlotOptions& o) {
  for (const auto& r : rows) {
    if (!std::isfinite(r.V))
      throw std::invalid_argument(fmt::format("cross-check plot: mode '{}' has a non-finite "
                                              "wind speed V = {}", r.mode, r.V));
    for (const auto& [spread, part] : {std::pair{r.fitted_spread_re, "Re"}, std::pair{r.fitted_spread_im, "Im"}})
      if (spread && !(std::isfinite(*spread) && *spread >= 0))
        throw std::invalid_argument(fmt::format("cross-check plot: mode '{}' at V = {} m/s has "
                                                "spread of {} = {}, expected a finite value >= 0",
                                                r.mode, r.V, part, *spread));
  }
  if (o.width < 200 || o.height < 150)
    throw std::invalid_argument(fmt::format("cross-check plot: {} x {} px is too small (at least "
                                            "200 x 150)", o.width, o.height));
}

// The rows of each mode, sorted by V; modes in order of first appearance.
std::vector<std::pair<std::string, std::vector<const CrosscheckPlotRow*>>> by_mode(
    const std::vector<CrosscheckPlotRow>& rows) {
  std::vector<std::pair<std::string, std::vector<const CrosscheckPlotRow*>>> out;
  for (const auto& r : rows) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& m) { return m.first == r.mode; });
    if (it == out.end()) it = out.insert(out.end(), {r.mode, {}});
    it->second.push_back(&r);
  }
  for (auto& m : out)
    std::stable_sort(m.second.begin(), m.second.end(),
                     [](const CrosscheckPlotRow* a, const CrosscheckPlotRow* b) { return a->V < b->V; });
  return out;
}

// One part of lambda (Re or Im) and its spread.
struct Part {
  double (*of)(const std::complex<double>&);
  std::optional<double> CrosscheckPlotRow::*spread;
};
double re_of(const std::complex<double>& z) { return z.real(); }
double im_of(const std::complex<double>& z) { return z.imag(); }
constexpr Part kRe{re_of, &CrosscheckPlotRow::fitted_spread_re};
constexpr Part kIm{im_of, &CrosscheckPlotRow::fitted_spread_im};

// Every value the panel of `part` draws: the three sources and the ends of the bars.
std::vector<double> values_of(const std::vector<CrosscheckPlotRow>& rows, const Part& part) {
  std::vector<double> v;
  for (const auto& r : rows) {
    v.push_back(part.of(r.report));
    v.push_back(part.of(r.linearized));
    if (!r.fitted) continue;
    const double f = part.of(*r.fitted);
    v.push_back(f);
    if (const auto& s = r.*part.spread) {
      v.push_back(f - *s);
      v.push_back(f + *s);
    }
  }
  return v;
}

// Series of one mode in one panel: fitted squares first (their white inside would otherwise
// hide the plus signs and crosses of equal values), then the report's and linearized lines.
void add_mode(Panel& p, const std::string& mode, const std::vector<const CrosscheckPlotRow*>& rs,
              const Colour& c, const Part& part, double cap) {
  const bool lines = rs.size() > 1;
  Series fitted{mode + " fitted", {}, {}, c, 0, {}, Marker::square, kSquareSize, true};
  Series report{mode + " report", {}, {}, c, lines ? kLineWidth : 0, {}, Marker::plus, kCrossSize, true};
  Series linearized{mode + " linearized", {}, {}, c, lines ? kLineWidth : 0, kDash, Marker::cross,
                    kCrossSize, true};
  Series bars{mode + " fitted spread", {}, {}, c, kBarWidth, {}, Marker::none, 0, false};
  for (const auto* r : rs) {
    report.x.push_back(r->V);
    report.y.push_back(part.of(r->report));
    linearized.x.push_back(r->V);
    linearized.y.push_back(part.of(r->linearized));
    if (!r->fitted) continue;
    const double f = part.of(*r->fitted);
    fitted.x.push_back(r->V);
    fitted.y.push_back(f);
    const auto& s = r->*part.spread;
    if (!s || !std::isfinite(f)) continue;
    // The bar, then its caps; NaN separates the pieces.
    for (const auto& [x0, y0, x1, y1] : {std::array{r->V, f - *s, r->V, f + *s},
                                         std::array{r->V - cap, f - *s, r->V + cap, f - *s},
                                         std::array{r->V - cap, f + *s, r->V + cap, f + *s}}) {
      bars.x.insert(bars.x.end(), {x0, x1, kNaN});
      bars.y.insert(bars.y.end(), {y0, y1, kNaN});
    }
  }
  if (!bars.x.empty()) p.series.push_back(std::move(bars));
  if (!fitted.x.empty()) p.series.push_back(std::move(fitted));
  p.series.push_back(std::move(report));
  p.series.push_back(std::move(linearized));
}

// A number with a true minus sign, as the tick labels have it.
std::string minus_sign(std::string s) {
  for (std::size_t at; (at = s.find('-')) != std::string::npos;) s.replace(at, 1, "\u2212");
  return s;
}

}  // namespace

std::string root_label(std::complex<double> z) {
  if (z.imag() == 0) return minus_sign(fmt::format("{:.4f}", z.real()));
  return minus_sign(fmt::format("{:.4f}", z.real())) + (z.imag() < 0 ? " \u2212 " : " + ") +
         fmt::format("{:.4f}i", std::abs(z.imag()));
}

namespace {

// The source key of the legend (after the modes, if any).
void add_source_key(Figure& fig, bool any_fitted, bool any_spread) {
  fig.legend.push_back({"linear module (report, 1973)", kDarkGrey, 0.0, {},
                        Marker::plus, kCrossSize, false});
  fig.legend.push_back({"nonlinear model, linearized", kDarkGrey, 0.0, {}, Marker::cross,
                        kCrossSize, false});
  if (any_fitted)
    fig.legend.push_back({any_spread ? "nonlinear model, fitted \u00b1 spread"
                                     : "nonlinear model, fitted",
                          kDarkGrey, 0, {}, Marker::square, kSquareSize, false});
}

// One speed: each axis's roots in the complex plane, growth rate Re(lambda) across and
// frequency Im(lambda) up (as the root locus), every mode's three roots at one place,
// labelled with the mode and the roots; the fitted spread as a cross of bars.
Figure single_speed_figure(const std::vector<CrosscheckPlotRow>& rows,
                           const CrosscheckPlotOptions& o) {
  const auto modes = by_mode(rows);
  std::vector<std::string> axes;  // in order of first appearance
  for (const auto& r : rows)
    if (std::find(axes.begin(), axes.end(), r.axis) == axes.end()) axes.push_back(r.axis);

  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  fig.title = o.title;
  fig.subtitle = o.subtitle;
  fig.share_x = false;
  bool any_fitted = false, any_spread = false;
  for (const std::string& axis : axes) {
    std::vector<CrosscheckPlotRow> mine;
    for (const auto& r : rows)
      if (r.axis == axis) mine.push_back(r);
    // Ranges: every value and bar end, with 0; room of 5 % of the span at each end (6 % on
    // the unstable side, the tinted strip) so that no symbol touches the frame.
    const auto span_of = [](std::vector<double> v, Range fallback) {
      const auto b = bulk_range(std::move(v));
      Range r = padded_nice_range({std::min(b ? b->lo : fallback.lo, 0.0),
                                   std::max(b ? b->hi : fallback.hi, 0.0)},
                                  8);
      const double span = r.hi - r.lo;
      r.lo -= 0.05 * span;
      r.hi += 0.06 * span;
      return r;
    };
    const Range rr = span_of(values_of(mine, kRe), {-1, 0});
    const Range ir = span_of(values_of(mine, kIm), {0, 1});
    Panel p;
    p.x = {"Re(\u03bb) (1/s): > 0 grows", rr, 10, true};
    p.y = {axis.empty() ? std::string("Im(\u03bb) (rad/s)")
                        : fmt::format("{}: Im(\u03bb) (rad/s)", axis),
           ir, 7, true};
    p.off_scale = {"root", "roots", true};
    p.shades.push_back({{0, rr.hi}, ir, kUnstableTint, 0.07});
    Label unstable;
    unstable.text = "Re(\u03bb) > 0: unstable";
    for (double f : {0.96, 0.5, 0.75, 0.25, 0.06})
      unstable.at.push_back({0.5 * rr.hi, ir.lo + f * (ir.hi - ir.lo)});
    unstable.around = false;
    unstable.halo = false;
    unstable.colour = {0.6, 0.25, 0.0};
    unstable.size = 14;
    unstable.priority = -1;
    unstable.within = std::make_pair(Point{0.0, ir.lo}, Point{rr.hi, ir.hi});
    p.labels.push_back(unstable);
    p.rules.push_back({true, 0.0, kBlack, 1.3, {}});
    p.rules.push_back({false, 0.0, kGrey, 1.0, {}});
    const double cap_x = 0.006 * (rr.hi - rr.lo), cap_y = 0.008 * (ir.hi - ir.lo);
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const auto& [mode, rs] = modes[i];
      const Colour c = series_colour(i);
      for (const auto* r : rs) {
        if (r->axis != axis) continue;
        Series bars{mode + " fitted spread", {}, {}, c, kBarWidth, {}, Marker::none, 0, false};
        Series fitted{mode + " fitted", {}, {}, c, 0, {}, Marker::square, kSquareSize, true};
        Series report{mode + " report", {r->report.real()}, {r->report.imag()}, c, 0, {},
                      Marker::plus, kCrossSize, true};
        Series linearized{mode + " linearized", {r->linearized.real()}, {r->linearized.imag()},
                          c, 0, {}, Marker::cross, kCrossSize, true};
        std::complex<double> at = r->linearized;
        if (r->fitted) {
          any_fitted = true;
          at = *r->fitted;
          fitted.x.push_back(at.real());
          fitted.y.push_back(at.imag());
          const double sr = r->fitted_spread_re.value_or(0), si = r->fitted_spread_im.value_or(0);
          any_spread = any_spread || r->fitted_spread_re || r->fitted_spread_im;
          const double x = at.real(), y = at.imag();
          // Bars with their caps, NaN between the pieces.
          const auto piece = [&](double x0, double y0, double x1, double y1) {
            bars.x.insert(bars.x.end(), {x0, x1, kNaN});
            bars.y.insert(bars.y.end(), {y0, y1, kNaN});
          };
          if (sr > 0) {
            piece(x - sr, y, x + sr, y);
            piece(x - sr, y - cap_y, x - sr, y + cap_y);
            piece(x + sr, y - cap_y, x + sr, y + cap_y);
          }
          if (si > 0) {
            piece(x, y - si, x, y + si);
            piece(x - cap_x, y - si, x + cap_x, y - si);
            piece(x - cap_x, y + si, x + cap_x, y + si);
          }
        }
        if (!bars.x.empty()) p.series.push_back(std::move(bars));
        if (!fitted.x.empty()) p.series.push_back(std::move(fitted));
        p.series.push_back(std::move(report));
        p.series.push_back(std::move(linearized));
        // The label: the mode and its roots, beside its symbols (the plus of the report's
        // root when it lies apart from the others).
        Label lab;
        const std::string who = r->name.empty() ? mode : fmt::format("{} ({})", mode, r->name);
        lab.text = r->fitted ? fmt::format("{}: fitted {}, linearized {}, report {}", who,
                                           root_label(*r->fitted), root_label(r->linearized),
                                           root_label(r->report))
                             : fmt::format("{}: linearized {}, report {}", who,
                                           root_label(r->linearized), root_label(r->report));
        lab.at = {{at.real(), at.imag()}, {r->report.real(), r->report.imag()}};
        lab.gap = 12;
        lab.colour = {0.6 * c.r, 0.6 * c.g, 0.6 * c.b};
        lab.size = 14;
        lab.optional = false;
        lab.priority = 5;
        p.labels.push_back(lab);
      }
    }
    fig.panels.push_back(std::move(p));
  }
  add_source_key(fig, any_fitted, any_spread);
  return fig;
}

}  // namespace

Figure crosscheck_figure(const std::vector<CrosscheckPlotRow>& rows, const CrosscheckPlotOptions& o) {
  check_input(rows, o);
  const bool one_speed =
      !rows.empty() && std::all_of(rows.begin(), rows.end(),
                                   [&](const CrosscheckPlotRow& r) { return r.V == rows.front().V; });
  if (one_speed) return single_speed_figure(rows, o);
  const auto modes = by_mode(rows);

  // Ranges. V: the speeds. Re: with 0, the upper end 6 % of the span above max(Re, 0) so the
  // unstable side always shows as a strip (as the speed plot). Im: with 0, and room below it
  // so symbols of real roots are not drawn on the frame. 3 % of room beyond the nice limits
  // at the outer ends (the top of the frequency panel, the bottom of the decay-rate panel),
  // so that the symbols there are not cut by the frame.
  Range vr{0, 1};
  if (!rows.empty()) {
    const auto [lo, hi] = std::minmax_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return a.V < b.V;
    });
    vr = padded_nice_range({lo->V, hi->V}, 10);
  }
  Range rr{-1, 1}, ir{0, 1};
  if (const auto b = bulk_range(values_of(rows, kRe))) {
    const double hi = std::max(b->hi, 0.0);
    rr = padded_nice_range({std::min(b->lo, 0.0), hi}, 7);
    rr.lo -= 0.03 * (hi - rr.lo);
    rr.hi = hi + 0.06 * (hi - rr.lo);
  }
  if (const auto b = bulk_range(values_of(rows, kIm))) {
    ir = padded_nice_range({std::min(b->lo, 0.0), std::max(b->hi, 0.0)}, 7);
    const double span = ir.hi - ir.lo;
    if (b->lo >= 0) ir.lo = -0.03 * span;
    ir.hi += 0.03 * span;
  }
  const double cap = 0.005 * (vr.hi - vr.lo);  // half-width of a bar's caps, m/s

  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  fig.title = o.title;
  fig.subtitle = o.subtitle;
  fig.share_x = true;
  auto [freq, decay] = speed_panels(vr, rr, ir);

  bool any_fitted = false, any_spread = false;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const auto& [mode, rs] = modes[i];
    add_mode(freq, mode, rs, series_colour(i), kIm, cap);
    add_mode(decay, mode, rs, series_colour(i), kRe, cap);
    fig.legend.push_back({mode, series_colour(i), 2.5, {}, Marker::none, 0, false});
    for (const auto* r : rs) {
      any_fitted = any_fitted || r->fitted.has_value();
      any_spread = any_spread || (r->fitted && (r->fitted_spread_re || r->fitted_spread_im));
    }
  }
  if (!modes.empty()) {
    fig.legend.push_back({"linear module (report, 1973)", kDarkGrey, kLineWidth, {},
                          Marker::plus, kCrossSize, false});
    fig.legend.push_back({"nonlinear model, linearized", kDarkGrey, kLineWidth, kDash,
                          Marker::cross, kCrossSize, false});
    if (any_fitted)
      fig.legend.push_back({any_spread ? "nonlinear model, fitted \u00b1 spread"
                                       : "nonlinear model, fitted",
                            kDarkGrey, 0, {}, Marker::square, kSquareSize, false});
  }
  if (fig.legend.empty()) fig.legend_place = LegendPlace::none;  // not the series fallback
  // The speed plot's order (render/root_plots.h): frequency above, growth rate below.
  fig.panels = {std::move(freq), std::move(decay)};
  return fig;
}

FigureReport write_crosscheck_plot(const std::vector<CrosscheckPlotRow>& rows,
                                   const CrosscheckPlotOptions& o, std::filesystem::path stem) {
  const Figure fig = crosscheck_figure(rows, o);
  if (stem.extension() == ".png" || stem.extension() == ".svg") stem.replace_extension();
  return write_figure(fig, stem);
}

}  // namespace kytoon::render
