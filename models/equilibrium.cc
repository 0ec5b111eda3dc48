#include "models/equilibrium.h"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "models/errors.h"

namespace kytoon::models {

Equilibrium solve_equilibrium(const BalloonParameters& p, const AeroModel& aero, double V,
                              Diagnostics& diagnostics) {
  Equilibrium eq;
  eq.V = V;
  eq.q = 0.5 * p.RHO * V * V;
  eq.trim = trim(p, aero, V);
  const TrimResult& t = eq.trim;
  const double deg = 180.0 / std::numbers::pi;
  if (!t.converged)
    diagnostics.push_back(
        {"trim-not-converged", "", V,
         fmt::format("ITERATION FOR TRIM DID NOT CONVERGE IN {} ITERATIONS, ALPHA = {:.6g} deg, "
                     "TALPHA = {:.6g} deg (V = {} m/s); the last iterate is used",
                     t.iterations, t.alpha * deg, t.next_alpha * deg, V)});
  for (const auto& [name, c] : {std::pair{"CD", &aero.CD}, std::pair{"CL", &aero.CL},
                                std::pair{"CMR", &aero.CMR}})
    if (!c->in_range(t.alpha))
      diagnostics.push_back(
          {"table-extrapolated", "", V,
           fmt::format("trim angle {:.4f} deg at V = {} m/s is outside the table of {}; the "
                       "table's end tangent is used",
                       t.alpha * deg, V, name)});

  if (!(std::abs(t.alpha) < 0.5 * std::numbers::pi)) {
    // No trim in -90 .. 90 deg (limitation 2). With no net buoyancy, that is a balloon whose
    // lift at this speed cannot raise the cable (limitation 3).
    const bool heavy = p.BUOY - p.WTS <= 0.0;
    throw InputError(
        "", 0, heavy ? "BUOY" : "trim",
        fmt::format("at V = {} m/s the balloon cannot trim: the trim iteration ends at alpha = "
                    "{:.4g} deg, outside -90 .. 90 deg (report limitation 2){}",
                    V, t.alpha * deg,
                    heavy ? fmt::format("; the net buoyancy BUOY - WTS = {:.6g} N and the lift "
                                        "cannot raise the cable",
                                        p.BUOY - p.WTS)
                          : "; check the aerodynamic coefficients"));
  }
  const double drag = t.CD * eq.q * p.S;
  const double vertical = t.CL * eq.q * p.S - p.WTS + p.BUOY;
  if (!(drag > 0.0))
    throw InputError("", 0, "CD",
                     fmt::format("balloon drag at trim is {:.6g} N at V = {} m/s (alpha = {:.4f} "
                                 "deg); it must be positive (report limitation 6)",
                                 drag, V, t.alpha * deg));
  if (!(vertical > 0.0))
    throw InputError("", 0, "BUOY",
                     fmt::format("net lift BUOY - WTS + lift = {:.6g} N at V = {} m/s cannot "
                                 "raise the cable; it must be positive (report limitation 3)",
                                 vertical, V));
  const double T1 = std::hypot(drag, vertical);                                   // (11a)
  const double gamma1 = std::acos(drag / T1);                                     // (11b)
  eq.cable = {p.CLC, p.WC, p.CDC * p.CDIAM * eq.q};                               // (12a)
  eq.tether = solve_flying_cable(eq.cable, T1, gamma1);
  if (eq.tether.on_ground)
    diagnostics.push_back(
        {"cable-on-ground", "", V,
         fmt::format("at V = {} m/s the balloon cannot hold the whole cable off the ground "
                     "(report limitation 1): the ground angle GAM0 is clamped at 0 and the "
                     "tether results do not meet the cable length",
                     V)});
  if (V < 0.5)
    diagnostics.push_back(
        {"low-speed", "", V,
         fmt::format("V = {} m/s is below the report's minimum of about 0.5 m/s (limitation 7): "
                     "tether springs lose significant figures and k_zz grows without bound",
                     V)});
  return eq;
}

}  // namespace kytoon::models
