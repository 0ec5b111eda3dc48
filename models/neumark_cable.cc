#include "models/neumark_cable.h"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <functional>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <queue>
#include <tuple>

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
  // (q + p - cos g) / (q - p + cos g), the base of tau, without cancellation where the cable
  // is nearly horizontal and p small (a strong wind): q - cos g = p^2 / (q + 1) + 2 sin^2(g/2)
  // and q - p = 1 / (q + p).
  double base(double g) const {
    const double h = std::sin(0.5 * g);
    return (p + p * p / (q + 1.0) + 2.0 * h * h) / (1.0 / (q + p) + std::cos(g));
  }
  double tau(double g) const { return std::pow(base(g), exponent); }
  // tau / (sin^2 g + 2p cos g): the integrand of eqs. (12d) and (13), with sin^2 g from sin g
  // (1 - cos^2 g would lose every digit at small g, where this integrand peaks).
  double lambda_integrand(double g) const {
    const double s = std::sin(g);
    return tau(g) / (s * s + 2.0 * p * std::cos(g));
  }
};

struct Piece {
  double a, b, value, error, l1;
  bool operator<(const Piece& o) const { return error < o.error; }
};

template <class F>
Piece gauss_kronrod_piece(F& f, double a, double b) {
  // One 15-point rule on [a, b] (no bisection); Boost's error of a single rule is that of
  // the rule on [-1, 1], so scale it by the half-width.
  double error = 0.0, l1 = 0.0;
  const double v =
      boost::math::quadrature::gauss_kronrod<double, 15>::integrate(f, a, b, 0, 0.0, &error, &l1);
  return {a, b, v, error * 0.5 * std::abs(b - a), l1};
}

template <class F>
double integrate(F f, double a, double b, const char* what) {
  if (a == b) return 0.0;
  std::priority_queue<Piece> pieces;
  pieces.push(gauss_kronrod_piece(f, a, b));
  double value = pieces.top().value, error = pieces.top().error, l1 = pieces.top().l1;
  while (error > kQuadratureTolerance * l1 && pieces.size() < kMaxPieces) {
    const Piece worst = pieces.top();
    pieces.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > std::min(worst.a, worst.b) && mid < std::max(worst.a, worst.b))) break;
    const Piece left = gauss_kronrod_piece(f, worst.a, mid), right = gauss_kronrod_piece(f, mid, worst.b);
    value += left.value + right.value - worst.value;
    error += left.error + right.error - worst.error;
    l1 += left.l1 + right.l1 - worst.l1;
    pieces.push(left);
    pieces.push(right);
  }
  if (!std::isfinite(value))
    throw NumericalError(fmt::format("cable quadrature of {} over [{}, {}] rad is not finite",
                                     what, a, b));
  if (error > kQuadratureGiveUp * l1) {
    // The running sums may have drifted: add the pieces up afresh before giving up.
    double e = 0.0, n = 0.0;
    for (; !pieces.empty(); pieces.pop()) e += pieces.top().error, n += pieces.top().l1;
    if (e > kQuadratureGiveUp * n)
      throw NumericalError(fmt::format(
          "cable quadrature of {} over [{}, {}] rad gave up after {} pieces: error estimate "
          "{:.3g} of the integral {:.6g}, above {:.0e}",
          what, a, b, kMaxPieces, e / n, value, kQuadratureGiveUp));
  }
  return value;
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
  const double target = n * eq.tau1 * cable.length / T1;
  auto f = [&](double g) { return shape.lambda_integrand(g); };
  const double lambda1 = integrate(f, 0.0, gamma1, "tau/(sin^2+2p cos)");
  if (lambda1 <= target) {
    eq.gamma0 = 0.0;  // the report's clamp 0 <= GAM0 (limitation 1)
    eq.on_ground = true;
  } else {
    // Newton-Raphson on h(g) = Integral_g^{gamma1} - target, h'(g) = -integrand(g).
    auto residual = [&](double g) {
      return std::tuple<double, double>(integrate(f, g, gamma1, "tau/(sin^2+2p cos)") - target,
                                        -f(g));
    };
    const double guess = std::clamp(gamma1 - target / f(gamma1), 0.0, gamma1);
    std::uintmax_t iterations = 60;
    eq.gamma0 = boost::math::tools::newton_raphson_iterate(
        residual, guess, 0.0, gamma1, std::numeric_limits<double>::digits - 10, iterations);
    if (iterations >= 60 || !std::isfinite(eq.gamma0))
      throw NumericalError(fmt::format(
          "ground cable angle did not converge (T1={} N, gamma1={} rad)", T1, gamma1));
  }
  eq.tau0 = shape.tau(eq.gamma0);
  eq.T0 = T1 * eq.tau0 / eq.tau1;
  eq.z1 = (T1 - eq.T0) / w;
  const double sigma = integrate(
      [&](double g) { return shape.lambda_integrand(g) * std::cos(g); }, eq.gamma0, gamma1,
      "tau cos/(sin^2+2p cos)");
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
  const CableShape shape(eq.p);
  const double c1 = std::cos(eq.gamma1), s1 = std::sin(eq.gamma1);
  const double integral = integrate(
      [&](double g) { return std::sqrt(shape.lambda_integrand(g)); }, eq.gamma0, eq.gamma1,
      "sqrt(tau/(sin^2+2p cos))");
  return cable.drag_per_length * std::sqrt(eq.tau1 * (s1 * s1 + 2.0 * eq.p * c1)) /
         integral;
}

}  // namespace kytoon::models
