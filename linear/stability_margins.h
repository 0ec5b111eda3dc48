// Stability margins at every speed of a tracked sweep: the least-stable mode (the root of
// largest Re), its damping ratio and its time to double or to half, and the oscillatory mode
// nearest neutral damping, flagged when it is lightly damped.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "linear/mode_tracking.h"
#include "linear/stability_events.h"

namespace kytoon::linear {

// An oscillatory mode is near neutral when |damping ratio| < kNearNeutralDamping. At 0.01 an
// oscillation needs ln 2 / (2 pi 0.01) = 11 cycles to halve or double its amplitude, the
// usual bound of a lightly damped mode. It is also the size of what the model's own options
// change in the LRC balloon's lightly damped modes: 0.005 (lat-2 at 3 m/s, wind-axis force
// coefficients; long-1 at 22 m/s, the pitch rate's drag) to 0.04 (long-1 at 22 m/s, the
// equation's Cm_alphadot factor) (docs/validation.md, "Critical speeds and margins"), so
// below it the model does not establish the sign of the damping.
inline constexpr double kNearNeutralDamping = 0.01;

struct MarginMode {
  int root = -1;                // index in the speed's ModeSet; -1 if there is none
  std::string mode;             // branch name
  std::string name;             // physical name at the speed
  Complex lambda;               // the root (Im >= 0), 1/s
  std::optional<double> damping_ratio;  // -Re/|lambda|, - (none for lambda = 0)
};

struct SpeedMargin {
  double V = 0.0;               // m/s
  MarginMode least_stable;      // the root of largest Re (of a pair, the one with Im > 0)
  std::optional<double> time_to_double;  // ln 2 / Re of least_stable, s, if Re > 0
  std::optional<double> time_to_half;    // ln 2 / -Re, s, if Re < 0
  MarginMode nearest_neutral;   // the root with Im > 0 of smallest |damping ratio| (root -1
                                // if every root is real)
  bool near_neutral = false;    // |nearest_neutral's damping ratio| < kNearNeutralDamping
  bool valid = true;            // V in no invalid region
  std::string invalid_reason;   // else their reasons
};

// One SpeedMargin per point. `names` the physical names of every root of every point
// (physical_names), `regions` the axis's invalid regions.
std::vector<SpeedMargin> stability_margins(const std::vector<ModeSet>& points,
                                           const ModeTracking& t,
                                           const std::vector<std::vector<std::string>>& names,
                                           const std::vector<InvalidRegion>& regions);

}  // namespace kytoon::linear
