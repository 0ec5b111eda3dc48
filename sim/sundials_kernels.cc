#include "sim/sundials_kernels.h"

#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <vector>

namespace kytoon::sim::sundials {

namespace {

// --- Vector operations (the serial N_Vector's arithmetic, element by element) ---------------

double* data(N_Vector v) { return NV_DATA_S(v); }
sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

// z = a x + b y. a == b and a == -b are summed first, a (x + y) and a (x - y), as the serial
// vector does; every other case, including its special ones for a or b = +-1, is a x + b y
// to the last bit.
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = length(x);
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(double c, N_Vector z) { std::fill(data(z), data(z) + length(z), c); }

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, double b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] + b;
}

double max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

double minimum(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (sunindextype i = 1, n = length(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}

// Sum of (x_i w_i)^2 in index order (the rounding of the serial vector's sum).
double weighted_square_sum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(length(x)));
}

void compare(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

// z = sum c_k X_k, accumulated term by term per element: what N_VLinearCombination does
// without a fused operation (a scale, then one linear sum per further term), in one pass
// when z is none of X_1 .. X_{nvec-1} (it may be X_0), else that way.
int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  if (std::find(X + 1, X + nvec, z) != X + nvec) {
    scale(c[0], X[0], z);
    for (int k = 1; k < nvec; ++k) linear_sum(c[k], X[k], 1.0, z, z);
    return 0;
  }
  double* zd = data(z);
  const sunindextype n = length(z);
  for (sunindextype i = 0; i < n; ++i) {
    double s = c[0] * data(X[0])[i];
    for (int k = 1; k < nvec; ++k) s += c[k] * data(X[k])[i];
    zd[i] = s;
  }
  return 0;
}

// Z_k = a_k x + Y_k.
int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const double* xd = data(x);
  const sunindextype n = length(x);
  for (int k = 0; k < nvec; ++k) {
    const double* yd = data(Y[k]);
    double* zd = data(Z[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

// --- Band matrix operations (SUNDIALS' band storage) -----------------------------------------

void install_matrix_kernels(SUNMatrix A);

int matrix_zero(SUNMatrix A) {
  std::fill(SM_DATA_B(A), SM_DATA_B(A) + SM_LDATA_B(A), 0.0);
  return 0;
}

// B = A: the band of A (mu above, ml below the diagonal) into a zeroed B of the same shape.
int matrix_copy(SUNMatrix A, SUNMatrix B) {
  if (SM_COLUMNS_B(A) != SM_COLUMNS_B(B) || SM_UBAND_B(A) != SM_UBAND_B(B) ||
      SM_LBAND_B(A) != SM_LBAND_B(B) || SM_SUBAND_B(A) != SM_SUBAND_B(B))
    return SUNMatCopy_Band(A, B);  // reshapes B
  matrix_zero(B);
  const sunindextype mu = SM_UBAND_B(A), ml = SM_LBAND_B(A);
  for (sunindextype j = 0, n = SM_COLUMNS_B(A); j < n; ++j) {
    const double* a = SM_COLUMN_B(A, j);
    double* b = SM_COLUMN_B(B, j);
    std::copy(a - mu, a + ml + 1, b - mu);
  }
  return 0;
}

// A = c A + I.
int matrix_scale_add_identity(double c, SUNMatrix A) {
  const sunindextype mu = SM_UBAND_B(A), ml = SM_LBAND_B(A);
  for (sunindextype j = 0, n = SM_COLUMNS_B(A); j < n; ++j) {
    double* a = SM_COLUMN_B(A, j);
    for (sunindextype i = -mu; i <= ml; ++i) a[i] *= c;
    a[0] += 1.0;
  }
  return 0;
}

SUNMatrix matrix_clone(SUNMatrix A) {
  SUNMatrix B = SUNMatClone_Band(A);
  if (B) install_matrix_kernels(B);
  return B;
}

void install_matrix_kernels(SUNMatrix A) {
  A->ops->zero = matrix_zero;
  A->ops->copy = matrix_copy;
  A->ops->scaleaddi = matrix_scale_add_identity;
  A->ops->clone = matrix_clone;
}

// --- The band LU solver ----------------------------------------------------------------------

struct BandSolver {
  std::vector<sunindextype> pivots;
  BandExtents extents;
  sunindextype last_flag = 0;
};

BandSolver& solver_of(SUNLinearSolver S) { return *static_cast<BandSolver*>(S->content); }

SUNLinearSolver_Type solver_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID solver_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int solver_initialize(SUNLinearSolver S) {
  solver_of(S).last_flag = 0;
  return SUNLS_SUCCESS;
}

int solver_setup(SUNLinearSolver S, SUNMatrix A) {
  BandSolver& s = solver_of(S);
  const sunindextype n = SM_COLUMNS_B(A);
  if (static_cast<sunindextype>(s.pivots.size()) != n) s.pivots.resize(static_cast<std::size_t>(n));
  s.last_flag = band_factor(SM_COLS_B(A), n, SM_UBAND_B(A), SM_LBAND_B(A), SM_SUBAND_B(A),
                            s.pivots.data(), &s.extents);
  return s.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int solver_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double) {
  BandSolver& s = solver_of(S);
  std::copy(data(b), data(b) + length(b), data(x));
  band_solve(SM_COLS_B(A), SM_COLUMNS_B(A), SM_SUBAND_B(A), SM_LBAND_B(A), s.pivots.data(),
             data(x), &s.extents);
  s.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype solver_last_flag(SUNLinearSolver S) { return solver_of(S).last_flag; }

int solver_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<BandSolver*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

void install_vector_kernels(N_Vector v) {
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
    throw std::invalid_argument("vector kernels: expected a serial N_Vector");
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvmaxnorm = max_norm;
  ops->nvmin = minimum;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvcompare = compare;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
}

SUNMatrix band_matrix(sunindextype n, sunindextype upper, sunindextype lower, SUNContext ctx) {
  SUNMatrix A = SUNBandMatrix(n, upper, lower, ctx);
  if (A) install_matrix_kernels(A);
  return A;
}

SUNLinearSolver band_solver(SUNMatrix A, SUNContext ctx) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_BAND) return nullptr;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->ops->gettype = solver_type;
  S->ops->getid = solver_id;
  S->ops->initialize = solver_initialize;
  S->ops->setup = solver_setup;
  S->ops->solve = solver_solve;
  S->ops->lastflag = solver_last_flag;
  S->ops->free = solver_free;
  S->content = new (std::nothrow) BandSolver;
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  solver_of(S).pivots.resize(static_cast<std::size_t>(SM_COLUMNS_B(A)));
  return S;
}

sunindextype band_factor(double** cols, sunindextype n, sunindextype mu, sunindextype ml,
                         sunindextype smu, sunindextype* pivots, BandExtents* extents) {
  if (extents) {
    extents->below.assign(static_cast<std::size_t>(n), 0);
    extents->above.assign(static_cast<std::size_t>(n), 0);
  }
  // The fill-in rows above the band start at zero.
  for (sunindextype c = 0; c < n; ++c) std::fill(cols[c], cols[c] + (smu - mu), 0.0);
  for (sunindextype k = 0; k + 1 < n; ++k) {
    double* col_k = cols[k];
    double* diag_k = col_k + smu;
    double* below_k = diag_k + 1;
    const sunindextype last_row = std::min(n - 1, k + ml);
    // The pivot: the largest magnitude on or below the diagonal (the first of equals).
    sunindextype l = k;
    double largest = std::abs(*diag_k);
    for (sunindextype i = k + 1; i <= last_row; ++i)
      if (std::abs(below_k[i - k - 1]) > largest) {
        l = i;
        largest = std::abs(below_k[i - k - 1]);
      }
    pivots[k] = l;
    const sunindextype storage_l = l - k + smu;
    if (col_k[storage_l] == 0.0) return k + 1;
    const bool swap = l != k;
    if (swap) std::swap(col_k[storage_l], *diag_k);
    // The multipliers -a(i,k) / a(k,k) below the diagonal, up to the last nonzero one: the
    // rows below it are left as they are (adding a zero multiple changes nothing).
    const double mult = -1.0 / *diag_k;
    sunindextype rows = last_row - k;
    for (sunindextype i = 0; i < rows; ++i) below_k[i] *= mult;
    while (rows > 0 && below_k[rows - 1] == 0.0) --rows;
    if (extents) extents->below[static_cast<std::size_t>(k)] = rows;
    // Row i -= [a(i,k) / a(k,k)] row k, one column j at a time.
    const sunindextype last_col = std::min(k + smu, n - 1);
    for (sunindextype j = k + 1; j <= last_col; ++j) {
      double* col_j = cols[j];
      const sunindextype at_l = l - j + smu, at_k = k - j + smu;
      const double a_kj = col_j[at_l];
      if (swap) {
        col_j[at_l] = col_j[at_k];
        col_j[at_k] = a_kj;
      }
      if (a_kj != 0.0) {
        double* below = col_j + at_k + 1;
        for (sunindextype i = 0; i < rows; ++i) below[i] += a_kj * below_k[i];
      }
    }
  }
  pivots[n - 1] = n - 1;
  if (cols[n - 1][smu] == 0.0) return n;
  if (extents)  // the first nonzero row of each column of U
    for (sunindextype k = 0; k < n; ++k) {
      const double* diag_k = cols[k] + smu;
      sunindextype first = std::max<sunindextype>(0, k - smu);
      while (first < k && diag_k[first - k] == 0.0) ++first;
      extents->above[static_cast<std::size_t>(k)] = first;
    }
  return 0;
}

void band_solve(double* const* cols, sunindextype n, sunindextype smu, sunindextype ml,
                const sunindextype* pivots, double* b, const BandExtents* extents) {
  // L y = P b.
  for (sunindextype k = 0; k + 1 < n; ++k) {
    const sunindextype l = pivots[k];
    const double mult = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = mult;
    }
    const double* below_k = cols[k] + smu + 1;
    const sunindextype rows = extents ? extents->below[static_cast<std::size_t>(k)]
                                      : std::min(n - 1, k + ml) - k;
    double* b_below = b + k + 1;
    for (sunindextype i = 0; i < rows; ++i) b_below[i] += mult * below_k[i];
  }
  // U x = y.
  for (sunindextype k = n - 1; k >= 0; --k) {
    const double* diag_k = cols[k] + smu;
    const sunindextype first_row = extents ? extents->above[static_cast<std::size_t>(k)]
                                           : std::max<sunindextype>(0, k - smu);
    b[k] /= *diag_k;
    const double mult = -b[k];
    for (sunindextype i = first_row; i < k; ++i) b[i] += mult * diag_k[i - k];
  }
}

}  // namespace kytoon::sim::sundials
