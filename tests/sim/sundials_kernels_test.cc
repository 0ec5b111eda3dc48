// Tests the compiled kernels of the integrator's SUNDIALS objects (sim/sundials_kernels.h)
// against SUNDIALS' own: the band LU's factors, pivots and solutions, the band matrix's
// operations, the linear solver through SUNDIALS' interface, and every vector operation
// installed, all to the last bit (the same arithmetic in the same order), plus the
// backward error of the band solve.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_band.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "sim/sundials_kernels.h"

namespace kytoon::sim::sundials {
namespace {

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

// A band matrix shaped like the dynamic tether's Newton matrix: blocks of 6 coupled to their
// neighbours along a chain, then a dense border of 13 coupled to the last block, with random
// entries (so that partial pivoting swaps rows) and zeros inside the band.
struct Structured {
  sunindextype n = 0, mu = 0, ml = 0;
  Eigen::MatrixXd A;
};

Structured chain_with_border(int blocks, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Structured s;
  const int chain = 6 * blocks;
  s.n = chain + 13;
  s.A = Eigen::MatrixXd::Zero(s.n, s.n);
  for (int b = 0; b < blocks; ++b)
    for (int nb = std::max(0, b - 1); nb <= std::min(blocks - 1, b + 1); ++nb)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) s.A(6 * b + i, 6 * nb + j) = u(rng);
  for (int i = chain - 6; i < s.n; ++i)
    for (int j = chain - 6; j < s.n; ++j)
      if (i >= chain || j >= chain) s.A(i, j) = u(rng);
  for (Eigen::Index j = 0; j < s.n; ++j)
    for (Eigen::Index i = 0; i < s.n; ++i)
      if (s.A(i, j) != 0.0) {
        s.mu = std::max<sunindextype>(s.mu, j - i);
        s.ml = std::max<sunindextype>(s.ml, i - j);
      }
  return s;
}

SUNMatrix band_of(const Structured& s, SUNContext ctx, bool ours) {
  SUNMatrix M = ours ? band_matrix(s.n, s.mu, s.ml, ctx) : SUNBandMatrix(s.n, s.mu, s.ml, ctx);
  SUNMatZero(M);
  for (sunindextype j = 0; j < s.n; ++j)
    for (sunindextype i = std::max<sunindextype>(0, j - s.mu); i <= std::min(s.n - 1, j + s.ml);
         ++i)
      SM_ELEMENT_B(M, i, j) = s.A(i, j);
  return M;
}

void expect_same_data(SUNMatrix a, SUNMatrix b) {
  ASSERT_EQ(SM_LDATA_B(a), SM_LDATA_B(b));
  for (sunindextype k = 0; k < SM_LDATA_B(a); ++k)
    ASSERT_EQ(SM_DATA_B(a)[k], SM_DATA_B(b)[k]) << "storage index " << k;
}

TEST(SundialsKernels, BandLuGivesSundialsFactorsAndSolutions) {
  Context c;
  std::mt19937 rng(7);
  for (const int blocks : {1, 3, 19}) {
    const Structured s = chain_with_border(blocks, rng);
    SUNMatrix ref = band_of(s, c.ctx, false), mine = band_of(s, c.ctx, true);
    const sunindextype smu = SM_SUBAND_B(ref);
    std::vector<sunindextype> p_ref(static_cast<std::size_t>(s.n)), p_mine(p_ref.size());
    BandExtents extents;
    ASSERT_EQ(SUNDlsMat_bandGBTRF(SM_COLS_B(ref), s.n, s.mu, s.ml, smu, p_ref.data()), 0);
    ASSERT_EQ(band_factor(SM_COLS_B(mine), s.n, s.mu, s.ml, smu, p_mine.data(), &extents), 0);
    EXPECT_EQ(p_ref, p_mine);
    expect_same_data(ref, mine);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd b(s.n);
    for (Eigen::Index i = 0; i < s.n; ++i) b(i) = u(rng);
    Eigen::VectorXd x_ref = b, x_mine = b, x_full = b;
    SUNDlsMat_bandGBTRS(SM_COLS_B(ref), s.n, smu, s.ml, p_ref.data(), x_ref.data());
    band_solve(SM_COLS_B(mine), s.n, smu, s.ml, p_mine.data(), x_mine.data(), &extents);
    band_solve(SM_COLS_B(mine), s.n, smu, s.ml, p_mine.data(), x_full.data());
    for (Eigen::Index i = 0; i < s.n; ++i) {
      EXPECT_EQ(x_mine(i), x_ref(i)) << "blocks " << blocks << ", x " << i;
      EXPECT_EQ(x_full(i), x_ref(i)) << "blocks " << blocks << ", x " << i;
    }
    // LU with partial pivoting is backward stable: the residual is a few rounding units of
    // |A| |x| (n <= 127 here, growth modest for random entries): 1e-12 relative.
    EXPECT_LT((s.A * x_mine - b).norm(), 1e-12 * s.A.norm() * x_mine.norm()) << "blocks " << blocks;
    SUNMatDestroy(ref);
    SUNMatDestroy(mine);
  }
}

TEST(SundialsKernels, ZeroPivotIsReportedAsSundialsDoes) {
  Context c;
  std::mt19937 rng(3);
  Structured s = chain_with_border(2, rng);
  s.A.col(4).setZero();  // column 4 is zero on and below the diagonal from the start
  SUNMatrix ref = band_of(s, c.ctx, false), mine = band_of(s, c.ctx, true);
  std::vector<sunindextype> p(static_cast<std::size_t>(s.n));
  const sunindextype expected =
      SUNDlsMat_bandGBTRF(SM_COLS_B(ref), s.n, s.mu, s.ml, SM_SUBAND_B(ref), p.data());
  EXPECT_GT(expected, 0);
  EXPECT_EQ(band_factor(SM_COLS_B(mine), s.n, s.mu, s.ml, SM_SUBAND_B(mine), p.data()), expected);
  SUNMatDestroy(ref);
  SUNMatDestroy(mine);
}

TEST(SundialsKernels, BandMatrixOperationsAndSolverMatchSundials) {
  Context c;
  std::mt19937 rng(11);
  const Structured s = chain_with_border(5, rng);
  SUNMatrix ref = band_of(s, c.ctx, false), mine = band_of(s, c.ctx, true);
  // CVODE's sequence: save the Jacobian (clone, copy), form I - gamma J, factor, solve.
  SUNMatrix ref_saved = SUNMatClone(ref), mine_saved = SUNMatClone(mine);
  EXPECT_EQ(mine_saved->ops->copy, mine->ops->copy);  // the kernels travel with clones
  ASSERT_EQ(SUNMatCopy(ref, ref_saved), 0);
  ASSERT_EQ(SUNMatCopy(mine, mine_saved), 0);
  expect_same_data(ref_saved, mine_saved);
  ASSERT_EQ(SUNMatScaleAddI(-0.37, ref), 0);
  ASSERT_EQ(SUNMatScaleAddI(-0.37, mine), 0);
  expect_same_data(ref, mine);
  N_Vector b = N_VNew_Serial(s.n, c.ctx), x_ref = N_VClone(b), x_mine = N_VClone(b);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (sunindextype i = 0; i < s.n; ++i) NV_Ith_S(b, i) = u(rng);
  SUNLinearSolver ls_ref = SUNLinSol_Band(b, ref, c.ctx), ls_mine = band_solver(mine, c.ctx);
  ASSERT_NE(ls_mine, nullptr);
  EXPECT_EQ(SUNLinSolGetType(ls_mine), SUNLINEARSOLVER_DIRECT);
  ASSERT_EQ(SUNLinSolInitialize(ls_ref), 0);
  ASSERT_EQ(SUNLinSolInitialize(ls_mine), 0);
  ASSERT_EQ(SUNLinSolSetup(ls_ref, ref), 0);
  ASSERT_EQ(SUNLinSolSetup(ls_mine, mine), 0);
  expect_same_data(ref, mine);
  ASSERT_EQ(SUNLinSolSolve(ls_ref, ref, x_ref, b, 0.0), 0);
  ASSERT_EQ(SUNLinSolSolve(ls_mine, mine, x_mine, b, 0.0), 0);
  for (sunindextype i = 0; i < s.n; ++i) EXPECT_EQ(NV_Ith_S(x_mine, i), NV_Ith_S(x_ref, i));
  // A singular matrix: the recoverable failure CVODE answers with a smaller step.
  ASSERT_EQ(SUNMatZero(mine), 0);
  EXPECT_EQ(SUNLinSolSetup(ls_mine, mine), SUNLS_LUFACT_FAIL);
  EXPECT_GT(SUNLinSolLastFlag(ls_mine), 0);
  SUNLinSolFree(ls_ref);
  SUNLinSolFree(ls_mine);
  for (N_Vector v : {b, x_ref, x_mine}) N_VDestroy(v);
  for (SUNMatrix m : {ref, mine, ref_saved, mine_saved}) SUNMatDestroy(m);
}

// Vectors with SUNDIALS' serial operations (fused operations off, as CVODE gets them) and
// the same with the kernels, filled alike.
struct VectorPair {
  static constexpr sunindextype n = 37;
  N_Vector plain, fast;
  VectorPair(SUNContext ctx, std::mt19937& rng, double lo = -2.0, double hi = 2.0)
      : plain(N_VNew_Serial(n, ctx)), fast(N_VNew_Serial(n, ctx)) {
    install_vector_kernels(fast);
    std::uniform_real_distribution<double> u(lo, hi);
    for (sunindextype i = 0; i < n; ++i) NV_Ith_S(plain, i) = NV_Ith_S(fast, i) = u(rng);
  }
  ~VectorPair() {
    N_VDestroy(plain);
    N_VDestroy(fast);
  }
  void expect_equal(const char* what) const {
    for (sunindextype i = 0; i < n; ++i)
      ASSERT_EQ(NV_Ith_S(fast, i), NV_Ith_S(plain, i)) << what << ", element " << i;
  }
};

TEST(SundialsKernels, VectorOperationsGiveTheSerialVectorsResults) {
  Context c;
  std::mt19937 rng(5);
  VectorPair x(c.ctx, rng), y(c.ctx, rng), z(c.ctx, rng), w(c.ctx, rng, 0.1, 3.0);
  const std::vector<std::pair<double, double>> coefficients = {
      {1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {2.5, 2.5}, {2.5, -2.5},
      {0.3, 1.0}, {1.0, 0.7}, {-1.0, 0.4}, {0.3, -1.0}, {0.3, 0.7}, {0.0, 0.7}};
  for (const auto& [a, b] : coefficients) {
    N_VLinearSum(a, x.plain, b, y.plain, z.plain);
    N_VLinearSum(a, x.fast, b, y.fast, z.fast);
    z.expect_equal("z = a x + b y");
    N_VLinearSum(a, x.plain, b, z.plain, z.plain);
    N_VLinearSum(a, x.fast, b, z.fast, z.fast);
    z.expect_equal("z = a x + b z");
    N_VLinearSum(a, z.plain, b, y.plain, z.plain);
    N_VLinearSum(a, z.fast, b, y.fast, z.fast);
    z.expect_equal("z = a z + b y");
  }
  for (const double s : {1.0, -1.0, 0.3}) {
    N_VScale(s, x.plain, z.plain);
    N_VScale(s, x.fast, z.fast);
    z.expect_equal("scale");
    N_VScale(s, z.plain, z.plain);
    N_VScale(s, z.fast, z.fast);
    z.expect_equal("scale in place");
  }
  N_VProd(x.plain, y.plain, z.plain);
  N_VProd(x.fast, y.fast, z.fast);
  z.expect_equal("product");
  N_VDiv(x.plain, w.plain, z.plain);
  N_VDiv(x.fast, w.fast, z.fast);
  z.expect_equal("quotient");
  N_VAbs(x.plain, z.plain);
  N_VAbs(x.fast, z.fast);
  z.expect_equal("abs");
  N_VInv(w.plain, z.plain);
  N_VInv(w.fast, z.fast);
  z.expect_equal("inverse");
  N_VAddConst(x.plain, 0.25, z.plain);
  N_VAddConst(x.fast, 0.25, z.fast);
  z.expect_equal("add constant");
  N_VCompare(1.0, x.plain, z.plain);
  N_VCompare(1.0, x.fast, z.fast);
  z.expect_equal("compare");
  N_VConst(0.125, z.plain);
  N_VConst(0.125, z.fast);
  z.expect_equal("constant");
  EXPECT_EQ(N_VMaxNorm(x.fast), N_VMaxNorm(x.plain));
  EXPECT_EQ(N_VMin(x.fast), N_VMin(x.plain));
  EXPECT_EQ(N_VWrmsNorm(x.fast, w.fast), N_VWrmsNorm(x.plain, w.plain));
  EXPECT_EQ(N_VWSqrSumLocal(x.fast, w.fast), N_VWSqrSumLocal(x.plain, w.plain));
  // The fused operations against what SUNDIALS does without them (CVODE's prediction,
  // corrections and interpolation): term by term through scale and linear sums.
  std::vector<double> coeffs = {1.0, -0.5, 0.75, 1.25};
  for (int nvec = 1; nvec <= 4; ++nvec) {
    N_Vector plain[4] = {z.plain, x.plain, y.plain, w.plain};
    N_Vector fast[4] = {z.fast, x.fast, y.fast, w.fast};
    N_VLinearCombination(nvec, coeffs.data(), plain, z.plain);  // z = z + ... (in place)
    N_VLinearCombination(nvec, coeffs.data(), fast, z.fast);
    z.expect_equal("linear combination in place");
    plain[0] = x.plain;
    fast[0] = x.fast;
    coeffs[0] = 0.6;
    N_VLinearCombination(nvec, coeffs.data(), plain, z.plain);
    N_VLinearCombination(nvec, coeffs.data(), fast, z.fast);
    z.expect_equal("linear combination");
    coeffs[0] = 1.0;
  }
  {  // z among the later terms: z is overwritten by the first term before it is read
    N_Vector plain[3] = {x.plain, z.plain, y.plain}, fast[3] = {x.fast, z.fast, y.fast};
    N_VLinearCombination(3, coeffs.data(), plain, z.plain);
    N_VLinearCombination(3, coeffs.data(), fast, z.fast);
    z.expect_equal("linear combination with z a later term");
  }
  double a[2] = {0.7, -1.0};
  N_Vector Yp[2] = {y.plain, w.plain}, Zp[2] = {z.plain, w.plain};
  N_Vector Yf[2] = {y.fast, w.fast}, Zf[2] = {z.fast, w.fast};
  N_VScaleAddMulti(2, a, x.plain, Yp, Zp);
  N_VScaleAddMulti(2, a, x.fast, Yf, Zf);
  z.expect_equal("scale-add multi");
  w.expect_equal("scale-add multi in place");
  // CVODE's own vectors are clones of the one it is given: they carry the kernels.
  N_Vector clone = N_VClone(x.fast);
  EXPECT_EQ(clone->ops->nvlinearsum, x.fast->ops->nvlinearsum);
  EXPECT_EQ(clone->ops->nvwrmsnorm, x.fast->ops->nvwrmsnorm);
  N_VDestroy(clone);
}

}  // namespace
}  // namespace kytoon::sim::sundials
