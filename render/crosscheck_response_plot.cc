// Scene extraction for the cross-check's response plot; drawing is chart.cc's.
#include "render/crosscheck_response_plot.h"

#include "render/crosscheck_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace kytoon::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Colour kResponseColour = series_colour(0);  // blue
const Colour kFitColour = series_colour(1);       // vermillion
const Colour kWindowTint{0.0, 0.447, 0.698};      // the response's blue, lightly
const std::vector<double> kFitDash{9, 5};
const std::vector<double> kEnvelopeDash{2, 4};

}  // namespace

namespace {

void check_input(const ResponsePlotData& d, const ResponsePlotOptions& o) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(
        fmt::format("response plot of {} at V = {} m/s: {}", d.mode, d.V, what));
  };
  if (o.width < 200 || o.height < 150)
    fail(fmt::format("{} x {} px is too small (at least 200 x 150)", o.width, o.height));
  if (d.channels.empty()) fail("no coordinate to plot");
  if (d.t.empty()) fail("no time");
  for (std::size_t k = 0; k < d.t.size(); ++k)
    if (!std::isfinite(d.t[k]) || (k > 0 && !(d.t[k] > d.t[k - 1])))
      fail(fmt::format("time {} is {} (expected finite and increasing)", k, d.t[k]));
  if (d.window > d.t.size())
    fail(fmt::format("the fit window of {} samples is longer than the {} times", d.window,
                     d.t.size()));
  for (const auto& c : d.channels) {
    if (c.response.size() != d.t.size())
      fail(fmt::format("{}: {} response values for {} times", c.label, c.response.size(),
                       d.t.size()));
    for (const auto* v : {&c.fitted, &c.envelope})
      if (!v->empty() && v->size() != d.window)
        fail(fmt::format("{}: {} fitted or envelope values for a window of {} samples", c.label,
                         v->size(), d.window));
    for (const auto* v : {&c.response, &c.fitted, &c.envelope})
      for (double x : *v)
        if (!std::isfinite(x)) fail(fmt::format("{}: a value is {}", c.label, x));
  }
}

}  // namespace

Figure response_figure(const ResponsePlotData& d, const ResponsePlotOptions& o) {
  check_input(d, o);
  Figure fig;
  fig.width = o.width;
  fig.height = o.height;
  const std::string who = d.name.empty() ? d.mode : fmt::format("{} ({})", d.mode, d.name);
  fig.title = fmt::format("{} at V = {:g} m/s: linearized {}, fitted {}", who, d.V,
                          root_label(d.linearized),
                          d.fitted ? root_label(*d.fitted) : std::string("none"));
  std::string spread;
  if (d.fitted && d.spread_re && d.spread_im)
    spread = fmt::format("; fit spread \u00b1{:.2g} (Re), \u00b1{:.2g} (Im)", *d.spread_re,
                         *d.spread_im);
  fig.subtitle = fmt::format("report (1973) {}{}{}{}", root_label(d.report), spread,
                             d.note.empty() ? "" : "; ", d.note);
  fig.share_x = true;
  fig.legend_panel = 0;

  const Range tr{d.t.front(), d.t.size() > 1 ? d.t.back() : d.t.front() + 1.0};
  const bool fitted = d.window > 0;
  const double t_window = fitted ? d.t[d.window - 1] : tr.lo;
  for (std::size_t i = 0; i < d.channels.size(); ++i) {
    const ResponseChannel& c = d.channels[i];
    Panel p;
    p.x = {"time t (s)", tr, 10, false};
    // The range of everything drawn, with 0 (the equilibrium).
    double lo = 0.0, hi = 0.0;
    for (double v : c.response) lo = std::min(lo, v), hi = std::max(hi, v);
    for (double v : c.fitted) lo = std::min(lo, v), hi = std::max(hi, v);
    for (double v : c.envelope) lo = std::min(lo, -v), hi = std::max(hi, v);
    const Range yr = padded_nice_range({lo, hi}, 6);
    p.y = {c.label, yr, 6, true};
    p.rules.push_back({false, 0.0, kGrey, 1.0, {}});
    if (fitted) {
      p.shades.push_back({{tr.lo, t_window}, yr, kWindowTint, 0.07});
      Label lab;
      lab.text = "fit window";
      lab.at = {{0.5 * (tr.lo + t_window), yr.hi - 0.06 * (yr.hi - yr.lo)},
                {0.5 * (tr.lo + t_window), yr.lo + 0.06 * (yr.hi - yr.lo)}};
      lab.around = false;
      lab.colour = {0.0, 0.3, 0.5};
      lab.size = 14;
      lab.priority = -1;
      lab.within = std::make_pair(Point{tr.lo, yr.lo}, Point{t_window, yr.hi});
      p.labels.push_back(lab);
    }
    if (!c.envelope.empty()) {
      Series env{"\u00b1 envelope of the fitted mode", {}, {}, kDarkGrey, 1.3, kEnvelopeDash,
                 Marker::none, 0, false};
      for (double sign : {1.0, -1.0}) {
        for (std::size_t k = 0; k < c.envelope.size(); ++k) {
          env.x.push_back(d.t[k]);
          env.y.push_back(sign * c.envelope[k]);
        }
        if (sign > 0) {
          env.x.push_back(kNaN);
          env.y.push_back(kNaN);
        }
      }
      p.series.push_back(std::move(env));
    }
    p.series.push_back({"nonlinear response", d.t, c.response, kResponseColour, 2.2, {},
                        Marker::none, 0, true});
    if (!c.fitted.empty())
      p.series.push_back({"fitted sum of exponentials", {d.t.begin(), d.t.begin() +
                                                          static_cast<std::ptrdiff_t>(d.window)},
                          c.fitted, kFitColour, 2.0, kFitDash, Marker::none, 0, true});
    fig.panels.push_back(std::move(p));
  }
  fig.legend.push_back({"nonlinear response", kResponseColour, 2.2, {}, Marker::none, 0, false});
  if (fitted) {
    fig.legend.push_back({"fitted sum of exponentials", kFitColour, 2.0, kFitDash, Marker::none,
                          0, false});
    fig.legend.push_back({"\u00b1 envelope of the fitted mode", kDarkGrey, 1.3, kEnvelopeDash,
                          Marker::none, 0, false});
  }
  return fig;
}

FigureReport write_response_plot(const ResponsePlotData& data, const ResponsePlotOptions& o,
                                 std::filesystem::path stem) {
  const Figure fig = response_figure(data, o);
  if (stem.extension() == ".png" || stem.extension() == ".svg") stem.replace_extension();
  return write_figure(fig, stem);
}

}  // namespace kytoon::render
