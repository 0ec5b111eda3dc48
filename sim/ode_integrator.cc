#include "sim/ode_integrator.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "models/errors.h"
#include "sim/sundials_kernels.h"

namespace kytoon::sim {

namespace {

void check(int flag, const char* function) {
  if (flag < 0) throw NumericalError(fmt::format("SUNDIALS {} failed with flag {}", function, flag));
}

template <class T>
T* check_ptr(T* p, const char* function) {
  if (!p) throw NumericalError(fmt::format("SUNDIALS {} returned no object", function));
  return p;
}

// position[j]: where state j stands in `order`. Throws std::invalid_argument unless `order` is
// a permutation of 0 .. n - 1.
std::vector<int> positions_in(const std::vector<int>& order, std::size_t n) {
  if (order.size() != n)
    throw std::invalid_argument(
        fmt::format("band layout: an order of {} states for {}", order.size(), n));
  std::vector<int> position(n, -1);
  for (std::size_t p = 0; p < n; ++p) {
    const int j = order[p];
    if (j < 0 || static_cast<std::size_t>(j) >= n || position[static_cast<std::size_t>(j)] >= 0)
      throw std::invalid_argument("band layout: the order must be a permutation of the states");
    position[static_cast<std::size_t>(j)] = static_cast<int>(p);
  }
  return position;
}

}  // namespace

struct OdeIntegrator::Impl {
  std::size_t n;
  Rhs rhs;
  double rtol, atol;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* cvode = nullptr;
  std::exception_ptr pending;   // exception from the right-hand side, rethrown by advance()
  std::string last_message;     // CVODE's last error message
  double t = 0.0;
  std::vector<std::vector<int>> groups, rows_of_column;  // grouped Jacobian, if given
  std::vector<double> y_work, f_work;
  long jacobian_rhs = 0;  // right-hand-side evaluations of the grouped Jacobian

  Jacobian analytic;  // set by set_jacobian()

  // Banded solve: CVODE's state z is the caller's y reordered, z[p] = y[order[p]].
  std::optional<BandLayout> band;
  std::vector<double> y_user, f_user;  // the caller's ordering of CVODE's y and f
  Eigen::MatrixXd jac_user;            // the Jacobian in the caller's ordering

  const double* to_user(const double* z, std::vector<double>& out) const {
    if (!band) return z;
    for (std::size_t p = 0; p < n; ++p) out[static_cast<std::size_t>(band->order[p])] = z[p];
    return out.data();
  }
  void from_user(const double* u, double* z) const {
    for (std::size_t p = 0; p < n; ++p) z[p] = u[static_cast<std::size_t>(band->order[p])];
  }

  // The Jacobian at (time, y0) in the caller's ordering into the column-major n x n array J, by
  // the analytic callable or the grouped difference quotient about f0 = f(time, y0).
  void fill_jacobian(double time, const double* y0, const double* f0, double* J) {
    const auto ni = static_cast<Eigen::Index>(n);
    Eigen::Map<Eigen::MatrixXd> Jm(J, ni, ni);
    Jm.setZero();
    if (analytic) {
      analytic(time, y0, Jm);
      return;
    }
    y_work.assign(y0, y0 + n);
    f_work.resize(n);
    const double root_eps = 1.4901161193847656e-08;  // sqrt of the double epsilon
    std::vector<double> h(n);
    for (const auto& group : groups) {
      for (const int j : group) {
        h[j] = root_eps * std::max(std::abs(y0[j]), 1.0);
        y_work[j] = y0[j] + h[j];
      }
      rhs(time, y_work.data(), f_work.data());
      ++jacobian_rhs;
      for (const int j : group) {
        for (const int i : rows_of_column[j]) Jm(i, j) = (f_work[i] - f0[i]) / h[j];
        y_work[j] = y0[j];
      }
    }
  }

  static int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    try {
      if (!self->band) {
        self->fill_jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                            SUNDenseMatrix_Data(J));
        return 0;
      }
      const auto n = static_cast<Eigen::Index>(self->n);
      self->jac_user.resize(n, n);
      const double* y0 = self->to_user(N_VGetArrayPointer(y), self->y_user);
      const double* f0 = self->to_user(N_VGetArrayPointer(fy), self->f_user);
      self->fill_jacobian(t, y0, f0, self->jac_user.data());
      // Into the band, reordered; a nonzero outside it would be lost from Newton's matrix.
      const std::vector<int>& order = self->band->order;
      const Eigen::Index upper = self->band->upper, lower = self->band->lower;
      for (Eigen::Index q = 0; q < n; ++q) {
        const auto jq = order[static_cast<std::size_t>(q)];
        double* col = SUNBandMatrix_Column(J, q);
        for (Eigen::Index p = 0; p < n; ++p) {
          const auto ip = order[static_cast<std::size_t>(p)];
          const double v = self->jac_user(ip, jq);
          if (p >= q - upper && p <= q + lower)
            SM_COLUMN_ELEMENT_B(col, p, q) = v;
          else if (v != 0.0)
            throw NumericalError(fmt::format(
                "the Jacobian entry d(dy{}/dt)/dy{} = {:.6g} lies outside the linear solver's "
                "band ({} diagonals above, {} below)",
                ip, jq, v, upper, lower));
        }
      }
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static int f(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      const double* yu = self->to_user(N_VGetArrayPointer(y), self->y_user);
      double* d = self->band ? self->f_user.data() : N_VGetArrayPointer(ydot);
      self->rhs(t, yu, d);
      for (std::size_t i = 0; i < self->n; ++i)
        if (!std::isfinite(d[i])) {
          self->pending = std::make_exception_ptr(NumericalError(fmt::format(
              "the state derivative {} is not finite at t = {} s", i, t)));
          return -1;
        }
      if (self->band) self->from_user(d, N_VGetArrayPointer(ydot));
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;  // unrecoverable: the message is the exception's
    }
  }
  static void error_handler(int, const char* module, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_message = fmt::format("{} {}: {}", module, function, msg);
  }
  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

BandLayout band_for(std::vector<int> order, const std::vector<std::vector<int>>& rows_of_column) {
  const std::size_t n = rows_of_column.size();
  const std::vector<int> position = positions_in(order, n);
  BandLayout b;
  for (std::size_t j = 0; j < n; ++j)
    for (const int i : rows_of_column[j]) {
      const int d = position.at(static_cast<std::size_t>(i)) - position[j];
      b.lower = std::max(b.lower, d);
      b.upper = std::max(b.upper, -d);
    }
  b.order = std::move(order);
  return b;
}

OdeIntegrator::OdeIntegrator(std::size_t size, Rhs rhs, double relative_tolerance,
                             double absolute_tolerance, std::optional<BandLayout> band)
    : impl_(std::make_unique<Impl>()) {
  if (band) {
    positions_in(band->order, size);
    const auto top = static_cast<int>(size) - 1;
    if (band->upper < 0 || band->lower < 0 || band->upper > top || band->lower > top)
      throw std::invalid_argument(fmt::format(
          "band layout: bandwidths {} and {} out of range for {} states", band->upper,
          band->lower, size));
  }
  impl_->band = std::move(band);
  if (impl_->band) {
    impl_->y_user.resize(size);
    impl_->f_user.resize(size);
  }
  impl_->n = size;
  impl_->rhs = std::move(rhs);
  impl_->rtol = relative_tolerance;
  impl_->atol = absolute_tolerance;
  check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
  const auto n = static_cast<sunindextype>(size);
  impl_->y = check_ptr(N_VNew_Serial(n, impl_->ctx), "N_VNew_Serial");
  sundials::install_vector_kernels(impl_->y);  // and of CVODE's clones of it
  N_VConst(0.0, impl_->y);
  impl_->cvode = check_ptr(CVodeCreate(CV_BDF, impl_->ctx), "CVodeCreate");
  check(CVodeInit(impl_->cvode, &Impl::f, 0.0, impl_->y), "CVodeInit");
  check(CVodeSetUserData(impl_->cvode, impl_.get()), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(impl_->cvode, &Impl::error_handler, impl_.get()),
        "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(impl_->cvode, relative_tolerance, absolute_tolerance),
        "CVodeSStolerances");
  if (impl_->band) {
    impl_->A = check_ptr(
        sundials::band_matrix(n, impl_->band->upper, impl_->band->lower, impl_->ctx),
        "SUNBandMatrix");
    impl_->LS = check_ptr(sundials::band_solver(impl_->A, impl_->ctx), "SUNLinSolNewEmpty");
  } else {
    impl_->A = check_ptr(SUNDenseMatrix(n, n, impl_->ctx), "SUNDenseMatrix");
    impl_->LS = check_ptr(SUNLinSol_Dense(impl_->y, impl_->A, impl_->ctx), "SUNLinSol_Dense");
  }
  check(CVodeSetLinearSolver(impl_->cvode, impl_->LS, impl_->A), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(impl_->cvode, 100000), "CVodeSetMaxNumSteps");
}

OdeIntegrator::~OdeIntegrator() = default;

void OdeIntegrator::set_jacobian_sparsity(std::vector<std::vector<int>> groups,
                                          std::vector<std::vector<int>> rows_of_column) {
  if (rows_of_column.size() != impl_->n)
    throw std::invalid_argument("Jacobian sparsity: one row list per column is needed");
  std::vector<int> seen(impl_->n, 0);
  for (const auto& g : groups)
    for (const int j : g) ++seen.at(static_cast<std::size_t>(j));
  for (const int s : seen)
    if (s != 1) throw std::invalid_argument("Jacobian sparsity: the groups must partition the columns");
  impl_->groups = std::move(groups);
  impl_->rows_of_column = std::move(rows_of_column);
  check(CVodeSetJacFn(impl_->cvode, &Impl::jacobian), "CVodeSetJacFn");
}

void OdeIntegrator::set_jacobian(Jacobian jacobian) {
  impl_->analytic = std::move(jacobian);
  check(CVodeSetJacFn(impl_->cvode, &Impl::jacobian), "CVodeSetJacFn");
}

void OdeIntegrator::reset(double t0, const std::vector<double>& y0) {
  if (y0.size() != impl_->n)
    throw std::invalid_argument(fmt::format("state has {} entries, expected {}", y0.size(), impl_->n));
  if (impl_->band)
    impl_->from_user(y0.data(), N_VGetArrayPointer(impl_->y));
  else
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(impl_->y));
  check(CVodeReInit(impl_->cvode, t0, impl_->y), "CVodeReInit");
  impl_->t = t0;
}

void OdeIntegrator::advance(double t_out, std::vector<double>& y) {
  double t = impl_->t;
  const int flag = CVode(impl_->cvode, t_out, impl_->y, &t, CV_NORMAL);
  impl_->t = t;
  if (impl_->pending) {
    auto e = impl_->pending;
    impl_->pending = nullptr;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& ex) {
      throw NumericalError(fmt::format("at t = {:.6g} s: {}", t, ex.what()));
    }
  }
  if (flag < 0)
    throw NumericalError(fmt::format("CVode failed at t = {:.6g} s (flag {}): {}", t, flag,
                                     impl_->last_message));
  const double* p = impl_->to_user(N_VGetArrayPointer(impl_->y), impl_->y_user);
  y.assign(p, p + impl_->n);
}

IntegratorStats OdeIntegrator::stats() const {
  IntegratorStats s;
  check(CVodeGetNumSteps(impl_->cvode, &s.steps), "CVodeGetNumSteps");
  check(CVodeGetNumRhsEvals(impl_->cvode, &s.rhs_evaluations), "CVodeGetNumRhsEvals");
  check(CVodeGetNumJacEvals(impl_->cvode, &s.jacobian_evaluations), "CVodeGetNumJacEvals");
  long rhs_ls = 0;
  check(CVodeGetNumLinRhsEvals(impl_->cvode, &rhs_ls), "CVodeGetNumLinRhsEvals");
  s.rhs_evaluations += rhs_ls + impl_->jacobian_rhs;
  check(CVodeGetNumNonlinSolvIters(impl_->cvode, &s.nonlinear_iterations),
        "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumErrTestFails(impl_->cvode, &s.error_test_failures), "CVodeGetNumErrTestFails");
  check(CVodeGetLastStep(impl_->cvode, &s.last_step), "CVodeGetLastStep");
  s.linear_solver = impl_->band ? fmt::format("banded direct solver ({} + {} diagonals)",
                                              impl_->band->upper, impl_->band->lower)
                                : "dense direct solver";
  return s;
}

}  // namespace kytoon::sim
