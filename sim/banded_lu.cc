#include "sim/banded_lu.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <utility>

namespace kytoon::sim {

BandedLu::BandedLu(int n, int lower, int upper) : n_(n), kl_(lower), ku_(upper) {
  if (n < 0 || lower < 0 || upper < 0)
    throw std::invalid_argument(
        fmt::format("BandedLu: size {} and bandwidths {}, {} must be non-negative", n, lower, upper));
  a_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(width()), 0.0);
  pivot_.assign(static_cast<std::size_t>(n), 0);
}

void BandedLu::refuse(int i, int j) const {
  if (factorized_) throw std::logic_error("BandedLu::add after the factorisation");
  throw std::out_of_range(fmt::format(
      "BandedLu::add: entry ({}, {}) outside the {} x {} matrix of bandwidths {}, {}", i, j, n_,
      n_, kl_, ku_));
}

double BandedLu::operator()(int i, int j) const {
  if (factorized_) throw std::logic_error("BandedLu: entries read after the factorisation");
  if (i < 0 || i >= n_ || j < 0 || j >= n_)
    throw std::out_of_range(fmt::format("BandedLu: entry ({}, {}) outside the {} x {} matrix", i,
                                        j, n_, n_));
  return j - i < -kl_ || j - i > ku_ ? 0.0 : entry(i, j);
}

bool BandedLu::factorize() {
  if (factorized_) {
    for (int k = 0; k < n_; ++k)
      if (row(k)[k] == 0.0) return false;
    return true;
  }
  factorized_ = true;
  bool regular = true;
  for (int k = 0; k < n_; ++k) {
    const int last_row = std::min(n_ - 1, k + kl_), last_col = std::min(n_ - 1, k + kl_ + ku_);
    // The largest candidate of column k (the first of equal ones, as the dense LU).
    int p = k;
    double big = std::abs(row(k)[k]);
    for (int i = k + 1; i <= last_row; ++i)
      if (std::abs(row(i)[k]) > big) big = std::abs(row(i)[k]), p = i;
    pivot_[static_cast<std::size_t>(k)] = p;
    if (big == 0.0) {  // nothing to eliminate below a zero pivot
      regular = false;
      continue;
    }
    double* const rk = row(k);
    if (p != k) {
      double* const rp = row(p);
      for (int j = k; j <= last_col; ++j) std::swap(rk[j], rp[j]);
    }
    const double pivot = rk[k];
    for (int i = k + 1; i <= last_row; ++i) {
      double* const ri = row(i);
      const double l = ri[k] / pivot;
      ri[k] = l;
      if (l == 0.0) continue;
      for (int j = k + 1; j <= last_col; ++j) ri[j] -= l * rk[j];
    }
  }
  return regular;
}

void BandedLu::solve_in_place(Eigen::Ref<Eigen::MatrixXd> b) {
  if (b.rows() != n_)
    throw std::invalid_argument(
        fmt::format("BandedLu::solve: {} rows for the {} x {} matrix", b.rows(), n_, n_));
  factorize();
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    double* x = b.col(c).data();
    for (int k = 0; k < n_; ++k) {  // L^{-1} P^T b, interchange by interchange
      const int p = pivot_[static_cast<std::size_t>(k)];
      if (p != k) std::swap(x[k], x[p]);
      const double xk = x[k];
      if (xk == 0.0) continue;
      for (int i = k + 1, last = std::min(n_ - 1, k + kl_); i <= last; ++i) x[i] -= row(i)[k] * xk;
    }
    for (int i = n_ - 1; i >= 0; --i) {  // U^{-1}
      const double* const ri = row(i);
      double s = x[i];
      for (int j = i + 1, last = std::min(n_ - 1, i + kl_ + ku_); j <= last; ++j) s -= ri[j] * x[j];
      x[i] = s / ri[i];
    }
  }
}

}  // namespace kytoon::sim
