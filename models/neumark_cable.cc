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
// rounding floor of the Gauss-Kronrod rules. The integrands peak sharply at one end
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
  double lambda_integrand(double s, double c) const {
    const double a = upper(s, c), b = lower(c);
    return std::pow(a / b, exponent) / (a * b);
  }
  double lambda_integrand(double g) const { return lambda_integrand(std::sin(g), std::cos(g)); }
  // d ln(lambda integrand) / dg = 2 sin g (2p - cos g) / (sin^2 g + 2p cos g).
  double log_slope(double s, double c) const {
    return 2.0 * s * (2.0 * p - c) / (upper(s, c) * lower(c));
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

// One (2n+1)-point Gauss-Kronrod rule on [a, b] (no bisection), with the n-point Gauss rule
// embedded for the error estimate, for each component as Boost.Math's gauss_kronrod<double,
// N> computes it (same nodes, weights, order of the sums and error max(|K - G|, 2 eps |K|)),
// scaled to [a, b]. `scale` normalises the components' errors for the priority.
template <std::size_t M, unsigned N, class F>
Piece<M> gauss_kronrod_piece(F& f, double a, double b, const Values<M>& scale) {
  using Rule = boost::math::quadrature::gauss_kronrod<double, N>;
  constexpr unsigned kGaussOrder = (N - 1) / 2;
  const auto& x = Rule::abscissa();
  const auto& wk = Rule::weights();
  const auto& wg = boost::math::quadrature::gauss<double, kGaussOrder>::weights();
  const double mean = 0.5 * (a + b), half = 0.5 * (b - a);
  Values<M> kronrod{}, gauss{}, l1{};
  const Values<M> centre = f(mean);
  // The centre is a Gauss node when the Gauss order is odd.
  constexpr unsigned kGaussStart = kGaussOrder % 2 == 1 ? 2 : 1;
  for (std::size_t k = 0; k < M; ++k) {
    kronrod[k] = centre[k] * wk[0];
    if constexpr (kGaussStart == 2) gauss[k] = centre[k] * wg[0];
    l1[k] = std::abs(kronrod[k]);
  }
  for (unsigned i = kGaussStart; i < x.size(); i += 2) {  // the Gauss nodes
    const Values<M> fp = f(half * x[i] + mean), fm = f(-half * x[i] + mean);
    for (std::size_t k = 0; k < M; ++k) {
      kronrod[k] += (fp[k] + fm[k]) * wk[i];
      l1[k] += (std::abs(fp[k]) + std::abs(fm[k])) * wk[i];
      gauss[k] += (fp[k] + fm[k]) * wg[i / 2];
    }
  }
  for (unsigned i = 3 - kGaussStart; i < x.size(); i += 2) {  // the Kronrod nodes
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

// Integral_a^b f (a <= b) of every component by (2n+1)-point rules (N = 2n + 1), bisecting
// the piece of largest (normalised) error until each component's summed error is within
// kQuadratureTolerance of its L1 norm, or of `part_of`'s when the integral is a part of a
// larger one (a Halley step's increment of the flying cable's integrals, whose accuracy is
// that of the whole).
template <std::size_t M, unsigned N, class F>
Values<M> integrate_all(F f, double a, double b, const char* what, const Values<M>& part_of = {}) {
  if (a == b) return Values<M>{};
  Values<M> scale;
  scale.fill(1.0);
  Piece<M> whole = gauss_kronrod_piece<M, N>(f, a, b, scale);
  Values<M> value = whole.value, error = whole.error, l1 = whole.l1;
  const auto converged = [&] {
    for (std::size_t k = 0; k < M; ++k)
      if (error[k] > kQuadratureTolerance * (l1[k] + part_of[k])) return false;
    return true;
  };
  std::priority_queue<Piece<M>> pieces;
  if (!converged()) {
    for (std::size_t k = 0; k < M; ++k)
      scale[k] = whole.l1[k] + part_of[k] > 0.0 ? whole.l1[k] + part_of[k] : 1.0;
    whole.priority = 0.0;
    for (std::size_t k = 0; k < M; ++k)
      whole.priority = std::max(whole.priority, whole.error[k] / scale[k]);
    pieces.push(whole);
  }
  while (!converged() && pieces.size() < kMaxPieces) {
    const Piece<M> worst = pieces.top();
    pieces.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > std::min(worst.a, worst.b) && mid < std::max(worst.a, worst.b))) break;
    const Piece<M> left = gauss_kronrod_piece<M, N>(f, worst.a, mid, scale),
                   right = gauss_kronrod_piece<M, N>(f, mid, worst.b, scale);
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
    Values<M> e{}, n = part_of;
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

// A scalar integral by 15-point rules.
template <class F>
double integrate(F f, double a, double b, const char* what) {
  return integrate_all<1, 15>([&](double g) { return Values<1>{f(g)}; }, a, b, what)[0];
}

// The integrands over the flying cable, per unit of T1 / (n tau1): ds/dg (eqs. 12d, 13),
// cos g ds/dg (x, eq. 15) and sqrt(tau/(sin^2 g + 2p cos g)) (k_yy, eq. 23), on one sine,
// cosine and power.
struct FlyingIntegrands {
  const CableShape& shape;
  Values<3> operator()(double g) const {
    const double s = std::sin(g), c = std::cos(g);
    const double f = shape.lambda_integrand(s, c);
    return {f, f * c, std::sqrt(f)};
  }
};

// Where the flying integrands stop being analytic, as seen from [a, b]: the parameter rho of
// the largest Bernstein ellipse with foci a, b free of their branch points, at q + p - cos g =
// 0 (g = +-i acosh(q + p), a distance ~sqrt(2p) from g = 0, the strong-wind peak) and at
// q - p + cos g = 0 (g = +-(pi/2 + asin(1/(q + p))), just beyond pi/2 in a weak wind). An
// n-point Gauss rule on [a, b] errs by about rho^-2n of the integral.
double analytic_rho(const CableShape& shape, double a, double b) {
  // The ellipse with foci -1, 1 through w = u + iv (the point in [a, b]'s coordinate) has
  // semi-axes summing to rho = A + sqrt(A^2 - 1), A = (|w - 1| + |w + 1|) / 2.
  const auto rho = [&](double re, double im) {
    const double u = (2.0 * re - (a + b)) / (b - a), v = 2.0 * im / (b - a);
    const double A = 0.5 * (std::sqrt((u - 1.0) * (u - 1.0) + v * v) +
                            std::sqrt((u + 1.0) * (u + 1.0) + v * v));
    return A + std::sqrt(A * A - 1.0);
  };
  // acosh(q + p) as log1p(x + sqrt(x (x + 2))), x = q + p - 1, without cancellation at small p.
  const double x = shape.p + shape.p * shape.p / (shape.q + 1.0);
  const double imaginary = std::log1p(x + std::sqrt(x * (x + 2.0)));
  const double real = 0.5 * std::numbers::pi + std::asin(1.0 / (shape.q + shape.p));
  return std::min({rho(0.0, imaginary), rho(real, 0.0), rho(-real, 0.0)});
}

// The flying integrands' integral over [a, b] by the lowest-order rule whose Gauss part the
// Bernstein ellipse (analytic_rho) expects within 1e-14 of the integral at once (rho^-2n <=
// 1e-14: n = 7 from rho = 10, n = 10 from rho = 5, else n = 15), bisected where it is not.
Values<3> integrate_flying(const FlyingIntegrands& flying, double a, double b, const char* what) {
  if (a == b) return Values<3>{};
  const double rho = analytic_rho(flying.shape, a, b);
  if (rho >= 10.0) return integrate_all<3, 15>(flying, a, b, what);
  if (rho >= 5.0) return integrate_all<3, 21>(flying, a, b, what);
  return integrate_all<3, 31>(flying, a, b, what);
}

// A first estimate of the ground angle, for the iteration of ground_angle() to start near
// the root: eq. (13) read as the cable's angle against its length, dg/dlambda = -(sin^2 g +
// 2p cos g)/tau (lambda = n tau1 s/T1 from the top), integrated from gamma1 to lambda =
// target by two classical Runge-Kutta steps. The slope is smooth where the integrand peaks
// (it vanishes there rather than growing), so two steps place g0 within ~1e-3 of the flying
// range for the LRC tether. `f1` is the integrand at gamma1.
double estimate_ground_angle(const CableShape& shape, double gamma1, double target, double f1) {
  const auto slope = [&](double g) {
    g = std::clamp(g, 0.0, gamma1);
    return -1.0 / shape.lambda_integrand(std::sin(g), std::cos(g));
  };
  constexpr int kSteps = 2;
  const double h = target / kSteps;
  double g = gamma1, k1 = -1.0 / f1;
  for (int step = 0; step < kSteps; ++step) {
    if (step > 0) k1 = slope(g);
    const double k2 = slope(g + 0.5 * h * k1), k3 = slope(g + 0.5 * h * k2),
                 k4 = slope(g + h * k3);
    g += h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
  }
  return std::isfinite(g) ? std::clamp(g, 0.0, gamma1) : 0.0;
}

// The ground angle g0: the root of h(g) = Integral_g^{gamma1} f - target (eq. 13, f the
// lambda integrand, > 0, so h falls to h(gamma1) = -target), if h(0) > 0; otherwise the
// cable cannot fly and the result is false, with g = 0. Halley's method (h' = -f,
// h'' = -f', cubic convergence) from `g` where `above` = Integral_g^{gamma1} of the three
// FlyingIntegrands, kept inside the bracket it narrows (a step leaving it bisects). Each
// iterate adds the integrals over its own step, I(g_k+1) = I(g_k) + Integral_{g_k+1}^{g_k},
// by 7-point Gauss-Kronrod rules to the tolerance of the whole integral. A Halley step within
// 2^-30 of the angle leaves g0 at the rounding level: it is the last, its integrals the
// second-order Taylor terms at g_k (remainder ~1e-27 of the range's). h(0) is found, by one
// integral from 0 to the iterate, only when a step would leave the bracket below (the
// root, if any, is then near the ground). `above` ends holding the integrals from g.
bool ground_angle(const FlyingIntegrands& flying, double gamma1, double target, double T1,
                  double& g, Values<3>& above) {
  constexpr int kMaxIterations = 60;
  const double last_step = std::ldexp(gamma1, -30);
  const char* what = "tau/(sin^2+2p cos)";
  const CableShape& shape = flying.shape;
  double lo = 0.0, hi = gamma1;  // h(lo) > 0 (once `flies`) > h(hi)
  bool flies = false;            // h(0) > 0 is known
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double h = above[0] - target;
    if (h > 0.0) {
      lo = g;
      flies = true;
    } else if (g == 0.0) {
      return false;  // Integral_0^{gamma1} f <= target: the report's clamp 0 <= GAM0
    } else if (h == 0.0) {
      return true;
    } else {
      hi = g;
    }
    // A miss within a few roundings of the target: a further step would chase the noise of
    // the summed integrals (reached only for a nearly vertical top of a very heavy cable,
    // where the steps stay above the last step's bound).
    if (std::abs(h) <= 4.0 * std::numeric_limits<double>::epsilon() * target) return true;
    const double s = std::sin(g), c = std::cos(g);
    const double f = shape.lambda_integrand(s, c), df = f * shape.log_slope(s, c);
    // Halley's step 2hf/(2f^2 + h f'), Newton's h/f where the correction is not small.
    const double w = h * df / (f * f);
    double step = std::abs(w) < 0.5 ? 2.0 * h / (f * (2.0 + w)) : h / f;
    double next = g + step;
    if (std::abs(step) <= last_step && next >= lo && next <= hi && (flies || next > 0.0)) {
      const double root = std::sqrt(f), half = 0.5 * step * step;
      above[0] -= f * step + df * half;
      above[1] -= f * c * step + (df * c - f * s) * half;
      above[2] -= root * step + 0.5 * df / root * half;
      g = next;
      return true;
    }
    if (!(next > lo && next < hi)) {
      if (!flies) {
        // Below the bracket with h(0) unknown: take the integrals from 0 and go on from there.
        const Values<3> rest = integrate_flying(flying, 0.0, g, what);
        for (std::size_t k = 0; k < 3; ++k) above[k] += rest[k];
        g = 0.0;
        continue;
      }
      next = 0.5 * (lo + hi);
      step = next - g;
    }
    const Values<3> whole{std::abs(above[0]), std::abs(above[1]), std::abs(above[2])};
    const Values<3> d = step < 0.0 ? integrate_all<3, 7>(flying, next, g, what, whole)
                                   : integrate_all<3, 7>(flying, g, next, what, whole);
    for (std::size_t k = 0; k < 3; ++k) above[k] += step < 0.0 ? d[k] : -d[k];
    g = next;
  }
  throw NumericalError(fmt::format("ground cable angle did not converge in {} Halley steps "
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
  const double s1 = std::sin(gamma1), c1 = std::cos(gamma1);
  const double a1 = shape.upper(s1, c1), b1 = shape.lower(c1);
  eq.tau1 = std::pow(a1 / b1, shape.exponent);  // shape.tau(gamma1)

  // Integral_{gamma0}^{gamma1} of the lambda integrand must equal n tau1 l_c / T1 (eq. 13),
  // solved from an estimate of g0 by ground_angle(), which also finds a cable that cannot
  // fly (Integral_0^{gamma1} <= target).
  const double target = n * eq.tau1 * cable.length / T1;
  const FlyingIntegrands flying{shape};
  double g = estimate_ground_angle(shape, gamma1, target, eq.tau1 / (a1 * b1));
  Values<3> above = integrate_flying(flying, g, gamma1, "tau/(sin^2+2p cos)");
  if (!ground_angle(flying, gamma1, target, T1, g, above)) eq.on_ground = true;
  eq.gamma0 = g;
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
