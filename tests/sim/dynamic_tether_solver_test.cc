// Tests the dynamic tether's banded solve (sim/simulation.h LinearSolverKind, the node-by-node
// ordering of TetheredSystem::banded_order): the reference run of 60 s at V = 30 m/s after a
// 1 deg pitch disturbance (20 segments) keeps the trajectory of the dense solve it replaces to
// within the integrator's tolerances, with either Jacobian; the Jacobian has no entry outside
// the row sets that set the band, in a sheared turbulent wind with nodes on the ground; the
// band is the balloon's coupling to the top node for any number of segments.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/simulation.h"

namespace kytoon::sim {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();
constexpr double kDeg = M_PI / 180.0;

SimulationConfig reference_run() {
  SimulationConfig c;
  c.wind_speed = 30.0;
  c.duration = 60.0;
  c.tether = TetherKind::dynamic;
  c.segments = 20;
  c.disturbance.pitch_deg = 1.0;
  return c;
}

// Both runs hold every step's local error to rtol |y_i| + atol per state; they differ by their
// global errors, which in this decaying motion stay within one step's allowance: for the
// c.m. rtol |r| + atol (65 um at 65 m from the winch), for the attitude, a unit quaternion,
// rtol + atol rad, and for the top tension what that allowance on the top node's position
// does to the top segment's stretch, EA / L0 (rtol |r_top| + atol) (3 N of 400 N).
void expect_same_motion(const SimulationResult& a, const SimulationResult& b,
                        const SimulationConfig& c) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const double L0 = kParams.CLC / c.segments;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const Sample& s = a.samples[k];
    const Sample& r = b.samples[k];
    ASSERT_EQ(s.t, r.t);
    const double position = c.relative_tolerance * r.cm_E.norm() + c.absolute_tolerance;
    EXPECT_LT((s.cm_E - r.cm_E).norm(), position) << "t = " << s.t;
    const double angle = (c.relative_tolerance + c.absolute_tolerance) / kDeg;
    EXPECT_LT((s.euler_deg - r.euler_deg).norm(), angle) << "t = " << s.t;
    const double stretch = c.relative_tolerance * r.nodes.back().norm() + c.absolute_tolerance;
    EXPECT_NEAR(s.tension_top, r.tension_top, c.axial_stiffness / L0 * stretch) << "t = " << s.t;
  }
}

TEST(DynamicTetherSolver, BandedSolveKeepsTheDenseSolvesTrajectory) {
  SimulationConfig c = reference_run();
  c.linear_solver = LinearSolverKind::dense;
  const SimulationResult dense = simulate(kParams, kAero, c);
  c.linear_solver = LinearSolverKind::banded;
  const SimulationResult banded = simulate(kParams, kAero, c);
  EXPECT_EQ(dense.stats.linear_solver, "dense direct solver");
  // The balloon's 13 states after the top node's 6: 13 + 6 - 1 diagonals each side.
  EXPECT_EQ(banded.stats.linear_solver, "banded direct solver (18 + 18 diagonals)");
  expect_same_motion(banded, dense, c);
  // The motion is the disturbance's: pitch 1 deg above the trim at the start, and moving.
  EXPECT_NEAR(banded.samples.front().euler_deg.y() - banded.trim_pitch / kDeg, 1.0, 1e-9);
  double swing = 0.0;
  for (const Sample& s : banded.samples)
    swing = std::max(swing, std::abs(s.euler_deg.y() - banded.samples.back().euler_deg.y()));
  EXPECT_GT(swing, 0.5);
}

TEST(DynamicTetherSolver, DifferenceQuotientJacobianInTheBandGivesTheSameMotion) {
  // The grouped difference quotient fills the band through the same row sets; 10 s with a
  // yaw disturbance, so that the lateral states move too.
  SimulationConfig c = reference_run();
  c.duration = 10.0;
  c.disturbance.yaw_deg = 2.0;
  c.jacobian = JacobianKind::difference_quotient;
  c.linear_solver = LinearSolverKind::dense;
  const SimulationResult dense = simulate(kParams, kAero, c);
  c.linear_solver = LinearSolverKind::banded;
  const SimulationResult banded = simulate(kParams, kAero, c);
  expect_same_motion(banded, dense, c);
}

TEST(DynamicTetherSolver, JacobianLiesInTheRowSetsOfTheBand) {
  // A power-law shear and moderate turbulence (node winds with gradients, varying in time),
  // the balloon moving, the nodes moving, the three nodes next to the winch pressed into the
  // ground: every nonzero of the automatic-differentiation Jacobian is in the row set of its
  // column, which is what sets the band.
  SimulationConfig run = reference_run();
  run.profile.kind = models::ProfileKind::power_law;
  run.turbulence = models::TurbulenceSpec{};
  run.turbulence->severity = models::Severity::moderate;
  run.duration = 10.0;
  TetheredSystem system(kParams, kAero, run.system());
  system.set_wind_field(run_wind_field(system, run));
  BalloonState s;
  s.attitude = balloon_attitude_for(system.equilibrium().pitch + 0.05, 0.02, -0.03);
  s.position_E = system.equilibrium().cm_E + Vec3(0.5, -0.3, 0.2);
  s.velocity_E = Vec3(0.4, 0.3, -0.2);
  s.rates_B = Vec3(0.01, -0.02, 0.015);
  std::vector<double> y = system.state_at(s);
  const LumpedTether& t = system.tether();
  for (int j = 1; j < t.segments(); ++j) {
    const auto v = static_cast<std::size_t>(kBodyStateSize + velocity_index(t, j));
    y[v] = 0.1 * std::sin(j);
    y[v + 1] = 0.2 * std::cos(j);
    y[v + 2] = -0.05;
  }
  for (int j = 1; j <= 3; ++j)
    y[static_cast<std::size_t>(kBodyStateSize + position_index(t, j) + 2)] = 0.5 * t.node_radius();
  for (int j = 1; j <= 3; ++j) {  // the ground pushes them up
    const auto at = static_cast<std::size_t>(kBodyStateSize + position_index(t, j));
    const auto v = static_cast<std::size_t>(kBodyStateSize + velocity_index(t, j));
    const Vec3 f = tether_detail::node_ground_force<double>(t, Vec3(y[at], y[at + 1], y[at + 2]),
                                                            Vec3(y[v], y[v + 1], y[v + 2]));
    ASSERT_LT(f.z(), 0.0) << "node " << j;
  }
  const int n = system.size();
  Eigen::MatrixXd J(n, n);
  system.jacobian(4.0, y.data(), J);
  const std::vector<std::vector<int>> rows = system.rows_of_columns();
  int nonzero = 0;
  for (int j = 0; j < n; ++j) {
    std::vector<bool> allowed(static_cast<std::size_t>(n), false);
    for (const int i : rows[static_cast<std::size_t>(j)]) allowed[static_cast<std::size_t>(i)] = true;
    for (int i = 0; i < n; ++i) {
      if (J(i, j) != 0.0) ++nonzero;
      EXPECT_TRUE(J(i, j) == 0.0 || allowed[static_cast<std::size_t>(i)])
          << "d(dy" << i << "/dt)/dy" << j << " = " << J(i, j);
    }
  }
  // A filled band, not an empty matrix: each interior node's 3 accelerations depend on the
  // 6 states of itself and of each neighbour (50 per node and more).
  EXPECT_GT(nonzero, 50 * t.interior_nodes());
}

TEST(DynamicTetherSolver, BandIsTheBalloonsCouplingForAnyNumberOfSegments) {
  for (const int segments : {2, 5, 40}) {
    SystemConfig c;
    c.wind_speed = 20.0;
    c.tether = TetherKind::dynamic;
    c.segments = segments;
    const TetheredSystem system(kParams, kAero, c);
    const BandLayout b = band_for(system.banded_order(), system.rows_of_columns());
    // Between nodes: a node's 6 states move its neighbours' accelerations, 11 below and 8
    // above; the balloon's 13 and the top node's 6 move each other: 18 both ways.
    EXPECT_EQ(b.upper, 18) << segments << " segments";
    EXPECT_EQ(b.lower, 18) << segments << " segments";
  }
}

}  // namespace
}  // namespace kytoon::sim
