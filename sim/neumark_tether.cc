#include "sim/neumark_tether.h"

#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::sim {

NeumarkPlanarTether::NeumarkPlanarTether(models::CableProperties cable, double T1_guess,
                                         double gamma1_guess)
    : cable_(cable), T1_(T1_guess), gamma1_(gamma1_guess) {}

Vec3 NeumarkPlanarTether::force_on_balloon(const Vec3& attachment_E) {
  if (std::abs(attachment_E.y()) > 1e-9 * cable_.length)
    throw NumericalError(fmt::format(
        "the planar Neumark tether needs an attachment in the wind plane, got y = {} m",
        attachment_E.y()));
  const Eigen::Vector2d target(attachment_E.x(), altitude(attachment_E));
  auto end_of = [&](double T1, double g1) {
    const auto eq = models::solve_flying_cable(cable_, T1, g1);
    return Eigen::Vector2d(eq.x1, eq.z1);
  };
  // Damped Newton on (ln T1, gamma1) with a backtracking line search: near a taut,
  // nearly straight cable the end point is very stiff in T1, so steps are taken in ln T1
  // and accepted only when they reduce the miss distance. Jacobian by central differences.
  double s = std::log(T1_), g = gamma1_;
  Eigen::Vector2d r = end_of(T1_, gamma1_) - target;
  for (int it = 0; it < 100; ++it) {
    if (r.norm() <= 1e-11 * cable_.length) {
      T1_ = std::exp(s);
      gamma1_ = g;
      last_ = models::solve_flying_cable(cable_, T1_, gamma1_);
      return {-T1_ * std::cos(gamma1_), 0.0, T1_ * std::sin(gamma1_)};
    }
    const double hs = 1e-6, hg = 1e-7;
    const double gp = std::min(g + hg, 0.5 * M_PI), gm = g - hg;
    Eigen::Matrix2d J;
    J.col(0) = (end_of(std::exp(s + hs), g) - end_of(std::exp(s - hs), g)) / (2.0 * hs);
    J.col(1) = (end_of(std::exp(s), gp) - end_of(std::exp(s), gm)) / (gp - gm);
    const Eigen::Vector2d step = J.partialPivLu().solve(-r);
    if (!step.allFinite()) break;
    double scale = 1.0;
    bool accepted = false;
    for (int k = 0; k < 40 && !accepted; ++k, scale *= 0.5) {
      const double s_new = s + scale * step(0);
      const double g_new = std::clamp(g + scale * step(1), 1e-9, 0.5 * M_PI);
      const Eigen::Vector2d r_new = end_of(std::exp(s_new), g_new) - target;
      if (r_new.norm() < r.norm()) {
        s = s_new;
        g = g_new;
        r = r_new;
        accepted = true;
      }
    }
    if (!accepted) break;
  }
  throw NumericalError(fmt::format(
      "no flying cable of length {} m ends at {} m downwind, {} m up (Newton on T1, gamma1 "
      "did not converge)",
      cable_.length, target(0), target(1)));
}

}  // namespace kytoon::sim
