// Tests the aerodynamic coefficient functions (models/aero_coefficients.h): the report's
// LRC curve fits (FCD, FCL, FCMR and the lateral FUNCTIONs), polynomial and sine forms,
// makima/pchip tables with end-tangent extrapolation, and the rejection of invalid tables.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/aero_coefficients.h"

namespace kytoon::models {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Central difference of a coefficient's value. The step 1e-6 rad balances the truncation
// h^2 |f'''| / 6 (< 2e-10 for every function below: |f'''| < 1e3 per rad^3 on the angles
// used) against the rounding eps |f| / h (~2e-10 for |f| ~ 1); the derivative is therefore
// checked to sqrt(eps) ~ 1.5e-8 of max(1, |f'|), which leaves a margin of ~50 over both
// and is far below any wrong derivative (an error of one coefficient term is O(1e-3) or
// more).
constexpr double kFdStep = 1e-6;
const double kFdTolerance = std::sqrt(kEps);

double central_difference(const Coefficient& c, double alpha, double h = kFdStep) {
  return (c(alpha + h).value - c(alpha - h).value) / (2 * h);
}

void expect_derivative_is_the_slope(const Coefficient& c, double alpha, double h = kFdStep) {
  const CoefficientValue v = c(alpha);
  EXPECT_NEAR(v.d_alpha, central_difference(c, alpha, h),
              kFdTolerance * std::max(1.0, std::abs(v.d_alpha)))
      << "alpha = " << alpha;
}

// The listing's FUNCTIONs, typed from the report (value, derivative), alpha in rad.
CoefficientValue fortran_fcd(double a) {
  const double x = a - .023, x5 = std::pow(x, 5);
  return {.0487 + 186.2 * x * x5, 1117.2 * x5};
}
CoefficientValue fortran_fcl(double a) {
  const double x = a - .023, x2 = x * x;
  return {x * (.82 - x2 * (5.023 - 111.4 * x2)), .82 - x2 * (15.069 - 557.0 * x2)};
}
CoefficientValue fortran_fcmr(double a) { return {-.0106 + .1435 * a, .1435}; }

const std::vector<double>& sample_angles() {
  static const std::vector<double> a = {-0.3, -0.17, -0.05, 0.0, 0.023, 0.08, 0.1530, 0.21, 0.3};
  return a;
}

TEST(AeroCoefficients, LrcReferenceIsTheReportsCurveFits) {
  const AeroModel m = AeroModel::lrc_reference();
  // Horner in kytoon against the listing's nested form: the same polynomial evaluated in a
  // different order agrees to a few ulp of the largest term (|terms| <= 1 here): 1e-14.
  constexpr double kOrder = 1e-14;
  for (double a : sample_angles()) {
    SCOPED_TRACE(fmt::format("alpha = {} rad", a));
    const auto cd = m.CD(a), cl = m.CL(a), cmr = m.CMR(a);
    EXPECT_NEAR(cd.value, fortran_fcd(a).value, kOrder);
    EXPECT_NEAR(cd.d_alpha, fortran_fcd(a).d_alpha, kOrder);
    EXPECT_NEAR(cl.value, fortran_fcl(a).value, kOrder);
    EXPECT_NEAR(cl.d_alpha, fortran_fcl(a).d_alpha, kOrder);
    EXPECT_NEAR(cmr.value, fortran_fcmr(a).value, kOrder);
    EXPECT_NEAR(cmr.d_alpha, fortran_fcmr(a).d_alpha, kOrder);
    for (const Coefficient* c : {&m.CD, &m.CL, &m.CMR}) expect_derivative_is_the_slope(*c, a);
  }
  // Spot values computed by hand from the fits: C_D(0.023) = 0.0487, C_L(0.023) = 0,
  // C_L,alpha(0.023) = 0.82, C_m,R(0) = -0.0106 (exact in the polynomial's own variable,
  // so a few ulp).
  EXPECT_NEAR(m.CD(0.023).value, 0.0487, 4 * kEps);
  EXPECT_EQ(m.CD(0.023).d_alpha, 0.0);
  EXPECT_EQ(m.CL(0.023).value, 0.0);
  EXPECT_NEAR(m.CL(0.023).d_alpha, 0.82, 4 * kEps);
  EXPECT_EQ(m.CMR(0.0).value, -0.0106);
}

TEST(AeroCoefficients, LrcReferenceLateralFunctionsAreTheListings) {
  AeroModel m = AeroModel::lrc_reference();
  struct Expected {
    const char* name;
    std::function<double(double)> f;
  };
  // FCLB ... FCYR of the lateral listing.
  const std::vector<Expected> expected = {
      {"CLB", [](double a) { return -.1435 * std::sin(a); }},
      {"CLBD", [](double) { return 0.0; }},
      {"CLP", [](double) { return -.0237; }},
      {"CLR", [](double a) { return -.178 * std::sin(a); }},
      {"CNB", [](double) { return -.1435; }},
      {"CNBD", [](double) { return .026; }},
      {"CNP", [](double a) { return -.0641 * std::sin(2. * a); }},
      {"CNR", [](double) { return -.189; }},
      {"CYB", [](double) { return -.82; }},
      {"CYBD", [](double) { return -.089; }},
      {"CYP", [](double a) { return .494 * std::sin(a); }},
      {"CYR", [](double) { return .685; }},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.name);
    const Coefficient* c = m.find(e.name);
    ASSERT_NE(c, nullptr);
    for (double a : sample_angles()) {
      // Same expression, same operations: equal to an ulp of the O(0.1-1) values.
      EXPECT_NEAR((*c)(a).value, e.f(a), 4 * kEps) << "alpha = " << a;
      expect_derivative_is_the_slope(*c, a);
    }
  }
  EXPECT_EQ(m.find("CD"), &m.CD);
  EXPECT_EQ(m.find("CYR"), &m.CYR);
  EXPECT_EQ(m.find("FCD"), nullptr);
  EXPECT_EQ(AeroModel::names().size(), 15u);
  for (auto name : AeroModel::names()) EXPECT_NE(m.find(name), nullptr) << name;
}

TEST(AeroCoefficients, PolynomialDerivativeIsExact) {
  // 1 - 2x + 3x^2 + 4x^3 in x = alpha - 0.5. At alpha = 0.75 (x = 0.25, dyadic) every
  // operation is exact: value 0.75, derivative -2 + 6x + 12x^2 = 0.25.
  const Coefficient c = Coefficient::polynomial(0.5, {1.0, -2.0, 3.0, 4.0});
  EXPECT_EQ(c(0.75).value, 0.75);
  EXPECT_EQ(c(0.75).d_alpha, 0.25);
  EXPECT_EQ(c(0.5).value, 1.0);
  EXPECT_EQ(c(0.5).d_alpha, -2.0);
  // Elsewhere the derivative is the analytic one to rounding (terms <= ~10: 1e-13).
  for (double a : {-0.31, 0.1, 0.37, 1.9}) {
    const double x = a - 0.5;
    EXPECT_NEAR(c(a).d_alpha, -2.0 + 6.0 * x + 12.0 * x * x, 1e-13) << a;
    EXPECT_NEAR(c(a).value, 1.0 - 2.0 * x + 3.0 * x * x + 4.0 * x * x * x, 1e-13) << a;
    expect_derivative_is_the_slope(c, a);
  }
  // No coefficients is the zero polynomial; a constant has zero slope.
  EXPECT_EQ(Coefficient::polynomial(0.0, {})(0.3).value, 0.0);
  EXPECT_EQ(Coefficient::polynomial(0.0, {})(0.3).d_alpha, 0.0);
  EXPECT_EQ(Coefficient::polynomial(1.0, {2.5})(0.3).d_alpha, 0.0);
  EXPECT_TRUE(c.in_range(100.0));  // only tables have a range
}

TEST(AeroCoefficients, SineHasItsDerivative) {
  const Coefficient c = Coefficient::sine(0.1, -0.0641, 2.0);
  for (double a : sample_angles()) {
    EXPECT_NEAR(c(a).value, 0.1 - 0.0641 * std::sin(2.0 * a), 4 * kEps);  // same expression
    EXPECT_NEAR(c(a).d_alpha, -0.0641 * 2.0 * std::cos(2.0 * a), 4 * kEps);
    expect_derivative_is_the_slope(c, a);
  }
}

// A non-monotone table with unequal spacing (a C_L-like curve with a stall).
const std::vector<double> kAlpha = {-0.2, -0.1, 0.0, 0.05, 0.15, 0.3};
const std::vector<double> kValues = {-0.15, -0.08, 0.0, 0.06, 0.09, 0.04};

class TableTest : public ::testing::TestWithParam<Interpolant> {};

TEST_P(TableTest, PassesThroughItsPoints) {
  const Coefficient c = Coefficient::table(kAlpha, kValues, GetParam());
  // Hermite interpolants reproduce their nodes; boost evaluates the cubic at t = 0 or at the
  // right end, which rounds by at most an ulp of the O(0.1) values.
  for (std::size_t i = 0; i < kAlpha.size(); ++i)
    EXPECT_NEAR(c(kAlpha[i]).value, kValues[i], 4 * kEps) << i;
}

TEST_P(TableTest, DerivativeIsThatOfTheInterpolant) {
  const Coefficient c = Coefficient::table(kAlpha, kValues, GetParam());
  // Inside each interval the interpolant is a cubic: |f'''| <= ~6 |dy| / h^3 ~ 1e3 for the
  // 0.05 rad intervals here, so the step-1e-6 central difference meets the sqrt(eps)
  // tolerance of expect_derivative_is_the_slope (see kFdStep). Points avoid the knots,
  // where the second derivative jumps.
  for (std::size_t i = 0; i + 1 < kAlpha.size(); ++i)
    for (double t : {0.13, 0.5, 0.81}) {
      const double a = kAlpha[i] + t * (kAlpha[i + 1] - kAlpha[i]);
      expect_derivative_is_the_slope(c, a);
      EXPECT_TRUE(c.in_range(a));
    }
}

TEST_P(TableTest, ExtrapolatesAlongTheEndTangents) {
  const Coefficient c = Coefficient::table(kAlpha, kValues, GetParam());
  const double lo = kAlpha.front(), hi = kAlpha.back();
  EXPECT_TRUE(c.in_range(lo));
  EXPECT_TRUE(c.in_range(hi));
  EXPECT_FALSE(c.in_range(std::nextafter(lo, -1.0)));
  EXPECT_FALSE(c.in_range(std::nextafter(hi, 1.0)));
  EXPECT_FALSE(c.in_range(-1.0));
  EXPECT_FALSE(c.in_range(1.0));
  for (double end : {lo, hi}) {
    SCOPED_TRACE(fmt::format("end alpha = {}", end));
    const double outward = end == lo ? -1.0 : 1.0;
    const CoefficientValue at = c(end);
    // Continuity at the end: 1e-9 rad either side moves the value by ~|f'| 1e-9 and the
    // slope by ~|f''| 1e-9 (|f''| < 1e2 here): 1e-7 bounds both.
    const double d = 1e-9;
    const CoefficientValue in = c(end - outward * d), out = c(end + outward * d);
    EXPECT_NEAR(in.value, out.value, 1e-7);
    EXPECT_NEAR(in.d_alpha, out.d_alpha, 1e-7);
    // Outside, the continuation is the straight end tangent: slope constant and equal to
    // the interpolant's end slope, value linear (exactly so, to rounding of O(0.1) terms).
    for (double dist : {0.01, 0.1, 0.5}) {
      const CoefficientValue v = c(end + outward * dist);
      EXPECT_EQ(v.d_alpha, at.d_alpha) << dist;
      EXPECT_NEAR(v.value, at.value + at.d_alpha * outward * dist, 1e-15) << dist;
      expect_derivative_is_the_slope(c, end + outward * dist);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolants, TableTest,
                         ::testing::Values(Interpolant::makima, Interpolant::pchip),
                         [](const auto& test_param) {
                           return std::string(
                               test_param.param == Interpolant::pchip ? "pchip" : "makima");
                         });

TEST(AeroCoefficients, PchipKeepsMonotoneDataMonotone) {
  // The property pchip exists for: monotone data, monotone interpolant (no overshoot).
  const std::vector<double> a = {0.0, 0.1, 0.12, 0.3, 0.35};
  const std::vector<double> v = {0.0, 0.01, 0.5, 0.51, 1.0};
  const Coefficient c = Coefficient::table(a, v, Interpolant::pchip);
  double previous = c(0.0).value;
  for (int i = 1; i <= 3500; ++i) {
    const double x = 0.35 * i / 3500.0;
    const CoefficientValue cv = c(x);
    EXPECT_GE(cv.value, previous - 4 * kEps) << x;  // rounding only
    EXPECT_GE(cv.d_alpha, -1e-12) << x;
    previous = cv.value;
  }
}

TEST(AeroCoefficients, InvalidTablesAreRejected) {
  for (Interpolant k : {Interpolant::makima, Interpolant::pchip}) {
    // Fewer than 4 points.
    EXPECT_THROW(Coefficient::table({0.0, 0.1, 0.2}, {1.0, 2.0, 3.0}, k), std::invalid_argument);
    EXPECT_THROW(Coefficient::table({}, {}, k), std::invalid_argument);
    // Angles not strictly increasing: a repeat, and a decrease.
    EXPECT_THROW(Coefficient::table({0.0, 0.1, 0.1, 0.2}, {1.0, 2.0, 3.0, 4.0}, k),
                 std::invalid_argument);
    EXPECT_THROW(Coefficient::table({0.0, 0.2, 0.1, 0.3}, {1.0, 2.0, 3.0, 4.0}, k),
                 std::invalid_argument);
    EXPECT_THROW(Coefficient::table({0.3, 0.2, 0.1, 0.0}, {1.0, 2.0, 3.0, 4.0}, k),
                 std::invalid_argument);
    // Sizes that differ.
    EXPECT_THROW(Coefficient::table({0.0, 0.1, 0.2, 0.3}, {1.0, 2.0, 3.0}, k),
                 std::invalid_argument);
    EXPECT_THROW(Coefficient::table({0.0, 0.1, 0.2, 0.3}, {1.0, 2.0, 3.0, 4.0, 5.0}, k),
                 std::invalid_argument);
    // The smallest valid table is accepted.
    EXPECT_NO_THROW(Coefficient::table({0.0, 0.1, 0.2, 0.3}, {1.0, 2.0, 3.0, 4.0}, k));
  }
}

}  // namespace
}  // namespace kytoon::models
