#include "sim/banded_lu.h"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include "sim/sundials_kernels.h"

namespace kytoon::sim {

struct BandedLu::Factors {
  std::vector<sunindextype> pivots;
  sundials::BandExtents extents;
};

BandedLu::BandedLu() : factors_(std::make_unique<Factors>()) {}

BandedLu::BandedLu(int n, int lower, int upper)
    : n_(n), kl_(lower), ku_(upper), factors_(std::make_unique<Factors>()) {
  if (n < 0 || lower < 0 || upper < 0)
    throw std::invalid_argument(
        fmt::format("BandedLu: size {} and bandwidths {}, {} must be non-negative", n, lower, upper));
  const std::size_t rows = static_cast<std::size_t>(2 * kl_ + ku_ + 1);
  a_.assign(static_cast<std::size_t>(n) * rows, 0.0);
  cols_.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) cols_[static_cast<std::size_t>(j)] = a_.data() + j * rows;
  factors_->pivots.assign(static_cast<std::size_t>(n), 0);
}

BandedLu::BandedLu(BandedLu&&) noexcept = default;
BandedLu& BandedLu::operator=(BandedLu&&) noexcept = default;
BandedLu::~BandedLu() = default;

void BandedLu::reset() {
  std::fill(a_.begin(), a_.end(), 0.0);
  factorized_ = false;
  regular_ = true;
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
  return j - i < -kl_ || j - i > ku_ ? 0.0 : cols_[static_cast<std::size_t>(j)][i - j + kl_ + ku_];
}

bool BandedLu::factorize() {
  if (factorized_) return regular_;
  factorized_ = true;
  if (n_ == 0) return regular_;
  regular_ = sundials::band_factor(cols_.data(), n_, ku_, kl_, kl_ + ku_,
                                   factors_->pivots.data(), &factors_->extents) == 0;
  return regular_;
}

void BandedLu::solve_in_place(Eigen::Ref<Eigen::MatrixXd> b) {
  if (b.rows() != n_)
    throw std::invalid_argument(
        fmt::format("BandedLu::solve: {} rows for the {} x {} matrix", b.rows(), n_, n_));
  if (!factorize()) {
    b.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  for (Eigen::Index c = 0; c < b.cols(); ++c)
    sundials::band_solve(cols_.data(), n_, kl_ + ku_, kl_, factors_->pivots.data(),
                         b.col(c).data(), &factors_->extents);
}

}  // namespace kytoon::sim
