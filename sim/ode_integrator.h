// SUNDIALS CVODE (BDF, Newton iteration with a dense direct linear solver) behind a small
// RAII interface (STYLE.md items 6-7). The right-hand side is a C++ callable; an exception
// thrown from it is caught at the C boundary, the step is refused, and advance() rethrows
// it as a NumericalError naming the time. Every SUNDIALS return value is checked and the
// failing function named. The Jacobian is a callable (the simulator's automatic
// differentiation), CVODE's dense difference quotient, or, given the sparsity of the
// right-hand side, a grouped (Curtis-Powell-Reid) difference quotient that perturbs
// structurally independent columns together.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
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
};

class OdeIntegrator {
 public:
  // dy/dt = rhs(t, y); `y` and `dydt` have `size` entries.
  using Rhs = std::function<void(double t, const double* y, double* dydt)>;

  OdeIntegrator(std::size_t size, Rhs rhs, double relative_tolerance, double absolute_tolerance);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // Sparsity for the grouped difference-quotient Jacobian: `groups` partitions the columns
  // into sets whose rows (rows_of_column[j], the entries of column j that can be nonzero)
  // do not overlap; one right-hand-side evaluation per group.
  void set_jacobian_sparsity(std::vector<std::vector<int>> groups,
                             std::vector<std::vector<int>> rows_of_column);

  // An analytic (e.g. automatic-differentiation) Jacobian: fill the dense n x n matrix J =
  // d(dy/dt)/dy at (t, y). Replaces the difference quotients.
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
