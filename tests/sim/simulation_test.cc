// Tests whole runs of the nonlinear simulator: the static equilibrium is a rest state with
// either tether, a pitch disturbance at V = 20 m/s oscillates at the frequency of the linear
// model's long-1 mode, and bad configurations are input errors.
#include <gtest/gtest.h>

#include <cmath>

#include "linear/sweep.h"
#include "models/errors.h"
#include "sim/simulation.h"

namespace kytoon::sim {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

TEST(Simulation, EquilibriumIsARestStateForBothTethers) {
  for (const auto kind : {TetherKind::quasi_static, TetherKind::dynamic}) {
    SimulationConfig c;
    c.wind_speed = 15.0;
    c.duration = 5.0;
    c.output_interval = 0.5;
    c.tether = kind;
    c.segments = 10;
    const auto r = simulate(kParams, kAero, c);
    for (const auto& s : r.samples) {
      // The equilibrium is solved to 1e-9 of the loads; the run keeps it to the integrator's
      // tolerances (rtol 1e-6): pitch within 1e-4 deg, c.m. within 1 mm.
      EXPECT_NEAR(s.euler_deg.y(), r.trim_pitch * 180.0 / M_PI, 1e-4) << "t=" << s.t;
      EXPECT_LT((s.cm_E - r.equilibrium_cm_E).norm(), 1e-3) << "t=" << s.t;
    }
  }
}

TEST(Simulation, PitchDisturbanceOscillatesAtTheLinearFrequency) {
  // Linear model at 20 m/s: long-1 = -0.0497 + 1.0705i (period 5.87 s), the slowest-decaying
  // mode, which dominates the pitch response after the others have died out.
  const auto sweep = linear::run_sweep(kParams, kAero, {20.0}, {linear::Axis::longitudinal}, {});
  double im = 0.0;
  for (const auto& m : sweep.axes[0].points[0].modes)
    if (std::abs(m.root.imag() - 1.07) < 0.05) im = m.root.imag();
  ASSERT_GT(im, 1.0);
  SimulationConfig c;
  c.wind_speed = 20.0;
  c.duration = 40.0;
  c.output_interval = 0.02;
  c.disturbance.pitch_deg = 0.5;  // small: the linear regime
  const auto r = simulate(kParams, kAero, c);
  // Period from the upward zero crossings of pitch - trim after 10 s (the faster modes
  // have decayed by then: long-3 halves in 0.7 s).
  const double trim = r.trim_pitch * 180.0 / M_PI;
  std::vector<double> crossings;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double a = r.samples[k - 1].euler_deg.y() - trim, b = r.samples[k].euler_deg.y() - trim;
    if (r.samples[k].t > 10.0 && a < 0.0 && b >= 0.0)
      crossings.push_back(r.samples[k - 1].t + (r.samples[k].t - r.samples[k - 1].t) * a / (a - b));
  }
  ASSERT_GE(crossings.size(), 4u);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  // The nonlinear model with the report's options linearizes to the report's equations up
  // to the tether (20 lumped segments against Neumark's continuous cable: springs within
  // 0.14 %, docs/tether-convergence.md) and the finite amplitude: the frequency agrees to
  // 0.5 % (measured 1.0718 against 1.0705 rad/s).
  EXPECT_NEAR(2.0 * M_PI / period, im, 0.005 * im);
}

TEST(Simulation, AutomaticAndDifferenceQuotientJacobiansGiveTheSameMotion) {
  // The Jacobian only steers CVODE's Newton iteration: both give the same trajectory to the
  // integration tolerance (rtol 1e-8 here), for both tethers, with a yaw disturbance so that
  // every coordinate moves.
  for (const auto kind : {TetherKind::quasi_static, TetherKind::dynamic}) {
    SimulationConfig c;
    c.wind_speed = 25.0;
    c.duration = 5.0;
    c.output_interval = 0.5;
    c.tether = kind;
    c.segments = 8;
    c.relative_tolerance = 1e-8;
    c.absolute_tolerance = 1e-10;
    c.disturbance.pitch_deg = 1.0;
    c.disturbance.yaw_deg = 2.0;
    c.jacobian = JacobianKind::automatic;
    const auto ad = simulate(kParams, kAero, c);
    c.jacobian = JacobianKind::difference_quotient;
    const auto dq = simulate(kParams, kAero, c);
    ASSERT_EQ(ad.samples.size(), dq.samples.size());
    for (std::size_t k = 0; k < ad.samples.size(); ++k) {
      EXPECT_LT((ad.samples[k].cm_E - dq.samples[k].cm_E).norm(), 1e-5) << "t=" << ad.samples[k].t;
      EXPECT_LT((ad.samples[k].euler_deg - dq.samples[k].euler_deg).norm(), 1e-5);
    }
  }
}

TEST(Simulation, BadConfigurationIsAnInputError) {
  SimulationConfig c;
  c.wind_speed = 0.0;
  EXPECT_THROW(simulate(kParams, kAero, c), InputError);
  c.wind_speed = 10.0;
  c.segments = 0;
  EXPECT_THROW(simulate(kParams, kAero, c), InputError);
  c.segments = 5;
  c.duration = -1.0;
  EXPECT_THROW(simulate(kParams, kAero, c), InputError);
}

}  // namespace
}  // namespace kytoon::sim
