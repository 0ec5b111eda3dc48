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
// Branch names: "<axis>-k" for the k-th root with Im >= 0 at the first speed (the report's
// order: real roots first, then ascending frequency), "<axis>-kc" for the conjugate partner
// of a complex one; axis is "long" or "lat".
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

struct ModeTracking {
  std::vector<std::string> names;         // branch name by branch index
  // branch index of each root eigen.roots[k] of each speed point: branch_of[speed][k]
  std::vector<std::array<int, 6>> branch_of;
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

// What tracking needs besides the solved sweep: branch-name prefix, weights of the
// coordinates in the MAC, and the model at any speed (to re-solve between sweep speeds).
struct TrackingProblem {
  std::string prefix;                                  // "long", "lat", ...
  Eigen::Vector3d weights = Eigen::Vector3d::Ones();   // per coordinate (m per unit)
  std::function<SecondOrderSystem(double V)> system_at;
};

// The problem of the balloon's models: rotations weighted by CBAR/2.
TrackingProblem balloon_tracking_problem(Axis axis, const models::BalloonParameters& p,
                                         const models::AeroModel& aero,
                                         const LinearOptions& options);

ModeTracking track_modes(const AxisSweep& sweep, const TrackingProblem& problem);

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
std::vector<ModeCrossing> find_mode_crossings(const AxisSweep& sweep, const ModeTracking& t,
                                              const TrackingProblem& problem);

}  // namespace kytoon::linear
