// Mode identities that are continuous across a sweep.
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
// nonlinear model's state matrices are tracked alike. What happens to each branch's stability
// along the sweep (crossings, passes through infinity, merges) is linear/stability_events.h.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "linear/sweep.h"

namespace kytoon::linear {

// Work cap of the tracking: re-solved speeds between two speeds of the sweep.
inline constexpr int kMaxRefinementsPerStep = 64;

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
  // Optional: the value of each of the problem's singularities at V (TrackingProblem::
  // singularities, in their order), when the model has them at hand; empty otherwise (they
  // are then evaluated where needed).
  std::vector<double> singular_values;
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

// A speed where some of the model's roots may pass through infinity: the zeros of a function
// of V that is continuous and changes sign there (the determinant of the leading matrix of a
// pencil A l^2 + B l + C, or the denominator of a coefficient that grows without bound).
struct Singularity {
  std::string reason;                  // what is 0 there, for messages: "the mass matrix A is singular"
  std::function<double(double V)> value;
};

// What tracking needs besides the solved sweep: branch-name prefix, the axis (for
// messages), and the model's modes at any speed (to re-solve between sweep speeds), with
// the same vector weighting as the sweep's ModeSets. The optional members serve
// linear/stability_events.h; a model without them (a first-order model, whose roots stay
// bounded) is classified by its roots alone.
struct TrackingProblem {
  std::string prefix;                                  // "long", "lat", ...
  Axis axis = Axis::longitudinal;
  std::function<ModeSet(double V)> solve;
  // Optional: the model's singular speeds (none for a model whose roots stay finite).
  std::vector<Singularity> singularities;
  // Optional: the model's diagnostics at any speed (the same codes as the sweep's), to
  // place the ends of the speed ranges where the model does not hold between sweep speeds.
  std::function<Diagnostics(double V)> diagnostics;
  // `solve`, `singularities` and `diagnostics` may run on several threads at once and give
  // the same result whatever the order of the calls: the steps of the sweep are then
  // tracked and classified in parallel. False for a solver that keeps state between calls
  // (one that starts from the nearest speed it solved before).
  bool concurrent = false;
};

// The ModeSet of a 3 x 3 quadratic pencil: its roots and mode_vector()s, coordinate i
// weighted by weights(i); tether_elevation is left 0.
ModeSet second_order_modes(double V, const SecondOrderSystem& s,
                           const std::array<Complex, 6>& roots, const Eigen::Vector3d& weights);
// The weights of the balloon's coordinates: rotations times CBAR/2, so that a rotation and
// a translation of the hull's ends compare (theta for longitudinal; phi and psi for lateral).
Eigen::Vector3d balloon_mode_weights(Axis axis, const models::BalloonParameters& p);
// A sweep's ModeSets for tracking: second_order_modes of each point, with the tether's
// elevation of its equilibrium and the values of balloon_tracking_problem's singularities
// (`equilibria` parallel to sweep.points; without them, both are left unset).
std::vector<ModeSet> sweep_modes(const AxisSweep& sweep,
                                 const std::vector<models::Equilibrium>& equilibria,
                                 const Eigen::Vector3d& weights);
// The ModeSet of one point of an axis's sweep as sweep_modes gives it (`eq` the point's
// equilibrium, or null to leave the tether's elevation and the singular values unset).
ModeSet point_modes(Axis axis, const SpeedPoint& point, const models::Equilibrium* eq,
                    const Eigen::Vector3d& weights);

// The problem of the 1973 model of one axis (linear/axis_model.h), with its singular speeds
// (the determinant of the equations' leading matrix, AxisModel::leading_determinant; for the
// longitudinal axis also Delta of eq. (17), the denominator of the tether springs (16)) and
// the diagnostics of its equilibrium at any speed.
TrackingProblem balloon_tracking_problem(Axis axis, const models::BalloonParameters& p,
                                         const models::AeroModel& aero,
                                         const LinearOptions& options);

// The steps between neighbouring speeds are linked on `threads` threads (0: one per core)
// where the problem is concurrent, else on one; the tracking is the same bit for bit
// whatever the number (each step's pairing depends only on its two mode sets and the
// problem; the branches are then chained in sweep order).
ModeTracking track_modes(const std::vector<ModeSet>& points, const TrackingProblem& problem,
                         unsigned threads = 0);

// The pairing of a's roots with b's as track_modes makes it: root i of `a` continues as root
// to[i] of `b`, the step halved and the model re-solved where the pairing is ambiguous (at
// most `budget` solves, down to |b.V - a.V| / 1024). Adds the re-solved speeds to `solves`;
// sets `unresolved` when an ambiguity is left (the pairing is then the best assignment of
// the last halving). A budget of 0 pairs the two sets directly (across a singular speed,
// where halving towards it cannot resolve the pairing of the roots at infinity).
std::vector<int> link_modes(const ModeSet& a, const ModeSet& b, const TrackingProblem& problem,
                            int& solves, bool& unresolved, int budget = kMaxRefinementsPerStep);

}  // namespace kytoon::linear
