#include "models/trim.h"

#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::models {

TrimResult trim(const BalloonParameters& p, const AeroModel& aero, double V) {
  constexpr double kStepTolerance = 1e-6;  // rad, the report's ERR
  constexpr int kMaxIterations = 100;      // the report's ITCMAX
  constexpr double kStart = 0.05;          // rad, the report's first TLPHA

  const double qS = 0.5 * p.RHO * V * V * p.S;
  // Distances from the c.m. (the report's SL, SH, BL, TL, TT, BH).
  const double sl = p.SLR + p.CGL, sh = p.SHR - p.CGH, bl = p.BLR - p.CGL;
  const double tl = p.TLR - p.CGL, tt = p.TTR - p.CGH, bh = p.CGH - p.BHR;
  const double d = p.BUOY * bl + p.WTS * sl;  // moment-arm sums of eqs. (6) and (9)
  const double e = p.BUOY * bh + p.WTS * sh;

  TrimResult r;
  double next = kStart;
  for (int iteration = 1;; ++iteration) {
    const double alpha = next;
    const CoefficientValue cl = aero.CL(alpha), cd = aero.CD(alpha), cmr = aero.CMR(alpha);
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    const double hk1 = tl * ca + tt * sa, hk2 = tt * ca - tl * sa;  // eqs. (8)
    const double f = (p.CGL * ca + p.CGH * sa) / p.CBAR;
    const double g = (p.CGH * ca - p.CGL * sa) / p.CBAR;
    const double cm = cmr.value - f * cl.value + g * cd.value;                   // (10b)
    const double cma = cmr.d_alpha - f * (cl.d_alpha + cd.value) -
                       g * (cl.value - cd.d_alpha);                              // (10d)
    const double CL = cl.value + p.DELCL, CM = cm + p.DELCM;
    const double CD = cd.value + p.DELCD + p.CDINS;
    const double vertical = p.BUOY - p.WTS + qS * CL;
    const double fun = hk1 * vertical - (hk2 * CD + CM * p.CBAR) * qS - d * ca + e * sa;
    const double dfun = hk2 * vertical + d * sa + e * ca +
                        (hk1 * (cl.d_alpha + CD) - hk2 * cd.d_alpha - cma * p.CBAR) * qS;
    next = alpha - fun / dfun;
    r = TrimResult{alpha, CD, CL,  CM, cd.d_alpha, cl.d_alpha, cma,  f,   g,
                   hk1,   hk2, sa, ca, iteration,  false,      next};
    if (!std::isfinite(next))
      throw NumericalError(fmt::format(
          "trim iteration at V = {} m/s produced a non-finite angle of attack (alpha = {} rad, "
          "d(eq. 7)/d(alpha) = {})",
          V, alpha, dfun));
    if (std::abs(alpha - next) <= kStepTolerance) {
      r.converged = true;
      return r;
    }
    if (iteration > kMaxIterations) return r;
  }
}

}  // namespace kytoon::models
