// Neumark's flying cable: equilibrium shape of a heavy tether in a uniform wind, and the
// tether springs seen by the balloon (report eqs. 11-18 and 23, after Neumark, R&M 3333).
//
// The cable has weight w per unit length and a drag n sin^2(gamma) per unit length normal
// to it (n = C_Dc d_c rho V^2 / 2, no tangential drag). Along the cable, with gamma the
// angle from the horizontal,
//   d ln T / d gamma = 2p sin g / (sin^2 g + 2p cos g),   ds/d gamma = T / (n (sin^2 g + 2p cos g))
// with p = w/(2n), q = sqrt(1 + p^2), whose solution is T = T1 tau(g)/tau(g1) with
//   tau(g) = ((q + p - cos g) / (q - p + cos g))^(p/q)                            (12e)
// so that the cable length l_c = T1/(n tau1) * Integral_{g0}^{g1} tau/(sin^2 g + 2p cos g) dg
// (eqs. 12d, 13), x1 = T1/(n tau1) Integral tau cos g/(...) dg (15), z1 = (T1 - T0)/w (14b).
// Integrals use adaptive Gauss-Kronrod rules (Boost.Math's), of an order chosen from where
// the integrand stops being analytic; g0 is found by Halley's method on eq. (13) from a
// Runge-Kutta estimate, each step adding the integral over that step only.
#pragma once

#include <vector>

namespace kytoon::models {

struct CableProperties {
  double length = 0.0;             // l_c, cable length, m
  double weight_per_length = 0.0;  // w_c, N/m (> 0)
  double drag_per_length = 0.0;    // n = C_Dc d_c rho V^2 / 2, N/m (> 0)
};

struct CableEquilibrium {
  double T1 = 0.0;      // tension at the balloon (bridle confluence), N
  double gamma1 = 0.0;  // cable angle above the horizontal at the balloon, rad
  double T0 = 0.0;      // tension at the ground winch, N
  double gamma0 = 0.0;  // cable angle above the horizontal at the winch, rad, in [0, pi/2]
  double x1 = 0.0;      // horizontal distance winch -> attachment, downwind positive, m
  double z1 = 0.0;      // height of the attachment above the winch, m
  double p = 0.0;       // w/(2n), eq. (12b), -
  double tau0 = 0.0;    // tau(gamma0), eq. (12e), -
  double tau1 = 0.0;    // tau(gamma1), -
  // Integral_{gamma0}^{gamma1} sqrt(tau / (sin^2 g + 2p cos g)) dg, rad: the lateral spring's
  // (eq. 23, lateral_spring()), found with the length and x integrals on the same nodes.
  double lateral_integral = 0.0;
  // True when the cable cannot be held off the ground over its whole length: gamma0 is
  // then clamped at 0 as in the report (limitation 1), and the cable length is not met.
  bool on_ground = false;
};

// Equilibrium of the cable whose upper end carries tension T1 at angle gamma1 (eq. 11).
// Throws NumericalError if a quadrature or the root search fails.
CableEquilibrium solve_flying_cable(const CableProperties& cable, double T1, double gamma1);

// Points of the equilibrium cable from the winch (0, 0) to the attachment (x1, z1): x
// downwind and height above the winch, m, at `points` (>= 2) cable angles evenly spaced from
// gamma0 to gamma1 (eqs. 14-15 integrated from gamma0 to each angle). For a cable on the
// ground (eq.on_ground) this is its flying part, as the report's equilibrium has it.
struct CablePoint {
  double x = 0.0, height = 0.0;  // m
};
// Most points flying_cable_shape() computes (each is a quadrature); InputError beyond.
inline constexpr int kMaxShapePoints = 100000;
std::vector<CablePoint> flying_cable_shape(const CableProperties& cable, const CableEquilibrium& eq,
                                           int points);

// Tether spring constants at the attachment point, earth axes (eqs. 16-17), N/m.
struct CableSprings {
  double kxx = 0.0, kxz = 0.0, kzx = 0.0, kzz = 0.0;
};
CableSprings longitudinal_springs(const CableProperties& cable, const CableEquilibrium& eq);
// Delta of eq. (17), the denominator of the four springs (16), m:
//   x1 (sin g1 - sin g0) + z1 (cos g0 - cos g1) - l_c sin(g1 - g0).
// Positive for a flying cable; with the cable on the ground (eq.on_ground, g0 clamped at 0)
// the flying part does not meet l_c and Delta can pass through 0, where the springs and the
// longitudinal roots they hold pass through infinity.
double spring_denominator(const CableProperties& cable, const CableEquilibrium& eq);

// Lateral spring k_yy at the attachment point, N/m, in the form of the listing's YSUBY
// (`eq` from solve_flying_cable, which holds the integral; NumericalError otherwise):
//   k_yy = n sqrt(tau1 (sin^2 g1 + 2p cos g1)) / Integral_{g0}^{g1} sqrt(tau/(sin^2 g + 2p cos g)) dg
// (eq. 23 as printed lacks the square roots and does not reproduce tape 31).
double lateral_spring(const CableProperties& cable, const CableEquilibrium& eq);

}  // namespace kytoon::models
