// Tests the time histories of a simulation (render/time_history_plot): the panels and series of each group's figure (the quantities, their samples, axis labels with units), the smallest scale of a quantity that hardly moves, the reduction of long series to their extremes, bad input, and the PNG/SVG files.
#include "support/temp_dir.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/chart.h"
#include "render/time_history_plot.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;

using kytoon::testing::TempDir;

// A made-up run of n samples 0.05 s apart: a damped pitch oscillation about its trim of 6 deg,
// a lateral motion of rounding noise only, tensions about 200 N.
TimeHistory sample_history(std::size_t n = 401) {
  TimeHistory h;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.05 * static_cast<double>(i);
    const double osc = std::exp(-0.05 * t) * std::cos(1.07 * t);
    h.t.push_back(t);
    h.pitch_deg.push_back(6 + 5 * osc);
    h.yaw_deg.push_back(1e-12 * std::sin(3.0 * t));
    h.roll_deg.push_back(-1e-12 * std::sin(2.0 * t));
    h.x.push_back(47 + 0.4 * osc);
    h.y.push_back(2e-11 * std::cos(t));
    h.altitude.push_back(44 - 0.3 * osc);
    h.q.push_back(-5 * 1.07 * std::exp(-0.05 * t) * std::sin(1.07 * t));
    h.r.push_back(0);
    h.p.push_back(1e-10);
    h.tension_winch.push_back(200 + 20 * osc);
    h.tension_top.push_back(213 + 21 * osc);
  }
  return h;
}

TimeHistoryOptions options() {
  TimeHistoryOptions o;
  o.case_title = "Test balloon";
  o.run = "V = 20 m/s, dynamic tether (10 segments)";
  o.conditions = "pitch +5 deg at t = 0";
  return o;
}
const std::string kTitle = "Test balloon: V = 20 m/s, dynamic tether (10 segments)";

TEST(TimeHistoryPlot, EachGroupHasItsQuantitiesOnePanelEachWithUnits) {
  const TimeHistory h = sample_history();
  struct Expected {
    TimeHistoryGroup group;
    std::vector<std::vector<const std::vector<double>*>> series;  // per panel
    std::vector<std::string> labels;
  };
  const Expected expected[] = {
      {TimeHistoryGroup::attitude,
       {{&h.pitch_deg}, {&h.yaw_deg}, {&h.roll_deg}},
       {"pitch \u03b8 (deg)", "yaw \u03c8 (deg)", "roll \u03c6 (deg)"}},
      {TimeHistoryGroup::position,
       {{&h.x}, {&h.y}, {&h.altitude}},
       {"x, downwind (m)", "y (m)", "altitude (m)"}},
      {TimeHistoryGroup::rates,
       {{&h.q}, {&h.r}, {&h.p}},
       {"pitch rate q (deg/s)", "yaw rate r (deg/s)", "roll rate p (deg/s)"}},
      {TimeHistoryGroup::tension, {{&h.tension_winch, &h.tension_top}}, {"tension (N)"}}};
  for (const auto& e : expected) {
    SCOPED_TRACE(time_history_stem(e.group));
    const Figure f = time_history_figure(h, e.group, options());
    EXPECT_EQ(f.title, kTitle);
    EXPECT_NE(f.subtitle.find("pitch +5 deg at t = 0"), std::string::npos) << f.subtitle;
    EXPECT_TRUE(f.share_x);
    ASSERT_EQ(f.panels.size(), e.series.size());
    for (std::size_t k = 0; k < f.panels.size(); ++k) {
      const Panel& p = f.panels[k];
      EXPECT_EQ(p.x.label, "time t (s)");
      EXPECT_EQ(p.y.label, e.labels[k]);
      ASSERT_TRUE(p.x.range.has_value());
      EXPECT_EQ(p.x.range->lo, h.t.front());  // the run's span exactly
      EXPECT_EQ(p.x.range->hi, h.t.back());
      ASSERT_EQ(p.series.size(), e.series[k].size());
      for (std::size_t s = 0; s < p.series.size(); ++s) {
        // Every sample, unchanged (below kMaxLinePoints nothing is reduced).
        EXPECT_EQ(p.series[s].x, h.t);
        EXPECT_EQ(p.series[s].y, *e.series[k][s]);
        ASSERT_TRUE(p.y.range.has_value());
        for (double v : p.series[s].y) {
          EXPECT_GE(v, p.y.range->lo);
          EXPECT_LE(v, p.y.range->hi);
        }
      }
    }
  }
  // The tension's two ends are named for the legend; the one-line panels need none.
  const Figure t = time_history_figure(h, TimeHistoryGroup::tension, options());
  EXPECT_EQ(t.panels[0].series[0].name, "at the winch");
  EXPECT_EQ(t.panels[0].series[1].name, "at the balloon");
  EXPECT_EQ(time_history_figure(h, TimeHistoryGroup::attitude, options()).legend_place,
            LegendPlace::none);
}

TEST(TimeHistoryPlot, LongTitlesAreRearrangedToFitTheWidth) {
  // Short texts: the title "<case>: <run>", the subtitle the caption and the conditions.
  const auto [title, subtitle] = time_history_titles(TimeHistoryGroup::tension, options());
  EXPECT_EQ(title, kTitle);
  EXPECT_EQ(subtitle, "Tether tension; pitch +5 deg at t = 0");
  // A long case title: the run moves under it, ahead of the conditions.
  TimeHistoryOptions o = options();
  o.case_title = "Aerostat of the coastal survey, second flight series with the long tether";
  const auto [t2, s2] = time_history_titles(TimeHistoryGroup::tension, o);
  EXPECT_EQ(t2, o.case_title);
  EXPECT_EQ(s2, o.run + "; Tether tension; pitch +5 deg at t = 0");
  // Still too long, and on a small figure: cut with an ellipsis, within the estimated room
  // (the chart's padding of 16 px either side, the estimated glyph widths).
  o.case_title += " and a title that goes on and on";
  o.conditions = "pitch +5 deg, yaw +3 deg, roll +2 deg, c.m. offset (1, 2, 3) m at t = 0; light "
                 "von-karman turbulence (seed 1); power-law profile; 1-cosine gust (u 3 m/s) at t = 5 s";
  o.width = 700;
  o.height = 500;
  const auto [t3, s3] = time_history_titles(TimeHistoryGroup::position, o);
  const double scale = std::sqrt(0.5 * 0.5), room = 700 - 32 * scale;
  const auto count = [](const std::string& s) {
    return std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
  };
  EXPECT_LE(static_cast<double>(count(t3)), room / (kTitleCharWidth * scale));
  EXPECT_LE(static_cast<double>(count(s3)), room / (kSubtitleCharWidth * scale));
  EXPECT_EQ(t3.substr(t3.size() - 3), "\u2026");
  EXPECT_EQ(s3.substr(0, o.run.size()), o.run);  // the caption left out first
  EXPECT_EQ(s3.substr(s3.size() - 3), "\u2026");
}

TEST(TimeHistoryPlot, ColoursPairEachAngleWithItsRate) {
  const TimeHistory h = sample_history();
  const Figure a = time_history_figure(h, TimeHistoryGroup::attitude, options());
  const Figure r = time_history_figure(h, TimeHistoryGroup::rates, options());
  for (std::size_t k = 0; k < 3; ++k) {  // pitch and q, yaw and r, roll and p
    const Colour ca = a.panels[k].series[0].colour, cr = r.panels[k].series[0].colour;
    EXPECT_EQ(ca.r, cr.r);
    EXPECT_EQ(ca.g, cr.g);
    EXPECT_EQ(ca.b, cr.b);
  }
}

TEST(TimeHistoryPlot, AQuantityThatHardlyMovesGetsTheSmallestSpan) {
  const TimeHistory h = sample_history();
  const Figure a = time_history_figure(h, TimeHistoryGroup::attitude, options());
  const Figure p = time_history_figure(h, TimeHistoryGroup::position, options());
  const Figure r = time_history_figure(h, TimeHistoryGroup::rates, options());
  // Rounding noise of 1e-12 deg and 2e-11 m: a scale of at least the stated span, about 0.
  const auto span = [](const Panel& panel) { return panel.y.range->hi - panel.y.range->lo; };
  EXPECT_GE(span(a.panels[1]), kMinimumSpan.angle_deg);
  EXPECT_GE(span(a.panels[2]), kMinimumSpan.angle_deg);
  EXPECT_GE(span(p.panels[1]), kMinimumSpan.position_m);
  EXPECT_GE(span(r.panels[1]), kMinimumSpan.rate_deg_s);  // r = 0 throughout
  EXPECT_GE(span(r.panels[2]), kMinimumSpan.rate_deg_s);
  // Not so wide that the moving ones are squashed: pitch swings over 10 deg, its scale is the
  // nice range of its data (at most twice the data's span, the nice step's rounding).
  EXPECT_LE(span(a.panels[0]), 2 * 10.0);
  EXPECT_LT(a.panels[1].y.range->lo, 0);
  EXPECT_GT(a.panels[1].y.range->hi, 0);
}

TEST(TimeHistoryPlot, LongSeriesKeepTheirExtremes) {
  const std::size_t n = 200001;  // 10000 s at 0.05 s
  std::vector<double> t(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0.05 * static_cast<double>(i);
    v[i] = std::sin(0.3 * t[i]) + (i == 123457 ? 5.0 : 0.0) - (i == 7 ? 4.0 : 0.0);
  }
  const auto [tx, vy] = line_points(t, v);
  ASSERT_EQ(tx.size(), vy.size());
  EXPECT_LE(tx.size(), 2 * kLineBuckets + 2);
  EXPECT_GT(tx.size(), kLineBuckets);
  EXPECT_EQ(tx.front(), t.front());
  EXPECT_EQ(tx.back(), t.back());
  EXPECT_TRUE(std::is_sorted(tx.begin(), tx.end()));
  // The spikes (a single sample each) survive the reduction exactly.
  EXPECT_EQ(*std::max_element(vy.begin(), vy.end()), *std::max_element(v.begin(), v.end()));
  EXPECT_EQ(*std::min_element(vy.begin(), vy.end()), *std::min_element(v.begin(), v.end()));
  // Below the limit every sample is kept.
  const std::vector<double> few(kMaxLinePoints, 1.0);
  EXPECT_EQ(line_points(few, few).first.size(), kMaxLinePoints);
}

TEST(TimeHistoryPlot, BadInputIsRefused) {
  TimeHistory h = sample_history(5);
  EXPECT_THROW(time_history_figure(TimeHistory{}, TimeHistoryGroup::attitude, options()),
               std::invalid_argument);
  TimeHistory short_yaw = h;
  short_yaw.yaw_deg.pop_back();
  EXPECT_THROW(time_history_figure(short_yaw, TimeHistoryGroup::attitude, options()),
               std::invalid_argument);
  TimeHistory nan = h;
  nan.tension_top[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(time_history_figure(nan, TimeHistoryGroup::tension, options()), std::invalid_argument);
  TimeHistory back = h;
  back.t[3] = back.t[1];
  EXPECT_THROW(time_history_figure(back, TimeHistoryGroup::position, options()), std::invalid_argument);
  TimeHistoryOptions tiny = options();
  tiny.width = 100;
  EXPECT_THROW(time_history_figure(h, TimeHistoryGroup::rates, tiny), std::invalid_argument);
  // A single sample is a point in time: a 1 s axis about it.
  TimeHistory one = sample_history(1);
  const Figure f = time_history_figure(one, TimeHistoryGroup::attitude, options());
  EXPECT_EQ(f.panels[0].x.range->lo, -0.5);
  EXPECT_EQ(f.panels[0].x.range->hi, 0.5);
}

TEST(TimeHistoryPlot, WritesFourFiguresAsPngAndSvg) {
  TempDir dir;
  TimeHistoryOptions o = options();
  o.width = 1000;
  o.height = 700;
  const auto reports = write_time_history_plots(sample_history(), o, dir.path());
  ASSERT_EQ(reports.size(), kTimeHistoryGroups.size());
  for (std::size_t k = 0; k < kTimeHistoryGroups.size(); ++k) {
    const std::string stem = time_history_stem(kTimeHistoryGroups[k]);
    SCOPED_TRACE(stem);
    const PngInfo info = read_png_info(dir.path() / (stem + ".png"));
    EXPECT_EQ(info.width, 1000);
    EXPECT_EQ(info.height, 700);
    EXPECT_GT(info.non_white, 10000u);  // lines, axes and text were drawn
    std::ifstream in(dir.path() / (stem + ".svg"));
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find("<svg"), std::string::npos);
    EXPECT_NE(ss.str().find("<title>" + kTitle + "</title>"), std::string::npos);
    // Every point on scale; the axis labels drawn with their units.
    for (const auto& p : reports[k].panels) EXPECT_EQ(p.off_any(), 0);
    EXPECT_NE(std::find(reports[k].texts.begin(), reports[k].texts.end(), "time t (s)"),
              reports[k].texts.end());
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 8);
}

}  // namespace
}  // namespace kytoon::render
