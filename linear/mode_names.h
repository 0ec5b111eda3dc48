// Physical names of the tethered balloon's modes, decided from each mode's shape at its own
// speed (docs/modes.md):
//   longitudinal  swing  the c.m.'s translation across the tether (the balloon swinging
//                        about the winch in the plane of the wind),
//                 heave  its translation along the tether (vertical in calm air, inclined
//                        with the tether in a wind),
//                 pitch  the hull's rotation about y (its ends moving by theta CBAR/2);
//   lateral       sway   the c.m.'s translation along y (the lateral swing),
//                 roll   the rotation about x (phi CBAR/2),
//                 yaw    the rotation about z (psi CBAR/2);
//   both          tether a mode in which the tether's own nodes carry most of the motion
//                        (a dynamic tether's string modes).
// A mode whose tether share is above 1/2 is a tether mode (numbered by |lambda| from 1);
// any other is named after the largest of its balloon shares; a real root gets
// "-aperiodic" after the name; a vector without motion (zero or not finite) gets no name; where two modes of one speed share a name, the one of
// larger |lambda| gets "-2" (then "-3", ...). A conjugate pair is one mode and carries one
// name. Because each name is decided at its speed from the shape alone, it does not depend
// on the sweep's range or on the order of the roots; the tracked branch names
// ("long-1", ..., linear/mode_tracking.h) stay as aliases that follow one root continuously.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "linear/mode_tracking.h"

namespace kytoon::linear {

// The three balloon components of an axis, in the order of ModeShares::balloon:
// {"swing", "heave", "pitch"} or {"sway", "roll", "yaw"}.
const std::array<std::string_view, 3>& shape_components(Axis axis);

// Shares of a mode's squared (weighted) vector, summing to 1.
struct ModeShares {
  std::array<double, 3> balloon{};  // shape_components() order
  double tether = 0.0;              // rows beyond the balloon's three (0 without tether states)
};

// Shares of root k of `m` (rows 0..2 the axis's balloon coordinates as ModeSet says; the
// longitudinal translation resolved along and across the tether at m.tether_elevation).
ModeShares mode_shares(Axis axis, const ModeSet& m, int k);

// The name of every root of `m` (a root with Im < 0 has its partner's name).
std::vector<std::string> physical_names(Axis axis, const ModeSet& m);

// The names of every root of every speed of a tracked sweep: names[speed][k].
std::vector<std::vector<std::string>> physical_names(Axis axis, const std::vector<ModeSet>& points);

// "swing (long-1)": a physical name with its branch alias, for messages.
std::string describe_mode(const std::string& name, const std::string& branch);

}  // namespace kytoon::linear
