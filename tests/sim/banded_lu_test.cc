// Tests the banded LU with partial pivoting (sim/banded_lu.h): solutions against the dense LU,
// row interchanges across a zero diagonal, singular matrices, mirror symmetry bit for bit, and
// the checks of the band.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "sim/banded_lu.h"

namespace kytoon::sim {
namespace {

// A random n x n band matrix (entries uniform in [-1, 1], a share of them exactly zero) as
// both a BandedLu and a dense matrix.
struct Pair {
  BandedLu band;
  Eigen::MatrixXd dense;
};
Pair random_band(int n, int kl, int ku, std::mt19937& rng, double zero_share = 0.2) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), share(0.0, 1.0);
  Pair p{BandedLu(n, kl, ku), Eigen::MatrixXd::Zero(n, n)};
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j) {
      const double v = share(rng) < zero_share ? 0.0 : u(rng);
      p.band.add(i, j, v);
      p.dense(i, j) = v;
    }
  return p;
}

TEST(BandedLu, SolvesLikeTheDenseLu) {
  // A well-conditioned band matrix whose rows are swapped in pairs (2i <-> 2i + 1): the
  // diagonal dominance of the unswapped matrix B (kl' and ku' diagonals) sits one row off, so
  // the elimination must interchange rows; A has kl' + 1 sub- and ku' + 1 super-diagonals.
  // Partial pivoting is backward stable: the residual of each solution is a few n eps of
  // |A| |x| (growth factors of order 1 here), so 1e-13 of it bounds the n <= 157 cases; the
  // dense LU's solution agrees to the condition number times that.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 2, 5, 37, 157})
    for (int kl : {0, 1, 5})
      for (int ku : {0, 1, 5}) {
        SCOPED_TRACE(testing::Message() << "n " << n << " kl' " << kl << " ku' " << ku);
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < n; ++i)
          for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j)
            B(i, j) = u(rng) + (i == j ? 2.0 + kl + ku : 0.0);
        Eigen::MatrixXd A = B;
        for (int i = 0; i + 1 < n; i += 2) A.row(i).swap(A.row(i + 1));
        BandedLu band(n, kl + 1, ku + 1);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            if (A(i, j) != 0.0) band.add(i, j, A(i, j));
        const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
        Eigen::MatrixXd x = b;
        EXPECT_TRUE(band.factorize());
        band.solve_in_place(x);
        const double scale = (A.cwiseAbs() * x.cwiseAbs()).maxCoeff();
        EXPECT_LT((A * x - b).cwiseAbs().maxCoeff(), 1e-13 * scale);
        const Eigen::MatrixXd inverse = A.inverse();
        const double cond = A.norm() * inverse.norm();
        EXPECT_LT((x - A.partialPivLu().solve(b)).norm(), 1e-13 * cond * x.norm());
      }
}

TEST(BandedLu, InterchangesRowsAcrossAZeroDiagonal) {
  // Every diagonal entry zero (as the inextensible tether's constraint rows, which do not
  // depend on their own force density): without interchanges the first pivot would be zero.
  const int n = 12;
  BandedLu band(n, 2, 2);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 2); j <= std::min(n - 1, i + 2); ++j)
      if (i != j) {
        const double v = 1.0 + 0.1 * i - 0.07 * j;
        band.add(i, j, v);
        dense(i, j) = v;
      }
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::MatrixXd x = b;
  EXPECT_TRUE(band.factorize());
  band.solve_in_place(x);
  // Rounding of a 12 x 12 solve with entries of order 1: 1e-13.
  EXPECT_LT((dense * x - b).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(BandedLu, SingularMatrixGivesNonFiniteSolutions) {
  // A zero first column: the factorisation reports the zero pivot and the solve is not
  // finite, as the dense LU's (the caller's check of the Newton step catches it).
  BandedLu band(3, 1, 1);
  for (const auto& [i, j] : {std::pair{0, 1}, {1, 1}, {1, 2}, {2, 1}, {2, 2}}) band.add(i, j, 1.0);
  EXPECT_FALSE(band.factorize());
  Eigen::MatrixXd x = Eigen::VectorXd::Ones(3);
  band.solve_in_place(x);
  EXPECT_FALSE(x.allFinite());
}

TEST(BandedLu, MirrorImageSystemsHaveMirrorImageSolutions) {
  // Changing the sign of some unknowns and of their equations (a lateral mirror: y -> -y)
  // changes only signs in every operation of the elimination, so the solution is the mirror
  // image to the last bit: a symmetric problem stays exactly symmetric.
  std::mt19937 rng(11);
  const int n = 41;
  Pair p = random_band(n, 6, 6, rng);
  BandedLu mirrored(n, 6, 6);
  Eigen::VectorXd D(n);
  for (int i = 0; i < n; ++i) D(i) = i % 4 == 2 ? -1.0 : 1.0;
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 6); j <= std::min(n - 1, i + 6); ++j)
      mirrored.add(i, j, D(i) * D(j) * p.dense(i, j));
  for (int i = 0; i < n; ++i) {  // regular
    p.band.add(i, i, 3.0);
    mirrored.add(i, i, 3.0);
  }
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  Eigen::MatrixXd x = b, y = D.asDiagonal() * b;
  p.band.solve_in_place(x);
  mirrored.solve_in_place(y);
  for (int i = 0; i < n; ++i) EXPECT_EQ(D(i) * x(i, 0), y(i, 0)) << "unknown " << i;
}

TEST(BandedLu, EntriesOutsideTheBandAreRefused) {
  BandedLu band(5, 1, 2);
  EXPECT_THROW(band.add(3, 1, 1.0), std::out_of_range);  // two below the diagonal
  EXPECT_THROW(band.add(0, 3, 1.0), std::out_of_range);  // three above
  EXPECT_THROW(band.add(5, 5, 1.0), std::out_of_range);  // outside the matrix
  band.add(1, 0, 2.0);
  band.add(1, 3, 3.0);
  EXPECT_EQ(band(1, 0), 2.0);
  EXPECT_EQ(band(1, 3), 3.0);
  EXPECT_EQ(band(4, 0), 0.0);
  for (int i = 0; i < 5; ++i) band.add(i, i, 1.0);
  band.factorize();
  EXPECT_THROW(band.add(0, 0, 1.0), std::logic_error);
}

}  // namespace
}  // namespace kytoon::sim
