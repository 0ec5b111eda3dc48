// Tests that the longitudinal and lateral sweeps reproduce the 1973 report's printed sample
// case (LRC balloon, reference configuration, V = 1..51 m/s): tapes 11, 30, 31, 32 and 33.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "linear/sweep.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "support/reference_table.h"

namespace kytoon::linear {
namespace {

using testing::g4_last_digit_unit;
using testing::read_reference_table;
using testing::reference_dir;

// Every printed root agrees to 2e-5 relative: the roots are printed with 6 significant
// digits (G16.6), so 2e-5 is a few units of the last digit of the smallest printed part.
constexpr double kRootTolerance = 2e-5;
// Tapes 30-33 are printed with G11.4 / G12.4 (4 or 5 significant digits). A value agrees
// when it is within 0.75 units of the last printed digit: half a unit for the rounding of
// the print, and a quarter unit for the 1973 program's own tolerances (Romberg EPS = 1e-8,
// trim step 1e-6 rad), which can move a cell that sits on a rounding boundary (the largest
// seen is 0.54 units, long_tether V=8 Z1).
constexpr double kPrintedDigitUnits = 0.75;

const std::string kBalloon = reference_dir() + "/balloon/";

const testing::OcrSlips& slips() {
  static const testing::OcrSlips s = testing::read_ocr_slips(
      {kBalloon + "ocr_slips.csv", std::string(KYTOON_TEST_DATA_DIR) + "/ocr_slips_extra.csv"});
  return s;
}

bool is_root_slip(const std::string& file, double V, double re, double im) {
  for (const auto& [f, v, column, printed] : slips().cells) {
    if (f != file || v != V || column != "root") continue;
    const auto sep = printed.find(';');
    const double pre = std::stod(printed.substr(0, sep)), pim = std::stod(printed.substr(sep + 1));
    // The list quotes the printed root to 6 significant digits: identify it to that.
    if (std::abs(pre - re) <= 1e-5 * std::abs(re) + 1e-12 &&
        std::abs(pim - im) <= 1e-5 * std::abs(im) + 1e-12)
      return true;
  }
  return false;
}

const SweepResult& sample_sweep() {
  static const SweepResult r = [] {
    std::vector<double> speeds(51);
    std::iota(speeds.begin(), speeds.end(), 1.0);
    return run_sweep(models::BalloonParameters{}, models::AeroModel::lrc_reference(), speeds,
                     {Axis::longitudinal, Axis::lateral}, LinearOptions{});
  }();
  return r;
}

const AxisSweep& axis_sweep(Axis axis) {
  for (const auto& a : sample_sweep().axes)
    if (a.axis == axis) return a;
  throw std::logic_error("axis not in sweep");
}

std::string prefix(Axis axis) { return axis == Axis::longitudinal ? "long_" : "lat_"; }

class ReportTables : public ::testing::TestWithParam<Axis> {};

TEST_P(ReportTables, Tape11RootsWithPositiveFrequency) {
  const Axis axis = GetParam();
  const std::string file = prefix(axis) + "roots.csv";
  const auto table = read_reference_table(kBalloon + file);
  const auto& sweep = axis_sweep(axis);
  int compared = 0, skipped = 0;
  for (const auto& row : table.rows) {
    const double V = row[0], re = row[1], im = row[2];
    if (is_root_slip(file, V, re, im)) {
      ++skipped;
      continue;
    }
    const auto& pt = sweep.points.at(static_cast<std::size_t>(V) - 1);
    ASSERT_EQ(pt.V, V);
    const Complex printed(re, im);
    double best = INFINITY;
    Complex nearest;
    for (const auto& m : pt.modes)
      if (std::abs(m.root - printed) < best) best = std::abs(m.root - printed), nearest = m.root;
    EXPECT_LE(best, kRootTolerance * std::abs(printed))
        << file << " V=" << V << ": printed " << re << (im < 0 ? "" : "+") << im
        << "i, nearest computed " << nearest.real() << "+" << nearest.imag() << "i";
    ++compared;
  }
  // The table prints every root with Im >= 0: as many as kytoon finds.
  std::size_t computed = 0;
  for (const auto& pt : sweep.points) computed += pt.modes.size();
  EXPECT_EQ(static_cast<std::size_t>(compared + skipped), computed);
  EXPECT_GT(compared, 180);
}

// Compares one printed table of G-format cells with computed values.
void expect_printed_digits(const std::string& file,
                           const std::function<double(std::size_t speed_index,
                                                      const std::string& column)>& computed) {
  const auto table = read_reference_table(kBalloon + file);
  int compared = 0, skipped = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double V = table.rows[r][0];
    const auto index = static_cast<std::size_t>(std::lround(V)) - 1;
    for (std::size_t c = 1; c < table.columns.size(); ++c) {
      const std::string& col = table.columns[c];
      const double printed = table.rows[r][c];
      if (slips().contains(file, V, col, table.text[r][c])) {
        ++skipped;
        continue;
      }
      const double value = computed(index, col);
      const double unit = g4_last_digit_unit(printed);
      const double allowed = printed == 0.0 ? 1e-12 : kPrintedDigitUnits * unit;
      EXPECT_LE(std::abs(value - printed), allowed)
          << file << " V=" << V << " " << col << ": printed " << table.text[r][c]
          << ", computed " << fmt::format("{:.8g}", value) << " ("
          << (unit > 0 ? std::abs(value - printed) / unit : 0.0) << " units of the last digit)";
      ++compared;
    }
  }
  EXPECT_GT(compared, 250) << file;
}

double named(const std::vector<std::string_view>& names, const std::vector<double>& values,
             const std::string& column) {
  const std::string key = column == "ALPHAD" ? "alpha_deg" : column;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == key) return values[i];
  throw std::logic_error("no computed column " + column);
}

TEST_P(ReportTables, Tape30AerodynamicCoefficientsAboutTheCentreOfMass) {
  const Axis axis = GetParam();
  const auto& sweep = axis_sweep(axis);
  expect_printed_digits(prefix(axis) + "aero.csv", [&](std::size_t i, const std::string& col) {
    return named(aero_columns(axis), sweep.points.at(i).model.aero, col);
  });
}

TEST_P(ReportTables, Tape31TetherSprings) {
  const Axis axis = GetParam();
  const auto& sweep = axis_sweep(axis);
  expect_printed_digits(prefix(axis) + "springs.csv", [&](std::size_t i, const std::string& col) {
    return named(spring_columns(axis), sweep.points.at(i).model.springs, col);
  });
}

TEST_P(ReportTables, Tape32TetherConditions) {
  const Axis axis = GetParam();
  expect_printed_digits(prefix(axis) + "tether.csv", [&](std::size_t i, const std::string& col) {
    const auto& eq = sample_sweep().equilibria.at(i);
    const double deg = 180.0 / M_PI;
    if (col == "X1") return eq.tether.x1;
    if (col == "Z1") return eq.tether.z1;
    if (col == "GAM0") return eq.tether.gamma0 * deg;
    if (col == "T0") return eq.tether.T0;
    if (col == "GAM1") return eq.tether.gamma1 * deg;
    if (col == "T1") return eq.tether.T1;
    if (col == "CDRAG") return eq.cable.drag_per_length;
    throw std::logic_error("no tether column " + col);
  });
}

TEST_P(ReportTables, Tape33UncoupledRoots) {
  const Axis axis = GetParam();
  const auto& sweep = axis_sweep(axis);
  const std::string letters = axis == Axis::longitudinal ? "XZT" : "YPS";
  expect_printed_digits(prefix(axis) + "uncoupled.csv", [&](std::size_t i, const std::string& col) {
    // RL<eq><k> / IM<eq><k>: equation letter, root k = 1 (+ sqrt) or 2 (- sqrt).
    const auto eqn = letters.find(col[2]);
    const std::size_t k = static_cast<std::size_t>(col[3] - '1');
    const Complex r = sweep.points.at(i).uncoupled.at(2 * eqn + k);
    return col.substr(0, 2) == "RL" ? r.real() : r.imag();
  });
}

INSTANTIATE_TEST_SUITE_P(BothAxes, ReportTables,
                         ::testing::Values(Axis::longitudinal, Axis::lateral),
                         [](const auto& param_info) { return std::string(axis_name(param_info.param)); });

}  // namespace
}  // namespace kytoon::linear
