// Tests the linear-versus-nonlinear cross-check chart (render/crosscheck_plot): two panels on one V axis in the speed plot's order, one series per mode and source in the mode's colour, error bars of the fit's spread, the single-speed figure (the complex plane, labelled, nothing clipped), the legend, bad input, and the PNG/SVG files.
#include "support/temp_dir.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/chart.h"
#include "render/crosscheck_plot.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;

using kytoon::testing::TempDir;
using cd = std::complex<double>;

constexpr double kSpreadRe = 0.004;  // 1/s, made-up uncertainty of the fit
constexpr double kSpreadIm = 0.02;   // rad/s

// Made-up cross-check at V = 10, 20, 30, 40 m/s, smooth in V:
//  long-1: report 0.1057 + 1.392i, linearized and fitted 0.0962 + 1.392i at 30 m/s;
//  long-3: about -1.58 + 3.91i, the linearized root 2 % off the report's.
std::vector<CrosscheckPlotRow> sample_rows(bool spreads = true) {
  std::vector<CrosscheckPlotRow> rows;
  for (double V : {10.0, 20.0, 30.0, 40.0}) {
    const double s = V / 30;
    CrosscheckPlotRow a;
    a.V = V;
    a.mode = "long-1";
    a.report = {0.1057 * std::pow(s, 1.5), 1.392 * (0.4 + 0.6 * s)};
    a.linearized = {0.0962 * std::pow(s, 1.5), 1.392 * (0.4 + 0.6 * s)};
    a.fitted = a.linearized + cd(0.001 * (s - 1), 0.004 * (s - 1));
    if (spreads) {
      a.fitted_spread_re = kSpreadRe;
      a.fitted_spread_im = kSpreadIm;
    }
    rows.push_back(a);
    CrosscheckPlotRow b;
    b.V = V;
    b.mode = "long-3";
    b.report = {-1.58 * (0.7 + 0.3 * s), 3.91 * (0.8 + 0.2 * s)};
    b.linearized = {1.02 * b.report.real(), 0.99 * b.report.imag()};
    b.fitted = b.linearized + cd(0.01, -0.01);
    if (spreads) {
      b.fitted_spread_re = 0.05;
      b.fitted_spread_im = 0.04;
    }
    rows.push_back(b);
  }
  return rows;
}

const Series* find_series(const Panel& p, const std::string& name) {
  for (const auto& s : p.series)
    if (s.name == name) return &s;
  return nullptr;
}

int count_named(const Panel& p, const std::string& name) {
  return static_cast<int>(std::count_if(p.series.begin(), p.series.end(),
                                        [&](const Series& s) { return s.name == name; }));
}

std::size_t finite_points(const Series& s) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) ++n;
  return n;
}

bool same_colour(const Colour& a, const Colour& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

bool has_text(const FigureReport& r, const std::string& s) {
  return std::find(r.texts.begin(), r.texts.end(), s) != r.texts.end();
}

TEST(CrosscheckPlot, TwoPanelsShareAVAxisThatCoversTheSpeeds) {
  const Figure fig = crosscheck_figure(sample_rows(), {"case", "sub", 1400, 1000});
  ASSERT_EQ(fig.panels.size(), 2u);
  EXPECT_TRUE(fig.share_x);
  // The speed plot's order (render/root_plots.h): frequency above, growth rate below.
  EXPECT_NE(fig.panels[0].y.label.find("Im("), std::string::npos);
  EXPECT_NE(fig.panels[1].y.label.find("Re("), std::string::npos);
  for (const auto& p : fig.panels) {
    ASSERT_TRUE(p.x.range);
    EXPECT_LE(p.x.range->lo, 10);
    EXPECT_GE(p.x.range->hi, 40);
    EXPECT_LT(p.x.range->hi - p.x.range->lo, 2 * 30);  // a nice range, not a wide margin
  }
  // Re: 0 inside with a tinted strip above it; every value (and bar end) inside.
  const Range re = *fig.panels[1].y.range;
  EXPECT_LT(re.lo, -1.58 * (0.7 + 0.3 * 40 / 30) * 1.02 - 0.05);
  EXPECT_GT(re.hi, 0.1057 * std::pow(40.0 / 30, 1.5));
  ASSERT_EQ(fig.panels[1].shades.size(), 1u);
  EXPECT_EQ(fig.panels[1].shades[0].y.lo, 0);
  // Im: from (just below) 0 to above the highest frequency with its bar.
  const Range im = *fig.panels[0].y.range;
  EXPECT_LT(im.lo, 0);
  EXPECT_GT(im.hi, 3.91 * (0.8 + 0.2 * 40 / 30) + 0.04);
}

TEST(CrosscheckPlot, OneSeriesPerModeAndSourceInTheModesColour) {
  const Figure fig = crosscheck_figure(sample_rows(), {});
  for (const auto& p : fig.panels) {
    const char* modes[] = {"long-1", "long-3"};
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string m = modes[i];
      for (const char* source : {" report", " linearized", " fitted"}) {
        EXPECT_EQ(count_named(p, m + source), 1) << m << source;
        const Series* s = find_series(p, m + source);
        ASSERT_NE(s, nullptr);
        EXPECT_TRUE(same_colour(s->colour, series_colour(i))) << m << source;
        EXPECT_EQ(finite_points(*s), 4u);
      }
      const Series& rep = *find_series(p, m + " report");
      const Series& lin = *find_series(p, m + " linearized");
      const Series& fit = *find_series(p, m + " fitted");
      EXPECT_GT(rep.line_width, 0);
      EXPECT_TRUE(rep.dash.empty());
      EXPECT_EQ(rep.marker, Marker::plus);
      EXPECT_GT(lin.line_width, 0);
      EXPECT_FALSE(lin.dash.empty());
      EXPECT_EQ(fit.line_width, 0);          // symbols only
      EXPECT_EQ(fit.marker, Marker::square);  // drawn open by chart.cc
      EXPECT_TRUE(std::is_sorted(rep.x.begin(), rep.x.end()));
    }
  }
  // The values are the rows' parts: long-1 at 30 m/s (index 2).
  const Series& re_rep = *find_series(fig.panels[1], "long-1 report");
  const Series& im_lin = *find_series(fig.panels[0], "long-1 linearized");
  EXPECT_DOUBLE_EQ(re_rep.x[2], 30);
  EXPECT_DOUBLE_EQ(re_rep.y[2], 0.1057);  // (30/30)^1.5 = 1 exactly
  EXPECT_DOUBLE_EQ(im_lin.y[2], 1.392);
}

TEST(CrosscheckPlot, SpreadsGiveErrorBarsAroundTheFit) {
  const auto rows = sample_rows();
  const Figure fig = crosscheck_figure(rows, {});
  const Series* bars_re = find_series(fig.panels[1], "long-1 fitted spread");
  const Series* bars_im = find_series(fig.panels[0], "long-1 fitted spread");
  ASSERT_NE(bars_re, nullptr);
  ASSERT_NE(bars_im, nullptr);
  EXPECT_FALSE(bars_re->count_off_scale);  // bars are not points
  // At V = 30 m/s (row 4), a vertical piece from fit - spread to fit + spread.
  const double f = rows[4].fitted->real();
  bool found = false;
  for (std::size_t i = 0; i + 1 < bars_re->x.size(); ++i)
    if (bars_re->x[i] == 30 && bars_re->x[i + 1] == 30) {
      found = true;
      // Both sides computed as f -+ spread in double: equal to the last bit.
      EXPECT_DOUBLE_EQ(bars_re->y[i], f - kSpreadRe);
      EXPECT_DOUBLE_EQ(bars_re->y[i + 1], f + kSpreadRe);
    }
  EXPECT_TRUE(found);
  std::vector<double> ends;  // the finite ends of all pieces (NaN separates them)
  std::copy_if(bars_im->y.begin(), bars_im->y.end(), std::back_inserter(ends),
               [](double y) { return std::isfinite(y); });
  const auto [lo, hi] = std::minmax_element(ends.begin(), ends.end());
  EXPECT_DOUBLE_EQ(*lo, rows[0].fitted->imag() - kSpreadIm);
  EXPECT_DOUBLE_EQ(*hi, rows[6].fitted->imag() + kSpreadIm);

  // Without spreads: no bars, and the legend does not mention them.
  const Figure plain = crosscheck_figure(sample_rows(false), {});
  for (const auto& p : plain.panels)
    for (const auto& s : p.series) EXPECT_EQ(s.name.find("spread"), std::string::npos) << s.name;
  for (const auto& e : plain.legend) EXPECT_EQ(e.text.find("spread"), std::string::npos);
}

// Every symbol of every series of `fig`, drawn as `report` says, lies wholly inside its
// panel's plot area: the symbol's box (marker_size px, at the 1400 x 1000 scale of these
// figures) around the point's pixel position, by the panel's ranges and area.
void expect_symbols_inside(const Figure& fig, const FigureReport& report) {
  ASSERT_EQ(report.panels.size(), fig.panels.size());
  for (std::size_t k = 0; k < fig.panels.size(); ++k) {
    const PanelReport& pr = report.panels[k];
    const Box& a = pr.area;
    for (const auto& s : fig.panels[k].series) {
      if (s.marker == Marker::none) continue;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const double px = a.x0 + (s.x[i] - pr.x.lo) / (pr.x.hi - pr.x.lo) * (a.x1 - a.x0);
        const double py = a.y1 - (s.y[i] - pr.y.lo) / (pr.y.hi - pr.y.lo) * (a.y1 - a.y0);
        const double h = 0.5 * s.marker_size + 1;  // half the symbol and its line's width
        EXPECT_GE(px - h, a.x0) << s.name;
        EXPECT_LE(px + h, a.x1) << s.name;
        EXPECT_GE(py - h, a.y0) << s.name;
        EXPECT_LE(py + h, a.y1) << s.name;
      }
    }
  }
}

std::vector<CrosscheckPlotRow> one_speed_rows() {
  std::vector<CrosscheckPlotRow> rows;
  for (const auto& r : sample_rows())
    if (r.V == 30) rows.push_back(r);
  return rows;
}

// One speed: the roots in the complex plane (Re across, Im up), every mode's three sources as
// single symbols, a label with the mode and its roots, nothing clipped.
TEST(CrosscheckPlot, OneSpeedIsTheComplexPlaneWithLabelledRoots) {
  auto rows = one_speed_rows();
  ASSERT_EQ(rows.size(), 2u);
  rows[0].name = "swing";
  const Figure fig = crosscheck_figure(rows, {});
  ASSERT_EQ(fig.panels.size(), 1u);
  const Panel& p = fig.panels[0];
  EXPECT_NE(p.x.label.find("Re("), std::string::npos);
  EXPECT_NE(p.y.label.find("Im("), std::string::npos);
  int symbols = 0;
  for (const auto& s : p.series) {
    if (s.name.find("spread") != std::string::npos) continue;  // a bar is a line by nature
    EXPECT_EQ(s.line_width, 0) << s.name;
    EXPECT_EQ(finite_points(s), 1u) << s.name;
    EXPECT_NE(s.marker, Marker::none) << s.name;
    ++symbols;
  }
  EXPECT_EQ(symbols, 2 * 3);  // two modes, three sources
  // The report's root of long-1 is where the row has it: Re across, Im up.
  const Series& rep = *find_series(p, "long-1 report");
  EXPECT_DOUBLE_EQ(rep.x[0], 0.1057);
  EXPECT_DOUBLE_EQ(rep.y[0], 1.392 * (0.4 + 0.6));
  // The unstable side tinted; both ranges hold every value and bar end with room.
  ASSERT_EQ(p.shades.size(), 1u);
  EXPECT_EQ(p.shades[0].x.lo, 0);
  EXPECT_GT(p.x.range->hi, 0.1057 + kSpreadRe);
  EXPECT_LT(p.y.range->lo, 0);
  ASSERT_EQ(p.labels.size(), 1u + 2u);  // the unstable side, then one per mode
  EXPECT_EQ(p.labels[1].text, "long-1 (swing): fitted " + root_label(*rows[0].fitted) +
                                  ", linearized " + root_label(rows[0].linearized) + ", report " +
                                  root_label(rows[0].report));
  EXPECT_FALSE(p.labels[1].optional);
  EXPECT_EQ(root_label({-1.5, 3.25}), "\u22121.5000 + 3.2500i");
  // The legend is the key of the sources (the labels name the modes).
  ASSERT_EQ(fig.legend.size(), 3u);
  EXPECT_EQ(fig.legend[0].marker, Marker::plus);

  const TempDir dir("single");
  const FigureReport r = write_crosscheck_plot(rows, {}, dir.path() / "one.png");
  EXPECT_TRUE(fs::exists(dir.path() / "one.png"));
  EXPECT_EQ(r.panels[0].off_any(), 0);
  expect_symbols_inside(fig, r);
  EXPECT_EQ(r.labels_skipped, 0);
  for (const Box& b : r.label_boxes) {  // every label inside the plot area
    EXPECT_GE(b.x0, r.panels[0].area.x0);
    EXPECT_LE(b.x1, r.panels[0].area.x1);
    EXPECT_GE(b.y0, r.panels[0].area.y0);
    EXPECT_LE(b.y1, r.panels[0].area.y1);
  }
  EXPECT_TRUE(has_text(r, p.labels[2].text));
}

// One speed, both axes: a complex plane per axis, stacked, each with its own modes; real roots
// (on Im = 0) and a root at the largest Re are not cut by the frame.
TEST(CrosscheckPlot, OneSpeedOfBothAxesHasAPlanePerAxis) {
  auto rows = one_speed_rows();
  for (auto& r : rows) r.axis = "longitudinal";
  CrosscheckPlotRow real;
  real.V = 30;
  real.mode = "lat-1";
  real.axis = "lateral";
  real.report = {-1.7953, 0};
  real.linearized = {-1.7953, 0};
  real.fitted = cd(-1.7950, 0);
  real.fitted_spread_re = 0.003;
  real.fitted_spread_im = 0;
  rows.push_back(real);
  CrosscheckPlotRow lat3 = real;
  lat3.mode = "lat-3";
  lat3.report = lat3.linearized = {-2.817, 9.239};
  lat3.fitted = cd(-2.8, 9.24);
  rows.push_back(lat3);
  const Figure fig = crosscheck_figure(rows, {});
  ASSERT_EQ(fig.panels.size(), 2u);
  EXPECT_FALSE(fig.share_x);
  EXPECT_EQ(fig.panels[0].y.label.rfind("longitudinal", 0), 0u);
  EXPECT_EQ(fig.panels[1].y.label.rfind("lateral", 0), 0u);
  EXPECT_NE(find_series(fig.panels[1], "lat-1 fitted"), nullptr);
  EXPECT_EQ(find_series(fig.panels[0], "lat-1 fitted"), nullptr);
  const TempDir dir("axes");
  const FigureReport r = write_crosscheck_plot(rows, {}, dir.path() / "both");
  expect_symbols_inside(fig, r);
  for (const auto& p : fig.panels)  // every mode's label drawn (the unstable side's may give way)
    for (std::size_t i = 1; i < p.labels.size(); ++i) EXPECT_TRUE(has_text(r, p.labels[i].text));
}

TEST(CrosscheckPlot, LegendListsModesInTheirColoursThenTheSources) {
  const Figure fig = crosscheck_figure(sample_rows(), {});
  ASSERT_EQ(fig.legend.size(), 2u + 3u);
  EXPECT_EQ(fig.legend[0].text, "long-1");
  EXPECT_EQ(fig.legend[1].text, "long-3");
  EXPECT_TRUE(same_colour(fig.legend[0].colour, series_colour(0)));
  EXPECT_TRUE(same_colour(fig.legend[1].colour, series_colour(1)));
  EXPECT_EQ(fig.legend[2].marker, Marker::plus);
  EXPECT_TRUE(fig.legend[2].dash.empty());
  EXPECT_EQ(fig.legend[3].marker, Marker::cross);
  EXPECT_FALSE(fig.legend[3].dash.empty());
  EXPECT_EQ(fig.legend[4].marker, Marker::square);
  EXPECT_EQ(fig.legend[4].line_width, 0);

  // Without fits, the key has no fitted entry; without rows, there is no legend.
  auto rows = sample_rows(false);
  for (auto& r : rows) r.fitted.reset();
  EXPECT_EQ(crosscheck_figure(rows, {}).legend.size(), 2u + 2u);
  const Figure empty = crosscheck_figure({}, {});
  EXPECT_EQ(empty.panels.size(), 2u);
  EXPECT_TRUE(empty.legend.empty());
  EXPECT_EQ(empty.legend_place, LegendPlace::none);
}

TEST(CrosscheckPlot, BadInputIsRejected) {
  auto rows = sample_rows();
  rows[3].V = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(crosscheck_figure(rows, {}), std::invalid_argument);
  rows = sample_rows();
  rows[1].fitted_spread_im = -0.1;
  EXPECT_THROW(crosscheck_figure(rows, {}), std::invalid_argument);
  EXPECT_THROW(crosscheck_figure(sample_rows(), {"", "", 100, 100}), std::invalid_argument);
}

TEST(CrosscheckPlot, WritesPngAndSvgThatDecode) {
  const TempDir dir("png");
  const FigureReport r =
      write_crosscheck_plot(sample_rows(), {"LRC balloon", "cross-check", 1400, 1000},
                            dir.path() / "crosscheck.png");
  const fs::path png = dir.path() / "crosscheck.png", svg = dir.path() / "crosscheck.svg";
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 0u);
  EXPECT_TRUE(fs::exists(svg));
  EXPECT_FALSE(fs::exists(dir.path() / "crosscheck.png.png"));
  const PngInfo info = read_png_info(png);
  EXPECT_EQ(info.width, 1400);
  EXPECT_EQ(info.height, 1000);
  EXPECT_GT(info.non_white, 10000u);  // frames, lines and text: far more than a blank page
  EXPECT_TRUE(has_text(r, "LRC balloon"));
  EXPECT_TRUE(has_text(r, "long-1"));
  EXPECT_TRUE(has_text(r, "long-3"));
  ASSERT_EQ(r.panels.size(), 2u);
  for (const auto& p : r.panels) EXPECT_EQ(p.off_any(), 0);  // every point on scale
  EXPECT_EQ(r.legend_covered, 0);                             // the legend hides no data
  // A stem without an extension works as write_figure's does.
  write_crosscheck_plot(sample_rows(), {}, dir.path() / "stem");
  EXPECT_TRUE(fs::exists(dir.path() / "stem.png"));
}

}  // namespace
}  // namespace kytoon::render
