// Tests the logarithmic chart axes (render/chart: decade ranges, decade ticks and their labels, values <= 0 off scale) and the frequency-response charts (render/frf_plot) on a single-degree-of-freedom oscillator's analytic response.
#include "support/temp_dir.h"
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/chart.h"
#include "render/frf_plot.h"

namespace kytoon::render {
namespace {

namespace fs = std::filesystem;
using kytoon::testing::TempDir;

bool has_text(const FigureReport& r, const std::string& s) {
  return std::find(r.texts.begin(), r.texts.end(), s) != r.texts.end();
}

int texts_starting(const FigureReport& r, const std::string& prefix) {
  return static_cast<int>(std::count_if(r.texts.begin(), r.texts.end(), [&](const std::string& t) {
    return t.rfind(prefix, 0) == 0;
  }));
}

// log10 of a range bound that should be a power of ten, and whether it is one: decade_range
// builds 10^e from the decimal "1e<e>", the correctly rounded double, whose log10 glibc
// returns within an ulp of e.
bool is_power_of_ten(double v) {
  const double e = std::log10(v);
  return std::abs(e - std::round(e)) < 1e-12;
}

// ---------------------------------------------------------------------------------------
// Logarithmic axis of the chart

TEST(LogAxis, PowerOfTenLabelsUseSuperscriptsAndTheRaisedMinus) {
  EXPECT_EQ(power_of_ten_label(0), "10\u2070");
  EXPECT_EQ(power_of_ten_label(2), "10\u00b2");
  EXPECT_EQ(power_of_ten_label(-2), "10\u207b\u00b2");
  EXPECT_EQ(power_of_ten_label(-12), "10\u207b\u00b9\u00b2");
  EXPECT_EQ(power_of_ten_label(308), "10\u00b3\u2070\u2078");
}

TEST(LogAxis, DecadeRangeEnclosesThePositiveData) {
  // Exact: both sides are the correctly rounded doubles of the same decimal powers of ten.
  auto expect_range = [](Range data, double lo, double hi) {
    const Range r = decade_range(data);
    EXPECT_EQ(r.lo, lo) << data.lo << " .. " << data.hi;
    EXPECT_EQ(r.hi, hi) << data.lo << " .. " << data.hi;
  };
  expect_range({1e-7, 1e3}, 1e-7, 1e3);          // powers of ten stay their own bounds
  expect_range({2.5e-7, 999}, 1e-7, 1e3);
  expect_range({0.0123, 87}, 1e-2, 1e2);
  expect_range({3, 7}, 1, 10);                   // within one decade
  expect_range({1, 1}, 0.1, 10);                 // one power of ten: a decade either side
  expect_range({0, 0}, 1, 10);                   // nothing positive
  expect_range({-5, 40}, 10, 100);               // lo not positive: from hi's decade
  expect_range({1e-320, 1e-310}, 1e-320, 1e-310);  // subnormal data keeps positive bounds
  const Range wide = decade_range({1e-300, 1.7e308});
  EXPECT_EQ(wide.lo, 1e-300);
  EXPECT_EQ(wide.hi, 1e308);                      // capped at the largest finite power
}

TEST(LogAxis, DecadeTicksLabelledAsPowersOfTenWithMinorTicks) {
  const LogTicks t = log_ticks({1e-2, 1e2}, 7);
  ASSERT_EQ(t.major.size(), 5u);
  const std::vector<std::string> labels{"10\u207b\u00b2", "10\u207b\u00b9", "10\u2070", "10\u00b9",
                                        "10\u00b2"};
  EXPECT_EQ(t.labels, labels);
  EXPECT_EQ(t.major.front(), 1e-2);
  EXPECT_EQ(t.major.back(), 1e2);
  EXPECT_EQ(t.minor.size(), 4u * 8u);  // 2 ... 9 in each of the four decades
  EXPECT_DOUBLE_EQ(t.minor.front(), 0.02);

  // Ten decades with target 7: every second decade, no minor ticks.
  const LogTicks w = log_ticks({1e-7, 1e3}, 7);
  const std::vector<std::string> wl{"10\u207b\u2076", "10\u207b\u2074", "10\u207b\u00b2",
                                    "10\u2070", "10\u00b2"};
  EXPECT_EQ(w.labels, wl);
  EXPECT_TRUE(w.minor.empty());
}

TEST(LogAxis, AtMost64TicksWhateverTheRange) {
  for (const Range r : {Range{1e-323, 1e308}, Range{1e-300, 1e300}, Range{1, 1e63}, Range{1, 1e7},
                        Range{1e-3, 1e4}, Range{2, 3}}) {
    for (int target : {1, 7, 63, 1000}) {
      const LogTicks t = log_ticks(r, target);
      EXPECT_LE(t.major.size() + t.minor.size(), 64u) << r.lo << " .. " << r.hi << " " << target;
      EXPECT_GE(t.major.size(), 1u) << r.lo << " .. " << r.hi << " " << target;
      EXPECT_EQ(t.major.size(), t.labels.size());
      EXPECT_LE(static_cast<int>(t.major.size()), std::clamp(target, 1, 63) + 1);
    }
  }
  EXPECT_TRUE(log_ticks({0, 10}, 7).major.empty());  // not a logarithmic range
  EXPECT_TRUE(log_ticks({10, 1}, 7).major.empty());
}

TEST(LogAxis, RangesOfADecadeOrLessGetOneTwoFiveTicksAsNumbers) {
  const LogTicks t = log_ticks({2, 50}, 7);
  const std::vector<std::string> labels{"2", "5", "10", "20", "50"};
  EXPECT_EQ(t.labels, labels);
  const LogTicks s = log_ticks({0.02, 0.5}, 7);
  const std::vector<std::string> small{"0.02", "0.05", "0.1", "0.2", "0.5"};
  EXPECT_EQ(s.labels, small);
  EXPECT_GE(log_ticks({2.1, 2.9}, 7).major.size(), 2u);  // nice linear ticks inside
}

Figure log_chart() {
  Figure fig;
  fig.title = "log axis";
  Panel p;
  p.x.log = true;
  p.x.label = "x";
  p.y.log = true;
  p.y.label = "y";
  Series s;
  s.x = {1, 10, 100, 1000, 1e4, 1e5};
  s.y = {1e-7, 1e-3, 0, 1, 1e3, -1};  // a zero and a negative value: not drawable
  s.colour = series_colour(0);
  p.series.push_back(s);
  p.off_scale = {"point", "points", true};
  fig.panels.push_back(p);
  return fig;
}

TEST(LogAxis, ChartRangeTicksAndOffScaleCounts) {
  TempDir tmp("log");
  const FigureReport r = write_figure(log_chart(), tmp.path() / "log");
  ASSERT_EQ(r.panels.size(), 1u);
  const PanelReport& p = r.panels[0];
  // The enclosing decades of the drawable data: y 1e-7 .. 1e3 exactly; x 1 .. 1e4, as the
  // point at x = 1e5 has y = -1 and so does not widen the x range.
  EXPECT_EQ(p.y.lo, 1e-7);
  EXPECT_EQ(p.y.hi, 1e3);
  EXPECT_EQ(p.x.lo, 1);
  EXPECT_EQ(p.x.hi, 1e4);
  // The zero and the negative value count off scale: the 0 at x = 100 as off_y, the point at
  // x = 1e5 (beyond the x range) as off_x.
  EXPECT_EQ(p.off_y, 1);
  EXPECT_EQ(p.off_x, 1);
  EXPECT_TRUE(has_text(r, "2 points off scale"));
  // Decade labels, and no more than 64 labelled ticks per axis.
  EXPECT_TRUE(has_text(r, "10\u207b\u2076") || has_text(r, "10\u207b\u2077"));
  EXPECT_TRUE(has_text(r, "10\u2070"));
  EXPECT_TRUE(has_text(r, "10\u00b3") || has_text(r, "10\u00b2"));
  EXPECT_LE(texts_starting(r, "10"), 2 * 64);
  const PngInfo png = read_png_info(tmp.path() / "log.png");
  EXPECT_EQ(png.width, 1400);
  EXPECT_GT(png.non_white, 0u);
}

TEST(LogAxis, AGivenRangeMustBePositive) {
  TempDir tmp("log-range");
  Figure fig = log_chart();
  fig.panels[0].y.range = Range{0, 10};
  EXPECT_THROW(write_figure(fig, tmp.path() / "bad"), std::invalid_argument);
  fig.panels[0].y.range = Range{1e-3, 10};
  const FigureReport r = write_figure(fig, tmp.path() / "good");
  EXPECT_EQ(r.panels[0].y.lo, 1e-3);
  // 1e-7 below the range, 1e3 above it, and the zero: three off_y.
  EXPECT_EQ(r.panels[0].off_y, 3);
}

TEST(LogAxis, OnlyNonPositiveValuesEverywhere) {
  TempDir tmp("log-empty");
  Figure fig = log_chart();
  fig.panels[0].series[0].y.assign(6, 0.0);
  const FigureReport r = write_figure(fig, tmp.path() / "empty");
  EXPECT_EQ(r.panels[0].y.lo, 1);
  EXPECT_EQ(r.panels[0].y.hi, 10);
  EXPECT_EQ(r.panels[0].off_any(), 6);
}

// ---------------------------------------------------------------------------------------
// Frequency-response charts

// A single-degree-of-freedom oscillator's acceleration per unit force per unit mass,
// H = -w^2 / (wn^2 - w^2 + 2 i zeta wn w), wn = 2 pi 3 Hz, zeta = 0.05, at 201 logarithmically
// spaced frequencies from 0.01 to 100 Hz.
FrfCurve oscillator() {
  const double wn = 2 * std::numbers::pi * 3, zeta = 0.05;
  FrfCurve c;
  c.coordinate = "u-coordinate 11";
  c.response = "acceleration";
  for (int i = 0; i <= 200; ++i) {
    const double f = std::pow(10.0, -2 + 4.0 * i / 200);
    const double w = 2 * std::numbers::pi * f;
    const std::complex<double> h = -w * w / std::complex<double>(wn * wn - w * w, 2 * zeta * wn * w);
    c.hz.push_back(f);
    c.amplitude.push_back(std::abs(h));
    c.phase_deg.push_back(std::arg(h) * 180 / std::numbers::pi);
  }
  return c;
}

// A flat input PSD of 1e-3 per Hz and the response PSD |H|^2 times it; the mean square by the
// trapezoidal rule.
void add_psd(FrfCurve& c) {
  c.psd_input.assign(c.hz.size(), 1e-3);
  c.mean_square = 0;
  for (std::size_t i = 0; i < c.hz.size(); ++i) {
    c.psd_response.push_back(c.amplitude[i] * c.amplitude[i] * c.psd_input[i]);
    if (i > 0)
      c.mean_square += 0.5 * (c.psd_response[i] + c.psd_response[i - 1]) * (c.hz[i] - c.hz[i - 1]);
  }
}

void add_sine(FrfCurve& c) {
  c.sine_input.assign(c.hz.size(), 0.5);
  for (double a : c.amplitude) c.sine_response.push_back(0.5 * a);
}

FrfPlotOptions options() { return {"SDOF OSCILLATOR", 11}; }

TEST(FrfPlot, WritesADecodablePngOfTheStatedSize) {
  TempDir tmp("frf");
  const FigureReport r = write_frf_plot(oscillator(), options(), tmp.path() / "frf");
  EXPECT_TRUE(fs::exists(tmp.path() / "frf.svg"));
  const PngInfo png = read_png_info(tmp.path() / "frf.png");
  EXPECT_EQ(png.height, 1100);  // 11 in at 100 px per inch
  EXPECT_EQ(png.width, 1430);   // 1.3 x the height
  // Lines, grid, text: more than a few thousand pixels, far from a filled image.
  EXPECT_GT(png.non_white, 5000u);
  EXPECT_LT(png.non_white, static_cast<std::size_t>(png.width) * png.height / 2);
  EXPECT_TRUE(has_text(r, "SDOF OSCILLATOR"));
  EXPECT_TRUE(has_text(r, "acceleration response per unit input at u-coordinate 11"));
}

TEST(FrfPlot, SizeIsClampedTo300To3000Pixels) {
  TempDir tmp("frf-size");
  write_frf_plot(oscillator(), {"small", 0.5}, tmp.path() / "small");
  const PngInfo small = read_png_info(tmp.path() / "small.png");
  EXPECT_EQ(small.height, 300);
  EXPECT_EQ(small.width, 390);
  EXPECT_THROW(write_frf_plot(oscillator(), {"bad", 0}, tmp.path() / "bad"), std::invalid_argument);
  EXPECT_THROW(write_frf_plot(oscillator(), {"bad", std::nan("")}, tmp.path() / "bad"),
               std::invalid_argument);
}

TEST(FrfPlot, AmplitudePanelCoversTheDataInWholeDecades) {
  TempDir tmp("frf-range");
  const FrfCurve c = oscillator();
  const FigureReport r = write_frf_plot(c, options(), tmp.path() / "frf");
  ASSERT_EQ(r.panels.size(), 2u);  // amplitude, phase: no input given
  const PanelReport& amp = r.panels[0];
  const auto [lo, hi] = std::minmax_element(c.amplitude.begin(), c.amplitude.end());
  // (2 pi 0.01)^2 / (2 pi 3)^2 = 1.1e-5 at the lowest frequency (to 0.1 %: the damping term
  // is 1e-5 of the stiffness there); the peak 1 / (2 zeta sqrt(1 - zeta^2)) = 10.01, which the
  // nearest sample, 0.02 decade apart, misses by less than 1 %.
  EXPECT_NEAR(*lo, 1.0 / 90000, 1e-8);
  EXPECT_NEAR(*hi, 10, 0.1);
  EXPECT_TRUE(is_power_of_ten(amp.y.lo)) << amp.y.lo;
  EXPECT_TRUE(is_power_of_ten(amp.y.hi)) << amp.y.hi;
  EXPECT_LE(amp.y.lo, *lo);
  EXPECT_GT(amp.y.lo * 10, *lo);  // the enclosing decade, not wider
  EXPECT_GE(amp.y.hi, *hi);
  EXPECT_LT(amp.y.hi / 10, *hi);
  EXPECT_EQ(amp.off_any(), 0);
  // The frequency axis: the decades 0.01 ... 100 Hz, every decade labelled, on both panels.
  for (const auto& p : r.panels) {
    EXPECT_EQ(p.x.lo, 0.01);
    EXPECT_EQ(p.x.hi, 100);
  }
  for (const char* label : {"10\u207b\u00b2", "10\u207b\u00b9", "10\u2070", "10\u00b9", "10\u00b2"})
    EXPECT_TRUE(has_text(r, label)) << label;
  // The phase: -180 ... 180 deg, ticks every 90.
  EXPECT_EQ(r.panels[1].y.lo, -180);
  EXPECT_EQ(r.panels[1].y.hi, 180);
  for (const char* label : {"\u2212180", "\u221290", "0", "90", "180"})
    EXPECT_TRUE(has_text(r, label)) << label;
  // Panels stacked top to bottom, amplitude taller than phase.
  EXPECT_LT(amp.area.y1, r.panels[1].area.y0);
  EXPECT_GT(amp.area.y1 - amp.area.y0, r.panels[1].area.y1 - r.panels[1].area.y0);
}

TEST(FrfPlot, ZeroAmplitudesAreLeftOutAndCountedOffScale) {
  TempDir tmp("frf-zero");
  FrfCurve c = oscillator();
  c.amplitude[0] = 0;
  c.amplitude[100] = 0;
  const FigureReport r = write_frf_plot(c, options(), tmp.path() / "frf");
  EXPECT_EQ(r.panels[0].off_y, 2);
  EXPECT_EQ(r.panels[0].off_x, 0);
  EXPECT_TRUE(has_text(r, "2 points off scale"));
  // The range comes from the positive amplitudes only: 1.1e-5 at hz[0] is gone, the lowest
  // left is at hz[1], 1.2e-5, in the same decade.
  EXPECT_EQ(r.panels[0].y.lo, 1e-5);
  EXPECT_EQ(r.panels[1].off_any(), 0);  // the phase is all drawn
}

TEST(FrfPlot, PsdPanelOnlyWithPsdData) {
  TempDir tmp("frf-psd");
  FrfCurve c = oscillator();
  add_psd(c);
  c.psd_response[5] = 0;
  const FigureReport r = write_frf_plot(c, options(), tmp.path() / "frf");
  ASSERT_EQ(r.panels.size(), 3u);
  EXPECT_EQ(r.panels[2].off_y, 1);
  EXPECT_TRUE(has_text(r, "input"));
  EXPECT_TRUE(has_text(r, "response"));
  EXPECT_EQ(texts_starting(r, "mean square "), 1);
  EXPECT_TRUE(has_text(r, fmt::format("mean square {:.4g}", c.mean_square))) << c.mean_square;
  ASSERT_TRUE(r.legend_box);
  // The legend sits in the PSD panel, clear of its lines.
  const Box& lb = *r.legend_box;
  const Box& a = r.panels[2].area;
  EXPECT_GE(lb.x0, a.x0);
  EXPECT_LE(lb.x1, a.x1);
  EXPECT_GE(lb.y0, a.y0);
  EXPECT_LE(lb.y1, a.y1);
  EXPECT_EQ(r.legend_covered, 0);
  EXPECT_EQ(r.labels_skipped, 0);
  for (const auto& b : r.label_boxes) EXPECT_FALSE(b.x0 < lb.x1 && lb.x0 < b.x1 && b.y0 < lb.y1 && lb.y0 < b.y1);
  const PngInfo png = read_png_info(tmp.path() / "frf.png");
  EXPECT_EQ(png.height, 1100);
}

TEST(FrfPlot, SinePanelOnlyWithSineData) {
  TempDir tmp("frf-sine");
  FrfCurve c = oscillator();
  add_sine(c);
  const FigureReport r = write_frf_plot(c, options(), tmp.path() / "frf");
  ASSERT_EQ(r.panels.size(), 3u);
  EXPECT_EQ(texts_starting(r, "mean square "), 0);
  EXPECT_TRUE(has_text(r, "sinusoidal amplitude"));
  EXPECT_FALSE(has_text(r, "PSD (per Hz)"));
  // 0.5 x the amplitude: 5.6e-6 ... 5, the decades 1e-6 ... 10.
  EXPECT_EQ(r.panels[2].y.lo, 1e-6);
  EXPECT_EQ(r.panels[2].y.hi, 10);

  FrfCurve both = oscillator();
  add_psd(both);
  add_sine(both);
  const FigureReport rb = write_frf_plot(both, options(), tmp.path() / "both");
  EXPECT_EQ(rb.panels.size(), 4u);
  EXPECT_TRUE(has_text(rb, "PSD (per Hz)"));
  EXPECT_TRUE(has_text(rb, "sinusoidal amplitude"));
}

TEST(FrfPlot, MismatchedLengthsAreRefused) {
  TempDir tmp("frf-bad");
  FrfCurve c = oscillator();
  c.phase_deg.pop_back();
  EXPECT_THROW(write_frf_plot(c, options(), tmp.path() / "a"), std::invalid_argument);
  c = oscillator();
  c.psd_input.assign(3, 1.0);
  c.psd_response.assign(3, 1.0);
  EXPECT_THROW(write_frf_plot(c, options(), tmp.path() / "b"), std::invalid_argument);
  c = oscillator();
  c.sine_input.assign(c.hz.size(), 1.0);  // the response missing
  EXPECT_THROW(write_frf_plot(c, options(), tmp.path() / "c"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(tmp.path() / "a.png"));
}

}  // namespace
}  // namespace kytoon::render
