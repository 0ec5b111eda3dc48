// The eigenvalues of a real 6 x 6 matrix (the companion matrix of a 3 x 3 quadratic pencil)
// by the Hessenberg reduction and Francis's double-shift QR iteration, exactly as Eigen's
// EigenSolver computes them (Eigen 3.4: the same scaling, shifts, deflation tests and order
// of operations, hence the same bits), with the Householder reflections of the iteration
// applied in loops over the fixed 6 x 6 storage rather than through Eigen's run-time-sized
// blocks, which cost most of Eigen's time at this size.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>

namespace kytoon::linear {

// The eigenvalues in the order EigenSolver<Matrix<double, 6, 6>>::eigenvalues() gives them
// (down the diagonal of the real Schur form; a complex pair as +Im then -Im). False where
// Eigen's solver reports a failure: no convergence within 40 iterations per row, or a
// non-finite eigenvalue.
bool real_schur_eigenvalues(const Eigen::Matrix<double, 6, 6>& matrix,
                            std::array<std::complex<double>, 6>& eigenvalues);

}  // namespace kytoon::linear
