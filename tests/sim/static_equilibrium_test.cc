// Tests the simulator's static equilibrium and loads: with Neumark's continuous tether it is
// the report's equilibrium (trim angle, tether conditions of tapes 30 and 32), and the
// loads are balanced there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/equilibrium.h"
#include "sim/lumped_tether.h"
#include "sim/neumark_tether.h"
#include "sim/static_equilibrium.h"

namespace kytoon::sim {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

TEST(BalloonBody, PointsFromTheReportsGeometry) {
  const auto b = BalloonBody::from(kParams);
  // Figure 2: the confluence TLR = 3.44 m forward and TTR = 3.82 m below the reference
  // point, the c.m. CGL = 1.10 m forward and CGH = 0.109 m below it.
  EXPECT_DOUBLE_EQ(b.confluence.x(), 3.44 - 1.10);
  EXPECT_DOUBLE_EQ(b.confluence.z(), 3.82 - 0.109);
  EXPECT_DOUBLE_EQ(b.reference_point.x(), -1.10);
  EXPECT_DOUBLE_EQ(b.structure_cm.x(), 0.66 - 1.10);  // SLR = -0.66 m is 0.66 m forward
}

TEST(BalloonLoads, AngleOfAttackIsThePitchInAHorizontalWind) {
  const auto b = BalloonBody::from(kParams);
  BalloonMotion m;
  m.attitude = balloon_attitude_for(0.1);
  const AirData a = air_data(b, m, 20.0);
  EXPECT_NEAR(a.alpha, 0.1, 1e-15);
  EXPECT_NEAR(a.beta, 0.0, 1e-15);
  EXPECT_NEAR(a.speed, 20.0, 1e-12);
}

TEST(BalloonLoads, PitchMomentIsTheReportsTransferToTheCentreOfMass) {
  // At zero rates the pitching moment about the c.m. from the aerodynamics alone is
  // q S cbar (C_m,R - F C_L + G C_D) with F, G of subroutine TRIM (eqs. 10b).
  auto p = kParams;
  p.WTS = 0.0;
  p.BUOY = 0.0;
  p.CDINS = 0.0;
  const auto b = BalloonBody::from(p);
  const double alpha = 0.12, V = 15.0;
  BalloonMotion m;
  m.attitude = balloon_attitude_for(alpha);
  const Loads l = balloon_loads(p, kAero, b, m, V);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double F = (p.CGL * ca + p.CGH * sa) / p.CBAR, G = (p.CGH * ca - p.CGL * sa) / p.CBAR;
  const double Cm = kAero.CMR(alpha).value - F * kAero.CL(alpha).value + G * kAero.CD(alpha).value;
  const double qSc = 0.5 * p.RHO * V * V * p.S * p.CBAR;
  EXPECT_NEAR(l.moment_B.y(), qSc * Cm, 1e-12 * qSc);
  // Drag along the wind, lift up, in earth axes.
  const Vec3 F_E = m.attitude.toRotationMatrix() * l.force_B;
  const double qS = qSc / p.CBAR;
  EXPECT_NEAR(F_E.x(), qS * kAero.CD(alpha).value, 1e-12 * qS);
  EXPECT_NEAR(-F_E.z(), qS * kAero.CL(alpha).value, 1e-12 * qS);
}

// The report's equilibrium and the simulator's, with Neumark's cable as the tether.
TEST(StaticEquilibrium, WithNeumarksCableItIsTheReportsEquilibrium) {
  for (const double V : {2.0, 10.0, 22.0, 40.0}) {
    Diagnostics d;
    const auto report = models::solve_equilibrium(kParams, kAero, V, d);
    NeumarkPlanarTether tether(report.cable, report.tether.T1, report.tether.gamma1);
    // Start away from the answer, by 5 mm and 0.06 deg: at V = 2 m/s the cable is so taut
    // that 10 cm nearer the winch no flying cable ends (the rest would lie on the ground).
    const Vec3 guess(report.tether.x1 + 0.005, 0.0, -(report.tether.z1 - 0.005));
    const auto eq = solve_static_equilibrium(
        kParams, kAero, V, [&](const Vec3& r) { return tether.force_on_balloon(r); }, guess,
        report.trim.alpha + 0.001);
    // The same equations solved two ways: they agree far below the printed digits (the
    // report's trim stops at a 1e-6 rad step; Newton here converges to 1e-9 of the loads).
    EXPECT_NEAR(eq.pitch, report.trim.alpha, 2e-7) << "V=" << V;
    EXPECT_NEAR(eq.confluence_E.x(), report.tether.x1, 1e-5 * kParams.CLC) << "V=" << V;
    EXPECT_NEAR(altitude(eq.confluence_E), report.tether.z1, 1e-5 * kParams.CLC) << "V=" << V;
    EXPECT_NEAR(tether.last().T1, report.tether.T1, 1e-6 * report.tether.T1) << "V=" << V;
    EXPECT_NEAR(tether.last().gamma1, report.tether.gamma1, 1e-6) << "V=" << V;
    EXPECT_NEAR(tether.last().T0, report.tether.T0, 1e-6 * report.tether.T0) << "V=" << V;
    EXPECT_NEAR(tether.last().gamma0, report.tether.gamma0, 1e-6) << "V=" << V;
  }
}

// With the lumped quasi-static tether the equilibrium approaches the report's as N grows
// (second order: the lumped tether's own error at a given top, docs/tether-convergence.md).
TEST(StaticEquilibrium, WithTheLumpedTetherItConvergesToTheReportsAsNGrows) {
  const double V = 20.0;
  Diagnostics d;
  const auto report = models::solve_equilibrium(kParams, kAero, V, d);
  double previous = 0.0;
  for (const int N : {20, 40, 80}) {
    const LumpedTether tether(TetherParameters::from(kParams, N));
    QuasiStaticSolution last;
    bool have = false;
    const auto eq = solve_static_equilibrium(
        kParams, kAero, V,
        [&](const Vec3& r) {
          last = solve_quasi_static(tether, r, V, have ? &last : nullptr);
          have = true;
          return last.force_on_balloon;
        },
        Vec3(report.tether.x1, 0.0, -report.tether.z1), report.trim.alpha);
    const double errors[] = {
        std::abs(eq.pitch / report.trim.alpha - 1.0),
        std::abs(eq.confluence_E.x() / report.tether.x1 - 1.0),
        std::abs(altitude(eq.confluence_E) / report.tether.z1 - 1.0),
        std::abs(last.T1 / report.tether.T1 - 1.0),
        std::abs(last.gamma1 / report.tether.gamma1 - 1.0),
        std::abs(last.T0 / report.tether.T0 - 1.0),
        std::abs(last.gamma0 / report.tether.gamma0 - 1.0)};
    const double worst = *std::max_element(std::begin(errors), std::end(errors));
    if (previous > 0.0) {
      EXPECT_GT(previous / worst, 3.0) << "N=" << N;  // ~4 per doubling
    }
    if (N == 80) {
      // 80 segments: the lumped tether's discretisation error is then below 1e-4 relative of
      // the continuous cable's equilibrium (it falls about 4 x per doubling, checked above).
      EXPECT_LT(worst, 1e-4);
    }
    previous = worst;
  }
}

}  // namespace
}  // namespace kytoon::sim
