// Tests the cross-check's response plot (render/crosscheck_response_plot): a panel per
// coordinate on one time axis with the response, the fitted curve, the envelope and the
// tinted fit window; the title's mode, speed and roots; bad input; the PNG/SVG files.
#include "render/crosscheck_response_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/chart.h"
#include "render/crosscheck_plot.h"
#include "support/temp_dir.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;

// A made-up growing oscillation, 0.0962 + 1.3918i, sampled every 0.1 s for 16 s; the fit
// window is the first 120 samples, where the "fit" is the response itself and the envelope
// 0.5 e^(0.0962 t) (deg) or 0.05 e^(0.0962 t) (m).
ResponsePlotData sample_data(bool with_fit = true) {
  ResponsePlotData d;
  d.mode = "long-1";
  d.name = "swing";
  d.V = 30;
  d.report = {0.1057, 1.3920};
  d.linearized = {0.0962, 1.3918};
  const std::size_t n = 161, window = 120;
  for (std::size_t k = 0; k < n; ++k) d.t.push_back(0.1 * static_cast<double>(k));
  for (const auto& [label, a] : {std::pair{"x (m)", 0.05}, std::pair{"z (m)", 0.02},
                                 std::pair{"\u03b8 (deg)", 0.5}}) {
    ResponseChannel c;
    c.label = label;
    for (double t : d.t) c.response.push_back(a * std::exp(0.0962 * t) * std::cos(1.3918 * t));
    if (with_fit)
      for (std::size_t k = 0; k < window; ++k) {
        c.fitted.push_back(c.response[k]);
        c.envelope.push_back(a * std::exp(0.0962 * d.t[k]));
      }
    d.channels.push_back(std::move(c));
  }
  if (with_fit) {
    d.window = window;
    d.fitted = std::complex<double>(0.0962, 1.3918);
    d.spread_re = 1e-5;
    d.spread_im = 2e-5;
  }
  d.note = "LRC balloon; 0.5 deg of theta along the linearized mode";
  return d;
}

const Series* find_series(const Panel& p, const std::string& name) {
  for (const auto& s : p.series)
    if (s.name == name) return &s;
  return nullptr;
}

TEST(CrosscheckResponsePlot, APanelPerCoordinateWithResponseFitEnvelopeAndWindow) {
  const ResponsePlotData d = sample_data();
  const Figure fig = response_figure(d);
  ASSERT_EQ(fig.panels.size(), 3u);
  EXPECT_TRUE(fig.share_x);
  EXPECT_NE(fig.title.find("long-1 (swing) at V = 30 m/s"), std::string::npos) << fig.title;
  EXPECT_NE(fig.title.find("linearized " + root_label(d.linearized)), std::string::npos);
  EXPECT_NE(fig.title.find("fitted " + root_label(*d.fitted)), std::string::npos);
  EXPECT_NE(fig.subtitle.find("report (1973) " + root_label(d.report)), std::string::npos);
  EXPECT_NE(fig.subtitle.find(d.note), std::string::npos);
  for (std::size_t i = 0; i < 3; ++i) {
    const Panel& p = fig.panels[i];
    EXPECT_EQ(p.y.label, d.channels[i].label);
    ASSERT_TRUE(p.x.range);
    EXPECT_EQ(p.x.range->lo, 0);
    EXPECT_DOUBLE_EQ(p.x.range->hi, 16);
    const Series* response = find_series(p, "nonlinear response");
    const Series* fitted = find_series(p, "fitted sum of exponentials");
    const Series* envelope = find_series(p, "\u00b1 envelope of the fitted mode");
    ASSERT_NE(response, nullptr);
    ASSERT_NE(fitted, nullptr);
    ASSERT_NE(envelope, nullptr);
    EXPECT_EQ(response->y, d.channels[i].response);
    EXPECT_EQ(fitted->x.size(), d.window);     // the fit only inside its window
    EXPECT_FALSE(fitted->dash.empty());
    EXPECT_EQ(envelope->x.size(), 2 * d.window + 1);  // + and -, a NaN between them
    EXPECT_TRUE(std::isnan(envelope->y[d.window]));
    EXPECT_EQ(envelope->y[0], d.channels[i].envelope[0]);
    EXPECT_EQ(envelope->y[d.window + 1], -d.channels[i].envelope[0]);
    // The window tinted from the first to the last time of the fit.
    ASSERT_EQ(p.shades.size(), 1u);
    EXPECT_EQ(p.shades[0].x.lo, 0);
    EXPECT_DOUBLE_EQ(p.shades[0].x.hi, d.t[d.window - 1]);
    // The y range holds the response, the fit and both sides of the envelope.
    const auto [lo, hi] = std::minmax_element(d.channels[i].response.begin(),
                                              d.channels[i].response.end());
    EXPECT_LE(p.y.range->lo, std::min(*lo, -d.channels[i].envelope.back()));
    EXPECT_GE(p.y.range->hi, std::max(*hi, d.channels[i].envelope.back()));
  }
  ASSERT_EQ(fig.legend.size(), 3u);
  EXPECT_EQ(fig.legend[0].text, "nonlinear response");

  // Without a fit: the response alone, no window, "fitted none".
  const Figure plain = response_figure(sample_data(false));
  for (const auto& p : plain.panels) {
    EXPECT_EQ(p.series.size(), 1u);
    EXPECT_TRUE(p.shades.empty());
  }
  EXPECT_NE(plain.title.find("fitted none"), std::string::npos);
  EXPECT_EQ(plain.legend.size(), 1u);
}

TEST(CrosscheckResponsePlot, BadInputIsRejected) {
  auto d = sample_data();
  d.channels[1].response.pop_back();
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  d = sample_data();
  d.channels[2].envelope.pop_back();
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  d = sample_data();
  d.t[5] = d.t[4];
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  d = sample_data();
  d.window = d.t.size() + 1;
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  d = sample_data();
  d.channels[0].fitted[3] = std::nan("");
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  d = sample_data();
  d.channels.clear();
  EXPECT_THROW(response_figure(d), std::invalid_argument);
  EXPECT_THROW(response_figure(sample_data(), {100, 100}), std::invalid_argument);
}

TEST(CrosscheckResponsePlot, WritesPngAndSvgThatDecode) {
  const kytoon::testing::TempDir dir("response");
  const ResponsePlotData d = sample_data();
  const FigureReport r = write_response_plot(d, {}, dir.path() / "response.png");
  const fs::path png = dir.path() / "response.png";
  ASSERT_TRUE(fs::exists(png));
  EXPECT_TRUE(fs::exists(dir.path() / "response.svg"));
  const PngInfo info = read_png_info(png);
  EXPECT_EQ(info.width, 1400);
  EXPECT_EQ(info.height, 1000);
  EXPECT_GT(info.non_white, 10000u);  // three panels of curves and text, not a blank page
  ASSERT_EQ(r.panels.size(), 3u);
  for (const auto& p : r.panels) EXPECT_EQ(p.off_any(), 0);  // every point on scale
  const auto has = [&](const std::string& s) {
    return std::find(r.texts.begin(), r.texts.end(), s) != r.texts.end();
  };
  EXPECT_TRUE(has(response_figure(d).title));
  EXPECT_TRUE(has("nonlinear response"));
  EXPECT_TRUE(has("fitted sum of exponentials"));
  EXPECT_TRUE(has("\u00b1 envelope of the fitted mode"));
  EXPECT_TRUE(has("fit window"));
}

}  // namespace
}  // namespace kytoon::render
