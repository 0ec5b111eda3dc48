// The fixed-size eigenvalue routine against Eigen's EigenSolver, whose arithmetic it
// follows: the eigenvalues must be the same bits (not merely close), so that the roots of
// every sweep, and every table written from them, stay exactly what Eigen's solver gives.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "linear/real_schur6.h"

namespace kytoon::linear {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Roots = std::array<std::complex<double>, 6>;

// Whether both give the same verdict and, on success, bit-identical eigenvalues in the
// same order.
::testing::AssertionResult same_as_eigen(const Matrix6d& m) {
  const Eigen::EigenSolver<Matrix6d> eigen(m, false);
  Roots ours{};
  const bool ok = real_schur_eigenvalues(m, ours);
  if (ok != (eigen.info() == Eigen::Success))
    return ::testing::AssertionFailure() << "success " << ok << " against Eigen's info "
                                         << eigen.info() << " for\n" << m;
  if (!ok) return ::testing::AssertionSuccess();
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> e = eigen.eigenvalues()[i], o = ours[static_cast<std::size_t>(i)];
    if (std::memcmp(&e, &o, sizeof e) != 0)
      return ::testing::AssertionFailure()
             << "eigenvalue " << i << ": " << o << " against Eigen's " << e << " for\n" << m;
  }
  return ::testing::AssertionSuccess();
}

// The companion matrix [-A^-1 B, -A^-1 C; I, 0] of a 3 x 3 pencil, as the sweep forms it.
Matrix6d companion(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B, const Eigen::Matrix3d& C) {
  const Eigen::Matrix3d Ainv = A.inverse();
  Matrix6d E = Matrix6d::Zero();
  E.topLeftCorner<3, 3>() = -Ainv * B;
  E.topRightCorner<3, 3>() = -Ainv * C;
  E.bottomLeftCorner<3, 3>().setIdentity();
  return E;
}

TEST(RealSchur6, CompanionMatricesOfPencilsOverManyScales) {
  // Damping and stiffness spread over ten decades each, as a sweep from 0.05 m/s to the
  // highest speeds gives them; diagonal pencils (real and repeated roots) and a stiffness
  // with a zero row (a zero root) among them.
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> decade(-5, 5);
  for (int c = 0; c < 20000; ++c) {
    Eigen::Matrix3d A, B, C;
    const double b_scale = std::pow(10.0, decade(rng)), c_scale = std::pow(10.0, decade(rng));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        A(i, j) = 0.1 * normal(rng) + (i == j ? 3.0 : 0.0);
        B(i, j) = b_scale * normal(rng);
        C(i, j) = c_scale * (normal(rng) + (i == j ? 3.0 : 0.0));
      }
    if (c % 4 == 1) B = Eigen::Matrix3d(B.diagonal().asDiagonal()), C = Eigen::Matrix3d(C.diagonal().asDiagonal());
    if (c % 4 == 2) C.row(2).setZero();
    if (c % 4 == 3) B.setZero();
    ASSERT_TRUE(same_as_eigen(companion(A, B, C))) << "case " << c;
  }
}

TEST(RealSchur6, GeneralMatrices) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int c = 0; c < 20000; ++c) {
    Matrix6d m;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) m(i, j) = normal(rng);
    ASSERT_TRUE(same_as_eigen(m)) << "case " << c;
  }
}

TEST(RealSchur6, SpecialMatrices) {
  // Zero (below the smallest normal number: all eigenvalues 0), diagonal, triangular, a
  // Jordan block (a sixfold root: the iteration needs its exceptional shifts), a cyclic
  // permutation (eigenvalues on the unit circle, where plain shifts stall), and matrices
  // that are not finite (a failure for both).
  EXPECT_TRUE(same_as_eigen(Matrix6d::Zero()));
  EXPECT_TRUE(same_as_eigen(Matrix6d::Constant(1e-320)));
  Matrix6d d = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) d(i, i) = 1.0 + i;
  EXPECT_TRUE(same_as_eigen(d));
  Matrix6d t = Matrix6d::Ones().triangularView<Eigen::Upper>();
  EXPECT_TRUE(same_as_eigen(t));
  Matrix6d jordan = 2.0 * Matrix6d::Identity();
  for (int i = 0; i + 1 < 6; ++i) jordan(i, i + 1) = 1.0;
  EXPECT_TRUE(same_as_eigen(jordan));
  EXPECT_TRUE(same_as_eigen(jordan.transpose()));
  Matrix6d cyclic = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) cyclic((i + 1) % 6, i) = 1.0;
  EXPECT_TRUE(same_as_eigen(cyclic));
  // Not finite: a NaN on the diagonal, an infinite entry.
  Matrix6d nan = Matrix6d::Identity();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  Matrix6d inf = Matrix6d::Ones();
  inf(1, 2) = std::numeric_limits<double>::infinity();
  for (const Matrix6d& bad : {nan, inf}) {
    EXPECT_TRUE(same_as_eigen(bad));
    Roots r{};
    EXPECT_FALSE(real_schur_eigenvalues(bad, r));
  }
}

}  // namespace
}  // namespace kytoon::linear
