// Level 1 of the cross-check (DESIGN.md): the nonlinear model with the quasi-static tether and
// the report's added mass, linearized by automatic differentiation about its own equilibrium,
// against the linear module.
#include "sim/linearization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "linear/sweep.h"
#include "models/errors.h"

namespace kytoon::sim {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

SystemConfig quasi_static(double V, int segments,
                          linear::AeroAxes axes = linear::AeroAxes::stability) {
  SystemConfig c;
  c.wind_speed = V;
  c.segments = segments;
  c.dynamics.aero_axes = axes;
  return c;
}

// Largest |lambda_linearized - lambda_linear| / |lambda_linear| over the axis's modes; the
// nonlinear model's loads in `nonlinear_axes`.
double worst_difference(linear::Axis axis, double V, int segments,
                        const linear::LinearOptions& options,
                        linear::AeroAxes nonlinear_axes = linear::AeroAxes::stability) {
  const auto sweep = linear::run_sweep(kParams, kAero, {V}, {axis}, options);
  const auto& pt = sweep.axes[0].points[0];
  std::vector<Complex> roots;
  for (const auto& m : pt.modes) roots.push_back(m.root);
  TetheredSystem system(kParams, kAero, quasi_static(V, segments, nonlinear_axes));
  const Linearization lin = linearize(system);
  double worst = 0.0;
  for (const MatchedMode& m : match_modes(lin, axis, pt.model.system, roots, kParams.CBAR / 2)) {
    worst = std::max(worst, std::abs(m.linearized - m.report) / std::abs(m.report));
    // The same mode, not merely a nearby root: the mode vectors agree.
    EXPECT_GT(m.mac, 0.999) << linear::axis_name(axis) << " V=" << V << " root " << m.report;
  }
  return worst;
}

// The contract's Level 1: within 0.5 % of |lambda| for N >= 40, every mode. The lateral
// roots are the report's own equations (default options, stability axes); the longitudinal
// ones need the pitch rate's drag at the reference point, which eq. (10a) leaves out
// (docs/validation.md). Measured at N = 40: 2.5e-4 longitudinal (V = 10), 1.2e-5 lateral;
// the remainder is the tether's discretization.
TEST(Linearization, Level1AgreesWithTheLinearModuleWithinHalfAPercent) {
  const auto consistent = linear::LinearOptions::consistent();
  for (double V : {10.0, 30.0, 45.0})
    EXPECT_LT(worst_difference(linear::Axis::longitudinal, V, 40, consistent), 5e-3) << V;
  const linear::LinearOptions report;
  for (double V : {10.0, 30.0})
    EXPECT_LT(worst_difference(linear::Axis::lateral, V, 40, report), 5e-3) << V;
}

// The same with wind-axis data on both sides: drag along the relative wind and side force
// normal to it in the nonlinear loads, C_Ybeta - C_D in the linear module.
TEST(Linearization, Level1HoldsForWindAxisData) {
  const auto wind = linear::LinearOptions::consistent(linear::CmAlphadotFactor::listing,
                                                      linear::AeroAxes::wind);
  for (double V : {10.0, 30.0}) {
    EXPECT_LT(worst_difference(linear::Axis::lateral, V, 40, wind, linear::AeroAxes::wind), 5e-3)
        << V;
    EXPECT_LT(worst_difference(linear::Axis::longitudinal, V, 40, wind, linear::AeroAxes::wind),
              5e-3)
        << V;
  }
}

// The difference converges as the lumped tether's springs converge to Neumark's: second
// order in 1/N (each doubling of N divides it by ~4; 3.5 allows for the last digits).
TEST(Linearization, DifferenceConvergesWithTheNodeCount) {
  const auto consistent = linear::LinearOptions::consistent();
  for (auto axis : {linear::Axis::longitudinal, linear::Axis::lateral}) {
    double previous = worst_difference(axis, 30.0, 10, consistent);
    for (int n : {20, 40, 80}) {
      const double d = worst_difference(axis, 30.0, n, consistent);
      EXPECT_LT(d, previous / 3.5) << linear::axis_name(axis) << " N=" << n;
      previous = d;
    }
  }
}

// What the axes of C_Ybeta are worth: reading stability-axis data as wind-axis data (or the
// reverse) moves lat-1 by 13 % at V = 10 m/s and 15 % at 30 (measured: 0.133, 0.155); the
// report's pitch-rate transfer without the drag moves the longitudinal roots by 0.68 % at
// 30 m/s, and the aerodynamic axes not at all. Bounds: the measured values to two digits.
TEST(Linearization, SensitivityToTheAxesOfTheSideForce) {
  const linear::LinearOptions report;
  EXPECT_NEAR(worst_difference(linear::Axis::lateral, 10.0, 40, report, linear::AeroAxes::wind),
              0.133, 0.005);
  EXPECT_NEAR(worst_difference(linear::Axis::lateral, 30.0, 40, report, linear::AeroAxes::wind),
              0.155, 0.005);
  EXPECT_NEAR(worst_difference(linear::Axis::longitudinal, 30.0, 40, report), 0.0068, 0.0005);
  // The pitch-rate drag closes the longitudinal axis; the axes do not touch it (beta = 0).
  linear::LinearOptions pitch_only;
  pitch_only.pitch_rate_drag = linear::PitchRateDrag::reference_point;
  EXPECT_LT(worst_difference(linear::Axis::longitudinal, 30.0, 40, pitch_only), 5e-4);
  EXPECT_LT(worst_difference(linear::Axis::longitudinal, 30.0, 40, pitch_only,
                             linear::AeroAxes::wind),
            5e-4);
}

// The second-order form of the linearization is the report's A^-1 C and A^-1 B term by term
// (with the consistent options): 2e-4 relative to each matrix's norm covers the tether's
// discretization at N = 40 (the springs differ from Neumark's by ~1e-4).
TEST(Linearization, SecondOrderMatricesMatchTheReportsElementByElement) {
  const double V = 20.0;
  TetheredSystem system(kParams, kAero, quasi_static(V, 40));
  const Linearization lin = linearize(system);
  const auto sweep = linear::run_sweep(kParams, kAero, {V},
                                       {linear::Axis::longitudinal, linear::Axis::lateral},
                                       linear::LinearOptions::consistent());
  for (const auto& ax : sweep.axes) {
    const auto& s = ax.points[0].model.system;
    const Eigen::Matrix3d K = s.A.inverse() * s.C, D = s.A.inverse() * s.B;
    EXPECT_LT((lin.stiffness(ax.axis) - K).norm(), 2e-4 * K.norm()) << linear::axis_name(ax.axis);
    EXPECT_LT((lin.damping(ax.axis) - D).norm(), 2e-4 * D.norm()) << linear::axis_name(ax.axis);
  }
  // The kinematic rows: dq/dt is the velocity part of the state, exactly.
  const Eigen::MatrixXd top_q = lin.state_matrix.topLeftCorner(6, 6);
  const Eigen::MatrixXd top_rates = lin.state_matrix.block(0, 6, 6, 6);
  EXPECT_LT((top_rates - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-12);
  EXPECT_LT(top_q.norm(), 1e-12);
  // Symmetry of the vertical plane of the wind: the axes do not couple (rounding of the AD
  // Jacobian, entries of order 1-100).
  for (int i : axis_coordinates(linear::Axis::longitudinal))
    for (int j : axis_coordinates(linear::Axis::lateral)) {
      EXPECT_LT(std::abs(lin.state_matrix(6 + i, j)), 1e-9);
      EXPECT_LT(std::abs(lin.state_matrix(6 + j, i)), 1e-9);
    }
}

// The coordinates map: the state built from xi reads back as xi (exact for the
// displacements; the rotation vector composes exactly).
TEST(Linearization, ReportCoordinatesRoundTrip) {
  TetheredSystem system(kParams, kAero, quasi_static(15.0, 10));
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(12);
  xi << 0.3, -0.2, 0.1, 0.02, -0.03, 0.04, 0, 0, 0, 0, 0, 0;
  const std::vector<double> y = state_from_coordinates(system, xi);
  const BalloonState s = BalloonState::unpack(y.data());
  const auto q = report_coordinates(system.equilibrium(), s.position_E, s.attitude);
  // Tolerances: rounding of positions of ~60 m (1e-14 m) and of unit quaternions.
  EXPECT_LT((q - xi.head<6>()).norm(), 1e-13);
  // Stability axes: +x is into the wind (earth -x), +z down, +theta nose up.
  EXPECT_NEAR(s.position_E.x() - system.equilibrium().cm_E.x(), -0.3, 1e-13);
  xi.setZero();
  xi(kTheta) = 0.01;
  const BalloonState t = BalloonState::unpack(state_from_coordinates(system, xi).data());
  EXPECT_NEAR(euler_relative_to_wind(t.attitude).y() - system.equilibrium().pitch, 0.01, 1e-12);
}

// A state that is not an equilibrium is refused, naming the residual.
TEST(Linearization, RefusesAPointThatIsNotAnEquilibrium) {
  TetheredSystem system(kParams, kAero, quasi_static(15.0, 10));
  // The static solve leaves ~1e-13; a bound below that must refuse.
  try {
    linearize(system, 1e-20);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not an equilibrium"), std::string::npos) << e.what();
  }
  EXPECT_LE(linearize(system).residual, 1e-10);
}

}  // namespace
}  // namespace kytoon::sim
