// Tests the options and invariants of the longitudinal and lateral models.
#include <gtest/gtest.h>

#include <cmath>

#include "linear/sweep.h"

namespace kytoon::linear {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

models::Equilibrium equilibrium(double V) {
  Diagnostics d;
  return models::solve_equilibrium(kParams, kAero, V, d);
}

TEST(AxisModel, CmAlphadotOptionHalvesTheAccelerationTermOfEquation3) {
  const auto eq = equilibrium(20.0);
  const auto listing = longitudinal_model(kParams, kAero, eq, {CmAlphadotFactor::listing});
  const auto equation = longitudinal_model(kParams, kAero, eq, {CmAlphadotFactor::equation});
  // -rho S cbar^2 Cmad / (2 Iy) against / (4 Iy): exactly a factor 2 (power of two).
  EXPECT_EQ(listing.system.A(2, 1), 2.0 * equation.system.A(2, 1));
  EXPECT_NE(listing.system.A(2, 1), 0.0);
  EXPECT_TRUE((listing.system.B - equation.system.B).isZero(0.0));
  EXPECT_TRUE((listing.system.C - equation.system.C).isZero(0.0));
  // Only that term differs, and it moves the roots (the tables need the listing's 2).
  const auto r1 = solve_quadratic_eigen(listing.system).roots;
  const auto r2 = solve_quadratic_eigen(equation.system).roots;
  double moved = 0.0;
  for (int i = 0; i < 6; ++i) moved = std::max(moved, std::abs(r1[i] - r2[i]) / std::abs(r1[i]));
  EXPECT_GT(moved, 1e-3);
}

TEST(AxisModel, LateralInertiaCouplingIsTheProductOfInertia) {
  const auto eq = equilibrium(15.0);
  const auto m = lateral_model(kParams, kAero, eq, {});
  const double sa = eq.trim.sin_alpha, ca = eq.trim.cos_alpha;
  const double Ix = kParams.XXOI * ca * ca + kParams.ZZOI * sa * sa;
  const double Iz = kParams.ZZOI * ca * ca + kParams.XXOI * sa * sa;
  const double Ixz = (kParams.XXOI - kParams.ZZOI) * sa * ca;
  // A(2,3) = -Ixz/Ix and A(3,2) = -Ixz/Iz (eqs. 20, 21), to rounding.
  EXPECT_NEAR(m.system.A(1, 2), -Ixz / Ix, 1e-15 * std::abs(Ixz / Ix));
  EXPECT_NEAR(m.system.A(2, 1), -Ixz / Iz, 1e-15 * std::abs(Ixz / Iz));
  // The tether springs about the c.m. are k_yy times the attachment arms (eqs. 22).
  const double kyy = m.springs[0], hk1 = eq.trim.hk1, hk2 = eq.trim.hk2;
  EXPECT_DOUBLE_EQ(m.springs[1], -hk2 * kyy);
  EXPECT_DOUBLE_EQ(m.springs[3], hk2 * hk2 * kyy);
  EXPECT_DOUBLE_EQ(m.springs[5], hk1 * hk1 * kyy);
}

TEST(AxisModel, RatiokyScalesTheLateralSpring) {
  auto p = kParams;
  p.RATIOKY = 2.5;
  const auto eq = equilibrium(10.0);
  EXPECT_DOUBLE_EQ(lateral_model(p, kAero, eq, {}).springs[0],
                   2.5 * lateral_model(kParams, kAero, eq, {}).springs[0]);
}

// Wind-axis data: the drag along the whole relative wind puts -C_D beta into the body side
// force, so the wind-axis model is the stability-axis model of C_Ybeta - C_D. Without the
// c.m. increments (CDINS = DELCD = 0) all of the drag acts at the reference point and that
// is exact: C_Ybeta = -0.82 and C_D = 0.0487 + 186.2 (alpha - 0.023)^6 give the curve
// -0.8687 - 186.2 (alpha - 0.023)^6. Tolerance: rounding of the transfers (entries ~1-100).
TEST(AxisModel, WindAxisDataIsTheStabilityAxisModelOfCYbetaMinusCD) {
  auto p = kParams;
  p.CDINS = 0.0;
  p.DELCD = 0.0;
  auto stability_data = kAero;
  stability_data.CYB = models::Coefficient::polynomial(0.023, {-0.82 - 0.0487, 0, 0, 0, 0, 0, -186.2});
  for (double V : {10.0, 30.0}) {
    Diagnostics d;
    const auto eq = models::solve_equilibrium(p, kAero, V, d);
    LinearOptions wind;
    wind.aero_axes = AeroAxes::wind;
    const auto w = lateral_model(p, kAero, eq, wind);
    const auto s = lateral_model(p, stability_data, eq, {});
    EXPECT_LT((w.system.B - s.system.B).norm(), 1e-12 * s.system.B.norm()) << V;
    EXPECT_LT((w.system.C - s.system.C).norm(), 1e-12 * s.system.C.norm()) << V;
    EXPECT_TRUE((w.system.A - s.system.A).isZero(0.0)) << V;
    // The longitudinal model does not depend on the axes of the side force.
    const auto lw = longitudinal_model(p, kAero, eq, wind);
    const auto ls = longitudinal_model(p, kAero, eq, {});
    EXPECT_TRUE((lw.system.B - ls.system.B).isZero(0.0) && (lw.system.C - ls.system.C).isZero(0.0));
  }
  // With the instrument package's CDINS (at the c.m.: force only) the wind-axis lat-1 of the
  // reference balloon is the nonlinear wind-axis model's (tests/sim/linearization_test.cc):
  // -0.77169 at 10 m/s against the report's -0.68131 (13 %). Bound: the printed digits.
  LinearOptions wind;
  wind.aero_axes = AeroAxes::wind;
  const auto eq = equilibrium(10.0);
  const auto roots_w = solve_quadratic_eigen(lateral_model(kParams, kAero, eq, wind).system).roots;
  const auto roots_s = solve_quadratic_eigen(lateral_model(kParams, kAero, eq, {}).system).roots;
  const auto has = [](const auto& roots, double re) {
    for (const auto& r : roots)
      if (std::abs(r.imag()) < 1e-9 && std::abs(r.real() - re) < 5e-6) return true;
    return false;
  };
  EXPECT_TRUE(has(roots_w, -0.77169));
  EXPECT_TRUE(has(roots_s, -0.68131));
}

// The pitch rate's drag at the reference point (the one group eq. 10a leaves out): long-1
// of the reference balloon at 30 m/s is 0.096284 + 1.392046i with it, as an independent
// implementation of the same terms gives, against the report's 0.105686 + 1.391963i.
// Bound: half a unit of the sixth digit.
TEST(AxisModel, PitchRateDragAtTheReferencePoint) {
  const auto eq = equilibrium(30.0);
  LinearOptions consistent;
  consistent.pitch_rate_drag = PitchRateDrag::reference_point;
  const auto has = [](const LinearOptions& o, const models::Equilibrium& e, Complex z) {
    for (const auto& r : solve_quadratic_eigen(longitudinal_model(kParams, kAero, e, o).system).roots)
      if (std::abs(r - z) < 5e-7) return true;
    return false;
  };
  EXPECT_TRUE(has(consistent, eq, {0.096284, 1.392046}));
  EXPECT_TRUE(has({}, eq, {0.105686, 1.391963}));
}

}  // namespace
}  // namespace kytoon::linear
