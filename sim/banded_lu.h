// LU factorisation with partial pivoting of a band matrix, A = P L U, for Newton matrices whose
// unknowns couple only their neighbours (the quasi-static tether's, sim/lumped_tether.h).
//
// A (n x n) has kl sub-diagonals and ku super-diagonals: A(i, j) = 0 unless -kl <= j - i <= ku.
// Partial pivoting interchanges rows within the band (every non-zero candidate of a column lies
// in its kl sub-diagonals), so L keeps kl sub-diagonals and U grows to kl + ku super-diagonals.
// Factorising costs O(n kl (kl + ku)) and a solve O(n (2 kl + ku)) per right-hand side, against
// O(n^3) and O(n^2) for the dense LU. The pivots are those the dense partial-pivoting LU chooses
// for the same matrix: the same stability.
//
// Storage and algorithm of LINPACK's dgbfa / dgbsl: row i holds columns i - kl .. i + kl + ku
// (the band and U's fill-in); the multipliers of L stay where they were computed, and the solve
// applies the interchanges one after the other. A zero pivot, as in the dense LU, leaves the
// factorisation complete but the solutions non-finite: callers check the result.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace kytoon::sim {

class BandedLu {
 public:
  BandedLu() = default;
  // The zero n x n matrix with `lower` sub- and `upper` super-diagonals (n, lower, upper >= 0).
  BandedLu(int n, int lower, int upper);

  int size() const { return n_; }
  int lower() const { return kl_; }
  int upper() const { return ku_; }
  bool factorized() const { return factorized_; }

  // Adds v to A(i, j). Throws std::out_of_range outside the matrix or its band, and
  // std::logic_error once factorised (both are errors of the caller's structure, not input).
  void add(int i, int j, double v) {
    if (factorized_ || i < 0 || i >= n_ || j < 0 || j >= n_ || j - i < -kl_ || j - i > ku_)
      refuse(i, j);
    entry(i, j) += v;
  }
  // A(i, j) before the factorisation (0 outside the band).
  double operator()(int i, int j) const;

  // Factorises in place (once: later calls do nothing). Returns false if a pivot is zero
  // (A singular; solve() then gives non-finite values).
  bool factorize();
  // b := A^{-1} b for each column of b (n rows); factorises first if needed.
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> b);

 private:
  [[noreturn]] void refuse(int i, int j) const;  // the exception of add()
  int width() const { return 2 * kl_ + ku_ + 1; }
  // Row i indexed by the column: row(i)[j] = A(i, j) for i - kl <= j <= i + kl + ku.
  double* row(int i) { return a_.data() + (i * (width() - 1) + kl_); }
  const double* row(int i) const { return a_.data() + (i * (width() - 1) + kl_); }
  double& entry(int i, int j) { return row(i)[j]; }
  double entry(int i, int j) const { return row(i)[j]; }

  int n_ = 0, kl_ = 0, ku_ = 0;
  std::vector<double> a_;      // n rows of width() entries
  std::vector<int> pivot_;     // row interchanged with row k at step k
  bool factorized_ = false;
};

}  // namespace kytoon::sim
