// Tests complex modes, component mode synthesis and the frequency-response engine on
// DYNALIST II's sample problem 2 (Appendix A of the manual) and on hand-checked systems.
#include "linear/component_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "linear/complex_modes.h"
#include "linear/frequency_response.h"
#include "support/dynalist_sample2.h"
#include "support/reference_table.h"

namespace kytoon::linear {
namespace {

using Complex = std::complex<double>;

// Half a unit of the last of 7 significant digits printed in E format (d.dddddd E+xx): the
// print's own precision, with 1 % margin for the rounding of our double.
double half_unit_7(double printed) {
  if (printed == 0) return 1e-300;
  const double e = std::floor(std::log10(std::abs(printed)));
  return 0.505 * std::pow(10.0, e - 6);
}

// Pairs each printed root with the nearest computed one, each computed root used once.
void expect_roots_match(const Eigen::VectorXcd& computed, const std::string& csv) {
  const auto table = testing::read_reference_table(testing::reference_dir() + "/dynalist/" + csv);
  ASSERT_EQ(static_cast<Eigen::Index>(table.rows.size()), computed.size());
  std::vector<bool> used(static_cast<std::size_t>(computed.size()), false);
  for (const auto& row : table.rows) {
    const Complex printed(row[0], row[1]);
    int best = -1;
    for (int i = 0; i < computed.size(); ++i)
      if (!used[static_cast<std::size_t>(i)] &&
          (best < 0 || std::abs(computed[i] - printed) < std::abs(computed[best] - printed)))
        best = i;
    used[static_cast<std::size_t>(best)] = true;
    EXPECT_NEAR(computed[best].real(), printed.real(), half_unit_7(printed.real()))
        << "root " << printed;
    EXPECT_NEAR(computed[best].imag(), printed.imag(), half_unit_7(printed.imag()))
        << "root " << printed;
  }
}

TEST(ComplexModes, Sample2TruckRootsToThePrintedSevenDigits) {
  const Component truck = testing::sample2_truck();
  expect_roots_match(truck.modes.lambda, "dynalist_s2_component_roots.csv");
}

TEST(ComplexModes, NumberedByDescendingModulusPairsTogether) {
  const Component truck = testing::sample2_truck();
  const Eigen::VectorXcd& l = truck.modes.lambda;
  for (int r = 0; r + 1 < l.size(); ++r) EXPECT_GE(std::abs(l[r]), std::abs(l[r + 1]) * (1 - 1e-12));
  for (int r = 0; r < l.size(); r += 2) {
    EXPECT_GT(l[r].imag(), 0);
    EXPECT_EQ(l[r + 1], std::conj(l[r]));
  }
  // The printed eigenvector of root 1 (the manual numbers -112.9 - 313.1i first; kytoon
  // puts the positive imaginary part first, so this is kytoon's mode 2), largest entry 1:
  // 9.05213E-01 -1.12694E-01, ..., 1.00000E+00 0. (6 printed digits: half a unit 5e-6).
  const Eigen::VectorXcd x = truck.modes.right.col(1).head(6);
  EXPECT_NEAR(x[0].real(), 9.05213e-01, 5e-6);
  EXPECT_NEAR(x[0].imag(), -1.12694e-01, 5e-6);
  EXPECT_NEAR(x[3].real(), 1.55911e-01, 5e-6);
  EXPECT_NEAR(x[3].imag(), 1.70382e-01, 5e-6);
  EXPECT_EQ(x[4], Complex(1.0, 0.0));
}

TEST(ComplexModes, LeftAndRightAreBiorthogonal) {
  const Component truck = testing::sample2_truck();
  const int n = 6;
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(2 * n, 2 * n), a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  e.bottomRightCorner(n, n) = truck.m.bottomRightCorner(n, n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -truck.k.bottomRightCorner(n, n);
  a.bottomRightCorner(n, n) = -truck.c.bottomRightCorner(n, n);
  const Eigen::MatrixXcd& v = truck.modes.right;
  const Eigen::MatrixXcd& w = truck.modes.left;
  // W^T E V = I and W^T A V = Lambda to 1e-10 of the largest root (the QR solver's
  // backward error times the conditioning of V, about 1e-3 here).
  const Eigen::MatrixXcd we = w.transpose() * e.cast<Complex>() * v;
  const Eigen::MatrixXcd wa = w.transpose() * a.cast<Complex>() * v;
  EXPECT_LT((we - Eigen::MatrixXcd::Identity(2 * n, 2 * n)).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::MatrixXcd lam = truck.modes.lambda.asDiagonal();
  EXPECT_LT((wa - lam).cwiseAbs().maxCoeff(), 1e-10 * 350);
}

TEST(ComponentSynthesis, Sample2SystemRootsToThePrintedSevenDigits) {
  const Component truck = testing::sample2_truck(), car = testing::sample2_car();
  const ModalSystem sys = synthesize(testing::sample2_assembly(truck, car));
  ASSERT_EQ(sys.lambda.size(), 28);  // NCOLT = 2 (2 + 2 + 2 - 4) + 12 + 12
  expect_roots_match(sys.lambda, "dynalist_s2_system_roots.csv");
}

TEST(ComponentSynthesis, WithoutTruncationEqualsTheDirectlyAssembledSystem) {
  const Component truck = testing::sample2_truck(), car = testing::sample2_car();
  const Assembly a = testing::sample2_assembly(truck, car);
  const ModalSystem sys = synthesize(a);
  const AssembledSystem direct = assemble_directly(a);
  ASSERT_EQ(direct.m.rows(), 14);
  const ComplexModes dm = complex_modes(direct.m, direct.c, direct.k, "direct");
  // Roots: 1e-9 relative to the largest (|lambda| ~ 330); the near-repeated pairs of the two
  // identical trucks are separated by ~1e-5 and each is found to ~1e-11 by both.
  for (int r = 0; r < 28; ++r) {
    double best = 1e300;
    for (int s = 0; s < 28; ++s) best = std::min(best, std::abs(sys.lambda[r] - dm.lambda[s]));
    EXPECT_LT(best, 1e-9 * 330) << sys.lambda[r];
  }
  // Frequency response of every u-coordinate to a force at every u-coordinate, 0.01-100 Hz:
  // the Hessenberg solve of the synthesized system against the direct solve of the
  // assembled second-order system, 1e-9 of the largest response at each frequency (rounding
  // of the O(n^3) reductions, condition of the dynamic stiffness at most ~1e5 here).
  const FrequencyResponse frf(sys.state);
  for (double hz : log_frequencies(0.01, 100, 40)) {
    const double w = 2 * std::numbers::pi * hz;
    for (int j = 0; j < 18; ++j) {
      Eigen::VectorXcd f = Eigen::VectorXcd::Zero(18);
      f[j] = 1.0;
      const Eigen::VectorXcd u_state = frf.response(w, f);
      const Eigen::VectorXcd q = direct_response(direct.m, direct.c, direct.k, w, direct.input * f);
      const Eigen::VectorXcd u_direct = direct.output * q;
      EXPECT_LT((u_state - u_direct).cwiseAbs().maxCoeff(), 1e-9 * u_direct.cwiseAbs().maxCoeff())
          << hz << " Hz, force at u" << j + 1;
    }
  }
}

TEST(ComponentSynthesis, ConstraintsHoldInEverySystemMode) {
  const Component truck = testing::sample2_truck(), car = testing::sample2_car();
  const Assembly a = testing::sample2_assembly(truck, car);
  const ModalSystem sys = synthesize(a);
  // G u = 0 for every mode shape, to rounding (entries of u up to 1, of G up to 41.5).
  const Eigen::MatrixXcd gu = a.g.cast<Complex>() * sys.modes_u;
  EXPECT_LT(gu.cwiseAbs().maxCoeff(), 1e-11);
}

TEST(ComponentSynthesis, ModalSumEqualsHessenbergSolveAwayFromRepeatedRoots) {
  // A 2-DOF system with well separated roots: the modal sum with V^-1 and the Hessenberg
  // solve agree to 1e-12 of the response (cond(V) ~ 10).
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(2, 2), c(2, 2), k(2, 2);
  c << 0.4, -0.1, -0.1, 0.2;
  k << 10, -3, 1, 4;
  const Component comp = make_component(5.0, 0, 0, 2, m, c, k, Eigen::MatrixXd::Identity(2, 2));
  const ModalSystem sys = component_system(comp);
  const FrequencyResponse frf(sys.state);
  ModalResponse modal{sys.lambda, sys.state.c * sys.right, sys.left_t * sys.state.b};
  for (double hz : log_frequencies(0.01, 10, 30)) {
    const double w = 2 * std::numbers::pi * hz;
    const Eigen::VectorXcd f = Eigen::Vector2cd(1.0, Complex(0.0, 0.5));
    const Eigen::VectorXcd a = frf.response(w, f), b = modal.response(w, f);
    const Eigen::VectorXcd d = direct_response(m, c, k, w, f);
    EXPECT_LT((a - d).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
    EXPECT_LT((b - d).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
  }
}

TEST(ComponentSynthesis, TruncationKeepsTheRetainedComponentRoots) {
  // A component alone in a subset of its modes has exactly those roots (projection with the
  // left eigenvectors decouples the kept modes).
  Component truck = testing::sample2_truck();
  const std::vector<int> split = keep_modes(truck, {7, 8, 11, 12, 3});
  ASSERT_EQ(split, std::vector<int>{3});  // mode 3's conjugate, mode 4, is dropped
  EXPECT_EQ(truck.numbers, (std::vector<int>{7, 8, 11, 12, 3}));
  const ModalSystem sys = component_system(truck);
  for (int r = 0; r < 5; ++r) {
    double best = 1e300;
    for (int s = 0; s < 5; ++s) best = std::min(best, std::abs(sys.lambda[r] - truck.modes.lambda[s]));
    EXPECT_LT(best, 1e-12 * 350);
  }
}

TEST(ComponentSynthesis, BadAssembliesAreRefusedWithAReason) {
  const Component truck = testing::sample2_truck(), car = testing::sample2_car();
  Assembly a = testing::sample2_assembly(truck, car);
  a.kdep = {0, 1, 10, 13};  // p14 is a free coordinate of the second truck
  EXPECT_THROW(
      {
        try {
          synthesize(a);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("free coordinate"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  a = testing::sample2_assembly(truck, car);
  a.g.row(3) = a.g.row(1);  // two equal constraints: p12 undetermined
  EXPECT_THROW(synthesize(a), std::invalid_argument);
  a = testing::sample2_assembly(truck, car);
  a.kdep.pop_back();
  EXPECT_THROW(synthesize(a), std::invalid_argument);
}

}  // namespace
}  // namespace kytoon::linear
