// SUNDIALS CVODE (BDF, Newton iteration with a dense or banded direct linear solver) behind
// a small RAII interface (STYLE.md items 6-7). The right-hand side is a C++ callable; an exception
// thrown from it is caught at the C boundary, the step is refused, and advance() rethrows
// it as a NumericalError naming the time. Every SUNDIALS return value is checked and the
// failing function named. The Jacobian is a callable (the simulator's automatic
// differentiation), CVODE's own (dense or band) difference quotient, or, given the sparsity
// of the right-hand side, a grouped (Curtis-Powell-Reid) difference quotient that perturbs
// structurally independent columns together. The vector operations and the band solver run
// this project's compiled kernels (sim/sundials_kernels.h); the dense solver is SUNDIALS'.
//
// Banded solve: a system whose states couple only to near neighbours in some ordering (a
// chain of masses, each moving its neighbours) has a Newton matrix I - gamma J that is banded
// in that ordering. CVODE then integrates the reordered state and factors the band (work
// n lower (upper + lower) instead of n^3 / 3): the same Newton iteration and the same error
// test (the weighted RMS norm does not depend on the order of the components); only the
// rounding of the linear solve differs, which may move CVODE's choices of step and order
// within its error control. The caller sees its own ordering everywhere.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kytoon::sim {

struct IntegratorStats {
  long steps = 0;            // internal steps taken
  long rhs_evaluations = 0;  // incl. those for difference-quotient Jacobians
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  double last_step = 0.0;    // s
  std::string linear_solver; // e.g. "dense direct solver"
};

// A banded ordering of the states: order[p] is the caller's index of the state at position p;
// in that ordering every nonzero of the Jacobian J(i, j) = d(dy_i/dt)/dy_j lies within `upper`
// diagonals above and `lower` below the main one.
struct BandLayout {
  std::vector<int> order;
  int upper = 0;
  int lower = 0;
};

// The narrowest band of `order` that holds the sparsity `rows_of_column` (rows_of_column[j]:
// the rows that can be nonzero in column j, caller's indices). Throws std::invalid_argument if
// `order` is not a permutation of the columns.
BandLayout band_for(std::vector<int> order, const std::vector<std::vector<int>>& rows_of_column);

class OdeIntegrator {
 public:
  // dy/dt = rhs(t, y); `y` and `dydt` have `size` entries.
  using Rhs = std::function<void(double t, const double* y, double* dydt)>;

  // With `band`, the banded direct solver in that layout (an analytic or grouped
  // difference-quotient Jacobian must have no nonzero outside the band: one there is a
  // NumericalError of advance(); CVODE's own difference quotient assumes the band);
  // otherwise the dense one. Throws std::invalid_argument for a
  // layout that is not a permutation of the states or whose bandwidths are out of range.
  OdeIntegrator(std::size_t size, Rhs rhs, double relative_tolerance, double absolute_tolerance,
                std::optional<BandLayout> band = std::nullopt);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // Sparsity for the grouped difference-quotient Jacobian: `groups` partitions the columns
  // into sets whose rows (rows_of_column[j], the entries of column j that can be nonzero)
  // do not overlap; one right-hand-side evaluation per group.
  void set_jacobian_sparsity(std::vector<std::vector<int>> groups,
                             std::vector<std::vector<int>> rows_of_column);

  // An analytic (e.g. automatic-differentiation) Jacobian: fill the dense n x n matrix J =
  // d(dy/dt)/dy at (t, y), in the caller's ordering (J starts at zero). Replaces the
  // difference quotients.
  using Jacobian = std::function<void(double t, const double* y, Eigen::Map<Eigen::MatrixXd> J)>;
  void set_jacobian(Jacobian jacobian);

  // Starts (or restarts) at time t0 from y0.
  void reset(double t0, const std::vector<double>& y0);
  // Integrates to t_out and writes the state into y. Throws NumericalError on failure.
  void advance(double t_out, std::vector<double>& y);
  IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kytoon::sim
