// Tests the modal ratios against tape 8 of the report (both axes, V = 1, 14, 30, 51 m/s)
// and the quadratic eigenproblem against its defining equations.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "linear/quadratic_eigen.h"
#include "linear/sweep.h"
#include "support/reference_table.h"

namespace kytoon::linear {
namespace {

// Tape 8 prints G13.5: fixed form with 5 significant digits for 0.1 <= |x| < 1e5, else a
// 6-digit mantissa. As for tapes 30-33, a cell agrees within 0.75 units of its last digit
// (half a unit of print rounding, a quarter for the 1973 program's tolerances).
double g5_last_digit_unit(double x) {
  const double a = std::abs(x);
  if (a == 0.0) return 0.0;
  const int e = static_cast<int>(std::floor(std::log10(a)));
  return std::pow(10.0, e - (a >= 0.1 && a < 1e5 ? 4 : 5));
}
constexpr double kPrintedDigitUnits = 0.75;

TEST(Tape8, ModalRatiosMatchThePrintedEigenvectors) {
  const auto table =
      testing::read_reference_table(std::string(KYTOON_TEST_DATA_DIR) + "/tape8_modal_ratios.csv");
  const auto slips = testing::read_ocr_slips({std::string(KYTOON_TEST_DATA_DIR) +
                                              "/ocr_slips_extra.csv"});
  const auto aero = models::AeroModel::lrc_reference();
  int compared = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const Axis axis = table.text[r][0] == "longitudinal" ? Axis::longitudinal : Axis::lateral;
    const double V = row[1];
    const auto sweep = run_sweep(models::BalloonParameters{}, aero, {V}, {axis}, {});
    const auto& modes = sweep.axes[0].points[0].modes;
    // Tape 8 reprints the root (with OCR slips of its own, e.g. -1.0554 for -1.0954 at
    // V = 30): it only identifies the mode, which must be unambiguous (the nearest computed
    // root at most half as far as the next one).
    const Complex printed_root(row[2], row[3]);
    std::vector<const ModalRatio*> by_distance;
    for (const auto& m : modes) by_distance.push_back(&m);
    std::sort(by_distance.begin(), by_distance.end(), [&](auto* a, auto* b) {
      return std::abs(a->root - printed_root) < std::abs(b->root - printed_root);
    });
    ASSERT_GE(by_distance.size(), 2u);
    const ModalRatio* mode = by_distance[0];
    ASSERT_LT(2.0 * std::abs(mode->root - printed_root),
              std::abs(by_distance[1]->root - printed_root))
        << "V=" << V << " root " << printed_root;
    const double computed[4] = {mode->ratio(0).real(), mode->ratio(0).imag(),
                                mode->ratio(1).real(), mode->ratio(1).imag()};
    for (int c = 0; c < 4; ++c) {
      const std::string& column = table.columns[4 + c];
      const double printed = row[4 + c];
      if (slips.contains("tape8_modal_ratios.csv", V, column, table.text[r][4 + c])) continue;
      const double unit = g5_last_digit_unit(printed);
      EXPECT_LE(std::abs(computed[c] - printed), printed == 0.0 ? 1e-12 : kPrintedDigitUnits * unit)
          << axis_name(axis) << " V=" << V << " root " << mode->root << " " << column
          << ": printed " << table.text[r][4 + c] << ", computed "
          << fmt::format("{:.7g}", computed[c]);
      ++compared;
    }
    EXPECT_EQ(mode->ratio(2), Complex(1.0, 0.0));  // normalised by the third coordinate
  }
  EXPECT_GE(compared, 110);
}

SecondOrderSystem sample_system(Axis axis, double V) {
  Diagnostics d;
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  return axis_model(axis, p, aero, models::solve_equilibrium(p, aero, V, d), {}).system;
}

TEST(QuadraticEigen, EveryRootMakesTheDynamicMatrixSingular) {
  for (const Axis axis : {Axis::longitudinal, Axis::lateral})
    for (const double V : {1.0, 13.0, 22.0, 51.0}) {
      const auto s = sample_system(axis, V);
      const auto sol = solve_quadratic_eigen(s);
      for (const Complex l : sol.roots) {
        const Eigen::Matrix3cd M = s.A.cast<Complex>() * l * l + s.B.cast<Complex>() * l +
                                   s.C.cast<Complex>();
        // Smallest singular value relative to the largest: zero up to the eigenvalue
        // solver's backward error (a few hundred eps times the condition of the 6x6 matrix).
        Eigen::JacobiSVD<Eigen::Matrix3cd> svd(M);
        const auto sv = svd.singularValues();
        EXPECT_LT(sv(2) / sv(0), 1e-9 * std::max(1.0, sol.cond_companion))
            << axis_name(axis) << " V=" << V << " root " << l;
      }
    }
}

TEST(QuadraticEigen, RootsComeInConjugatePairsSortedByFrequency) {
  const auto sol = solve_quadratic_eigen(sample_system(Axis::lateral, 20.0));
  for (int i = 0; i + 1 < 6; ++i) EXPECT_LE(sol.roots[i].imag(), sol.roots[i + 1].imag());
  for (const Complex l : sol.roots) {
    int conj = 0;
    for (const Complex m : sol.roots) conj += std::abs(m - std::conj(l)) <= 1e-12 * std::abs(l);
    EXPECT_GE(conj, 1) << l;
  }
}

TEST(QuadraticEigen, DecoupledSystemGivesTheUncoupledRoots) {
  SecondOrderSystem s;
  s.B.diagonal() << 0.2, 3.0, -0.1;
  s.C.diagonal() << 4.0, 1.0, 9.0;
  const auto sol = solve_quadratic_eigen(s);
  const auto unc = uncoupled_roots(s);
  for (const Complex u : unc) {
    double best = INFINITY;
    for (const Complex r : sol.roots) best = std::min(best, std::abs(r - u));
    EXPECT_LT(best, 1e-12) << u;  // a decoupled system is exact to rounding
  }
  EXPECT_NEAR(sol.cond_mass, 1.0 / 3.0 * 3.0, 1e-15);  // ||I|| ||I^-1|| / n = 3/3
}

TEST(QuadraticEigen, CompanionConditionIsTuringsOfTheCompanionMatrix) {
  // cond_companion comes from the blocks of E = [-A^-1 B, -A^-1 C; I, 0] (its inverse is
  // [0, I; -C^-1 A, -C^-1 B]); it must be Turing's number of E itself. Tolerance 1e-12
  // relative: the two differ by the rounding of two ways to the same inverse, each
  // accurate to about cond * 1e-16, and these systems have cond below 1e4.
  for (int c = 0; c < 6; ++c) {
    SecondOrderSystem s;
    s.A << 2.0 + c, 0.3, -0.1, 0.2, 1.5, 0.05 * c, -0.4, 0.1, 3.0;
    s.B << 0.1 * c, -1.0, 0.4, 0.7, 0.2, -0.3, 0.05, 0.6, 1.0 + c;
    s.C << 9.0, 1.0 + c, -2.0, 0.5, 4.0 + 2.0 * c, 0.3, -1.0, 0.2, 0.5 + c;
    const auto sol = solve_quadratic_eigen(s);
    const Eigen::Matrix3d Ainv = s.A.inverse();
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(6, 6);
    E.topLeftCorner(3, 3) = -Ainv * s.B;
    E.topRightCorner(3, 3) = -Ainv * s.C;
    E.bottomLeftCorner(3, 3).setIdentity();
    const double expected = turing_condition(E);
    EXPECT_NEAR(sol.cond_companion, expected, 1e-12 * expected) << "case " << c;
  }
  // C singular: so is E.
  SecondOrderSystem s;
  s.B.diagonal() << 0.2, 3.0, -0.1;
  s.C.diagonal() << 4.0, 0.0, 9.0;
  EXPECT_TRUE(std::isinf(solve_quadratic_eigen(s).cond_companion));
  // C nearly singular (its last row the sum of the others but for 1e-14): large enough to be
  // reported, so E's own LU gives it, to the bit (the same computation).
  SecondOrderSystem n;
  n.B.diagonal() << 0.2, 3.0, -0.1;
  n.C << 4.0, 1.0, 0.5, 0.3, 2.0, 0.1, 4.3, 3.0, 0.6 + 1e-14;
  const Eigen::Matrix3d Ainv = n.A.inverse();
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(6, 6);
  E.topLeftCorner(3, 3) = -Ainv * n.B;
  E.topRightCorner(3, 3) = -Ainv * n.C;
  E.bottomLeftCorner(3, 3).setIdentity();
  const double cond = solve_quadratic_eigen(n).cond_companion;
  EXPECT_GT(cond, kCompanionConditionLimit);
  EXPECT_EQ(cond, turing_condition(E));
}

TEST(QuadraticEigen, TuringConditionNumberOfTheReport) {
  // ||M||_F ||M^-1||_F / n for diag(1, 10): sqrt(101) * sqrt(1.01) / 2.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2, 2);
  m(0, 0) = 1.0;
  m(1, 1) = 10.0;
  EXPECT_NEAR(turing_condition(m), std::sqrt(101.0) * std::sqrt(1.01) / 2.0, 1e-14);
  m(1, 1) = 0.0;
  EXPECT_TRUE(std::isinf(turing_condition(m)));
}

}  // namespace
}  // namespace kytoon::linear
