// The linearized nonlinear model over a range of wind speeds, in the form the mode tracker
// takes (linear/mode_tracking.h): at each speed the static equilibrium of the nonlinear
// model (sim/tethered_system.h: quasi-static or dynamic tether, report or body added mass,
// stability- or wind-axis aerodynamics) and its linearization (sim/linearization.h), its
// modes split by axis into linear::ModeSets.
//
// Axes: by the symmetry of the vertical plane of the wind, the state matrix does not couple
// the states in that plane (the balloon's x, z, theta, their rates, the tether nodes' x and z
// displacements and velocities) with those across it (y, phi, psi, the nodes' y): each
// axis's block is decomposed alone (checked uncoupled to 1e-9 of the largest entry; the
// two eigenproblems of 162 and 84 states at N = 40 take a third of one of 246). The quasi-static
// tether has no state: 6 roots per axis. The dynamic tether of N segments adds the motion of
// its N - 1 interior nodes: 6 + 4 (N - 1) roots longitudinal (the nodes' transverse and
// axial motion in the plane) and 6 + 2 (N - 1) lateral, at every speed.
//
// Tracked: the balloon's modes with the kTrackedTetherModes lowest tether modes of each axis,
// i.e. the 6 + 2 kTrackedTetherModes roots of smallest |lambda| (all where there are fewer).
// Above them lie the tether's higher string harmonics (at N = 40 the reference balloon's
// 11th vibrates at about 30 rad/s at 20 m/s, where the balloon's modes stay below 8 rad/s)
// and, in the plane, its axial modes (from about 100 rad/s, with real roots from -1200 1/s
// down). Tracked too, those real roots would take the first positional names (long-1 ...
// long-36 at 1 m/s) and crowd the tables and plots. A root left out with Re >= 0 is a
// diagnostic ("untracked-unstable"). docs/performance.md measures the tracking of all roots
// against this cut.
//
// The ModeSet of an axis (linear::ModeSet): rows 0..2 the axis's balloon coordinates of the
// eigenvector ((x, z, theta) or (y, phi, psi), stability axes of the equilibrium at the
// c.m.), weighted by linear::balloon_mode_weights; then, for the dynamic tether, the
// displacement of each interior node 1 .. N-1 in the same axes ((x, z) of each node, or y),
// weighted by sqrt(m_node / TMASS), m_node = w_c l_c / (N g) the node's mass and TMASS the
// balloon's (without its added mass): the square of a tether row then compares with a
// balloon translation's by kinetic energy. Velocities are left out (lambda times the
// displacement in a mode). Unit norm. The roots are sorted as the report sorts them (Im
// ascending, equal Im by Re descending), so that those with Im >= 0 come real roots first,
// then by ascending frequency, and the tracker's positional names (long-1, ...) read as the
// 1973 model's. tether_elevation: the tether's angle above the horizontal at the balloon.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "linear/mode_tracking.h"
#include "models/equilibrium.h"
#include "sim/linearization.h"
#include "sim/tethered_system.h"

namespace kytoon::sim {

// Tether modes tracked per axis with the balloon's (header comment).
inline constexpr int kTrackedTetherModes = 10;

// The nonlinear model that is linearized.
struct LinearizedModel {
  TetherKind tether = TetherKind::quasi_static;
  int segments = 40;  // N (dynamic tether: 6 (N - 1) states; quasi-static: the solve's nodes)
  AddedMass added_mass = AddedMass::report;
  linear::AeroAxes aero_axes = linear::AeroAxes::stability;
  linear::CmAlphadotFactor cm_alphadot = linear::CmAlphadotFactor::listing;  // the case's
  int tether_modes = kTrackedTetherModes;  // tracked per axis (header comment); < 0: all
};

// The system configuration of `model` at wind speed V.
SystemConfig system_config(const LinearizedModel& model, double V);

// The ModeSet of `axis` of a linearization of `system` (header comment): its roots of the
// `tether_modes` lowest tether modes with the balloon's (< 0: all). `untracked_max_re`, when
// given, is raised to the largest Re of the roots left out. Throws NumericalError if the
// modes do not split into the axes' counts above, or if the cut falls within a conjugate
// pair.
linear::ModeSet axis_modes(const Linearization& lin, const TetheredSystem& system,
                           linear::Axis axis, int tether_modes = kTrackedTetherModes,
                           double* untracked_max_re = nullptr);

// The tape-8 ratios of root k of an axis's ModeSet from its balloon rows (`weights`: the
// rows' weights, linear::balloon_mode_weights): q1/q3 and q2/q3 with q3 (theta or psi) one
// degree, i.e. x/theta and z/theta in m/deg, or y/psi in m/deg and phi/psi in deg/deg.
// nullopt when the mode does not move q3 at all.
std::optional<Eigen::Vector2cd> tape8_ratios(const linear::ModeSet& m, int k, linear::Axis axis,
                                             const Eigen::Vector3d& weights);

// The nonlinear static equilibrium in the report's record (models::Equilibrium), for the
// tables a sweep writes: V, q, trim.alpha (the pitch: the trim angle of attack in a
// horizontal wind; converged), cable (the report's length, weight and drag per length at
// V), tether (x1, z1 of the attachment point; T1, gamma1 from the tether's force on the
// balloon; T0, gamma0 from the first segment of the lumped tether; on_ground when an
// interior node touches the ground). The report's other fields stay zero.
models::Equilibrium equilibrium_record(const TetheredSystem& system);

// One linearized speed.
struct LinearizedPoint {
  double V = 0.0;                      // m/s
  models::Equilibrium equilibrium;     // equilibrium_record()
  double residual = 0.0;               // of the equilibrium (Linearization::residual)
  int static_iterations = 0;           // Newton steps of the static solve
  std::vector<linear::ModeSet> modes;  // one per axis of the solver, in its order
  std::vector<double> untracked_max_re;  // per axis: largest Re of the roots not tracked (-inf: none)
};

// Linearizes the model at any speed: the sweep's speeds and the tracker's intermediate ones.
// Each speed is solved once (kept); the static solve starts from the equilibrium of the
// nearest speed solved before (docs/performance.md measures the Newton steps it saves).
class LinearizedSolver {
 public:
  LinearizedSolver(const models::BalloonParameters& p, const models::AeroModel& aero,
                   const LinearizedModel& model, std::vector<linear::Axis> axes);
  // Throws InputError (a configuration out of range) and NumericalError (no equilibrium,
  // eigenvalues not converged, modes that do not split by axis) naming the speed.
  const LinearizedPoint& solve(double V);
  const std::vector<linear::Axis>& axes() const { return axes_; }
  int axis_index(linear::Axis axis) const;  // -1 if not solved
  const LinearizedModel& model() const { return model_; }
  int linearizations() const { return linearizations_; }  // computed, not taken from the kept

 private:
  models::BalloonParameters p_;
  models::AeroModel aero_;
  LinearizedModel model_;
  std::vector<linear::Axis> axes_;
  std::map<double, LinearizedPoint> solved_;
  int linearizations_ = 0;
};

struct LinearizedSweep {
  std::vector<linear::Axis> axes;                    // in the order asked
  std::vector<LinearizedPoint> points;               // one per speed, in sweep order
  std::vector<std::vector<linear::ModeSet>> modes;   // modes[axis][speed]
  // The report's equilibrium diagnostics at each speed (trim-not-converged,
  // table-extrapolated, cable-on-ground, low-speed): properties of the case's data at
  // that speed; the nonlinear static solve starts from that equilibrium. And
  // "untracked-unstable": a root beyond the tracked tether modes with Re >= 0.
  Diagnostics diagnostics;
  std::shared_ptr<LinearizedSolver> solver;          // for tracking_problem()
};

// The sweep of at most models::kMaxSpeeds speeds (InputError beyond); errors as
// LinearizedSolver::solve and models::solve_equilibrium.
LinearizedSweep run_linearized_sweep(const models::BalloonParameters& p,
                                     const models::AeroModel& aero,
                                     const std::vector<double>& speeds,
                                     const std::vector<linear::Axis>& axes,
                                     const LinearizedModel& model);

// The tracking problem of one axis of a sweep: prefix "long" or "lat", solve(V) the axis's
// ModeSet at V through the sweep's solver (re-linearizing at a new speed).
linear::TrackingProblem tracking_problem(const LinearizedSweep& sweep, linear::Axis axis);

}  // namespace kytoon::sim
