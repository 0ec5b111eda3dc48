// Complex modes of a damped, non-symmetric second-order system of any order n,
//   M q'' + C q' + K q = f,
// through its first-order (descriptor) form with the state z = [q; q'],
//   E z' = A z + B f,   E = [I 0; 0 M],  A = [0 I; -K -C],  B = [0; I],
// solved as the eigenproblem of S = E^-1 A with Eigen's real nonsymmetric solver (Hessenberg
// reduction and shifted QR, the algorithm DYNALIST II uses). Each root lambda has a right
// eigenvector v = [x; lambda x] with (lambda^2 M + lambda C + K) x = 0, and a left
// eigenvector w with w^T (lambda E - A) = 0; the left ones are the rows of V^-1 E^-1, so that
// W^T E V = I and W^T A V = diag(lambda) hold to rounding whatever the conditioning of V.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace kytoon::linear {

// The 2n roots and their eigenvectors, in DYNALIST's order: by descending |lambda|, a complex
// pair kept together (Im > 0 first), real roots by descending value among equal moduli.
struct ComplexModes {
  Eigen::VectorXcd lambda;   // 2n roots (1/time)
  // 2n x 2n: column r is v_r = [x_r; lambda_r x_r], scaled so that the displacement
  // component x_r of largest modulus is exactly 1 + 0i (the first such one on a tie).
  Eigen::MatrixXcd right;
  Eigen::MatrixXcd left;     // 2n x 2n: column r is w_r, W^T E V = I
  double conditioning = 0;   // reciprocal condition estimate of V (0: defective)
};

// Throws NumericalError if M is singular, the QR iteration fails or the eigenvectors are
// not independent (a defective repeated root). `what` names the system in the messages,
// e.g. "component 1.00".
ComplexModes complex_modes(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                           const Eigen::MatrixXd& k, const std::string& what);

// The order DYNALIST numbers roots in (see ComplexModes), as a permutation of 0..n-1.
std::vector<int> dynalist_order(const Eigen::VectorXcd& lambda);

// Scales each column of `vectors` so that its entry of largest modulus among `rows` (all
// rows when empty) is exactly 1 + 0i; returns the scale factors applied (column r was
// multiplied by factor[r]). A zero column is left as it is (factor 1).
Eigen::VectorXcd normalise_largest(Eigen::MatrixXcd& vectors, int rows = -1);

}  // namespace kytoon::linear
