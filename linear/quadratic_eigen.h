// Roots and modal ratios of a damped, non-symmetric second-order system
//   A q'' + B q' + C q = 0,  q = q_bar e^(lambda t),  det(A lambda^2 + B lambda + C) = 0,
// through the 2n x 2n first-order form of the report's subroutine QUADET,
//   lambda [lambda q; q] = [-A^-1 B, -A^-1 C; I, 0] [lambda q; q],
// solved by the Hessenberg reduction and the shifted QR iteration (as the report's REIG) of
// Eigen's real eigenvalue solver, to the bit (linear/real_schur6.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>

namespace kytoon::linear {

using Complex = std::complex<double>;

struct SecondOrderSystem {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();  // mass (acceleration) coefficients
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();      // rate coefficients
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();      // displacement coefficients
};

struct QuadraticEigenSolution {
  // All 2n roots, 1/s, ordered by ascending Im as the report sorts them (roots of equal Im,
  // e.g. real roots, by descending Re).
  std::array<Complex, 6> roots;
  double cond_mass = 0.0;       // Turing condition number ||A||_F ||A^-1||_F / n
  double cond_companion = 0.0;  // the same for the 2n x 2n matrix
};

// Throws NumericalError if A is singular or the eigenvalue iteration fails.
QuadraticEigenSolution solve_quadratic_eigen(const SecondOrderSystem& s);

// Turing's condition number ||M||_F ||M^-1||_F / n of the report's QUADET and MATRIX
// (infinite for a singular matrix).
double turing_condition(const Eigen::MatrixXd& m);

// Modal ratios of root lambda as on tape 8: the first two coordinates per degree of the third
// (x/theta and z/theta in m/deg; y/psi in m/deg and phi/psi in rad/deg), third = 1.
// Solves the first two rows of (A lambda^2 + B lambda + C) q = 0 with q3 = 1 deg.
// Throws NumericalError if the mode has no component in the third coordinate.
Eigen::Vector3cd modal_ratios(const SecondOrderSystem& s, Complex lambda);

// Roots of each diagonal quadratic A_ii l^2 + B_ii l + C_ii alone (tape 33; A_ii = 1 in both
// models): for equation i, -B_ii/2 + sqrt(B_ii^2/4 - C_ii) then -B_ii/2 - sqrt(...).
std::array<Complex, 6> uncoupled_roots(const SecondOrderSystem& s);

}  // namespace kytoon::linear
