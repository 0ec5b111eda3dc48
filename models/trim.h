// Static trim of the tethered balloon: Newton iteration of the report's eq. (7),
//   h_k1 (C_L q S + B - W_s) - M_s2 - (h_k2 C_D + cbar C_m) q S = 0,
// with h_k1, h_k2 of eqs. (8) and M_s2 of eq. (9), all functions of the trim angle alpha_t,
// and the static coefficients transferred from the reference point to the c.m. (eqs. 10b, 10d).
// As in subroutine TRIM: start at alpha = 0.05 rad, stop when a Newton step is at most
// 1e-6 rad, give up as the listing does when the step count exceeds 100 (ITC > ITCMAX), and
// return the coefficients at the last iterate evaluated.
// C_m and C_m,alpha are formed with C_D before CDINS and DELCD are added; C_D, C_L and C_m
// then include their constant increments (DELCD + CDINS, DELCL, DELCM).
#pragma once

#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"

namespace kytoon::models {

struct TrimResult {
  double alpha = 0.0;  // trim angle of attack alpha_t, rad
  double CD = 0.0;     // C_D incl. CDINS and DELCD, -
  double CL = 0.0;     // C_L incl. DELCL, -
  double CM = 0.0;     // C_m about the c.m. incl. DELCM, -
  double CDA = 0.0;    // C_D,alpha, per rad (DELCDA not included)
  double CLA = 0.0;    // C_L,alpha, per rad (DELCLA not included)
  double CMA = 0.0;    // C_m,alpha about the c.m., per rad (DELCMA not included)
  double xoc = 0.0;    // x_t/cbar: c.m. ahead of the reference point, stability axes, -
  double zoc = 0.0;    // z_t/cbar: c.m. below the reference point, stability axes, -
  double hk1 = 0.0;    // h_k1 of eq. (8a), m
  double hk2 = 0.0;    // h_k2 of eq. (8b), m
  double sin_alpha = 0.0, cos_alpha = 0.0;
  int iterations = 0;      // Newton steps taken
  bool converged = false;  // false: the report's "ITERATION FOR TRIM DID NOT CONVERGE"
  double next_alpha = 0.0; // the iterate after the last one (TLPHA), rad
};

// Trim at wind speed V (m/s). Throws NumericalError if the iteration produces a non-finite
// value; non-convergence is reported through `converged`, not thrown.
TrimResult trim(const BalloonParameters& p, const AeroModel& aero, double V);

}  // namespace kytoon::models
