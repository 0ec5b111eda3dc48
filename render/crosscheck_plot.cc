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

}  // namespace

Figure crosscheck_figure(const std::vector<CrosscheckPlotRow>& rows, const CrosscheckPlotOptions& o) {
  check_input(rows, o);
  const auto modes = by_mode(rows);

  // Ranges. V: the speeds. Re: with 0, the upper end 6 % of the span above max(Re, 0) so the
  // unstable side always shows as a strip (as the speed plot). Im: with 0, and room below it
  // so symbols of real roots are not drawn on the frame. Where the panels meet (Re's lower
  // end, Im's upper end), 3 % of the span beyond the nice limit, so the end tick labels of
  // the two panels do not run into each other across the narrow gap between them.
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
    add_mode(decay, mode, rs, series_colour(i), kRe, cap);
    add_mode(freq, mode, rs, series_colour(i), kIm, cap);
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
  fig.panels = {std::move(decay), std::move(freq)};
  return fig;
}

FigureReport write_crosscheck_plot(const std::vector<CrosscheckPlotRow>& rows,
                                   const CrosscheckPlotOptions& o, std::filesystem::path stem) {
  const Figure fig = crosscheck_figure(rows, o);
  if (stem.extension() == ".png" || stem.extension() == ".svg") stem.replace_extension();
  return write_figure(fig, stem);
}

}  // namespace kytoon::render
