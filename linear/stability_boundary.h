// Wind speeds at which the linear system changes stability: the spectral abscissa
// a(V) = max Re(lambda) over all 2n roots changes sign. Each sign change between two speeds
// of a sweep is refined by re-solving the model at intermediate speeds (Boost TOMS 748
// bracketing) to 1e-6 m/s. The root that crosses is reported with its frequency: a complex
// pair (Hopf, flutter-like) or a real root (divergence).
//
// This uses the whole spectrum, so it needs no mode identity; per-mode crossings follow the
// mode tracking of a later module.
#pragma once

#include <vector>

#include "linear/sweep.h"

namespace kytoon::linear {

struct CriticalSpeed {
  Axis axis = Axis::longitudinal;
  double V = 0.0;      // wind speed where max Re(lambda) = 0, m/s
  Complex root;        // the crossing root at V (Im >= 0), 1/s
  bool oscillatory = false;  // complex pair (true) or real root (false)
  bool onset = false;        // true if the system is unstable just above V
};

inline constexpr double kCriticalSpeedTolerance = 1e-6;  // m/s

std::vector<CriticalSpeed> find_critical_speeds(const AxisSweep& sweep,
                                                const models::BalloonParameters& p,
                                                const models::AeroModel& aero,
                                                const LinearOptions& options);

}  // namespace kytoon::linear
