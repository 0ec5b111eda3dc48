#include "linear/complex_modes.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::linear {

using Complex = std::complex<double>;

std::vector<int> dynalist_order(const Eigen::VectorXcd& lambda) {
  const int n = static_cast<int>(lambda.size());
  // Pair each root of positive imaginary part with the unpaired root nearest its conjugate
  // (exact conjugates for a real system; within 1e-8 relative for a synthesized one).
  struct Group {
    int first = -1, second = -1;
    double modulus = 0, re = 0;
  };
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  std::vector<Group> groups;
  std::vector<int> by_imag(static_cast<std::size_t>(n));
  std::iota(by_imag.begin(), by_imag.end(), 0);
  std::stable_sort(by_imag.begin(), by_imag.end(),
                   [&](int a, int b) { return lambda[a].imag() > lambda[b].imag(); });
  for (int i : by_imag) {
    if (used[static_cast<std::size_t>(i)]) continue;
    used[static_cast<std::size_t>(i)] = true;
    Group g{i, -1, std::abs(lambda[i]), lambda[i].real()};
    if (lambda[i].imag() > 0) {
      int best = -1;
      double best_gap = 0;
      for (int j = 0; j < n; ++j) {
        if (used[static_cast<std::size_t>(j)] || lambda[j].imag() >= 0) continue;
        const double gap = std::abs(lambda[j] - std::conj(lambda[i]));
        if (best < 0 || gap < best_gap) best = j, best_gap = gap;
      }
      if (best >= 0 && best_gap <= 1e-8 * std::max(1.0, std::abs(lambda[i]))) {
        used[static_cast<std::size_t>(best)] = true;
        g.second = best;
        g.modulus = 0.5 * (g.modulus + std::abs(lambda[best]));
      }
    }
    groups.push_back(g);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
    return a.modulus != b.modulus ? a.modulus > b.modulus : a.re > b.re;
  });
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  for (const Group& g : groups) {
    order.push_back(g.first);
    if (g.second >= 0) order.push_back(g.second);
  }
  return order;
}

Eigen::VectorXcd normalise_largest(Eigen::MatrixXcd& vectors, int rows) {
  const Eigen::Index nr = rows < 0 ? vectors.rows() : rows;
  Eigen::VectorXcd factor = Eigen::VectorXcd::Ones(vectors.cols());
  for (Eigen::Index r = 0; r < vectors.cols(); ++r) {
    Eigen::Index at = 0;
    double largest = 0;
    for (Eigen::Index i = 0; i < nr; ++i) {
      const double a = std::abs(vectors(i, r));
      if (a > largest * (1 + 1e-12)) largest = a, at = i;
    }
    if (largest == 0) continue;
    factor[r] = 1.0 / vectors(at, r);
    vectors.col(r) *= factor[r];
    vectors(at, r) = Complex(1.0, 0.0);
  }
  return factor;
}

ComplexModes complex_modes(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                           const Eigen::MatrixXd& k, const std::string& what) {
  const Eigen::Index n = m.rows();
  const Eigen::PartialPivLU<Eigen::MatrixXd> mass(m);
  if (n == 0) return {};
  if (!(mass.rcond() > 1e-14))
    throw NumericalError(fmt::format(
        "{}: the mass matrix of its free coordinates is singular (reciprocal condition "
        "{:.3g}); every free coordinate needs a mass or an inertia",
        what, mass.rcond()));
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  s.topRightCorner(n, n).setIdentity();
  s.bottomLeftCorner(n, n) = -mass.solve(k);
  s.bottomRightCorner(n, n) = -mass.solve(c);
  if (!s.allFinite())
    throw NumericalError(fmt::format("{}: the first-order system matrix is not finite", what));

  const Eigen::EigenSolver<Eigen::MatrixXd> solver(s, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success)
    throw NumericalError(
        fmt::format("{}: the QR iteration for the eigenvalues did not converge", what));
  const std::vector<int> order = dynalist_order(solver.eigenvalues());
  ComplexModes out;
  out.lambda.resize(2 * n);
  out.right.resize(2 * n, 2 * n);
  const Eigen::MatrixXcd v = solver.eigenvectors();
  for (Eigen::Index r = 0; r < 2 * n; ++r) {
    out.lambda[r] = solver.eigenvalues()[order[static_cast<std::size_t>(r)]];
    out.right.col(r) = v.col(order[static_cast<std::size_t>(r)]);
  }
  normalise_largest(out.right, static_cast<int>(n));
  // Restore the exact structure [x; lambda x] after the scaling.
  for (Eigen::Index r = 0; r < 2 * n; ++r)
    out.right.col(r).tail(n) = out.lambda[r] * out.right.col(r).head(n);

  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(out.right);
  out.conditioning = lu.rcond();
  if (!(out.conditioning > 1e-13))
    throw NumericalError(fmt::format(
        "{}: its eigenvectors are not independent (reciprocal condition {:.3g}): a repeated "
        "root with too few eigenvectors; part the repeated roots slightly (for a generated "
        "rail vehicle, ASYMM)",
        what, out.conditioning));
  // W^T = V^-1 E^-1, E = diag(I, M).
  Eigen::MatrixXcd wt = lu.inverse();
  const Eigen::MatrixXcd mass_inverse = mass.inverse().cast<Complex>();
  wt.rightCols(n) = (wt.rightCols(n) * mass_inverse).eval();
  out.left = wt.transpose();
  if (!out.left.allFinite() || !out.right.allFinite())
    throw NumericalError(fmt::format("{}: an eigenvector is not finite", what));
  return out;
}

}  // namespace kytoon::linear
