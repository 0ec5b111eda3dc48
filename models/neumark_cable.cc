#include "models/neumark_cable.h"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <queue>
#include <array>

#include "models/errors.h"

namespace kytoon::models {
namespace {

// Relative accuracy asked of every cable quadrature (sum of the pieces' error estimates over
// the integral's L1 norm): far below the report's 6 printed digits and well above the
// rounding floor of a 15-point Gauss-Kronrod rule. The integrands peak sharply at one end
// in a strong wind (near gamma = 0, width sqrt(2p)) or a weak one (near pi/2, width 1/(2p)),
// so the bisection is global, always of the piece with the largest error; at most
// kMaxPieces pieces bound the work of one quadrature, and an estimate still above
// kQuadratureGiveUp there is a NumericalError.
constexpr double kQuadratureTolerance = 1e-12;
constexpr std::size_t kMaxPieces = 2000;
constexpr double kQuadratureGiveUp = 1e-8;

struct CableShape {
  double p, q, exponent;  // p, q of eqs. (12b, 12c) and p/q
  explicit CableShape(double p_) : p(p_), q(std::sqrt(1.0 + p_ * p_)), exponent(p_ / q) {}
  // q + p - cos g and q - p + cos g, the numerator and denominator of tau's base, without
  // cancellation where the cable is nearly horizontal and p small (a strong wind):
  // q - cos g = p^2 / (q + 1) + (1 - cos g), 1 - cos g = sin^2 g / (1 + cos g) (g in
  // [0, pi/2]), and q - p = 1 / (q + p).
  double upper(double s, double c) const { return p + p * p / (q + 1.0) + s * s / (1.0 + c); }
  double lower(double c) const { return 1.0 / (q + p) + c; }
  double tau(double g) const {
    const double s = std::sin(g), c = std::cos(g);
    return std::pow(upper(s, c) / lower(c), exponent);
  }
  // tau / (sin^2 g + 2p cos g): the integrand of eqs. (12d) and (13). The denominator is
  // q^2 - (cos g - p)^2 = (q + p - cos g)(q - p + cos g), the product of tau's two factors,
  // so that one sine, one cosine and one power give it to a few ulps everywhere (1 - cos^2 g
  // would lose every digit at small g, where this integrand peaks).
  double lambda_integrand(double g) const {
    const double s = std::sin(g), c = std::cos(g);
    const double a = upper(s, c), b = lower(c);
    return std::pow(a / b, exponent) / (a * b);
  }
};

// An integrand of M components, integrated together on the same pieces (the cable's length,
// x and lateral-spring integrals share their nodes: one sine, cosine and power per node).
template <std::size_t M>
using Values = std::array<double, M>;

template <std::size_t M>
struct Piece {
  double a, b;
  Values<M> value, error, l1;
  double priority;  // the largest error_k / scale_k, the piece bisected first
  bool operator<(const Piece& o) const { return priority < o.priority; }
};

// One 15-point Gauss-Kronrod rule on [a, b] (no bisection), with the 7-point Gauss rule
// embedded for the error estimate, for each component as Boost.Math's gauss_kronrod<double,
// 15> computes it (same nodes, weights, order of the sums and error max(|K - G|, 2 eps |K|)),
// scaled to [a, b]. `scale` normalises the components' errors for the priority.
template <std::size_t M, class F>
Piece<M> gauss_kronrod_piece(F& f, double a, double b, const Values<M>& scale) {
  using Rule = boost::math::quadrature::gauss_kronrod<double, 15>;
  const auto& x = Rule::abscissa();
  const auto& wk = Rule::weights();
  const auto& wg = boost::math::quadrature::gauss<double, 7>::weights();
  const double mean = 0.5 * (a + b), half = 0.5 * (b - a);
  Values<M> kronrod{}, gauss{}, l1{};
  const Values<M> centre = f(mean);
  for (std::size_t k = 0; k < M; ++k) {
    kronrod[k] = centre[k] * wk[0];
    gauss[k] = centre[k] * wg[0];
    l1[k] = std::abs(kronrod[k]);
  }
  for (unsigned i = 2; i < x.size(); i += 2) {  // the Gauss nodes
    const Values<M> fp = f(half * x[i] + mean), fm = f(-half * x[i] + mean);
    for (std::size_t k = 0; k < M; ++k) {
      kronrod[k] += (fp[k] + fm[k]) * wk[i];
      l1[k] += (std::abs(fp[k]) + std::abs(fm[k])) * wk[i];
      gauss[k] += (fp[k] + fm[k]) * wg[i / 2];
    }
  }
  for (unsigned i = 1; i < x.size(); i += 2) {  // the Kronrod nodes
    const Values<M> fp = f(half * x[i] + mean), fm = f(-half * x[i] + mean);
    for (std::size_t k = 0; k < M; ++k) {
      kronrod[k] += (fp[k] + fm[k]) * wk[i];
      l1[k] += (std::abs(fp[k]) + std::abs(fm[k])) * wk[i];
    }
  }
  Piece<M> piece{a, b, {}, {}, {}, 0.0};
  const double width = std::abs(half);
  for (std::size_t k = 0; k < M; ++k) {
    piece.value[k] = half * kronrod[k];
    piece.error[k] =
        width * std::max(std::abs(kronrod[k] - gauss[k]),
                         std::abs(kronrod[k] * std::numeric_limits<double>::epsilon() * 2.0));
    piece.l1[k] = width * l1[k];
    piece.priority = std::max(piece.priority, piece.error[k] / scale[k]);
  }
  return piece;
}

// Integral_a^b f (a <= b) of every component, bisecting the piece of largest (normalised)
// error until each component's summed error is within kQuadratureTolerance of its L1 norm.
template <std::size_t M, class F>
Values<M> integrate_all(F f, double a, double b, const char* what) {
  if (a == b) return Values<M>{};
  Values<M> scale;
  scale.fill(1.0);
  Piece<M> whole = gauss_kronrod_piece<M>(f, a, b, scale);
  for (std::size_t k = 0; k < M; ++k) scale[k] = whole.l1[k] > 0.0 ? whole.l1[k] : 1.0;
  whole.priority = 0.0;
  for (std::size_t k = 0; k < M; ++k)
    whole.priority = std::max(whole.priority, whole.error[k] / scale[k]);
  std::priority_queue<Piece<M>> pieces;
  pieces.push(whole);
  Values<M> value = whole.value, error = whole.error, l1 = whole.l1;
  const auto converged = [&] {
    for (std::size_t k = 0; k < M; ++k)
      if (error[k] > kQuadratureTolerance * l1[k]) return false;
    return true;
  };
  while (!converged() && pieces.size() < kMaxPieces) {
    const Piece<M> worst = pieces.top();
    pieces.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > std::min(worst.a, worst.b) && mid < std::max(worst.a, worst.b))) break;
    const Piece<M> left = gauss_kronrod_piece<M>(f, worst.a, mid, scale),
                   right = gauss_kronrod_piece<M>(f, mid, worst.b, scale);
    for (std::size_t k = 0; k < M; ++k) {
      value[k] += left.value[k] + right.value[k] - worst.value[k];
      error[k] += left.error[k] + right.error[k] - worst.error[k];
      l1[k] += left.l1[k] + right.l1[k] - worst.l1[k];
    }
    pieces.push(left);
    pieces.push(right);
  }
  for (std::size_t k = 0; k < M; ++k)
    if (!std::isfinite(value[k]))
      throw NumericalError(fmt::format("cable quadrature of {} over [{}, {}] rad is not finite",
                                       what, a, b));
  if (!converged()) {
    // The running sums may have drifted: add the pieces up afresh before giving up.
    Values<M> e{}, n{};
    for (; !pieces.empty(); pieces.pop())
      for (std::size_t k = 0; k < M; ++k) e[k] += pieces.top().error[k], n[k] += pieces.top().l1[k];
    for (std::size_t k = 0; k < M; ++k)
      if (e[k] > kQuadratureGiveUp * n[k])
        throw NumericalError(fmt::format(
            "cable quadrature of {} over [{}, {}] rad gave up after {} pieces: error estimate "
            "{:.3g} of the integral {:.6g}, above {:.0e}",
            what, a, b, kMaxPieces, e[k] / n[k], value[k], kQuadratureGiveUp));
  }
  return value;
}

// A scalar integral by the same rule.
template <class F>
double integrate(F f, double a, double b, const char* what) {
  return integrate_all<1>([&](double g) { return Values<1>{f(g)}; }, a, b, what)[0];
}

// A first estimate of the ground angle, for the Newton iteration of ground_angle() to start
// near the root: Newton's method on eq. (13) from the top's slope, each integral by one
// 15-point rule over [g, gamma1] (accurate to a few digits away from the integrand's peak),
// at most 8 steps or until the step is below 1e-4 of the flying range.
double approximate_ground_angle(const CableShape& shape, double gamma1, double target) {
  const auto f = [&](double g) { return Values<1>{shape.lambda_integrand(g)}; };
  const Values<1> unit{1.0};
  double g = std::clamp(gamma1 - target / f(gamma1)[0], 0.0, gamma1);
  for (int iteration = 0; iteration < 8 && g < gamma1; ++iteration) {
    const double h = gauss_kronrod_piece<1>(f, g, gamma1, unit).value[0] - target;
    const double next = std::clamp(g + h / f(g)[0], 0.0, gamma1);
    const bool small = std::abs(next - g) <= 1e-4 * (gamma1 - g);
    g = next;
    if (small) break;
  }
  return g;
}

// The integrands over the flying cable, per unit of T1 / (n tau1): ds/dg (eqs. 12d, 13),
// cos g ds/dg (x, eq. 15) and sqrt(tau/(sin^2 g + 2p cos g)) (k_yy, eq. 23).
struct FlyingIntegrands {
  const CableShape& shape;
  Values<3> operator()(double g) const {
    const double f = shape.lambda_integrand(g);
    return {f, f * std::cos(g), std::sqrt(f)};
  }
};

// The ground angle g0 of a flying cable: the root of h(g) = Integral_g^{gamma1} f - target
// (eq. 13, f the lambda integrand, > 0, so h falls from h(0) > 0 to h(gamma1) = -target).
// Newton's method, h'(g) = -f(g), from `g` where `above` = Integral_g^{gamma1} of the three
// FlyingIntegrands, kept inside the bracket it narrows (a step leaving it bisects). Each
// iterate adds the integrals over its own step, I(g_k+1) = I(g_k) + Integral_{g_k+1}^{g_k},
// a short interval that one or two rules resolve, so that the root and the flying cable's
// three integrals cost about one quadrature of the flying part. Converged when the miss is
// within the quadrature's tolerance or the step below 2^-43 of the angle (a Newton iteration
// to 43 of the 53 bits); `above` then holds the integrals from g0.
double ground_angle(const FlyingIntegrands& flying, double gamma1, double target, double T1,
                    double g, Values<3>& above) {
  constexpr int kMaxIterations = 60;
  const double step_tolerance = std::ldexp(1.0, -43);
  const char* what = "tau/(sin^2+2p cos)";
  double lo = 0.0, hi = gamma1;  // h(lo) > 0 > h(hi)
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double h = above[0] - target;
    // A miss within the integral's own accuracy: a further step would chase its rounding.
    if (std::abs(h) <= kQuadratureTolerance * target) return g;
    if (h > 0.0) lo = g;
    else hi = g;
    double next = g + h / flying.shape.lambda_integrand(g);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = next - g;
    const Values<3> d = step < 0.0 ? integrate_all<3>(flying, next, g, what)
                                   : integrate_all<3>(flying, g, next, what);
    for (std::size_t k = 0; k < 3; ++k) above[k] += step < 0.0 ? d[k] : -d[k];
    g = next;
    if (std::abs(step) <= step_tolerance * std::max(g, gamma1 * 1e-3)) return g;
  }
  throw NumericalError(fmt::format("ground cable angle did not converge in {} Newton steps "
                                   "(T1={} N, gamma1={} rad)",
                                   kMaxIterations, T1, gamma1));
}

}  // namespace

CableEquilibrium solve_flying_cable(const CableProperties& cable, double T1, double gamma1) {
  const double n = cable.drag_per_length;
  const double w = cable.weight_per_length;
  if (!(n > 0.0) || !(w > 0.0) || !(cable.length > 0.0) || !(T1 > 0.0))
    throw NumericalError(fmt::format(
        "flying cable needs positive drag, weight, length and tension (n={}, w={}, l={}, T1={})",
        n, w, cable.length, T1));
  const CableShape shape(0.5 * w / n);
  CableEquilibrium eq;
  eq.T1 = T1;
  eq.gamma1 = gamma1;
  eq.p = shape.p;
  eq.tau1 = shape.tau(gamma1);

  // Integral_{gamma0}^{gamma1} of the lambda integrand must equal n tau1 l_c / T1 (eq. 13).
  // Newton starts from an estimate of g0 by single rules. If the integral from there to
  // gamma1 falls short of it, the part from 0 decides whether the cable flies at all (its
  // Integral_0^{gamma1} is then the sum of two positive parts, no cancellation).
  const double target = n * eq.tau1 * cable.length / T1;
  const FlyingIntegrands flying{shape};
  const char* what = "tau/(sin^2+2p cos)";
  const double start = approximate_ground_angle(shape, gamma1, target);
  Values<3> above = integrate_all<3>(flying, start, gamma1, what);
  if (above[0] <= target &&
      integrate([&](double g) { return shape.lambda_integrand(g); }, 0.0, start, what) +
              above[0] <= target) {
    eq.gamma0 = 0.0;  // the report's clamp 0 <= GAM0 (limitation 1)
    eq.on_ground = true;
    const Values<3> rest = integrate_all<3>(flying, 0.0, start, what);
    for (std::size_t k = 0; k < 3; ++k) above[k] += rest[k];
  } else {
    eq.gamma0 = ground_angle(flying, gamma1, target, T1, start, above);
  }
  eq.tau0 = shape.tau(eq.gamma0);
  eq.T0 = T1 * eq.tau0 / eq.tau1;
  eq.z1 = (T1 - eq.T0) / w;
  eq.lateral_integral = above[2];
  const double sigma = above[1];
  eq.x1 = T1 * sigma / (n * eq.tau1);
  return eq;
}

std::vector<CablePoint> flying_cable_shape(const CableProperties& cable, const CableEquilibrium& eq,
                                           int points) {
  const double w = cable.weight_per_length, n = cable.drag_per_length;
  const CableShape shape(w / (2.0 * n));
  const double scale = eq.T1 / (n * eq.tau1);
  if (points > kMaxShapePoints)
    throw InputError("", 0, "points",
                     fmt::format("{} points of the cable shape; at most {}", points, kMaxShapePoints));
  std::vector<CablePoint> out;
  const int m = std::max(points, 2);
  for (int k = 0; k < m; ++k) {
    const double g = eq.gamma0 + (eq.gamma1 - eq.gamma0) * k / (m - 1);
    const double x = scale * integrate([&](double a) { return shape.lambda_integrand(a) * std::cos(a); },
                                       eq.gamma0, g, "tau cos/(sin^2+2p cos)");
    const double T = eq.T1 * shape.tau(g) / eq.tau1;
    out.push_back({x, (T - eq.T0) / w});
  }
  return out;
}

double spring_denominator(const CableProperties& cable, const CableEquilibrium& eq) {
  return eq.x1 * (std::sin(eq.gamma1) - std::sin(eq.gamma0)) +
         eq.z1 * (std::cos(eq.gamma0) - std::cos(eq.gamma1)) -
         cable.length * std::sin(eq.gamma1 - eq.gamma0);  // (17)
}

CableSprings longitudinal_springs(const CableProperties& cable, const CableEquilibrium& eq) {
  const double n = cable.drag_per_length, w = cable.weight_per_length, l = cable.length;
  const double s0 = std::sin(eq.gamma0), c0 = std::cos(eq.gamma0);
  const double s1 = std::sin(eq.gamma1), c1 = std::cos(eq.gamma1);
  const double s1_3 = s1 * s1 * s1;
  const double r = 1.0 / spring_denominator(cable, eq);
  const double vertical = w + n * s1 * s1 * c1;
  CableSprings k;
  k.kxx = r * (eq.T1 * c1 * (s1 - s0) + n * (eq.z1 - l * s0) * s1_3);      // (16a)
  k.kxz = r * (eq.T1 * c1 * (c0 - c1) + n * (l * c0 - eq.x1) * s1_3);      // (16b)
  k.kzx = r * (eq.T1 * s1 * (s1 - s0) - vertical * (eq.z1 - l * s0));      // (16c)
  k.kzz = r * (eq.T1 * s1 * (c0 - c1) - vertical * (l * c0 - eq.x1));      // (16d)
  return k;
}

double lateral_spring(const CableProperties& cable, const CableEquilibrium& eq) {
  if (!(eq.lateral_integral > 0.0))
    throw NumericalError(fmt::format(
        "lateral tether spring: the cable equilibrium has no integral of sqrt(tau/(sin^2+2p cos)) "
        "(got {}); it must come from solve_flying_cable",
        eq.lateral_integral));
  const double c1 = std::cos(eq.gamma1), s1 = std::sin(eq.gamma1);
  return cable.drag_per_length * std::sqrt(eq.tau1 * (s1 * s1 + 2.0 * eq.p * c1)) /
         eq.lateral_integral;
}

}  // namespace kytoon::models
