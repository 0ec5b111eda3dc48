// Tests the stability margins at every speed: the least-stable root, its damping ratio and
// time to double or half, and the near-neutral flag, against the roots themselves and against
// a synthetic oscillator whose damping ratio is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "linear/mode_names.h"
#include "linear/stability_margins.h"

namespace kytoon::linear {
namespace {

std::vector<double> range(double v0, double dv, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = v0 + i * dv;
  return v;
}

// x: l^2 + (0.2 - 0.1 V) l + 1 = 0, a unit-frequency oscillator of damping ratio
// zeta = 0.1 - 0.05 V (neutral at V = 2); y and z more damped.
SecondOrderSystem oscillator(double V) {
  SecondOrderSystem s;
  s.B.diagonal() << 0.2 - 0.1 * V, 1.0, 2.0;
  s.C.diagonal() << 1.0, 4.0, 9.0;
  return s;
}

TEST(StabilityMargins, DampingRatioAndTimesOfAnOscillatorInClosedForm) {
  const auto speeds = range(1.55, 0.1, 10);  // 1.55 .. 2.45
  std::vector<ModeSet> points;
  for (const double V : speeds) {
    const auto s = oscillator(V);
    points.push_back(second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones()));
  }
  TrackingProblem p;
  p.prefix = "syn";
  p.solve = [](double V) {
    const auto s = oscillator(V);
    return second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones());
  };
  const auto t = track_modes(points, p);
  const auto names = physical_names(Axis::longitudinal, points);
  // An invalid region over the first three speeds (1.55, 1.65, 1.75).
  InvalidRegion r;
  r.code = "cable-on-ground";
  r.reason = "the cable lies on the ground (report limitation 1)";
  r.lo = 1.55, r.hi = 1.8;
  const auto m = stability_margins(points, t, names, {r});
  ASSERT_EQ(m.size(), speeds.size());
  for (std::size_t s = 0; s < m.size(); ++s) {
    const double V = speeds[s], zeta = 0.1 - 0.05 * V;
    SCOPED_TRACE(V);
    // x is the least stable and the nearest neutral (y: zeta 0.25, z: 1/3).
    ASSERT_GE(m[s].least_stable.root, 0);
    EXPECT_EQ(m[s].least_stable.mode, m[s].nearest_neutral.mode);
    // The eigenvalue solver's rounding: 1e-14 on roots of size 1.
    EXPECT_NEAR(*m[s].least_stable.damping_ratio, zeta, 1e-14);
    EXPECT_NEAR(m[s].least_stable.lambda.real(), -zeta, 1e-14);
    EXPECT_NEAR(m[s].least_stable.lambda.imag(), std::sqrt(1.0 - zeta * zeta), 1e-14);
    if (zeta > 0.0) {
      ASSERT_TRUE(m[s].time_to_half);
      EXPECT_FALSE(m[s].time_to_double);
      EXPECT_NEAR(*m[s].time_to_half, std::numbers::ln2 / zeta, 1e-12 / (zeta * zeta));
    } else {
      ASSERT_TRUE(m[s].time_to_double);
      EXPECT_FALSE(m[s].time_to_half);
      EXPECT_NEAR(*m[s].time_to_double, std::numbers::ln2 / -zeta, 1e-12 / (zeta * zeta));
    }
    // |zeta| < 0.01 for 1.8 < V < 2.2 (1.85 .. 2.15 here); 1.75 and 2.25 give 0.0125.
    EXPECT_EQ(m[s].near_neutral, std::abs(zeta) < kNearNeutralDamping);
    EXPECT_EQ(m[s].valid, V > 1.8);
    EXPECT_EQ(m[s].invalid_reason, m[s].valid ? "" : r.reason);
  }
}

TEST(StabilityMargins, TheReportsCaseAgainstItsRoots) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  const auto sweep = run_sweep(p, aero, range(1.0, 1.0, 51), {Axis::longitudinal, Axis::lateral}, {});
  for (const auto& ax : sweep.axes) {
    const auto points = sweep_modes(ax, sweep.equilibria, balloon_mode_weights(ax.axis, p));
    const auto t = track_modes(points, balloon_tracking_problem(ax.axis, p, aero, {}));
    const auto names = physical_names(ax.axis, points);
    const auto m = stability_margins(points, t, names, {});
    ASSERT_EQ(m.size(), points.size());
    for (std::size_t s = 0; s < m.size(); ++s) {
      SCOPED_TRACE(std::string(axis_name(ax.axis)) + " V = " + std::to_string(points[s].V));
      // The least-stable root is the root of largest Re (with Im >= 0), exactly.
      double largest = -INFINITY, smallest_ratio = INFINITY;
      for (const Complex r : ax.points[s].eigen.roots) {
        largest = std::max(largest, r.real());
        if (r.imag() > 0.0) smallest_ratio = std::min(smallest_ratio, std::abs(r.real()) / std::abs(r));
      }
      const auto& l = m[s].least_stable;
      EXPECT_EQ(l.lambda.real(), largest);
      EXPECT_GE(l.lambda.imag(), 0.0);
      EXPECT_EQ(*l.damping_ratio, -l.lambda.real() / std::abs(l.lambda));
      EXPECT_EQ(l.name, names[s][static_cast<std::size_t>(l.root)]);
      if (largest < 0.0) {
        EXPECT_EQ(*m[s].time_to_half, std::numbers::ln2 / -largest);
      } else {
        EXPECT_EQ(*m[s].time_to_double, std::numbers::ln2 / largest);
      }
      EXPECT_EQ(std::abs(*m[s].nearest_neutral.damping_ratio), smallest_ratio);
      EXPECT_EQ(m[s].near_neutral, smallest_ratio < kNearNeutralDamping);
    }
    if (ax.axis == Axis::lateral) {
      // The lateral sway (lat-2) at 3 m/s is within 0.1 % of neutral damping: -2.07e-4 +
      // 0.2698i (tape 11), damping ratio 7.7e-4.
      const auto& at3 = m[2];
      EXPECT_TRUE(at3.near_neutral);
      EXPECT_EQ(at3.nearest_neutral.mode, "lat-2");
      EXPECT_EQ(at3.nearest_neutral.name, "sway");
      EXPECT_NEAR(*at3.nearest_neutral.damping_ratio, 0.000767, 5e-6);
    }
  }
}

}  // namespace
}  // namespace kytoon::linear
