#include "linear/quadratic_eigen.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "linear/real_schur6.h"
#include "models/errors.h"

namespace kytoon::linear {

namespace {

// Turing's condition number of any matrix type: the LU and the inverse in the same type.
template <class Matrix>
double turing_condition_of(const Matrix& m) {
  Eigen::FullPivLU<Matrix> lu(m);
  if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
  return m.norm() * Matrix(lu.inverse()).norm() / static_cast<double>(m.rows());
}

}  // namespace

double turing_condition(const Eigen::MatrixXd& m) { return turing_condition_of(m); }

QuadraticEigenSolution solve_quadratic_eigen(const SecondOrderSystem& s) {
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(s.A);
  QuadraticEigenSolution out;
  const Eigen::Matrix3d Ainv = lu.inverse();
  out.cond_mass = s.A.norm() * Ainv.norm() / 3.0;
  if (!std::isfinite(out.cond_mass) || lu.determinant() == 0.0)
    throw NumericalError("the mass matrix A is singular");

  Eigen::Matrix<double, 6, 6> E = Eigen::Matrix<double, 6, 6>::Zero();
  E.topLeftCorner<3, 3>() = -Ainv * s.B;
  E.topRightCorner<3, 3>() = -Ainv * s.C;
  E.bottomLeftCorner<3, 3>().setIdentity();
  // Turing's condition number of E from its blocks, without inverting the 6 x 6 matrix:
  // E [x; y] = [u; v] gives x = v and y = -C^-1 (A u + B v), so E^-1 = [0, I; -C^-1 A,
  // -C^-1 B] and ||E^-1||^2 = 3 + ||C^-1 A||^2 + ||C^-1 B||^2 (Frobenius norms). It differs
  // from the number of E's own LU inverse by rounding, about cond * 1e-16 relative, and only
  // its comparison with the sweep's limit (1e6, linear/sweep.h) uses it. Near that limit, and
  // where C is singular or nearly so, E's LU gives the number, as the sweep reports it (and
  // its test of singularity, E's rather than C's).
  constexpr double kFromBlocksBelow = 1e5;
  const Eigen::FullPivLU<Eigen::Matrix3d> clu(s.C);
  double from_blocks = std::numeric_limits<double>::infinity();
  if (clu.isInvertible())
    from_blocks = E.norm() *
                  std::sqrt(3.0 + clu.solve(s.A).squaredNorm() + clu.solve(s.B).squaredNorm()) / 6.0;
  // The companion matrix in storage of its own size: the same operations as on a MatrixXd
  // (sizes known at run time), without allocating.
  using Companion = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  out.cond_companion =
      from_blocks < kFromBlocksBelow ? from_blocks : turing_condition_of(Companion(E));

  if (!real_schur_eigenvalues(E, out.roots))
    throw NumericalError("the QR iteration for the eigenvalues did not converge");
  std::sort(out.roots.begin(), out.roots.end(), [](Complex a, Complex b) {
    return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() > b.real();
  });
  return out;
}

Eigen::Vector3cd modal_ratios(const SecondOrderSystem& s, Complex lambda) {
  const Eigen::Matrix3cd M = s.A.cast<Complex>() * (lambda * lambda) +
                             s.B.cast<Complex>() * lambda + s.C.cast<Complex>();
  const double third_per_degree = std::numbers::pi / 180.0;
  const Eigen::Vector2cd rhs = -M.block<2, 1>(0, 2) * third_per_degree;
  // Cramer's rule on the 2 x 2 block, as small and as exact as the report's CXINV.
  const Complex det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  const Eigen::Vector2cd r((rhs(0) * M(1, 1) - M(0, 1) * rhs(1)) / det,
                           (M(0, 0) * rhs(1) - M(1, 0) * rhs(0)) / det);
  if (det == 0.0 || !r.allFinite())
    throw NumericalError(fmt::format(
        "modal ratios of root {:.6g}{:+.6g}i: the mode has no component in the third "
        "coordinate to normalise by",
        lambda.real(), lambda.imag()));
  return {r(0), r(1), Complex(1.0, 0.0)};
}

std::array<Complex, 6> uncoupled_roots(const SecondOrderSystem& s) {
  std::array<Complex, 6> r;
  for (int m = 0; m < 3; ++m) {
    const double b = s.B(m, m) / s.A(m, m), c = s.C(m, m) / s.A(m, m);
    const Complex rad = std::sqrt(Complex(0.25 * b * b - c, 0.0));
    r[2 * m] = -0.5 * b + rad;
    r[2 * m + 1] = -0.5 * b - rad;
  }
  return r;
}

}  // namespace kytoon::linear
