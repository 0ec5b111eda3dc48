// Mode identities that are continuous across a sweep, per-mode critical speeds, and the
// per-mode table of frequencies and damping.
//
// The report sorts the roots by frequency at each speed, so a line of its plots jumps where
// two frequencies cross or a complex pair splits into two real roots. Here every one of the
// 2n roots belongs to a branch: roots at neighbouring speeds are paired by a minimum-cost
// assignment (Hungarian method) whose cost weighs the relative eigenvalue distance and the
// modal assurance criterion (MAC) of the mode vectors; where the pairing is ambiguous the
// speed step is halved locally and the model re-solved, at most kMaxRefinementsPerStep
// times between two speeds of the sweep and down to 1/1024 of their step; a pairing still
// ambiguous then is kept and named in ModeTracking::diagnostics. A complex pair that meets the real
// axis and splits continues as two real roots (the upper root of the pair takes the larger
// real root), and two real roots that merge continue as a pair (the larger takes Im > 0).
//
// Branch names: "<axis>-k" for the k-th root with Im >= 0 at the first speed (in the order
// the model gives them; the report's: real roots first, then ascending frequency),
// "<axis>-kc" for the conjugate partner of a complex one; axis is "long" or "lat".
//
// The tracker works on any model: a ModeSet per speed (its roots, conjugate pairs complete,
// and a mode vector per root), so that the 1973 model's 3 x 3 pencils and the linearized
// nonlinear model's state matrices are tracked alike.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "linear/sweep.h"

namespace kytoon::linear {

// Work caps of the tracking and of the critical speeds: re-solved speeds between two speeds
// of the sweep, and TOMS 748 iterations (each a solve) for one crossing.
inline constexpr int kMaxRefinementsPerStep = 64;
inline constexpr int kMaxCrossingIterations = 100;

// The roots of a model at one speed and the vector of each, of unit norm. Rows 0..2 of a
// vector are the axis's three balloon coordinates, (x, z, theta) or (y, phi, psi), weighted
// by balloon_mode_weights(); further rows, if any, are the model's other coordinates (a
// dynamic tether's nodes), weighted so that their squares compare with the balloon's
// (sim/linearized_sweep.h). The MAC of two vectors and the mode names (linear/mode_names.h)
// are taken on these.
struct ModeSet {
  double V = 0.0;                  // m/s
  Eigen::VectorXcd roots;          // every root, 1/s; conjugate pairs complete
  Eigen::MatrixXcd vectors;        // column k: the mode vector of roots(k)
  double tether_elevation = 0.0;   // the tether's angle above the horizontal at the balloon, rad
  int size() const { return static_cast<int>(roots.size()); }
};

struct ModeTracking {
  std::vector<std::string> names;         // branch name by branch index
  // branch index of each root k of each speed point (ModeSet::roots, or SpeedPoint
  // eigen.roots): branch_of[speed][k]
  std::vector<std::vector<int>> branch_of;
  int refinements = 0;                    // intermediate speeds solved to resolve ambiguity
  // "tracking-ambiguous": steps whose pairing stayed ambiguous within the work cap (the
  // roots are right; which branch continues which is uncertain there).
  Diagnostics diagnostics;
};

// Vector of the mode of root lambda: the null vector v of A l^2 + B l + C (M v = 0), unit
// norm, with the third coordinate (theta or psi) weighted by `length` (m); pass 1 and weight
// each coordinate for a MAC of translations and rotations (TrackingProblem::weights).
Eigen::Vector3cd mode_vector(const SecondOrderSystem& s, Complex lambda, double length);

// Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2), in [0, 1].
double mac(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b);

// Minimum-cost assignment of rows to columns of a square cost matrix (Hungarian method,
// O(n^3)); returns the column of each row.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

// What tracking needs besides the solved sweep: branch-name prefix, the axis (for
// messages), and the model's modes at any speed (to re-solve between sweep speeds), with
// the same vector weighting as the sweep's ModeSets.
struct TrackingProblem {
  std::string prefix;                                  // "long", "lat", ...
  Axis axis = Axis::longitudinal;
  std::function<ModeSet(double V)> solve;
};

// The ModeSet of a 3 x 3 quadratic pencil: its roots and mode_vector()s, coordinate i
// weighted by weights(i); tether_elevation is left 0.
ModeSet second_order_modes(double V, const SecondOrderSystem& s,
                           const std::array<Complex, 6>& roots, const Eigen::Vector3d& weights);
// The weights of the balloon's coordinates: rotations times CBAR/2, so that a rotation and
// a translation of the hull's ends compare (theta for longitudinal; phi and psi for lateral).
Eigen::Vector3d balloon_mode_weights(Axis axis, const models::BalloonParameters& p);
// A sweep's ModeSets for tracking: second_order_modes of each point, with the tether's
// elevation of its equilibrium (`equilibria` parallel to sweep.points).
std::vector<ModeSet> sweep_modes(const AxisSweep& sweep,
                                 const std::vector<models::Equilibrium>& equilibria,
                                 const Eigen::Vector3d& weights);

// The problem of the 1973 model of one axis (linear/axis_model.h).
TrackingProblem balloon_tracking_problem(Axis axis, const models::BalloonParameters& p,
                                         const models::AeroModel& aero,
                                         const LinearOptions& options);

ModeTracking track_modes(const std::vector<ModeSet>& points, const TrackingProblem& problem);

struct ModeCrossing {
  std::string mode;          // branch name
  double V = 0.0;            // speed where Re(lambda) of the branch is 0, m/s (to 1e-6)
  Complex root;              // the branch's root there (Im >= 0), 1/s
  bool oscillatory = false;  // complex root (Hopf, flutter-like) or real root (divergence)
  bool onset = false;        // the branch is unstable just above V
};

inline constexpr double kCrossingTolerance = 1e-6;  // m/s

// Every speed where a branch's Re(lambda) changes sign between two speeds of the sweep,
// refined by re-solving at intermediate speeds (TOMS 748) to kCrossingTolerance. A complex
// crossing is reported once, for the branch with Im > 0. Throws NumericalError naming the
// mode, the axis and the bracket if a refinement needs more than kMaxCrossingIterations
// solves.
std::vector<ModeCrossing> find_mode_crossings(const std::vector<ModeSet>& points,
                                              const ModeTracking& t,
                                              const TrackingProblem& problem);

}  // namespace kytoon::linear
