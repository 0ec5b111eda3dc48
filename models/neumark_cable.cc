#include "models/neumark_cable.h"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <functional>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <tuple>

#include "models/errors.h"

namespace kytoon::models {
namespace {

// Relative accuracy asked of every cable quadrature (error estimate over the integral's L1
// norm): far below the report's 6 printed digits and well above the rounding floor of a
// 15-point Gauss-Kronrod rule, so that the adaptive bisection stops after a few levels.
constexpr double kQuadratureTolerance = 1e-12;
constexpr unsigned kMaxDepth = 15;

struct CableShape {
  double p, q, exponent;  // p, q of eqs. (12b, 12c) and p/q
  explicit CableShape(double p_) : p(p_), q(std::sqrt(1.0 + p_ * p_)), exponent(p_ / q) {}
  double tau(double g) const {
    const double c = std::cos(g);
    return std::pow((q + p - c) / (q - p + c), exponent);
  }
  // tau / (sin^2 g + 2p cos g): the integrand of eqs. (12d) and (13).
  double lambda_integrand(double g) const {
    const double c = std::cos(g);
    return std::pow((q + p - c) / (q - p + c), exponent) / (1.0 - c * c + 2.0 * p * c);
  }
};

template <class F>
double integrate(F f, double a, double b, const char* what) {
  if (a == b) return 0.0;
  double error = 0.0;
  const double v = boost::math::quadrature::gauss_kronrod<double, 15>::integrate(
      f, a, b, kMaxDepth, kQuadratureTolerance, &error);
  if (!std::isfinite(v))
    throw NumericalError(fmt::format("cable quadrature of {} over [{}, {}] rad is not finite",
                                     what, a, b));
  return v;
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

CableSprings longitudinal_springs(const CableProperties& cable, const CableEquilibrium& eq) {
  const double n = cable.drag_per_length, w = cable.weight_per_length, l = cable.length;
  const double s0 = std::sin(eq.gamma0), c0 = std::cos(eq.gamma0);
  const double s1 = std::sin(eq.gamma1), c1 = std::cos(eq.gamma1);
  const double s1_3 = s1 * s1 * s1;
  const double delta =
      eq.x1 * (s1 - s0) + eq.z1 * (c0 - c1) - l * std::sin(eq.gamma1 - eq.gamma0);  // (17)
  const double r = 1.0 / delta;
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
  const double c1 = std::cos(eq.gamma1);
  const double integral = integrate(
      [&](double g) { return std::sqrt(shape.lambda_integrand(g)); }, eq.gamma0, eq.gamma1,
      "sqrt(tau/(sin^2+2p cos))");
  return cable.drag_per_length * std::sqrt(eq.tau1 * (1.0 - c1 * c1 + 2.0 * eq.p * c1)) /
         integral;
}

}  // namespace kytoon::models
