#include "sim/ode_integrator.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "models/errors.h"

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

  static int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    try {
      if (self->analytic) {
        const auto n = static_cast<Eigen::Index>(self->n);
        self->analytic(t, N_VGetArrayPointer(y), Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(J), n, n));
        return 0;
      }
      const double* y0 = N_VGetArrayPointer(y);
      const double* f0 = N_VGetArrayPointer(fy);
      SUNMatZero(J);
      self->y_work.assign(y0, y0 + self->n);
      self->f_work.resize(self->n);
      const double root_eps = 1.4901161193847656e-08;  // sqrt of the double epsilon
      std::vector<double> h(self->n);
      for (const auto& group : self->groups) {
        for (const int j : group) {
          h[j] = root_eps * std::max(std::abs(y0[j]), 1.0);
          self->y_work[j] = y0[j] + h[j];
        }
        self->rhs(t, self->y_work.data(), self->f_work.data());
        ++self->jacobian_rhs;
        for (const int j : group) {
          double* col = SUNDenseMatrix_Column(J, j);
          for (const int i : self->rows_of_column[j]) col[i] = (self->f_work[i] - f0[i]) / h[j];
          self->y_work[j] = y0[j];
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
      self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      const double* d = N_VGetArrayPointer(ydot);
      for (std::size_t i = 0; i < self->n; ++i)
        if (!std::isfinite(d[i])) {
          self->pending = std::make_exception_ptr(NumericalError(fmt::format(
              "the state derivative {} is not finite at t = {} s", i, t)));
          return -1;
        }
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

OdeIntegrator::OdeIntegrator(std::size_t size, Rhs rhs, double relative_tolerance,
                             double absolute_tolerance)
    : impl_(std::make_unique<Impl>()) {
  impl_->n = size;
  impl_->rhs = std::move(rhs);
  impl_->rtol = relative_tolerance;
  impl_->atol = absolute_tolerance;
  check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
  const auto n = static_cast<sunindextype>(size);
  impl_->y = check_ptr(N_VNew_Serial(n, impl_->ctx), "N_VNew_Serial");
  N_VConst(0.0, impl_->y);
  impl_->cvode = check_ptr(CVodeCreate(CV_BDF, impl_->ctx), "CVodeCreate");
  check(CVodeInit(impl_->cvode, &Impl::f, 0.0, impl_->y), "CVodeInit");
  check(CVodeSetUserData(impl_->cvode, impl_.get()), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(impl_->cvode, &Impl::error_handler, impl_.get()),
        "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(impl_->cvode, relative_tolerance, absolute_tolerance),
        "CVodeSStolerances");
  impl_->A = check_ptr(SUNDenseMatrix(n, n, impl_->ctx), "SUNDenseMatrix");
  impl_->LS = check_ptr(SUNLinSol_Dense(impl_->y, impl_->A, impl_->ctx), "SUNLinSol_Dense");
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
  const double* p = N_VGetArrayPointer(impl_->y);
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
  return s;
}

}  // namespace kytoon::sim
