// Tests the root plots on real sweeps of the LRC balloon (the 1000-speed sweeps from 0.5 m/s
// of both axes, and the report's sample): labels that never overlap, scales on the bulk, the
// zoom on the least-stable roots; and the sweep's speeds as the decimals the input asks for.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "app/case_config.h"
#include "app/csv_file.h"
#include "app/plot_command.h"
#include "app/sweep_command.h"
#include "render/chart.h"
#include "render/root_plots.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios/";

bool has_text(const FigureReport& r, const std::string& s) {
  return std::find(r.texts.begin(), r.texts.end(), s) != r.texts.end();
}

// Boxes overlap when they share more than half a pixel both ways: text boxes that only touch
// at an edge (neighbouring tick labels, a label set against the legend's margin) do not
// overlap in ink.
bool overlap(const Box& a, const Box& b) {
  constexpr double kSlack = 0.5;  // px
  return a.x0 < b.x1 - kSlack && b.x0 < a.x1 - kSlack && a.y0 < b.y1 - kSlack && b.y0 < a.y1 - kSlack;
}

bool inside(const Box& in, const Box& out) {
  return in.x0 >= out.x0 && in.x1 <= out.x1 && in.y0 >= out.y0 && in.y1 <= out.y1;
}

// The three sweeps, run once for the suite: lon1000 and lat1000 (VMIN 0.5, DELV 0.05, NVEL
// 1000 on the LRC decks) and ref (the report's sample, lrc-reference.toml).
class RealSweeps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / fmt::format("kytoon-root-plots-sweeps-{}", ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::vector<std::string> thousand{"VMIN=0.5", "DELV=0.05", "NVEL=1000"};
    run(kScenarios + "lrc-longitudinal.deck", "lon1000", thousand);
    run(kScenarios + "lrc-lateral.deck", "lat1000", thousand);
    run(kScenarios + "lrc-reference.toml", "ref", {});
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static void run(const std::string& input, const std::string& name,
                  const std::vector<std::string>& sets) {
    app::SweepRequest r;
    r.input = input;
    r.out = (root_ / name).string();
    r.sets = sets;
    std::ostringstream out;
    app::run_sweep_command(r, out);
  }
  static std::vector<fs::path> axis_dirs() {
    return {root_ / "lon1000" / "longitudinal", root_ / "lat1000" / "lateral",
            root_ / "ref" / "longitudinal", root_ / "ref" / "lateral"};
  }
  static inline fs::path root_;
};

TEST_F(RealSweeps, TextsNeverOverlapAndLabelsStayInsideThePlotArea) {
  for (const auto& dir : axis_dirs()) {
    const RootPlotData data = app::read_axis_plot_data(dir);
    for (const bool symbols : {false, true}) {
      RootPlotOptions o;
      o.symbol_cycling = symbols;
      const fs::path out = root_ / "plots" / dir.parent_path().filename() / dir.filename();
      fs::create_directories(out);
      for (const PlotReport& r : {write_speed_plot(data, o, out / "speed_plot"),
                                  write_root_locus(data, o, out / "root_locus")}) {
        const FigureReport& f = r.figure;
        const std::string where = fmt::format("{} {}symbols {}", dir.string(), symbols ? "" : "no ",
                                              f.panels.size());
        // Every text of the figure (title, ticks, axis labels, notes, captions, legend and
        // the placed labels) apart from every other.
        ASSERT_EQ(f.text_boxes.size(), f.texts.size()) << where;
        const Box page{0, 0, static_cast<double>(o.width), static_cast<double>(o.height)};
        for (std::size_t i = 0; i < f.text_boxes.size(); ++i)
          EXPECT_TRUE(inside(f.text_boxes[i], page)) << where << ": '" << f.texts[i] << "' leaves the figure";
        for (std::size_t i = 0; i < f.text_boxes.size(); ++i)
          for (std::size_t j = i + 1; j < f.text_boxes.size(); ++j)
            EXPECT_FALSE(overlap(f.text_boxes[i], f.text_boxes[j]))
                << where << ": '" << f.texts[i] << "' and '" << f.texts[j] << "'";
        // The placed labels (with their halo): apart, off the legend, inside a plot area.
        for (std::size_t i = 0; i < f.label_boxes.size(); ++i) {
          const Box& b = f.label_boxes[i];
          for (std::size_t j = i + 1; j < f.label_boxes.size(); ++j)
            EXPECT_FALSE(overlap(b, f.label_boxes[j])) << where << " labels " << i << ", " << j;
          if (f.legend_box) {
            EXPECT_FALSE(overlap(b, *f.legend_box)) << where << " label " << i;
          }
          EXPECT_TRUE(std::any_of(f.panels.begin(), f.panels.end(),
                                  [&](const PanelReport& p) { return inside(b, p.area); }))
              << where << " label " << i;
        }
        // No speed with float noise in any text (0.8500000000000001, 2.9000000000000004).
        for (const auto& t : f.texts)
          EXPECT_EQ(t.find("0000000"), std::string::npos) << where << ": " << t;
      }
    }
  }
}

TEST_F(RealSweeps, RootLocusLabelsRoundSpeeds) {
  const RootPlotData data = app::read_axis_plot_data(root_ / "lon1000" / "longitudinal");
  const PlotReport r = write_root_locus(data, {}, root_ / "locus-labels");
  // V from 0.5 to 50.45 m/s: labels at multiples of 10 m/s (and the first speed, 0.5), never
  // at the sweep's odd speeds such as 13.95.
  EXPECT_TRUE(has_text(r.figure, "V=10"));
  EXPECT_TRUE(has_text(r.figure, "V=50"));
  for (const auto& t : r.figure.texts) {
    if (t.rfind("V=", 0) != 0) continue;
    const double v = std::stod(t.substr(2));
    EXPECT_TRUE(v == 0.5 || std::fmod(v, 10) == 0) << t;
  }
}

TEST_F(RealSweeps, ScalesHoldTheBulkOfTheThousandSpeedSweeps) {
  {
    // Longitudinal: the heave root falls from 375 rad/s at 0.5 m/s to below 8 rad/s by
    // 3 m/s; every other root stays below 7.3 rad/s. The scale holds the bulk (up to
    // 7.3 rad/s) and ends well below the tail (at most 15 rad/s: the fence reaches half the
    // cores' span above them, the nice range a step more).
    const RootPlotData data = app::read_axis_plot_data(root_ / "lon1000" / "longitudinal");
    const PlotReport s = write_speed_plot(data, {}, root_ / "lon-speed");
    EXPECT_GE(s.im.hi, 7.3);
    EXPECT_LE(s.im.hi, 15);
    EXPECT_GT(s.off_scale_im, 0);
    EXPECT_LT(s.off_scale_im, 100);  // the heave's first speeds only, of ~3700 points
    EXPECT_EQ(s.off_scale_re, 0);    // every growth rate, -9.8 .. 0.29 1/s, on scale
    const PlotReport l = write_root_locus(data, {}, root_ / "lon-locus");
    EXPECT_LE(l.im.hi, 15);
    EXPECT_EQ(l.off_scale_re, 0);
    // The zoom: the swing mode (long-1), unstable above 22.36 m/s, around the origin.
    EXPECT_EQ(l.zoom_mode, "long-1");
    ASSERT_TRUE(l.zoom_re && l.zoom_im);
    EXPECT_LT(l.zoom_re->lo, 0);
    EXPECT_GT(l.zoom_re->hi, 0.285);  // its largest growth rate, at 50.45 m/s
    EXPECT_LT(l.zoom_im->hi, 3);
  }
  {
    // Lateral: everything on scale; the least-stable mode, sway (lat-2, |lambda| < 0.5 1/s,
    // Re > -0.2 1/s), gets the zoom, a window a few hundredths of the main one.
    const RootPlotData data = app::read_axis_plot_data(root_ / "lat1000" / "lateral");
    const PlotReport s = write_speed_plot(data, {}, root_ / "lat-speed");
    EXPECT_EQ(s.off_scale, 0);
    EXPECT_LE(s.im.hi, 16);
    const PlotReport l = write_root_locus(data, {}, root_ / "lat-locus");
    EXPECT_EQ(l.off_scale, 0);
    EXPECT_EQ(l.zoom_mode, "lat-2");
    ASSERT_TRUE(l.zoom_re && l.zoom_im);
    EXPECT_LT(l.zoom_re->hi - l.zoom_re->lo, 0.5);
    EXPECT_LT(l.zoom_im->hi, 1);
    EXPECT_TRUE(std::any_of(l.figure.texts.begin(), l.figure.texts.end(), [](const std::string& t) {
      return t.rfind("Zoom on the least-stable roots", 0) == 0 && t.find("lat-2") != std::string::npos;
    }));
  }
  {
    // The report's sample (1 .. 51 m/s): the bulk below 8 rad/s, the heave's 94, 24 and
    // 11 rad/s at 1, 2 and 3 m/s off scale.
    const RootPlotData data = app::read_axis_plot_data(root_ / "ref" / "longitudinal");
    const PlotReport s = write_speed_plot(data, {}, root_ / "ref-speed");
    EXPECT_GE(s.im.hi, 7.3);
    EXPECT_LE(s.im.hi, 10.5);
    EXPECT_GE(s.off_scale_im, 1);
    EXPECT_LE(s.off_scale_im, 3);
    EXPECT_EQ(s.off_scale_re, 0);
  }
}

TEST_F(RealSweeps, SpeedsInTheTablesAreTheDecimalsAsked) {
  const app::CsvFile csv = app::read_csv(root_ / "lon1000" / "longitudinal" / "roots.csv", "", "roots");
  const std::size_t cv = csv.column("V");
  ASSERT_FALSE(csv.rows.empty());
  for (const auto& row : csv.rows) {
    const std::string& v = row[cv];
    const auto dot = v.find('.');
    EXPECT_TRUE(dot == std::string::npos || v.size() - dot - 1 <= 2) << v;
  }
}

TEST(CaseSpeeds, AreTheDoublesOfTheDecimalTexts) {
  app::CaseConfig c;
  c.params.VMIN = 0.5;
  c.params.DELV = 0.05;
  c.params.NVEL = 1000;
  const auto v = app::case_speeds(c);
  ASSERT_EQ(v.size(), 1000u);
  for (int i = 0; i < 1000; ++i) {
    const int hundredths = 50 + 5 * i;
    const std::string text = fmt::format("{}.{:02d}", hundredths / 100, hundredths % 100);
    EXPECT_EQ(v[static_cast<std::size_t>(i)], std::strtod(text.c_str(), nullptr)) << text;
  }
  EXPECT_EQ(v[7], 0.85);  // 0.5 + 7 * 0.05 is 0.8500000000000001 in binary
  EXPECT_EQ(v[48], 2.9);  // and 0.5 + 48 * 0.05 is 2.9000000000000004
  EXPECT_EQ(v.back(), 50.45);

  c.params.VMIN = 0.1;  // the largest sweep: 0.1 .. 1000 m/s in steps of 0.1
  c.params.DELV = 0.1;
  c.params.NVEL = 10000;
  EXPECT_EQ(app::case_speeds(c).back(), 1000.0);

  c.params.VMIN = 1;  // the report's sample: integers, as before
  c.params.DELV = 1;
  c.params.NVEL = 51;
  const auto whole = app::case_speeds(c);
  for (int i = 0; i < 51; ++i) EXPECT_EQ(whole[static_cast<std::size_t>(i)], 1.0 + i);

  c.params.VMIN = 0.5;  // no short decimal: VMIN + i DELV in binary, as before
  c.params.DELV = 1.0 / 3.0;
  c.params.NVEL = 10;
  const auto third = app::case_speeds(c);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(third[static_cast<std::size_t>(i)], 0.5 + i * (1.0 / 3.0));

  c.speed_list = std::vector<double>{3.0, 1.5};  // an explicit list is used as given
  EXPECT_EQ(app::case_speeds(c), (std::vector<double>{3.0, 1.5}));
}

}  // namespace
}  // namespace kytoon::render
