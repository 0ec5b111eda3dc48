// Tests the root plots of programs VPLOT and RTLOCUS (render/root_plots, render/chart) and `kytoon plot` (app/plot_command): nice ticks, robust scales, off-scale counts, line breaks where a branch leaves Im >= 0, symbol cycling, PNG/SVG files, sweep folders.
#include "support/temp_dir.h"
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/plot_command.h"
#include "models/errors.h"
#include "render/chart.h"
#include "render/root_plots.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;

using kytoon::testing::TempDir;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Enough of XML to check well-formedness: balanced, properly nested elements, one root.
// Returns the root element's name, or "" if the document is not well formed.
std::string xml_root_if_well_formed(const std::string& doc) {
  std::vector<std::string> stack;
  std::string root;
  std::size_t i = 0;
  int roots = 0;
  while ((i = doc.find('<', i)) != std::string::npos) {
    if (doc.compare(i, 4, "<!--") == 0) {
      i = doc.find("-->", i);
      if (i == std::string::npos) return "";
      i += 3;
      continue;
    }
    if (doc.compare(i, 9, "<![CDATA[") == 0) {
      i = doc.find("]]>", i);
      if (i == std::string::npos) return "";
      i += 3;
      continue;
    }
    // Find the tag's end, skipping quoted attribute values.
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < doc.size(); ++j) {
      const char c = doc[j];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (j >= doc.size()) return "";
    const std::string tag = doc.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.empty()) return "";
    if (tag[0] == '?' || tag[0] == '!') continue;  // declaration, doctype
    if (tag[0] == '/') {
      const std::string name = tag.substr(1, tag.find_first_of(" \t\n") - 1);
      if (stack.empty() || stack.back() != name) return "";
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (stack.empty()) {
      ++roots;
      root = name;
    }
    if (tag.back() != '/') stack.push_back(name);
  }
  return stack.empty() && roots == 1 ? root : "";
}

bool has_text(const FigureReport& r, const std::string& s) {
  return std::find(r.texts.begin(), r.texts.end(), s) != r.texts.end();
}

// Synthetic sweep, V = 1 .. 51 m/s, shaped like the LRC longitudinal case:
//  long-1 / long-1c: a slow complex pair (Im = +-0.3 rad/s) that splits into two real roots
//    at V = 13 m/s, after which long-1c is drawn too (real roots have Im = 0);
//  long-2: Im = 1 + 0.02 V rad/s, Re = -0.5 + 0.03 V 1/s: unstable above 50/3 m/s;
//  long-3: Im = 94/V^2 + 0.1 V: 95.1, 23.7, 10.7 rad/s at V = 1, 2, 3 m/s, then below 7.
RootPlotData synthetic() {
  RootPlotData d;
  d.title = "Synthetic balloon";
  d.axis = "longitudinal";
  RootBranch b1{"long-1", {}, {}, {}, {}}, b1c{"long-1c", {}, {}, {}, {}}, b2{"long-2", {}, {}, {}, {}},
      b3{"long-3", {}, {}, {}, {}};
  for (int i = 1; i <= 51; ++i) {
    const double V = i;
    const bool split = i >= 13;
    for (auto* b : {&b1, &b1c, &b2, &b3}) b->V.push_back(V);
    b1.re.push_back(split ? -0.2 - 0.01 * V : -0.1);
    b1.im.push_back(split ? 0.0 : 0.3);
    b1c.re.push_back(split ? -0.5 - 0.1 * V : -0.1);
    b1c.im.push_back(split ? 0.0 : -0.3);
    b2.re.push_back(-0.5 + 0.03 * V);
    b2.im.push_back(1 + 0.02 * V);
    b3.re.push_back(-0.05 * V);
    b3.im.push_back(94 / (V * V) + 0.1 * V);
  }
  d.branches = {b1, b1c, b2, b3};
  d.critical = {{"long-2", 50.0 / 3.0, 0.0, 1 + 0.02 * 50.0 / 3.0, "oscillatory"}};
  return d;
}

// ---------------------------------------------------------------------------------------
// Chart primitives

TEST(NiceTicks, StepsAreOneTwoFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(10, 5), 2);
  EXPECT_DOUBLE_EQ(nice_step(50, 10), 5);
  EXPECT_DOUBLE_EQ(nice_step(1, 10), 0.1);
  EXPECT_DOUBLE_EQ(nice_step(0.3, 6), 0.05);
  EXPECT_DOUBLE_EQ(nice_step(7.27, 7), 2);      // 1 would give 7.27 intervals > 7
  EXPECT_DOUBLE_EQ(nice_step(94.1, 7), 20);
  EXPECT_DOUBLE_EQ(nice_step(3e-4, 3), 1e-4);
  EXPECT_DOUBLE_EQ(nice_step(0, 5), 1);         // degenerate span
}

TEST(NiceTicks, TicksAreTheStepMultiplesInsideTheRange) {
  const auto t = nice_ticks({0, 55}, 11);       // step 5
  ASSERT_EQ(t.size(), 12u);
  EXPECT_DOUBLE_EQ(t.front(), 0);
  EXPECT_DOUBLE_EQ(t.back(), 55);
  EXPECT_EQ(nice_ticks({0, 55}, 10).size(), 6u);  // 5 would make 11 intervals: step 10
  const auto u = nice_ticks({-10.2, 0.9}, 8);   // step 2
  ASSERT_EQ(u.size(), 6u);
  EXPECT_DOUBLE_EQ(u.front(), -10);
  EXPECT_EQ(u.back(), 0.0);
  EXPECT_FALSE(std::signbit(u.back()));         // no "-0"
  const auto w = nice_ticks({0.1, 0.7}, 6);     // step 0.1: 0.1 ... 0.7, no roundoff drop
  EXPECT_EQ(w.size(), 7u);
}

TEST(NiceTicks, RangesWidenToEnclosingTicks) {
  const Range v = nice_range({1, 51}, 10);
  EXPECT_DOUBLE_EQ(v.lo, 0);
  EXPECT_DOUBLE_EQ(v.hi, 55);
  const Range re = nice_range({-9.86, 0.29}, 7);
  EXPECT_DOUBLE_EQ(re.lo, -10);
  EXPECT_DOUBLE_EQ(re.hi, 2);
  const Range flat = nice_range({3, 3}, 5);
  EXPECT_LT(flat.lo, 3);
  EXPECT_GT(flat.hi, 3);
  // Data on a nice limit gets 2 % of room so its symbols are not cut by the frame.
  const Range im = padded_nice_range({0, 7.27}, 7);
  EXPECT_LT(im.lo, 0);
  EXPECT_DOUBLE_EQ(im.hi, 8);
}

TEST(NiceTicks, LabelsUseTheStepsDecimalsAndATrueMinus) {
  EXPECT_EQ(tick_label(-2, 2), "\u22122");
  EXPECT_EQ(tick_label(0.05, 0.05), "0.05");
  EXPECT_EQ(tick_label(1.5, 0.5), "1.5");
  EXPECT_EQ(tick_label(1e-17, 0.2), "0.0");
  EXPECT_EQ(tick_label(-1e-17, 0.2), "0.0");
  EXPECT_EQ(tick_label(40, 10), "40");
}

TEST(Markers, NasaSequenceCyclesEveryTenSymbols) {
  EXPECT_EQ(nasa_symbol(1), Marker::circle);
  EXPECT_EQ(nasa_symbol(2), Marker::square);
  EXPECT_EQ(nasa_symbol(5), Marker::right_triangle);
  EXPECT_EQ(nasa_symbol(7), Marker::dog_house);
  EXPECT_EQ(nasa_symbol(10), Marker::house);
  EXPECT_EQ(nasa_symbol(11), Marker::circle);  // IK2 = 1 + MOD(IK1 - 1, 10)
  EXPECT_EQ(marker_name(nasa_symbol(5)), "rt trngl");
  EXPECT_EQ(marker_name(nasa_symbol(9)), "lng dmnd");
}

TEST(Chart, ClipsAndCountsPointsOffScale) {
  TempDir tmp;
  Figure fig;
  fig.title = "clip test";
  Panel p;
  p.x = {"x (m)", Range{0, 10}, 5, false};
  p.y = {"y (m)", Range{0, 1}, 5, false};
  Series s;
  s.name = "data";
  s.x = {1, 2, 3, 4, 12, 13};
  s.y = {0.5, 2.0, -1.0, 0.5, 0.5, 5.0};
  s.colour = series_colour(0);
  s.marker = Marker::circle;
  p.series.push_back(s);
  p.off_scale = {"point", "points", true};
  fig.panels.push_back(p);
  const FigureReport r = write_figure(fig, tmp.path() / "clip");
  ASSERT_EQ(r.panels.size(), 1u);
  EXPECT_EQ(r.panels[0].off_x, 2);  // x = 12, 13
  EXPECT_EQ(r.panels[0].off_y, 2);  // y = 2, -1 with x inside
  EXPECT_TRUE(has_text(r, "4 points off scale"));
  const PngInfo png = read_png_info(tmp.path() / "clip.png");
  EXPECT_EQ(png.width, 1400);
  EXPECT_EQ(png.height, 1000);
}

TEST(Chart, LabelsNeverOverlapAndCrowdedOnesAreSkipped) {
  TempDir tmp;
  Figure fig;
  Panel p;
  p.x = {"x", Range{0, 10}, 5, false};
  p.y = {"y", Range{0, 10}, 5, false};
  for (int i = 0; i < 40; ++i) {  // 40 labels at nearly one point cannot all fit
    Label lab;
    lab.text = "label " + std::to_string(i);
    lab.at = {{5 + 0.01 * i, 5}};
    p.labels.push_back(lab);
  }
  fig.panels.push_back(p);
  const FigureReport r = write_figure(fig, tmp.path() / "labels");
  EXPECT_GT(r.labels_skipped, 0);
  EXPECT_EQ(static_cast<int>(r.label_boxes.size()) + r.labels_skipped, 40);
  for (std::size_t i = 0; i < r.label_boxes.size(); ++i)
    for (std::size_t j = i + 1; j < r.label_boxes.size(); ++j) {
      const Box& a = r.label_boxes[i];
      const Box& b = r.label_boxes[j];
      const bool overlap = a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
      EXPECT_FALSE(overlap) << "labels " << i << " and " << j;
    }
}

TEST(Chart, UnreadableFileIsAnError) {
  TempDir tmp;
  write_file(tmp.path() / "not.png", "this is not a PNG");
  EXPECT_THROW(read_png_info(tmp.path() / "not.png"), std::runtime_error);
}

// ---------------------------------------------------------------------------------------
// Root plots

// The legend names a branch by its identity and the physical names it carries along the
// sweep, at most three.
TEST(RootPlots, BranchLabelsCarryThePhysicalNames) {
  RootBranch b{"long-2", {}, {}, {}, {}};
  EXPECT_EQ(branch_label(b), "long-2");
  b.names = {"pitch", "swing-aperiodic"};
  EXPECT_EQ(branch_label(b), "long-2: pitch, swing-aperiodic");
  b.names = {"a", "b", "c", "d", "e"};
  EXPECT_EQ(branch_label(b), "long-2: a, b, c, ...");
}

TEST(RootPlots, BulkRangeLeavesOutFarTailsOnly) {
  std::vector<std::vector<double>> im;
  for (const auto& b : synthetic().branches) {
    im.emplace_back();
    for (std::size_t j = 0; j < b.V.size(); ++j)
      if (is_drawn_root(b.re[j], b.im[j])) im.back().push_back(b.im[j]);
  }
  const auto r = bulk_range_of(im);
  ASSERT_TRUE(r);
  // 95.1, 23.7 and 10.7 rad/s are left out; the next value, 94/16 + 0.4, is the top.
  EXPECT_DOUBLE_EQ(r->hi, 94.0 / 16 + 0.4);
  EXPECT_DOUBLE_EQ(r->lo, 0);

  std::vector<double> even;  // evenly spread data: nothing is an outlier
  for (int i = 0; i <= 100; ++i) even.push_back(i);
  const auto e = bulk_range(even);
  EXPECT_DOUBLE_EQ(e->lo, 0);
  EXPECT_DOUBLE_EQ(e->hi, 100);

  std::vector<double> few{1, 2, 3, 1000};  // too few points (under 20) to call any an outlier
  EXPECT_DOUBLE_EQ(bulk_range(few)->hi, 1000);
  EXPECT_FALSE(bulk_range({}));
  EXPECT_FALSE(bulk_range_of({{}, {std::nan("")}}));
}

// A densely sampled far tail, as a 1000-speed sweep gives where the old isolated-extreme
// rule saw no gap: three branches over V = 0.5 .. 50.45 m/s in steps of 0.05, one of them
// falling as 375 (0.5 / V)^2 rad/s from 375 rad/s at the first speed; a few far points of
// another branch (a root tracked into a far place for five speeds).
RootPlotData dense_tail() {
  RootPlotData d;
  d.axis = "longitudinal";
  RootBranch a{"long-1", {}, {}, {}, {}}, b{"long-2", {}, {}, {}, {}}, c{"long-3", {}, {}, {}, {}};
  for (int i = 0; i < 1000; ++i) {
    const double V = (50 + 5 * i) / 100.0;
    for (auto* x : {&a, &b, &c}) x->V.push_back(V);
    a.re.push_back(-0.01 * V);
    a.im.push_back(1 + 0.1 * V);
    b.re.push_back(-0.1 * V);
    b.im.push_back(i >= 500 && i < 505 ? 300.0 : 0.3);
    c.re.push_back(-0.05 * V);
    c.im.push_back(375 * (0.5 / V) * (0.5 / V) + 0.05 * V);
  }
  d.branches = {a, b, c};
  return d;
}

TEST(RootPlots, ScalesHoldTheBulkAndCountTheFarPointsOffScale) {
  TempDir tmp;
  const RootPlotData d = dense_tail();
  for (const bool locus : {false, true}) {
    const PlotReport r = locus ? write_root_locus(d, {}, tmp.path() / "locus")
                               : write_speed_plot(d, {}, tmp.path() / "speed");
    // The bulk: everything but the tail lies below 1 + 0.1 * 50.45 = 6.045 rad/s; the scale
    // ends above it but far below the tail's 375 rad/s (at most twice the bulk's top).
    EXPECT_GE(r.im.hi, 6.045) << locus;
    EXPECT_LE(r.im.hi, 12.5) << locus;
    // The off-scale count is exactly the points above the drawn range (none is below it,
    // and every growth rate is on scale).
    int above = 0;
    for (const auto& b : d.branches)
      for (double im : b.im) above += im > r.im.hi;
    EXPECT_GE(above, 5 + 20) << locus;  // the five far points and the tail's first speeds
    EXPECT_EQ(r.off_scale_im, above) << locus;
    EXPECT_EQ(r.off_scale_re, 0) << locus;
    EXPECT_TRUE(has_text(r.figure, fmt::format("{} {} off scale", above,
                                               locus ? "roots" : "frequencies")));
  }
  // Given ranges still override the automatic ones.
  RootPlotOptions o;
  o.im_range = {0.0, 400.0};
  EXPECT_EQ(write_speed_plot(d, o, tmp.path() / "all").off_scale, 0);
}

// Path length in px of a polyline of data points, drawn on a panel of the given report.
double pixel_length(const Series& s, const PanelReport& p) {
  double len = 0;
  const double kx = (p.area.x1 - p.area.x0) / (p.x.hi - p.x.lo);
  const double ky = (p.area.y1 - p.area.y0) / (p.y.hi - p.y.lo);
  for (std::size_t i = 1; i < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i]) && std::isfinite(s.y[i - 1]))
      len += std::hypot((s.x[i] - s.x[i - 1]) * kx, (s.y[i] - s.y[i - 1]) * ky);
  return len;
}

TEST(RootPlots, MarkersAreThinnedToTheirSpacingAlongEachBranch) {
  TempDir tmp;
  const RootPlotData d = dense_tail();
  const RootPlotOptions o;
  for (const bool locus : {false, true}) {
    const Figure fig = locus ? root_locus_figure(d, o) : speed_plot_figure(d, o);
    const PlotReport r = locus ? write_root_locus(d, o, tmp.path() / "locus")
                               : write_speed_plot(d, o, tmp.path() / "speed");
    ASSERT_EQ(r.figure.panels.size(), fig.panels.size());
    int dotted = 0;
    for (std::size_t k = 0; k < fig.panels.size(); ++k) {
      const auto& panel = fig.panels[k];
      const auto& rep = r.figure.panels[k];
      ASSERT_EQ(rep.markers.size(), panel.series.size());
      for (std::size_t i = 0; i < panel.series.size(); ++i) {
        const Series& s = panel.series[i];
        if (s.marker == Marker::none) {
          EXPECT_EQ(rep.markers[i], 0);
          continue;
        }
        ++dotted;
        EXPECT_EQ(s.line_width, 0);  // the dots ride on the branch's own line series
        // Round speeds: at most max_markers + 1 (both ends of the range on a multiple).
        EXPECT_LE(rep.markers[i], o.max_markers + 1) << k << " " << i;
        // Spacing: consecutive dots at least marker_spacing px apart along the branch (the
        // figure is 1400 x 1000, where sizes are not scaled), so no more than its length
        // allows.
        EXPECT_LE(rep.markers[i], std::floor(pixel_length(s, rep) / o.marker_spacing) + 1)
            << k << " " << i;
      }
    }
    EXPECT_GE(dotted, 3) << locus;  // one dot series per branch at least on the main panels
  }
  // The report's symbols instead: every speed gets its NASA symbol or plus sign as marks.
  RootPlotOptions sym;
  sym.symbol_cycling = true;
  const Figure fig = speed_plot_figure(d, sym);
  for (const auto& s : fig.panels[0].series) EXPECT_EQ(s.marker, Marker::none);
  EXPECT_EQ(fig.panels[0].marks.size(), 3000u);
}

TEST(RootPlots, OnlyRootsWithNonNegativeFrequencyAreDrawn) {
  EXPECT_TRUE(is_drawn_root(-1, 0.5));
  EXPECT_TRUE(is_drawn_root(-1, 0));
  EXPECT_TRUE(is_drawn_root(-1, -1e-14));  // roundoff of a real root
  EXPECT_FALSE(is_drawn_root(-1, -0.3));
  EXPECT_FALSE(is_drawn_root(std::nan(""), 1));
}

// The branches' line series of a panel, in branch order (the dot series beside them draw no
// line).
std::vector<const Series*> lines(const Panel& p) {
  std::vector<const Series*> out;
  for (const auto& s : p.series)
    if (s.line_width > 0) out.push_back(&s);
  return out;
}

// Number of unbroken runs of finite values.
int runs(const std::vector<double>& y) {
  int n = 0;
  bool in = false;
  for (double v : y) {
    if (std::isfinite(v) && !in) ++n;
    in = std::isfinite(v);
  }
  return n;
}

TEST(RootPlots, BranchLeavingNonNegativeFrequencyBreaksTheLine) {
  RootPlotData d = synthetic();
  // A branch that dips below Im = 0 between 20 and 30 m/s (where its partner takes over).
  RootBranch dip{"long-4", {}, {}, {}, {}};
  for (int i = 1; i <= 51; ++i) {
    dip.V.push_back(i);
    dip.re.push_back(-1);
    dip.im.push_back(i > 20 && i < 30 ? -0.4 : 0.4);
  }
  d.branches.push_back(dip);
  const Figure fig = speed_plot_figure(d, {});
  ASSERT_EQ(fig.panels.size(), 2u);
  for (const auto& panel : fig.panels) {
    const auto line = lines(panel);
    ASSERT_EQ(line.size(), 5u);
    EXPECT_EQ(runs(line[4]->y), 2);  // long-4: two pieces
    EXPECT_EQ(runs(line[0]->y), 1);  // long-1: whole sweep
    // long-1c appears only where it is real, from 13 m/s on.
    EXPECT_EQ(runs(line[1]->y), 1);
    EXPECT_TRUE(std::isnan(line[1]->y[11]));
    EXPECT_TRUE(std::isfinite(line[1]->y[12]));
  }
  const Figure locus = root_locus_figure(d, {});
  EXPECT_EQ(runs(lines(locus.panels[0])[4]->y), 2);
  EXPECT_EQ(runs(lines(locus.panels[0])[1]->x), 1);
}

TEST(RootPlots, LegendListsModesInNameOrderWithPartnersAfterTheirBase) {
  RootPlotData d = synthetic();
  std::reverse(d.branches.begin(), d.branches.end());  // as a table sorted by Im may give
  const Figure fig = speed_plot_figure(d, {});
  ASSERT_GE(fig.legend.size(), 4u);
  EXPECT_EQ(fig.legend[0].text, "long-1");
  EXPECT_EQ(fig.legend[1].text, "long-1c");
  EXPECT_EQ(fig.legend[2].text, "long-2");
  EXPECT_EQ(fig.legend[3].text, "long-3");
  EXPECT_EQ(fig.legend[0].colour.b, series_colour(0).b);  // first colour to the first mode
}

TEST(RootPlots, ConjugatePartnerSharesColourAndIsDashed) {
  const Figure fig = speed_plot_figure(synthetic(), {});
  const auto s = lines(fig.panels[0]);
  EXPECT_EQ(s[0]->colour.r, s[1]->colour.r);
  EXPECT_EQ(s[0]->colour.b, s[1]->colour.b);
  EXPECT_TRUE(s[0]->dash.empty());
  EXPECT_FALSE(s[1]->dash.empty());
  EXPECT_NE(s[0]->colour.b, s[2]->colour.b);
  // No symbol on the dashed line itself: its dashes stay visible between the thinned dots.
  EXPECT_EQ(s[1]->marker, Marker::none);
}

TEST(RootPlots, SpeedPlotCountsFrequenciesOffScaleAsVplot) {
  TempDir tmp;
  const PlotReport r = write_speed_plot(synthetic(), {}, tmp.path() / "speed");
  // Automatic scale on the bulk: 95.1, 23.7 and 10.7 rad/s are off scale.
  EXPECT_EQ(r.off_scale_im, 3);
  EXPECT_EQ(r.off_scale_re, 0);
  EXPECT_DOUBLE_EQ(r.im.hi, 7);
  EXPECT_LT(r.im.lo, 0);                  // room for real roots (Im = 0) above the frame
  EXPECT_LE(r.re.lo, -0.05 * 51);         // all growth rates inside
  EXPECT_GT(r.re.hi, -0.5 + 0.03 * 51);
  EXPECT_DOUBLE_EQ(r.v.lo, 0);
  EXPECT_DOUBLE_EQ(r.v.hi, 55);
  EXPECT_TRUE(has_text(r.figure, "3 frequencies off scale"));
  EXPECT_EQ(r.figure.legend_covered, 0);  // the legend covers no data
}

TEST(RootPlots, OverriddenRangesAreUsedAndOffScalePointsCounted) {
  TempDir tmp;
  const RootPlotData d = synthetic();
  RootPlotOptions o;
  o.im_range = {0.0, 1.5};
  o.re_range = {-1.0, 0.5};
  o.v_range = {0.0, 40.0};
  // Count as the report does: every drawn root (Im >= 0) in the V range, outside its range.
  int im_off = 0, re_off = 0, locus_re_off = 0, locus_im_off = 0;
  for (const auto& b : d.branches)
    for (std::size_t j = 0; j < b.V.size(); ++j) {
      if (!is_drawn_root(b.re[j], b.im[j]) || b.V[j] > 40) continue;
      const bool im_out = b.im[j] > 1.5, re_out = b.re[j] < -1.0 || b.re[j] > 0.5;
      im_off += im_out;
      re_off += re_out;
      locus_re_off += re_out;
      locus_im_off += !re_out && im_out;
    }
  const PlotReport s = write_speed_plot(d, o, tmp.path() / "speed");
  EXPECT_EQ(s.off_scale_im, im_off);
  EXPECT_EQ(s.off_scale_re, re_off);
  EXPECT_DOUBLE_EQ(s.im.hi, 1.5);
  EXPECT_DOUBLE_EQ(s.re.lo, -1.0);
  EXPECT_DOUBLE_EQ(s.v.hi, 40.0);
  const PlotReport l = write_root_locus(d, o, tmp.path() / "locus");
  EXPECT_EQ(l.off_scale_re, locus_re_off);
  EXPECT_EQ(l.off_scale_im, locus_im_off);
  EXPECT_EQ(l.off_scale, locus_re_off + locus_im_off);
  EXPECT_TRUE(has_text(l.figure, std::to_string(l.off_scale) + " roots off scale"));

  o.im_range = {2.0, 1.0};
  EXPECT_THROW(write_speed_plot(d, o, tmp.path() / "bad"), std::invalid_argument);
}

TEST(RootPlots, SpeedWindowChoosesTheLabelsAndTheLegendsCriticalSpeeds) {
  RootPlotOptions o;
  o.v_range = {0.0, 10.0};  // below the critical speed, 16.667 m/s
  const Figure locus = root_locus_figure(synthetic(), o);
  for (const auto& e : locus.legend) EXPECT_EQ(e.text.find("critical speed"), std::string::npos);
  // Round speeds of the window 1 .. 10 m/s (a step of 2 m/s: at most six), not of the sweep.
  bool two = false;
  for (const auto& l : locus.panels[0].labels) {
    EXPECT_NE(l.text, "V=20");
    two = two || l.text == "V=2";
  }
  EXPECT_TRUE(two);
}

TEST(RootPlots, FilesDecodeAndCarryTitleAxesLegendAndCriticalSpeed) {
  TempDir tmp;
  const RootPlotData d = synthetic();
  const PlotReport s = write_speed_plot(d, {}, tmp.path() / "speed_plot");
  const PlotReport l = write_root_locus(d, {}, tmp.path() / "root_locus");
  for (const char* stem : {"speed_plot", "root_locus"}) {
    const PngInfo png = read_png_info(tmp.path() / (std::string(stem) + ".png"));
    EXPECT_EQ(png.width, 1400);
    EXPECT_EQ(png.height, 1000);
    EXPECT_GT(png.non_white, 1400u * 1000u / 50) << stem << ": hardly anything drawn";
    const std::string svg = read_file(tmp.path() / (std::string(stem) + ".svg"));
    EXPECT_EQ(xml_root_if_well_formed(svg), "svg") << stem;
    EXPECT_NE(svg.find("<title>Synthetic balloon: longitudinal</title>"), std::string::npos);
    for (const auto& e : fs::directory_iterator(tmp.path()))  // no temporary file left
      EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
  for (const auto* r : {&s, &l}) {
    EXPECT_TRUE(has_text(r->figure, "Synthetic balloon: longitudinal"));
    EXPECT_TRUE(has_text(r->figure, "Im(\u03bb) (rad/s)"));
    EXPECT_TRUE(has_text(r->figure, "Re(\u03bb) (1/s): > 0 grows"));
    for (const char* mode : {"long-1", "long-1c", "long-2", "long-3"})
      EXPECT_TRUE(has_text(r->figure, mode)) << mode;
    EXPECT_TRUE(has_text(r->figure, "16.667 m/s"));
    EXPECT_TRUE(has_text(r->figure, "critical speed (oscillatory)"));
  }
  EXPECT_TRUE(has_text(s.figure, "wind speed V (m/s)"));
  for (const char* zeta : {"\u03b6 = 0.05", "\u03b6 = 0.1", "\u03b6 = 0.2", "\u03b6 = 0.3",
                           "\u03b6 = 0.5", "\u03b6 = 0.7"})
    EXPECT_TRUE(has_text(l.figure, zeta)) << zeta;
  EXPECT_TRUE(has_text(l.figure, "V=10"));
  EXPECT_TRUE(has_text(l.figure, "V=50"));
  EXPECT_EQ(l.figure.legend_covered, 0);
}

TEST(RootPlots, SymbolCyclingMarksEveryTenthSpeedWithTheNasaSequence) {
  RootPlotOptions o;
  o.symbol_cycling = true;
  const RootPlotData d = synthetic();
  const Figure fig = speed_plot_figure(d, o);
  // long-2 (Im > 0 at every speed): find its marks in the frequency panel by position.
  auto marker_at = [&](double V) {
    for (const auto& m : fig.panels[0].marks)
      if (m.at.x == V && std::abs(m.at.y - (1 + 0.02 * V)) < 1e-12) return m.marker;
    return Marker::none;
  };
  EXPECT_EQ(marker_at(10), Marker::circle);
  EXPECT_EQ(marker_at(20), Marker::square);
  EXPECT_EQ(marker_at(30), Marker::diamond);
  EXPECT_EQ(marker_at(40), Marker::triangle);
  EXPECT_EQ(marker_at(50), Marker::right_triangle);
  EXPECT_EQ(marker_at(11), Marker::plus);
  EXPECT_EQ(marker_at(1), Marker::plus);
  const bool key = std::any_of(fig.legend.begin(), fig.legend.end(), [](const LegendEntry& e) {
    return e.text == "V = 10 m/s" && e.marker == Marker::circle;
  });
  EXPECT_TRUE(key);
  EXPECT_EQ(sweep_speeds(d).size(), 51u);
}

TEST(RootPlots, EmptyDataStillGivesFramedPlots) {
  TempDir tmp;
  RootPlotData d;
  d.title = "nothing";
  d.branches.push_back({"all-negative", {1, 2}, {-1, -1}, {-2, -3}, {}});  // no root with Im >= 0
  const PlotReport s = write_speed_plot(d, {}, tmp.path() / "speed");
  const PlotReport l = write_root_locus(RootPlotData{}, {}, tmp.path() / "locus");
  EXPECT_EQ(s.off_scale, 0);
  EXPECT_EQ(l.off_scale, 0);
  EXPECT_EQ(read_png_info(tmp.path() / "speed.png").width, 1400);
  EXPECT_EQ(xml_root_if_well_formed(read_file(tmp.path() / "locus.svg")), "svg");
  EXPECT_FALSE(has_text(s.figure, "all-negative"));  // never drawn, so not in the legend
}

TEST(RootPlots, SmallFigureSizeIsHonoured) {
  TempDir tmp;
  RootPlotOptions o;
  o.width = 800;
  o.height = 600;
  write_root_locus(synthetic(), o, tmp.path() / "small");
  const PngInfo png = read_png_info(tmp.path() / "small.png");
  EXPECT_EQ(png.width, 800);
  EXPECT_EQ(png.height, 600);
}

// ---------------------------------------------------------------------------------------
// `kytoon plot DIR`

// Writes an axis folder as `kytoon sweep` does, with the mode column.
void write_axis_folder(const fs::path& dir, const RootPlotData& d, bool with_critical_csv) {
  std::ostringstream roots;
  roots.precision(17);
  roots << "V,re,im,mode\n";
  const std::size_t n = d.branches.front().V.size();
  for (std::size_t j = 0; j < n; ++j)
    for (const auto& b : d.branches) roots << b.V[j] << "," << b.re[j] << "," << b.im[j] << "," << b.mode << "\n";
  write_file(dir / "roots.csv", roots.str());
  if (with_critical_csv) {
    std::ostringstream c;
    c.precision(17);
    c << "mode,V,re,im,kind\n";
    for (const auto& m : d.critical) c << m.mode << "," << m.V << "," << m.re << "," << m.im << "," << m.kind << "\n";
    write_file(dir / "critical.csv", c.str());
  }
  write_file(dir / "summary.json",
             R"({"case": {"title": ")" + d.title + R"(", "line": 1},
                 "critical_speeds": [{"V": 16.6666, "axis": ")" + d.axis + R"(", "kind": "oscillatory",
                                      "root": {"re": 0.0, "im": 1.33}}]})");
}

TEST(PlotCommand, WritesBothPlotsInEveryAxisFolder) {
  TempDir tmp;
  RootPlotData d = synthetic();
  write_axis_folder(tmp.path() / "longitudinal", d, true);
  d.axis = "lateral";
  write_axis_folder(tmp.path() / "lateral", d, false);
  std::ostringstream out;
  const fs::path plots = tmp.path() / "plots";
  app::run_plot_command({tmp.path().string(), false, {}, {}, {}, plots.string()}, out);
  for (const char* axis : {"longitudinal", "lateral"})
    for (const char* f : {"speed_plot.png", "speed_plot.svg", "root_locus.png", "root_locus.svg"}) {
      EXPECT_TRUE(fs::is_regular_file(plots / axis / f)) << axis << "/" << f;
      EXPECT_FALSE(fs::exists(tmp.path() / axis / f)) << "written into the sweep: " << f;
    }
  EXPECT_NE(out.str().find("3 frequencies off scale"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find((plots / "lateral" / "root_locus").string()), std::string::npos);
}

TEST(PlotCommand, ReadsModesCriticalSpeedsAndTitle) {
  TempDir tmp;
  write_axis_folder(tmp.path() / "longitudinal", synthetic(), true);
  const RootPlotData d = app::read_axis_plot_data(tmp.path() / "longitudinal");
  EXPECT_EQ(d.title, "Synthetic balloon");
  EXPECT_EQ(d.axis, "longitudinal");
  ASSERT_EQ(d.branches.size(), 4u);
  EXPECT_EQ(d.branches[1].mode, "long-1c");
  EXPECT_EQ(d.branches[1].V.size(), 51u);
  EXPECT_DOUBLE_EQ(d.branches[3].im[0], 94.0 + 0.1);
  ASSERT_EQ(d.critical.size(), 1u);
  EXPECT_EQ(d.critical[0].mode, "long-2");
  EXPECT_DOUBLE_EQ(d.critical[0].V, 50.0 / 3.0);

  // Without critical.csv the critical speeds come from summary.json.
  fs::remove(tmp.path() / "longitudinal" / "critical.csv");
  const RootPlotData e = app::read_axis_plot_data(tmp.path() / "longitudinal");
  ASSERT_EQ(e.critical.size(), 1u);
  EXPECT_DOUBLE_EQ(e.critical[0].V, 16.6666);
}

TEST(PlotCommand, RootsWithoutModeColumnGetOneBranchPerSortedIndex) {
  TempDir tmp;
  write_file(tmp.path() / "lateral" / "roots.csv",
             "V,re,im\n1,-1,-2\n1,-0.5,0\n1,-1,2\n2,-1.1,-2.1\n2,-0.6,0\n2,-1.1,2.1\n");
  std::ostringstream notes;
  const RootPlotData d = app::read_axis_plot_data(tmp.path() / "lateral", &notes);
  ASSERT_EQ(d.branches.size(), 3u);
  EXPECT_EQ(d.branches[0].mode, "root 1");
  EXPECT_EQ(d.branches[2].V, (std::vector<double>{1, 2}));
  EXPECT_EQ(d.branches[2].im, (std::vector<double>{2, 2.1}));
  EXPECT_NE(notes.str().find("no mode column"), std::string::npos);
  EXPECT_TRUE(d.title.empty());
}

TEST(PlotCommand, FindsCaseFoldersAndAnAxisFolderGivenDirectly) {
  TempDir tmp;
  RootPlotData d = synthetic();
  write_axis_folder(tmp.path() / "case-1" / "longitudinal", d, true);
  write_axis_folder(tmp.path() / "case-2" / "longitudinal", d, true);
  std::ostringstream out;
  const fs::path plots = tmp.path() / "plots";
  app::run_plot_command({tmp.path().string(), true, {}, {}, {}, plots.string()}, out);
  EXPECT_TRUE(fs::is_regular_file(plots / "case-1" / "longitudinal" / "speed_plot.png"));
  EXPECT_TRUE(fs::is_regular_file(plots / "case-2" / "longitudinal" / "root_locus.svg"));
  // An axis folder given directly: its plots at the top of the plot folder.
  const fs::path one = tmp.path() / "one";
  app::run_plot_command(
      {(tmp.path() / "case-1" / "longitudinal").string(), false, {}, {}, {}, one.string()}, out);
  EXPECT_TRUE(fs::is_regular_file(one / "speed_plot.png"));
}

TEST(PlotCommand, BadInputNamesFileLineAndColumn) {
  TempDir tmp;
  std::ostringstream out;
  // No sweep result.
  EXPECT_THROW(app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out), InputError);
  EXPECT_THROW(app::run_plot_command({(tmp.path() / "missing").string(), false, {}, {}, {}, {}}, out),
               InputError);
  // A malformed number.
  write_file(tmp.path() / "longitudinal" / "roots.csv", "V,re,im,mode\n1,-1,2,long-1\n2,x,2,long-1\n");
  try {
    app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "re");
    EXPECT_NE(e.file().find("roots.csv"), std::string::npos);
  }
  // A row with a missing field.
  write_file(tmp.path() / "longitudinal" / "roots.csv", "V,re,im,mode\n1,-1,2,long-1\n2,-1,long-1\n");
  try {
    app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  // A missing column.
  write_file(tmp.path() / "longitudinal" / "roots.csv", "V,re,mode\n1,-1,long-1\n");
  EXPECT_THROW(app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out), InputError);
  // A bad kind in critical.csv, and a bad range.
  write_file(tmp.path() / "longitudinal" / "roots.csv", "V,re,im,mode\n1,-1,2,long-1\n2,-1,2,long-1\n");
  write_file(tmp.path() / "longitudinal" / "critical.csv", "mode,V,re,im,kind\nlong-1,1.5,0,2,flutter\n");
  EXPECT_THROW(app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out), InputError);
  fs::remove(tmp.path() / "longitudinal" / "critical.csv");
  EXPECT_THROW(app::run_plot_command({tmp.path().string(), false, std::make_pair(5.0, 1.0), {}, {}, {}}, out),
               InputError);
  // A speed window holding none of the sweep's speeds (1 and 2 m/s) would draw empty panels.
  try {
    app::run_plot_command({tmp.path().string(), false, std::make_pair(5.0, 6.0), {}, {}, {}}, out);
    ADD_FAILURE() << "an empty --v-range was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--v-range");
    EXPECT_NE(e.detail().find("it covers 1 .. 2 m/s"), std::string::npos) << e.what();
  }
  // Malformed summary.json.
  write_file(tmp.path() / "longitudinal" / "summary.json", "{\"case\": ");
  EXPECT_THROW(app::run_plot_command({tmp.path().string(), false, {}, {}, {}, {}}, out), InputError);
}

}  // namespace
}  // namespace kytoon::render
