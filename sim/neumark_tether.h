// Neumark's continuous flying cable (models/neumark_cable.h) as a quasi-static tether of
// the simulator, in the vertical plane of the wind: for an attachment point (x downwind,
// altitude h, y = 0) it finds the top tension T1 and angle gamma1 whose cable ends there
// (2-D Newton on solve_flying_cable, warm-started from the last point), and returns the
// force on the balloon -T1 (cos g1, 0, -sin g1) in earth axes. It is the limit the lumped
// tether must approach as its node count grows, and reproduces the report's equilibrium.
#pragma once

#include "models/neumark_cable.h"
#include "sim/frames.h"

namespace kytoon::sim {

class NeumarkPlanarTether {
 public:
  // `cable`: length, weight and drag per length at the wind speed of interest; (T1, gamma1):
  // a first guess of the top tension (N) and angle (rad), e.g. the report's equilibrium.
  NeumarkPlanarTether(models::CableProperties cable, double T1_guess, double gamma1_guess);

  // Force on the balloon at `attachment_E` (earth axes, y must be 0). Throws NumericalError
  // if no flying cable ends there (e.g. beyond the cable's reach).
  Vec3 force_on_balloon(const Vec3& attachment_E);
  const models::CableEquilibrium& last() const { return last_; }

 private:
  models::CableProperties cable_;
  double T1_, gamma1_;
  models::CableEquilibrium last_;
};

}  // namespace kytoon::sim
