#include "linear/real_schur6.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Jacobi>
#include <algorithm>
#include <cmath>
#include <limits>

namespace kytoon::linear {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
constexpr int kSize = 6;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// T(r0 .. r0+Ess, c0 .. 5) = (I - tau [1; ess] [1; ess]^T) T(...): Eigen's
// applyHouseholderOnTheLeft element by element (tmp_j = ess . bottom_j + top_j; top_j -=
// tau tmp_j; bottom_kj -= tmp_j (tau ess_k)).
template <int Ess>
inline void householder_left(Matrix6d& T, int r0, int c0, const Eigen::Matrix<double, Ess, 1>& ess,
                             double tau) {
  if (tau == 0.0) return;
  double tau_ess[Ess];
  for (int k = 0; k < Ess; ++k) tau_ess[k] = tau * ess(k);
  for (int j = c0; j < kSize; ++j) {
    double t = ess(0) * T(r0 + 1, j);
    if constexpr (Ess == 2) t = t + ess(1) * T(r0 + 2, j);
    t += T(r0, j);
    T(r0, j) -= tau * t;
    for (int k = 0; k < Ess; ++k) T(r0 + 1 + k, j) -= t * tau_ess[k];
  }
}

// T(0 .. r1, c0 .. c0+Ess) = T(...) (I - tau [1; ess] [1; ess]^T): Eigen's
// applyHouseholderOnTheRight element by element.
template <int Ess>
inline void householder_right(Matrix6d& T, int r1, int c0, const Eigen::Matrix<double, Ess, 1>& ess,
                              double tau) {
  if (tau == 0.0) return;
  for (int i = 0; i <= r1; ++i) {
    double t = T(i, c0 + 1) * ess(0);
    if constexpr (Ess == 2) t = t + T(i, c0 + 2) * ess(1);
    t += T(i, c0);
    const double tau_t = tau * t;
    T(i, c0) -= tau_t;
    for (int k = 0; k < Ess; ++k) T(i, c0 + 1 + k) -= ess(k) * tau_t;
  }
}

// RealSchur::findSmallSubdiagEntry.
int small_subdiagonal(const Matrix6d& T, int iu, double consider_as_zero) {
  int res = iu;
  while (res > 0) {
    double s = std::abs(T(res - 1, res - 1)) + std::abs(T(res, res));
    s = std::max(s * kEpsilon, consider_as_zero);
    if (std::abs(T(res, res - 1)) <= s) break;
    --res;
  }
  return res;
}

// RealSchur::splitOffTwoRows (without the Schur vectors).
void split_off_two_rows(Matrix6d& T, int iu, double exshift) {
  const double p = 0.5 * (T(iu - 1, iu - 1) - T(iu, iu));
  const double q = p * p + T(iu, iu - 1) * T(iu - 1, iu);
  T(iu, iu) += exshift;
  T(iu - 1, iu - 1) += exshift;
  if (q >= 0.0) {  // two real eigenvalues
    const double z = std::sqrt(std::abs(q));
    Eigen::JacobiRotation<double> rot;
    if (p >= 0.0) rot.makeGivens(p + z, T(iu, iu - 1));
    else rot.makeGivens(p - z, T(iu, iu - 1));
    T.rightCols(kSize - iu + 1).applyOnTheLeft(iu - 1, iu, rot.adjoint());
    T.topRows(iu + 1).applyOnTheRight(iu - 1, iu, rot);
    T(iu, iu - 1) = 0.0;
  }
  if (iu > 1) T(iu - 1, iu - 2) = 0.0;
}

// RealSchur::computeShift: Wilkinson's exceptional shift at iteration 10, MATLAB's at 30.
void compute_shift(Matrix6d& T, int iu, int iter, double& exshift, Eigen::Vector3d& shift) {
  shift(0) = T(iu, iu);
  shift(1) = T(iu - 1, iu - 1);
  shift(2) = T(iu, iu - 1) * T(iu - 1, iu);
  if (iter == 10) {
    exshift += shift(0);
    for (int i = 0; i <= iu; ++i) T(i, i) -= shift(0);
    const double s = std::abs(T(iu, iu - 1)) + std::abs(T(iu - 1, iu - 2));
    shift(0) = 0.75 * s;
    shift(1) = 0.75 * s;
    shift(2) = -0.4375 * s * s;
  }
  if (iter == 30) {
    double s = (shift(1) - shift(0)) / 2.0;
    s = s * s + shift(2);
    if (s > 0.0) {
      s = std::sqrt(s);
      if (shift(1) < shift(0)) s = -s;
      s = s + (shift(1) - shift(0)) / 2.0;
      s = shift(0) - shift(2) / s;
      exshift += s;
      for (int i = 0; i <= iu; ++i) T(i, i) -= s;
      shift.setConstant(0.964);
    }
  }
}

// RealSchur::initFrancisQRStep: where the step starts (im) and its first Householder vector.
int init_francis_step(const Matrix6d& T, int il, int iu, const Eigen::Vector3d& shift,
                      Eigen::Vector3d& v) {
  int im;
  for (im = iu - 2; im >= il; --im) {
    const double Tmm = T(im, im);
    const double r = shift(0) - Tmm;
    const double s = shift(1) - Tmm;
    v(0) = (r * s - shift(2)) / T(im + 1, im) + T(im, im + 1);
    v(1) = T(im + 1, im + 1) - Tmm - r - s;
    v(2) = T(im + 2, im + 1);
    if (im == il) break;
    const double lhs = T(im, im - 1) * (std::abs(v(1)) + std::abs(v(2)));
    const double rhs = v(0) * (std::abs(T(im - 1, im - 1)) + std::abs(Tmm) + std::abs(T(im + 1, im + 1)));
    if (std::abs(lhs) < kEpsilon * rhs) break;
  }
  return im;
}

// RealSchur::performFrancisQRStep on rows il..iu, columns im..iu.
void francis_step(Matrix6d& T, int il, int im, int iu, const Eigen::Vector3d& first) {
  for (int k = im; k <= iu - 2; ++k) {
    const bool first_iteration = k == im;
    Eigen::Vector3d v = first_iteration ? first : Eigen::Vector3d(T.block<3, 1>(k, k - 1));
    double tau, beta;
    Eigen::Vector2d ess;
    v.makeHouseholder(ess, tau, beta);
    if (beta != 0.0) {
      if (first_iteration && k > il) T(k, k - 1) = -T(k, k - 1);
      else if (!first_iteration) T(k, k - 1) = beta;
      householder_left<2>(T, k, k, ess, tau);
      householder_right<2>(T, std::min(iu, k + 3), k, ess, tau);
    }
  }
  const Eigen::Vector2d v = T.block<2, 1>(iu - 1, iu - 2);
  double tau, beta;
  Eigen::Matrix<double, 1, 1> ess;
  v.makeHouseholder(ess, tau, beta);
  if (beta != 0.0) {
    T(iu - 1, iu - 2) = beta;
    householder_left<1>(T, iu - 1, iu - 1, ess, tau);
    householder_right<1>(T, iu, iu - 1, ess, tau);
  }
  // Round-off below the subdiagonal.
  for (int i = im + 2; i <= iu; ++i) {
    T(i, i - 2) = 0.0;
    if (i > im + 2) T(i, i - 3) = 0.0;
  }
}

}  // namespace

bool real_schur_eigenvalues(const Matrix6d& matrix, std::array<std::complex<double>, 6>& eigenvalues) {
  constexpr int kMaxIterations = 40 * kSize;
  Matrix6d T;
  const double scale = matrix.cwiseAbs().maxCoeff();
  if (scale < std::numeric_limits<double>::min()) {
    T.setZero();
  } else {
    Eigen::HessenbergDecomposition<Matrix6d> hess(matrix / scale);
    T = hess.matrixH();
    // RealSchur::computeFromHessenberg.
    int iu = kSize - 1, iter = 0, total = 0;
    double exshift = 0.0;
    double norm = 0.0;
    for (int j = 0; j < kSize; ++j) norm += T.col(j).segment(0, std::min(kSize, j + 2)).cwiseAbs().sum();
    const double consider_as_zero =
        std::max(norm * (kEpsilon * kEpsilon), std::numeric_limits<double>::min());
    if (norm != 0.0) {
      while (iu >= 0) {
        const int il = small_subdiagonal(T, iu, consider_as_zero);
        if (il == iu) {  // one root
          T(iu, iu) = T(iu, iu) + exshift;
          if (iu > 0) T(iu, iu - 1) = 0.0;
          --iu;
          iter = 0;
        } else if (il == iu - 1) {  // two roots
          split_off_two_rows(T, iu, exshift);
          iu -= 2;
          iter = 0;
        } else {
          Eigen::Vector3d first = Eigen::Vector3d::Zero(), shift;
          compute_shift(T, iu, iter, exshift, shift);
          ++iter;
          ++total;
          if (total > kMaxIterations) return false;
          const int im = init_francis_step(T, il, iu, shift, first);
          francis_step(T, il, im, iu, first);
        }
      }
    }
    T *= scale;
  }
  // EigenSolver::compute: the eigenvalues of the diagonal blocks.
  int i = 0;
  while (i < kSize) {
    if (i == kSize - 1 || T(i + 1, i) == 0.0) {
      eigenvalues[static_cast<std::size_t>(i)] = T(i, i);
      if (!std::isfinite(T(i, i))) return false;
      ++i;
    } else {
      const double p = 0.5 * (T(i, i) - T(i + 1, i + 1));
      double t0 = T(i + 1, i), t1 = T(i, i + 1);
      const double maxval = std::max(std::abs(p), std::max(std::abs(t0), std::abs(t1)));
      t0 /= maxval;
      t1 /= maxval;
      const double p0 = p / maxval;
      const double z = maxval * std::sqrt(std::abs(p0 * p0 + t0 * t1));
      const std::complex<double> a(T(i + 1, i + 1) + p, z), b(T(i + 1, i + 1) + p, -z);
      if (!std::isfinite(a.real()) || !std::isfinite(a.imag()) || !std::isfinite(b.imag()))
        return false;
      eigenvalues[static_cast<std::size_t>(i)] = a;
      eigenvalues[static_cast<std::size_t>(i) + 1] = b;
      i += 2;
    }
  }
  return true;
}

}  // namespace kytoon::linear
