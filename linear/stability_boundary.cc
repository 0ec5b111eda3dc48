#include "linear/stability_boundary.h"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::linear {
namespace {

Complex least_stable(const QuadraticEigenSolution& e) {
  Complex best = e.roots[0];
  for (const Complex r : e.roots)
    if (r.real() > best.real() || (r.real() == best.real() && r.imag() > best.imag())) best = r;
  return {best.real(), std::abs(best.imag())};
}

}  // namespace

std::vector<CriticalSpeed> find_critical_speeds(const AxisSweep& sweep,
                                                const models::BalloonParameters& p,
                                                const models::AeroModel& aero,
                                                const LinearOptions& options) {
  std::vector<CriticalSpeed> out;
  auto solve_at = [&](double V) {
    Diagnostics scratch;  // diagnostics at refinement speeds are not the sweep's
    const auto eq = models::solve_equilibrium(p, aero, V, scratch);
    return least_stable(solve_speed_point(sweep.axis, p, aero, eq, options, scratch).eigen);
  };
  const auto& pts = sweep.points;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double v0 = pts[i].V, v1 = pts[i + 1].V;
    const double a0 = least_stable(pts[i].eigen).real();
    const double a1 = least_stable(pts[i + 1].eigen).real();
    if (!((a0 < 0.0 && a1 >= 0.0) || (a0 >= 0.0 && a1 < 0.0))) continue;
    double lo = std::min(v0, v1), hi = std::max(v0, v1);
    double V = a1 == 0.0 ? v1 : 0.0;
    if (a1 != 0.0) {
      std::uintmax_t iterations = 100;
      const auto tol = [](double a, double b) { return std::abs(b - a) <= kCriticalSpeedTolerance; };
      const double flo = v0 < v1 ? a0 : a1, fhi = v0 < v1 ? a1 : a0;
      const auto bracket = boost::math::tools::toms748_solve(
          [&](double v) { return solve_at(v).real(); }, lo, hi, flo, fhi, tol, iterations);
      V = 0.5 * (bracket.first + bracket.second);
    }
    CriticalSpeed c;
    c.axis = sweep.axis;
    c.V = V;
    c.root = solve_at(V);
    c.oscillatory = c.root.imag() > 1e-9 * std::max(1.0, std::abs(c.root.real()));
    c.onset = (v0 < v1) ? (a1 >= 0.0) : (a0 >= 0.0);
    out.push_back(c);
  }
  return out;
}

}  // namespace kytoon::linear
