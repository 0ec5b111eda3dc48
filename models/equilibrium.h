// Steady equilibrium of the balloon and its tether at one wind speed: trim (eq. 7), tether
// top conditions (eq. 11) and Neumark's flying cable (eqs. 12-15). It is the same for the
// longitudinal and the lateral analysis (tapes 30 and 32 of both programs agree).
#pragma once

#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/diagnostics.h"
#include "models/neumark_cable.h"
#include "models/trim.h"

namespace kytoon::models {

struct Equilibrium {
  double V = 0.0;        // wind speed, m/s
  double q = 0.0;        // dynamic pressure rho V^2 / 2, Pa
  TrimResult trim;
  CableProperties cable;  // length, weight and drag per length n at this speed
  CableEquilibrium tether;
};

// Solves the equilibrium at wind speed V and appends the report's diagnostics (trim not
// converged, cable on the ground, low speed) to `diagnostics`.
// Throws InputError for a trim angle outside -90 .. 90 deg (limitation 2), a non-positive
// drag (limitation 6) and a net lift that cannot raise the cable (limitation 3): they are
// properties of the input. NumericalError if a solve fails.
Equilibrium solve_equilibrium(const BalloonParameters& p, const AeroModel& aero, double V,
                              Diagnostics& diagnostics);

}  // namespace kytoon::models
