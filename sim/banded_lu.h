// A band matrix with its LU factorisation (partial pivoting within the band), for Newton
// matrices whose unknowns couple only their neighbours (the quasi-static tether's,
// sim/lumped_tether.h).
//
// A (n x n) has kl sub-diagonals and ku super-diagonals: A(i, j) = 0 unless -kl <= j - i <= ku.
// Partial pivoting interchanges rows within the band (every non-zero candidate of a column lies
// in its kl sub-diagonals), so L keeps kl sub-diagonals and U grows to kl + ku super-diagonals.
// Factorising costs O(n kl (kl + ku)) and a solve O(n (2 kl + ku)) per right-hand side, against
// O(n^3) and O(n^2) for the dense LU; the pivots are those the dense partial-pivoting LU chooses
// for the same matrix: the same stability. The storage is SUNDIALS' band layout and the
// factorisation and solves the integrator's own band kernels (sim/sundials_kernels.h: LINPACK's
// algorithm), so the project has one band LU. A zero pivot leaves the matrix singular: the
// solutions are then NaN, which callers' checks of the result catch.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace kytoon::sim {

class BandedLu {
 public:
  BandedLu();
  // The zero n x n matrix with `lower` sub- and `upper` super-diagonals (n, lower, upper >= 0).
  BandedLu(int n, int lower, int upper);
  BandedLu(BandedLu&&) noexcept;
  BandedLu& operator=(BandedLu&&) noexcept;
  ~BandedLu();

  int size() const { return n_; }
  int lower() const { return kl_; }
  int upper() const { return ku_; }
  bool factorized() const { return factorized_; }

  // The zero matrix again, in the same storage (for a matrix refilled at every iteration).
  void reset();

  // Adds v to A(i, j). Throws std::out_of_range outside the matrix or its band, and
  // std::logic_error once factorised (both are errors of the caller's structure, not input).
  void add(int i, int j, double v) {
    if (factorized_ || i < 0 || i >= n_ || j < 0 || j >= n_ || j - i < -kl_ || j - i > ku_)
      refuse(i, j);
    cols_[static_cast<std::size_t>(j)][i - j + kl_ + ku_] += v;
  }
  // A(i, j) before the factorisation (0 outside the band).
  double operator()(int i, int j) const;

  // Factorises in place (once: later calls do nothing). Returns false if a pivot is zero.
  bool factorize();
  // b := A^{-1} b for each column of b (n rows), NaN if A is singular; factorises first if
  // needed.
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> b);

 private:
  [[noreturn]] void refuse(int i, int j) const;  // the exception of add()
  struct Factors;                                // pivots and extents (SUNDIALS' index type)

  int n_ = 0, kl_ = 0, ku_ = 0;
  std::vector<double> a_;       // n columns of kl + ku (U's fill-in included) + 1 + kl rows
  std::vector<double*> cols_;   // column j: element i at cols_[j][i - j + kl + ku]
  std::unique_ptr<Factors> factors_;
  bool factorized_ = false, regular_ = true;
};

}  // namespace kytoon::sim
