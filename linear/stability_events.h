// What happens to the stability of every tracked branch along a sweep, classified:
//
//   crossing          a zero of Re(lambda) at finite |lambda|: oscillatory (a complex pair,
//                     Hopf) or divergence (a real root through 0), unstable or stable above.
//   through infinity  a root's |lambda| grows without bound between two speeds and comes back
//                     from the other side of the plane: the model is singular there (its
//                     leading matrix, or a coefficient's denominator; TrackingProblem::
//                     singularities), not neutral. The 1973 longitudinal model has one where
//                     the cable lies on the ground: Delta of eq. (17) passes through 0, the
//                     tether springs through infinity, and a real pair (+inf, -inf) comes back
//                     as a complex pair from +-i inf.
//   merge, split      two real roots meeting and leaving as a complex pair (merge, in the
//                     direction of increasing speed) or the reverse (split). Reported only
//                     where it matters for a sign of Re: with Re > 0 (an instability changes
//                     between divergence and oscillation) or in a step that also holds
//                     another event of one of the two branches.
//   unresolved        a sign change of Re that is none of these (the branch's root jumps, or
//                     its identity is ambiguous there): reported as such, never as a crossing.
//
// From these, the speed intervals where a branch is unstable (Re > 0), each end classified
// (an end of the sweep, a crossing, a pass through infinity, a merge or split), and their
// union per axis. Where the model's assumptions fail (invalidating diagnostic codes below)
// the speeds form invalid regions, and every event and interval end inside one is marked.
//
// Generic over ModeSet: the 1973 pencils and the linearized nonlinear model are classified
// alike; a model without singularities is classified from its roots alone: a pass through
// infinity is then a root that grows without bound towards one speed from both sides
// (kInfinityRatio, kInfinityGrowth), which a first-order model with a bounded state matrix
// never shows.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "linear/mode_tracking.h"
#include "models/diagnostics.h"

namespace kytoon::linear {

// Refinement of event speeds (TOMS 748 for crossings and singular speeds, bisection for
// merges and the ends of invalid regions), and its work cap: solves for one crossing.
inline constexpr double kCrossingTolerance = 1e-6;  // m/s
inline constexpr int kMaxCrossingIterations = 100;

// A refined zero must be one: at the crossing speed |Re| <= kZeroBound (|lambda| + m), m the
// median |lambda| of the roots there (the scale of a root that passes through 0). Over the
// 1e-6 m/s bracket a root moves by |d lambda/dV| 1e-6; the roots of these models scale
// roughly with V (|d lambda/dV| <~ 2 (|lambda| + m)/V, below 4 (|lambda| + m) per m/s above
// the report's 0.5 m/s), so a true zero has |Re| <~ 4e-6 (|lambda| + m); the bound leaves a
// factor 25, and the root of another branch or a root near a pole (|Re| ~ |lambda|) fails it.
inline constexpr double kZeroBound = 1e-4;
// At infinity: |lambda| at least kInfinityRatio times the largest root of both sweep speeds
// around it, and (without a singularity to refine) growing on both sides towards the speed,
// by at least kInfinityGrowth over a hundredfold approach (a simple pole gives 100, the
// square-root pole of a real pair turning complex gives 10, a jump to another root 1).
inline constexpr double kInfinityRatio = 10.0;
inline constexpr double kInfinityGrowth = 3.0;

enum class EventKind { crossing, through_infinity, merge, split, unresolved };
std::string_view event_kind_name(EventKind kind);  // "crossing", "through-infinity", ...

// One branch's part in an event.
struct EventBranch {
  std::string mode;       // branch name (linear/mode_tracking.h)
  std::string name;       // its physical name at the event (linear/mode_names.h); through
                          // infinity: of its root just below, or just above if it has no
                          // name below
  Complex below, above;   // its root just below and just above the event speed, 1/s (the
                          // ends of the refined bracket; through infinity: V -+ the offset
                          // StabilityEvent::offset, where |lambda| is large)
  Complex at_lo, at_hi;   // its root at the sweep speeds around the event, 1/s
  bool unstable_below = false;  // Re(below) > 0
  bool unstable_above = false;  // Re(above) > 0
};

struct StabilityEvent {
  EventKind kind = EventKind::crossing;
  double V = 0.0;               // m/s; to kCrossingTolerance (a singular speed: to 1e-9 m/s)
  double V_lo = 0.0, V_hi = 0.0;  // the sweep speeds around it, V_lo < V_hi, m/s
  // crossing: the branch; through infinity: every branch at infinity there (a real root
  // alone, or the two of a pair); merge/split: the branch that has Im > 0 on the complex side,
  // then its partner; unresolved: the branch.
  std::vector<EventBranch> branches;
  Complex root;                 // crossing: the root at V (Im >= 0); merge/split: the double
                                // real root; otherwise 0 (not a finite root)
  bool oscillatory = false;     // crossing: a complex pair (Hopf) or a real root (divergence)
  double offset = 0.0;          // through infinity: the distance of below/above from V, m/s
  std::string reason;           // through infinity: what is singular; unresolved: what failed
  // Validity (the invalid regions holding V): valid, or the reasons joined by "; ".
  bool valid = true;
  std::string invalid_reason;
};

// The diagnostic codes that make the model not hold at a speed, and the reason for users
// ("" for a code that does not): cable-on-ground (report limitation 1: the flying-cable
// solution does not meet the cable length, its springs are not the tether's), low-speed
// (limitation 7: below about 0.5 m/s the springs lose their significant figures) and
// trim-not-converged (the model is linearized about a point that is not an equilibrium).
// table-extrapolated does not count (the coefficients are continued by the table's end
// tangent: a property of the user's data, not of the model), nor do the conditioning codes
// (they bound the digits of the computed roots, and condition-a-matrix necessarily appears
// near a singular speed, which is an event of the model), nor tracking-ambiguous.
std::string_view invalidating_reason(std::string_view code);

// Speeds of one axis where the model does not hold for one reason.
struct InvalidRegion {
  std::string code;     // the diagnostic code
  std::string reason;   // invalidating_reason(code)
  double lo = 0.0, hi = 0.0;  // m/s, lo <= hi
  // The region reaches the sweep's lowest (highest) speed; otherwise its end lies between a
  // sweep speed with the code and one without, refined to kCrossingTolerance where the
  // problem gives its diagnostics at any speed (`refined`), else at the last speed with it.
  bool from_lowest = false, to_highest = false;
  bool refined = false;
};

// One end of an instability interval.
enum class EndKind { sweep_end, crossing, through_infinity, merge, split, unresolved };
std::string_view end_kind_name(EndKind kind);  // "sweep-end", "crossing", ...

struct IntervalEnd {
  double V = 0.0;                 // m/s
  EndKind kind = EndKind::sweep_end;
  int event = -1;                 // index in AxisStability::events (-1 for a sweep end)
  std::string mode;               // the branch whose event it is ("" for a sweep end)
  bool valid = true;
  std::string invalid_reason;
};

// Speeds where one branch is unstable (Re > 0; a complex pair counted once, for the branch
// with Im > 0). The ends are open at events and closed at sweep ends.
struct BranchInterval {
  std::string mode;               // branch name
  std::string name;               // physical name at the first sweep speed inside (or at
                                  // the event that opens it, if none is inside)
  bool oscillatory = false;       // a complex root there
  IntervalEnd lo, hi;             // lo.V <= hi.V
};

// The union of the branches' intervals: the speeds where some branch of the axis is unstable.
struct InstabilityInterval {
  IntervalEnd lo, hi;
  std::vector<BranchInterval> branches;  // those that make it up, by lo
};

struct AxisStability {
  std::vector<InvalidRegion> invalid_regions;      // by lo
  std::vector<StabilityEvent> events;              // by V
  std::vector<BranchInterval> branch_intervals;    // by lo
  std::vector<InstabilityInterval> intervals;      // by lo, disjoint
  int solves = 0;                                  // speeds re-solved for the refinements
};

// Classifies a tracked sweep. `points` and `t` as track_modes gives them (the sweep's speeds
// in its order, ascending or not); `diagnostics` the sweep's (only those of this axis or of
// both, codes at the sweep's speeds, count). A speed between sweep speeds where problem.solve
// throws NumericalError (an exactly singular matrix) is solved 1e-9 m/s above; otherwise
// throws what problem.solve throws.
AxisStability classify_stability(const std::vector<ModeSet>& points, const ModeTracking& t,
                                 const TrackingProblem& problem, const Diagnostics& diagnostics);
// The same with the physical names of every root of every point given (names[speed][k], as
// physical_names(problem.axis, points) gives them). The steps between neighbouring speeds
// are classified on `threads` threads (0: one per core) where the problem is concurrent,
// else on one; the result is the same bit for bit whatever the number.
AxisStability classify_stability(const std::vector<ModeSet>& points, const ModeTracking& t,
                                 const TrackingProblem& problem, const Diagnostics& diagnostics,
                                 const std::vector<std::vector<std::string>>& names,
                                 unsigned threads = 0);

// The invalid regions alone (classify_stability's).
std::vector<InvalidRegion> invalid_regions(const std::vector<ModeSet>& points,
                                           const TrackingProblem& problem,
                                           const Diagnostics& diagnostics);

// The reasons of the regions holding V (closed), joined by "; "; "" if none.
std::string invalid_reason_at(const std::vector<InvalidRegion>& regions, double V);

}  // namespace kytoon::linear
