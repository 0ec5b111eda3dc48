// Tests Neumark's flying cable (models/neumark_cable.h, report eqs. 12-17 and 23) against an
// independent integration of the cable ODE, the catenary and short-cable limits, finite
// differences of the statics for the springs of eqs. (16)-(17), and the on-ground clamp.
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "models/neumark_cable.h"
#include "support/reference_table.h"

namespace kytoon::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// --- Independent cable ODE ---------------------------------------------------------------
// State along the arc length s (increasing upward from the winch), wind horizontal towards
// +x, gamma above the horizontal:
//   dT/ds = w sin g,  T dg/ds = w cos g + n sin^2 g,  dx/ds = cos g,  dz/ds = sin g.
struct CableState {
  double T = 0.0, g = 0.0, x = 0.0, z = 0.0;
};

CableState axpy(const CableState& y, const CableState& k, double h) {
  return {y.T + h * k.T, y.g + h * k.g, y.x + h * k.x, y.z + h * k.z};
}

CableState rk4_step(const CableState& y, double h, auto&& rhs) {
  const CableState k1 = rhs(y), k2 = rhs(axpy(y, k1, 0.5 * h)), k3 = rhs(axpy(y, k2, 0.5 * h)),
                   k4 = rhs(axpy(y, k3, h));
  return {y.T + h / 6.0 * (k1.T + 2.0 * k2.T + 2.0 * k3.T + k4.T),
          y.g + h / 6.0 * (k1.g + 2.0 * k2.g + 2.0 * k3.g + k4.g),
          y.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
          y.z + h / 6.0 * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z)};
}

struct OdeResult {
  double T0 = 0.0, gamma0 = 0.0, x1 = 0.0, z1 = 0.0, length = 0.0;
};

// RK4 in s from the balloon (s = l, tension T1 at gamma1) down to the winch (s = 0) in
// `steps` equal steps. x, z start at 0 at the top, so the winch ends at (-x1, -z1).
OdeResult integrate_cable_down(double n, double w, double l, double T1, double gamma1,
                               int steps) {
  auto rhs = [n, w](const CableState& y) {
    const double s = std::sin(y.g), c = std::cos(y.g);
    return CableState{w * s, (w * c + n * s * s) / y.T, c, s};
  };
  CableState y{T1, gamma1, 0.0, 0.0};
  const double h = -l / steps;
  for (int i = 0; i < steps; ++i) y = rk4_step(y, h, rhs);
  return {y.T, y.g, -y.x, -y.z, l};
}

// The same equations with gamma as the independent variable (for a cable whose lower part
// lies on the ground: integrate from gamma1 down to gamma = 0, the touch-down point):
//   dT/dg = T w sin g / N,  ds/dg = T / N,  dx/dg = T cos g / N,  dz/dg = T sin g / N,
// N = w cos g + n sin^2 g. The state's g slot carries the arc length s.
OdeResult integrate_cable_in_gamma(double n, double w, double T1, double gamma1, int steps) {
  double gamma = gamma1;
  auto rhs_at = [n, w](double g) {
    return [n, w, g](const CableState& y) {
      const double s = std::sin(g), c = std::cos(g), N = w * c + n * s * s;
      return CableState{y.T * w * s / N, y.T / N, y.T * c / N, y.T * s / N};
    };
  };
  CableState y{T1, 0.0, 0.0, 0.0};
  const double h = -gamma1 / steps;
  for (int i = 0; i < steps; ++i) {
    // Non-autonomous RK4: the right-hand side depends on gamma explicitly.
    const CableState k1 = rhs_at(gamma)(y);
    const CableState k2 = rhs_at(gamma + 0.5 * h)(axpy(y, k1, 0.5 * h));
    const CableState k3 = rhs_at(gamma + 0.5 * h)(axpy(y, k2, 0.5 * h));
    const CableState k4 = rhs_at(gamma + h)(axpy(y, k3, h));
    y = {y.T + h / 6.0 * (k1.T + 2.0 * k2.T + 2.0 * k3.T + k4.T),
         y.g + h / 6.0 * (k1.g + 2.0 * k2.g + 2.0 * k3.g + k4.g),
         y.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
         y.z + h / 6.0 * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z)};
    gamma += h;
  }
  // Integrating from gamma1 to 0 with h < 0 makes s, x, z decrease: their magnitudes are
  // the lifted length and the attachment coordinates.
  return {y.T, 0.0, -y.x, -y.z, -y.g};
}

// Cable drag per length of the LRC tether (eq. 12a with the report's C_Dc, d_c, rho).
double lrc_drag_per_length(double V) { return 1.17 * 0.0141 * 0.5 * 1.225 * V * V; }

struct TopCondition {
  double V, T1, gamma1;  // m/s, N, rad
};

// T1, GAM1 printed on tape 32 at wind speed V (the table's own top conditions).
TopCondition lrc_top(double V) {
  const auto t = testing::read_reference_table(testing::reference_dir() +
                                               "/balloon/long_tether.csv");
  const int cv = t.column("V"), ct = t.column("T1"), cg = t.column("GAM1");
  for (const auto& row : t.rows)
    if (row[cv] == V) return {V, row[ct], row[cg] * kDeg};
  throw std::runtime_error(fmt::format("long_tether.csv has no row V = {}", V));
}

struct CableCase {
  std::string name;
  CableProperties cable;
  double T1, gamma1;
};

std::vector<CableCase> ode_cases() {
  std::vector<CableCase> cases;
  for (double V : {2.0, 10.0, 30.0}) {
    const TopCondition top = lrc_top(V);
    cases.push_back({fmt::format("LRC V={}", V), {61.0, 0.343, lrc_drag_per_length(V)},
                     top.T1, top.gamma1});
  }
  // Off-reference cases: heavy cable in a strong wind, light cable in a weak one.
  cases.push_back({"heavy", {30.0, 1.0, 0.5}, 50.0, 1.2});
  cases.push_back({"light", {120.0, 0.05, 0.02}, 20.0, 0.7});
  return cases;
}

TEST(NeumarkCable, MatchesAnIndependentIntegrationOfTheCableOde) {
  // RK4 with 2000 steps (h = l/2000, 0.03 m for the LRC tether): the global error is
  // ~(h/L)^4 L with L = T/(w + n) >= 30 m the length over which the cable turns, i.e.
  // ~1e-13 m, at the rounding level. Checked: halving the step must change the ODE result
  // by < 1e-12 of the scale (T1, 1 rad, l; observed <= 3e-15). The reference is therefore
  // exact for this purpose, and the tolerance is the solver's: its quadratures are asked
  // for a relative accuracy of 1e-12 (kQuadratureTolerance in neumark_cable.cc), which the
  // root for gamma0 and eqs. (14)-(15) carry over with a factor O(1-100): 1e-10 of the scale (observed agreement ~1e-14, Gauss-Kronrod converging far past its request).
  // A wrong eq. 12e, 13, 14 or 15 would be O(1e-3) or larger.
  constexpr int kSteps = 2000;
  constexpr double kStepHalvingTolerance = 1e-12;
  constexpr double kTolerance = 1e-10;
  for (const auto& c : ode_cases()) {
    SCOPED_TRACE(c.name);
    const double n = c.cable.drag_per_length, w = c.cable.weight_per_length, l = c.cable.length;
    const OdeResult ode = integrate_cable_down(n, w, l, c.T1, c.gamma1, kSteps);
    const OdeResult fine = integrate_cable_down(n, w, l, c.T1, c.gamma1, 2 * kSteps);
    ASSERT_GT(ode.gamma0, 0.0) << "the case must keep the whole cable off the ground";
    EXPECT_NEAR(fine.T0, ode.T0, kStepHalvingTolerance * c.T1);
    EXPECT_NEAR(fine.gamma0, ode.gamma0, kStepHalvingTolerance);
    EXPECT_NEAR(fine.x1, ode.x1, kStepHalvingTolerance * l);
    EXPECT_NEAR(fine.z1, ode.z1, kStepHalvingTolerance * l);

    const CableEquilibrium eq = solve_flying_cable(c.cable, c.T1, c.gamma1);
    EXPECT_FALSE(eq.on_ground);
    EXPECT_DOUBLE_EQ(eq.T1, c.T1);
    EXPECT_DOUBLE_EQ(eq.gamma1, c.gamma1);
    EXPECT_NEAR(eq.T0, fine.T0, kTolerance * c.T1);
    EXPECT_NEAR(eq.gamma0, fine.gamma0, kTolerance);
    EXPECT_NEAR(eq.x1, fine.x1, kTolerance * l);
    EXPECT_NEAR(eq.z1, fine.z1, kTolerance * l);
    EXPECT_DOUBLE_EQ(eq.p, 0.5 * w / n);  // eq. (12b)
  }
}

TEST(NeumarkCable, ReproducesTape32AtTheReferenceTopConditions) {
  // With tape 32's own T1 and GAM1 as input, X1, Z1, GAM0, T0 come out as printed, which
  // ties the CDRAG column to the n of eq. (12a) and the table to eqs. (13)-(15). The inputs
  // are themselves rounded to 4 digits (T1 to 0.05 %, GAM1 to 0.005 deg); propagated, that
  // moves the outputs by up to ~0.1 %, so they are checked to 0.3 % (observed <= 0.04 %).
  // The exact physics is checked against the ODE above.
  constexpr double kRounded = 3e-3;
  for (double V : {20.0, 30.0, 40.0, 51.0}) {  // rows without OCR slips in tape 32
    SCOPED_TRACE(fmt::format("V = {}", V));
    const auto t = testing::read_reference_table(testing::reference_dir() +
                                                 "/balloon/long_tether.csv");
    const TopCondition top = lrc_top(V);
    const CableEquilibrium eq =
        solve_flying_cable({61.0, 0.343, lrc_drag_per_length(V)}, top.T1, top.gamma1);
    for (const auto& row : t.rows) {
      if (row[t.column("V")] != V) continue;
      // CDRAG printed to 4 significant digits: within one unit of the last digit (half a
      // unit of print rounding, the rest margin).
      EXPECT_NEAR(lrc_drag_per_length(V), row[t.column("CDRAG")],
                  testing::g4_last_digit_unit(row[t.column("CDRAG")]));
      EXPECT_NEAR(eq.x1, row[t.column("X1")], kRounded * row[t.column("X1")]);
      EXPECT_NEAR(eq.z1, row[t.column("Z1")], kRounded * row[t.column("Z1")]);
      EXPECT_NEAR(eq.gamma0 / kDeg, row[t.column("GAM0")], kRounded * row[t.column("GAM0")]);
      EXPECT_NEAR(eq.T0, row[t.column("T0")], kRounded * row[t.column("T0")]);
    }
  }
}

TEST(NeumarkCable, LateralSpringReproducesTape31) {
  // The listing's YSUBY form of k_yy (neumark_cable.h) at tape 32's top conditions gives
  // tape 31's SKYY (lateral program, RATIOKY = 1). Same 0.3 % as above for the rounded
  // inputs (observed <= 0.03 %).
  constexpr double kRounded = 3e-3;
  const auto springs = testing::read_reference_table(testing::reference_dir() +
                                                     "/balloon/lat_springs.csv");
  for (double V : {5.0, 10.0, 30.0, 51.0}) {
    SCOPED_TRACE(fmt::format("V = {}", V));
    const TopCondition top = lrc_top(V);
    const CableProperties cable{61.0, 0.343, lrc_drag_per_length(V)};
    const double kyy = lateral_spring(cable, solve_flying_cable(cable, top.T1, top.gamma1));
    int found = 0;
    for (const auto& row : springs.rows)
      if (row[springs.column("V")] == V) {
        EXPECT_NEAR(kyy, row[springs.column("SKYY")], kRounded * row[springs.column("SKYY")]);
        ++found;
      }
    EXPECT_EQ(found, 1);
  }
}

// --- The same equations in long double -------------------------------------------------
// Eq. (13) solved by Newton's method to convergence on Boost's adaptive 61-point
// Gauss-Kronrod rule in long double (64-bit mantissa) asked for 1e-16, and eqs. (14), (15)
// and the k_yy integral on the same rule: an independent computation within about 1e-16 of
// the exact solution, 100 times below the tolerance of the test that uses it.
struct LongDoubleCable {
  long double gamma0, x1, z1, lateral_integral;
};

LongDoubleCable long_double_cable(const CableProperties& cable, double T1, double gamma1) {
  using R = long double;
  const R n = cable.drag_per_length, w = cable.weight_per_length, p = w / (2 * n);
  const R q = std::sqrt(1 + p * p), e = p / q;
  const auto tau = [&](R g) {
    return std::pow((q + p - std::cos(g)) / (q - p + std::cos(g)), e);
  };
  // sin^2 g + 2p cos g = (q + p - cos g)(q - p + cos g); sin^2 directly, no cancellation.
  const auto f = [&](R g) {
    return tau(g) / (std::sin(g) * std::sin(g) + 2 * p * std::cos(g));
  };
  const R g1 = gamma1, tau1 = tau(g1), target = n * tau1 * cable.length / T1;
  using Rule = boost::math::quadrature::gauss_kronrod<R, 61>;
  const auto integral = [](auto&& h, R a, R b) { return Rule::integrate(h, a, b, 12, 1e-16L); };
  R lo = 0, hi = g1, g = g1 / 2;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const R miss = integral(f, g, g1) - target;
    if (miss > 0) lo = g;
    else hi = g;
    R next = g + miss / f(g);
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;
    // Converged when the step is below 1e-17 of the angle (the long double rounding of the
    // miss, ~1e-19 of the integral, moves the root by less).
    const bool done = std::abs(next - g) <= 1e-17L * g1;
    g = next;
    if (done) break;
  }
  const R sigma = integral([&](R a) { return f(a) * std::cos(a); }, g, g1);
  const R lateral = integral([&](R a) { return std::sqrt(f(a)); }, g, g1);
  return {g, T1 * sigma / (n * tau1), (T1 - T1 * tau(g) / tau1) / w, lateral};
}

TEST(NeumarkCable, AgreesWithTheSameEquationsInLongDoubleToRounding) {
  // The quadratures' own accuracy (1e-12 of each integral asked; the rules converge far
  // past it) and a root to the last bit make gamma0, x1, z1 and the k_yy integral agree
  // with the long double solution to the double solution's rounding: <= 1.2e-15 observed
  // (the sums of ~40 nodes and the Newton increments). 1e-14 of each quantity's scale
  // (gamma1; the cable length; the integral) leaves that margin, and is below the 1e-12
  // by which a root accepted anywhere within the quadrature's tolerance would miss: the
  // roots of the linear model amplify such errors 100-fold and more at low speeds, where
  // the springs' Delta (eq. 17) is a difference of nearly equal terms.
  constexpr double kTolerance = 1e-14;
  std::vector<CableCase> cases = ode_cases();
  // Top conditions between tape 32's rows (strong, moderate and weak wind, 61 and 30 m).
  for (const double V : {5.85, 20.7}) {
    const TopCondition top = lrc_top(std::round(V));
    for (const double l : {61.0, 30.0})
      cases.push_back({fmt::format("LRC V={} l={}", V, l), {l, 0.343, lrc_drag_per_length(V)},
                       top.T1, top.gamma1});
  }
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const CableEquilibrium eq = solve_flying_cable(c.cable, c.T1, c.gamma1);
    const LongDoubleCable ref = long_double_cable(c.cable, c.T1, c.gamma1);
    ASSERT_FALSE(eq.on_ground);
    const double l = c.cable.length;
    EXPECT_NEAR(eq.gamma0, static_cast<double>(ref.gamma0), kTolerance * c.gamma1);
    EXPECT_NEAR(eq.x1, static_cast<double>(ref.x1), kTolerance * l);
    EXPECT_NEAR(eq.z1, static_cast<double>(ref.z1), kTolerance * l);
    EXPECT_NEAR(eq.lateral_integral, static_cast<double>(ref.lateral_integral),
                kTolerance * static_cast<double>(ref.lateral_integral));
  }
}

// --- Vanishing drag: the catenary -------------------------------------------------------
struct Catenary {
  double T0, gamma0, x1, z1;
};

// Catenary of weight w per length hanging from (T1, gamma1) over the length l: the
// horizontal tension H = T1 cos g1 is constant and tan g falls by w/H per unit length.
Catenary catenary(double w, double l, double T1, double gamma1) {
  const double H = T1 * std::cos(gamma1);
  const double gamma0 = std::atan(std::tan(gamma1) - w * l / H);
  return {H / std::cos(gamma0), gamma0,
          H / w * (std::asinh(std::tan(gamma1)) - std::asinh(std::tan(gamma0))),
          H / w * (1.0 / std::cos(gamma1) - 1.0 / std::cos(gamma0))};
}

TEST(NeumarkCable, VanishingDragGivesTheCatenary) {
  // First-order bounds from the drag as a perturbation: the drag per length is at most n,
  // so with the top force fixed the force vector at the winch differs from the catenary's
  // by at most n l (weight totals agree): |dT0| <= n l, |d gamma0| <= n l / T0. The tension
  // vector anywhere differs by at most n l and T >= T0, so the angle along the cable
  // differs by at most n l / T0 and the end point by at most l * n l / T0. These hold to
  // O(n^2), negligible at n = 1e-6 w; rounding in q - p (p = 5e5: ~1e-10 relative) is far
  // smaller than the bounds (~1e-7).
  struct Case {
    double w, l, T1, gamma1;
  };
  for (const Case& c : {Case{0.343, 61.0, 100.0, 1.0}, Case{0.343, 61.0, 40.0, 0.9},
                        Case{2.0, 10.0, 60.0, 1.0}}) {
    SCOPED_TRACE(fmt::format("w={} l={} T1={} gamma1={}", c.w, c.l, c.T1, c.gamma1));
    const Catenary cat = catenary(c.w, c.l, c.T1, c.gamma1);
    ASSERT_GT(cat.gamma0, 0.1) << "the case must lift the whole cable";
    auto errors = [&](double ratio) {
      const double n = ratio * c.w;
      const CableEquilibrium eq = solve_flying_cable({c.l, c.w, n}, c.T1, c.gamma1);
      EXPECT_FALSE(eq.on_ground);
      const double nl = n * c.l;
      EXPECT_LE(std::abs(eq.T0 - cat.T0), nl);
      EXPECT_LE(std::abs(eq.gamma0 - cat.gamma0), nl / cat.T0);
      EXPECT_LE(std::abs(eq.x1 - cat.x1), c.l * nl / cat.T0);
      EXPECT_LE(std::abs(eq.z1 - cat.z1), c.l * nl / cat.T0);
      return std::array<double, 4>{eq.T0 - cat.T0, eq.gamma0 - cat.gamma0, eq.x1 - cat.x1,
                                   eq.z1 - cat.z1};
    };
    const auto e6 = errors(1e-6);
    const auto e5 = errors(1e-5);
    // The deviation is linear in n: ten times the drag, ten times the deviation (within
    // 5 %, the O(n^2) term and rounding being ~1e-5 and ~1e-3 of the deviation).
    for (std::size_t i = 0; i < e6.size(); ++i) EXPECT_NEAR(e5[i] / e6[i], 10.0, 0.5) << i;
  }
}

// --- Short cable: the straight pendulum -------------------------------------------------
TEST(NeumarkCable, ShortCableIsStraightAndItsLateralSpringIsThePendulum) {
  // For l -> 0 the cable is a straight segment: gamma0 -> gamma1, T0 -> T1,
  // x1 -> l cos g1, z1 -> l sin g1, and k_yy -> T1 / l (a string of tension T1 and length
  // l displaced sideways). Each error is O(l) (relative to its scale): halving l halves
  // it. Ratios are checked to 5 % (the O(l^2) remainder moves them by <= 2.5 %, at the
  // first halving 2 m -> 1 m, and by less for shorter cables).
  const double n = 1.0, w = 0.343, T1 = 100.0, g1 = 1.0;
  const double s1 = std::sin(g1), c1 = std::cos(g1);
  auto errors = [&](double l) {
    const CableProperties cable{l, w, n};
    const CableEquilibrium eq = solve_flying_cable(cable, T1, g1);
    EXPECT_FALSE(eq.on_ground);
    return std::array<double, 5>{g1 - eq.gamma0, (T1 - eq.T0) / T1, eq.x1 / l - c1,
                                 eq.z1 / l - s1, lateral_spring(cable, eq) * l / T1 - 1.0};
  };
  auto previous = errors(2.0);
  for (double l = 1.0; l >= 1.0 / 64.0; l /= 2.0) {
    SCOPED_TRACE(fmt::format("l = {} m", l));
    const auto e = errors(l);
    for (std::size_t i = 0; i < e.size(); ++i) {
      EXPECT_NE(e[i], 0.0) << i;
      EXPECT_NEAR(previous[i] / e[i], 2.0, 0.1) << i;
    }
    // The leading term of the angle change: d gamma/ds = (w cos g1 + n sin^2 g1)/T1 at the
    // top, so (g1 - g0)/l differs from it by O(l); 0.01 * l relative bounds the observed
    // 0.002 * l (the curvature's own rate of change).
    const double slope = (w * c1 + n * s1 * s1) / T1;
    EXPECT_NEAR(e[0] / l, slope, 0.01 * l * slope);
    // T1 - T0 -> w l sin g1 (dT/ds = w sin g), same O(l) reasoning (observed 0.003 * l).
    EXPECT_NEAR(e[1] * T1 / l, w * s1, 0.01 * l * w * s1);
    previous = e;
  }
}

// --- Springs of eqs. (16)-(17) against finite differences of the statics ---------------
std::array<double, 2> attachment(const CableProperties& cable, double T1, double gamma1) {
  const CableEquilibrium eq = solve_flying_cable(cable, T1, gamma1);
  return {eq.x1, eq.z1};
}

// The top tension and angle that put the cable end at (X, Z): 2-D Newton on
// solve_flying_cable, with a central-difference Jacobian, from (T, g), each step halved
// until it reduces the miss (the near-taut cable is strongly nonlinear). It stops when no
// step reduces the miss any more (the solver's own rounding, ~1e-15 l) and must end below
// 1e-13 l, so that the force error it leaves is below the finite differences' noise.
std::array<double, 2> top_for_attachment(const CableProperties& cable, double X, double Z,
                                         double T, double g) {
  auto miss_at = [&](double t, double a) {
    const auto at = attachment(cable, t, a);
    return std::array<double, 3>{at[0] - X, at[1] - Z, std::hypot(at[0] - X, at[1] - Z)};
  };
  auto r = miss_at(T, g);
  for (int iteration = 0; iteration < 50 && r[2] > 0.0; ++iteration) {
    const double dT = 1e-6 * T, dg = 1e-7;
    const auto tp = attachment(cable, T + dT, g), tm = attachment(cable, T - dT, g);
    const auto gp = attachment(cable, T, g + dg), gm = attachment(cable, T, g - dg);
    const double a = (tp[0] - tm[0]) / (2 * dT), b = (gp[0] - gm[0]) / (2 * dg);
    const double c = (tp[1] - tm[1]) / (2 * dT), d = (gp[1] - gm[1]) / (2 * dg);
    const double det = a * d - b * c;
    const double step_T = -(d * r[0] - b * r[1]) / det, step_g = -(-c * r[0] + a * r[1]) / det;
    bool improved = false;
    for (double f = 1.0; f > 1e-6; f *= 0.5) {
      const auto trial = miss_at(T + f * step_T, g + f * step_g);
      if (trial[2] < r[2]) {
        T += f * step_T;
        g += f * step_g;
        r = trial;
        improved = true;
        break;
      }
    }
    if (!improved) break;  // converged to rounding
  }
  EXPECT_LT(r[2], 1e-13 * cable.length)
      << "Newton for the top conditions did not converge at X=" << X << " Z=" << Z;
  return {T, g};
}

TEST(NeumarkCable, LongitudinalSpringsAreTheDerivativesOfTheTetherForce) {
  // Convention found: with F = -T1 (cos g1, sin g1) the tether force on the balloon in
  // earth axes (x downwind, z up) and X = (x1, z1) the attachment point,
  //   k_xx = -dF_x/dx1, k_xz = -dF_x/dz1, k_zx = -dF_z/dx1, k_zz = -dF_z/dz1,
  // i.e. K = -dF/dX, first index the force component, second the displacement. The
  // report's stability axes (x forward into the wind, z down) reverse both axes, so F and
  // X both change sign and K is the same matrix there: no sign flips, and (16) can be
  // used unchanged as the restoring force -K (x, z) of eqs. (1)-(2). K is not symmetric
  // (the drag is not conservative): k_xz != k_zx, and the differences confirm it.
  //
  // Step: the statics are nonlinear on the scale of the slack l - |X| (the cable is taut
  // when the end has moved that far: 5 mm at V = 2 m/s), so h = min(2 mm, slack / 50).
  // Tolerance: central differences at h and h/2, Richardson-extrapolated, leave an O(h^4)
  // truncation, ~(h / slack)^4 < 1e-6 of k (the O(h^2) error observed at V = 5 and
  // h = 1 mm is 3e-5 of k, so the extrapolated one is ~1e-9); the end point is solved to
  // < 1e-13 l (Newton) on statics reproducible to ~1e-15 l, an error k * 1e-13 l / (2h) <
  // 1e-7 of k. 1e-6 of the largest spring leaves a margin above both (observed <= 2e-8,
  // at V = 2 m/s; <= 6e-9 elsewhere); a wrong sign or term of
  // (16) would be O(1), and the near-taut V = 2 m/s case is where a step that is too large
  // shows (0.5 % off k_zz at h = 2 mm).
  constexpr double kMaxStep = 2e-3;       // m
  constexpr double kRelTolerance = 1e-6;  // of max |k|, see above
  std::vector<CableCase> cases;
  for (double V : {2.0, 5.0, 10.0, 30.0}) {
    const TopCondition top = lrc_top(V);
    cases.push_back({fmt::format("LRC V={}", V), {61.0, 0.343, lrc_drag_per_length(V)},
                     top.T1, top.gamma1});
  }
  cases.push_back({"heavy", {30.0, 1.0, 0.5}, 50.0, 1.2});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const CableEquilibrium eq = solve_flying_cable(c.cable, c.T1, c.gamma1);
    ASSERT_FALSE(eq.on_ground);
    const CableSprings k = longitudinal_springs(c.cable, eq);
    auto force = [&](double X, double Z) {
      const auto top = top_for_attachment(c.cable, X, Z, eq.T1, eq.gamma1);
      return std::array<double, 2>{-top[0] * std::cos(top[1]), -top[0] * std::sin(top[1])};
    };
    // -dF/dX by central differences at step h, columns x1 then z1.
    auto minus_jacobian = [&](double h) {
      const auto xp = force(eq.x1 + h, eq.z1), xm = force(eq.x1 - h, eq.z1);
      const auto zp = force(eq.x1, eq.z1 + h), zm = force(eq.x1, eq.z1 - h);
      return std::array<double, 4>{-(xp[0] - xm[0]) / (2 * h), -(zp[0] - zm[0]) / (2 * h),
                                   -(xp[1] - xm[1]) / (2 * h), -(zp[1] - zm[1]) / (2 * h)};
    };
    const double slack = c.cable.length - std::hypot(eq.x1, eq.z1);
    const double h = std::min(kMaxStep, slack / 50.0);
    const auto coarse = minus_jacobian(h), fine = minus_jacobian(0.5 * h);
    std::array<double, 4> fd{};
    for (std::size_t i = 0; i < 4; ++i) fd[i] = (4.0 * fine[i] - coarse[i]) / 3.0;
    const std::array<double, 4> report{k.kxx, k.kxz, k.kzx, k.kzz};
    double scale = 0.0;
    for (double v : report) scale = std::max(scale, std::abs(v));
    const char* names[] = {"kxx", "kxz", "kzx", "kzz"};
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR(report[i], fd[i], kRelTolerance * scale) << names[i];
    // The stiffness is positive along x and z: displacing the attachment downwind or up
    // pulls it back.
    EXPECT_GT(k.kxx, 0.0);
    EXPECT_GT(k.kzz, 0.0);
  }
}

// --- Cable partly on the ground -----------------------------------------------------------
TEST(NeumarkCable, CableThatCannotBeLiftedLiesOnTheGround) {
  // T1 sin g1 = 4.8 N cannot carry the 20.9 N of 61 m of cable.
  const CableProperties cable{61.0, 0.343, 0.2};
  const double T1 = 10.0, g1 = 0.5;
  const CableEquilibrium eq = solve_flying_cable(cable, T1, g1);
  EXPECT_TRUE(eq.on_ground);
  EXPECT_EQ(eq.gamma0, 0.0);
  // The lifted part ends where gamma reaches 0: the ODE in gamma from g1 to 0 (RK4, 4000
  // steps of 1.25e-4 rad: truncation ~1e-14, as for the ODE in s above) gives its tension,
  // end point and length, which must be shorter than the cable.
  const OdeResult lifted = integrate_cable_in_gamma(0.2, 0.343, T1, g1, 4000);
  EXPECT_LT(lifted.length, cable.length);
  EXPECT_NEAR(eq.T0, lifted.T0, 1e-8 * T1);  // same reasoning as the ODE comparison above
  EXPECT_NEAR(eq.x1, lifted.x1, 1e-8 * cable.length);
  EXPECT_NEAR(eq.z1, lifted.z1, 1e-8 * cable.length);

  // A top tension that carries the whole cable (T1 sin g1 = 84 N > w l = 20.9 N) lifts it.
  const CableEquilibrium flying = solve_flying_cable(cable, 100.0, 1.0);
  EXPECT_FALSE(flying.on_ground);
  EXPECT_GT(flying.gamma0, 0.0);
}

}  // namespace
}  // namespace kytoon::models

namespace kytoon::models {
namespace {

// The shape ends where the equilibrium puts the attachment, starts at the winch at the
// winch angle, and climbs monotonically (tolerances: the quadrature's 1e-12 relative).
TEST(FlyingCableShape, RunsFromTheWinchToTheAttachment) {
  const CableProperties cable{61.0, 0.343, 1.17 * 0.0141 * 1.225 * 0.5 * 900.0};
  const CableEquilibrium eq = solve_flying_cable(cable, 400.0, 1.2);
  const auto pts = flying_cable_shape(cable, eq, 50);
  ASSERT_EQ(pts.size(), 50u);
  EXPECT_NEAR(pts.front().x, 0.0, 1e-12);
  EXPECT_NEAR(pts.front().height, 0.0, 1e-12);
  EXPECT_NEAR(pts.back().x, eq.x1, 1e-9 * eq.x1);
  EXPECT_NEAR(pts.back().height, eq.z1, 1e-9 * eq.z1);
  double length = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    EXPECT_GT(pts[k].height, pts[k - 1].height);
    length += std::hypot(pts[k].x - pts[k - 1].x, pts[k].height - pts[k - 1].height);
  }
  // The chords of 49 arcs are shorter than the cable by O(1/49^2) of its curvature.
  EXPECT_LT(length, cable.length);
  EXPECT_GT(length, 0.999 * cable.length);
}

// A strong wind (p = w / 2n of 1e-8) and a nearly horizontal cable: the integrands peak
// within 1e-4 rad of the ground angle, yet the quadratures converge within their bisection
// cap, and the cable's end stays within its length (chord <= length, to 1e-9).
TEST(NeumarkCable, StrongWindAndFlatCableConvergeWithinTheWorkCap) {
  for (const double gamma1 : {1e-3, 0.05, 1.2}) {
    const CableProperties cable{61.0, 0.343, 1.7e7};
    const CableEquilibrium eq = solve_flying_cable(cable, 1e9, gamma1);
    EXPECT_TRUE(std::isfinite(eq.x1) && std::isfinite(eq.z1)) << gamma1;
    EXPECT_LE(std::hypot(eq.x1, eq.z1), cable.length * (1.0 + 1e-9)) << gamma1;
    EXPECT_TRUE(std::isfinite(lateral_spring(cable, eq))) << gamma1;
  }
}

}  // namespace
}  // namespace kytoon::models
