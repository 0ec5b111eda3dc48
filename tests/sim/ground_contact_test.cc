// Tests the ground contact (sim/ground_contact.h): ODE's sphere and capsule contacts against
// the plane z = 0 (depth, normal, points), the penalty spring-damper and the regularised
// friction, the contact sizing rule and the RAII ownership of the ODE library.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "models/errors.h"
#include "sim/ground_contact.h"

namespace kytoon::sim {
namespace {

// ODE computes depths and points in double precision from a handful of operations on
// O(1 m) numbers: 1e-12 m is ~1e4 rounding units, far below any modelling effect.
constexpr double kGeometryTolerance = 1e-12;

TEST(GroundContact, SphereAboveTheGroundHasNoContact) {
  const GroundContact ground;
  EXPECT_TRUE(ground.sphere_contacts(Vec3(1.0, 2.0, -0.5), 0.1).empty());
  // Exactly touching (depth 0) carries no force and is not reported.
  EXPECT_TRUE(ground.sphere_contacts(Vec3(0.0, 0.0, -0.1), 0.1).empty());
}

TEST(GroundContact, SpherePenetrationNormalAndPoint) {
  const GroundContact ground;
  const double r = 0.007;
  for (double z : {-0.006, 0.0, 0.01}) {
    SCOPED_TRACE(z);
    const auto c = ground.sphere_contacts(Vec3(3.0, -1.0, z), r);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].depth, z + r, kGeometryTolerance);  // z down: depth = z + r
    // The normal points into the first geom (the sphere): up, (0, 0, -1) in earth axes.
    EXPECT_NEAR((c[0].normal - Vec3(0.0, 0.0, -1.0)).norm(), 0.0, kGeometryTolerance);
    EXPECT_NEAR(c[0].position.x(), 3.0, kGeometryTolerance);
    EXPECT_NEAR(c[0].position.y(), -1.0, kGeometryTolerance);
  }
}

TEST(GroundContact, CapsuleLyingFlatTouchesWithBothEnds) {
  const GroundContact ground;
  // Hull of radius 1 m and 7.64 m overall, axis along x, sunk 5 cm.
  Capsule hull{Vec3(2.0, 0.0, -0.95), Vec3(1.0, 0.0, 0.0), 1.0, 7.64};
  const auto c = ground.capsule_contacts(hull);
  ASSERT_EQ(c.size(), 2u);
  std::vector<double> xs;
  for (const auto& p : c) {
    EXPECT_NEAR(p.depth, 0.05, kGeometryTolerance);
    EXPECT_NEAR((p.normal - Vec3(0.0, 0.0, -1.0)).norm(), 0.0, kGeometryTolerance);
    xs.push_back(p.position.x());
  }
  // The contacts sit under the end-cap centres, half the cylinder length from the centre.
  const double half_cylinder = 0.5 * (7.64 - 2.0);
  EXPECT_NEAR(std::min(xs[0], xs[1]), 2.0 - half_cylinder, kGeometryTolerance);
  EXPECT_NEAR(std::max(xs[0], xs[1]), 2.0 + half_cylinder, kGeometryTolerance);
}

TEST(GroundContact, TiltedCapsuleTouchesWithItsLowerCap) {
  const GroundContact ground;
  // Axis 30 deg nose-up in the x-z plane (z down: the nose end goes to negative z). The lower
  // (tail) cap centre is at centre - half_cylinder * axis.
  const double a = 30.0 * M_PI / 180.0;
  const Vec3 axis(std::cos(a), 0.0, -std::sin(a));
  const double radius = 1.0, length = 7.64, half_cylinder = 0.5 * (length - 2.0 * radius);
  const Vec3 centre(0.0, 0.0, -(half_cylinder * std::sin(a) + radius - 0.2));  // tail 0.2 m in
  const auto c = ground.capsule_contacts({centre, axis, radius, length});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].depth, 0.2, kGeometryTolerance);
  EXPECT_NEAR(c[0].position.x(), centre.x() - half_cylinder * axis.x(), kGeometryTolerance);
  EXPECT_NEAR((c[0].normal - Vec3(0.0, 0.0, -1.0)).norm(), 0.0, kGeometryTolerance);
}

TEST(GroundContact, BadShapesAreInputErrors) {
  const GroundContact ground;
  EXPECT_THROW(ground.sphere_contacts(Vec3::Zero(), 0.0), InputError);
  EXPECT_THROW(ground.capsule_contacts({Vec3::Zero(), Vec3::UnitX(), 1.0, 1.0}), InputError);
  EXPECT_THROW(ground.capsule_contacts({Vec3::Zero(), Vec3::Zero(), 1.0, 3.0}), InputError);
  EXPECT_THROW(ContactParameters::for_mass(-1.0, 9.81), InputError);
}

TEST(PenaltyForce, SpringDamperAlongTheNormalNeverPulls) {
  ContactParameters p;
  p.stiffness = 1000.0;
  p.damping = 20.0;
  p.friction = 0.5;
  p.slip_speed = 0.01;
  const Vec3 up(0.0, 0.0, -1.0);
  // Static: N = k delta along the normal (the force on the shape points up, -z).
  Vec3 f = penalty_force<double>(1e-3, up, Vec3::Zero(), p);
  EXPECT_DOUBLE_EQ(f.z(), -1.0);
  EXPECT_DOUBLE_EQ(f.x(), 0.0);
  // Moving down into the ground (v_n = n.v = -0.1 m/s): N = k delta + c 0.1 = 3 N.
  f = penalty_force<double>(1e-3, up, Vec3(0.0, 0.0, 0.1), p);
  EXPECT_DOUBLE_EQ(f.z(), -3.0);
  // Separating fast: k delta - c v_n < 0 gives no force, not a pull.
  f = penalty_force<double>(1e-3, up, Vec3(0.0, 0.0, -0.1), p);
  EXPECT_EQ(f.norm(), 0.0);
  // No penetration, no force.
  EXPECT_EQ(penalty_force<double>(0.0, up, Vec3(1.0, 0.0, 0.1), p).norm(), 0.0);
}

TEST(PenaltyForce, RegularisedFrictionIsSmoothAndTendsToCoulomb) {
  ContactParameters p;
  p.stiffness = 1000.0;
  p.damping = 0.0;
  p.friction = 0.5;
  p.slip_speed = 0.01;
  const Vec3 up(0.0, 0.0, -1.0);
  const double N = 1.0;  // k delta with delta = 1 mm
  auto friction_x = [&](double v) { return penalty_force<double>(1e-3, up, Vec3(v, 0.0, 0.0), p).x(); };
  // Far above the slip speed: Coulomb, -mu N sign(v), within (v_s / v)^2 / 2 = 5e-7 at 10 m/s.
  EXPECT_NEAR(friction_x(10.0), -p.friction * N, 1e-6 * p.friction * N);
  EXPECT_NEAR(friction_x(-10.0), p.friction * N, 1e-6 * p.friction * N);
  // At rest: no force; odd in v; slope at 0 = -mu N / v_s (viscous regime).
  EXPECT_EQ(friction_x(0.0), 0.0);
  const double h = 1e-6;  // central difference: error ~h^2 |f'''| / 6 ~ 1e-12 / v_s^2 relative
  const double slope = (friction_x(h) - friction_x(-h)) / (2.0 * h);
  EXPECT_NEAR(slope, -p.friction * N / p.slip_speed, 1e-6 * p.friction * N / p.slip_speed);
  // Smooth: the slope varies continuously across v = 0 and decreases monotonically in |v|
  // (no jump of the derivative anywhere on a fine grid; the largest change between grid
  // points 1e-4 m/s apart is bounded by max |f''| h, with f'' = 3 mu N v_s^2 v / (v^2 +
  // v_s^2)^(5/2) largest at v = v_s / 2: 0.859 mu N / v_s^2; 0.86 is that bound rounded up).
  double previous_slope = slope;
  double max_jump = 0.0;
  for (double v = 1e-4; v < 0.1; v += 1e-4) {
    const double s = (friction_x(v + h) - friction_x(v - h)) / (2.0 * h);
    max_jump = std::max(max_jump, std::abs(s - previous_slope));
    EXPECT_LE(s, 0.0);
    previous_slope = s;
  }
  EXPECT_LT(max_jump, 0.86 * p.friction * N / (p.slip_speed * p.slip_speed) * 1e-4);
  // The friction never exceeds mu N.
  for (double v : {1e-3, 1e-2, 0.1, 1.0}) EXPECT_LE(std::abs(friction_x(v)), p.friction * N);
}

TEST(ContactParameters, SizingGivesTheStaticSinkingAndCriticalDamping) {
  const double m = 0.107, g = 9.80665;
  const ContactParameters p = ContactParameters::for_mass(m, g, 1e-3, 1.0);
  EXPECT_NEAR(m * g / p.stiffness, 1e-3, 1e-15);  // rounding of one division
  EXPECT_NEAR(p.damping, 2.0 * std::sqrt(p.stiffness * m), 1e-12);
  // The struct defaults are this rule for the 20-segment LRC tether node (0.343 * 61 / 20 N),
  // to the 4 digits they are written with.
  const ContactParameters d;
  const ContactParameters node = ContactParameters::for_mass(0.343 * 61.0 / 20.0 / g, g);
  EXPECT_NEAR(d.stiffness, node.stiffness, 5e-4 * node.stiffness);
  EXPECT_NEAR(d.damping, node.damping, 5e-3 * node.damping);
}

TEST(OdeLibrary, InitialisedOnceWhileHandlesLiveAndClosedAfter) {
  {
    const GroundContact a;
    const int count = OdeLibrary::init_count();
    EXPECT_TRUE(OdeLibrary::initialised());
    {
      const GroundContact b;  // a second owner does not initialise again
      EXPECT_EQ(OdeLibrary::init_count(), count);
    }
    EXPECT_TRUE(OdeLibrary::initialised());  // a still holds it
  }
  EXPECT_FALSE(OdeLibrary::initialised());
  // Concurrent acquisition from several threads initialises ODE once, and the queries work.
  const int before = OdeLibrary::init_count();
  {
    const GroundContact shared;
    std::vector<std::thread> threads;
    std::vector<int> ok(8, 0);
    for (std::size_t i = 0; i < ok.size(); ++i)
      threads.emplace_back([&, i] {
        const GroundContact own;
        const double z = 0.001 * static_cast<double>(i);
        const auto c = shared.sphere_contacts(Vec3(0.0, 0.0, z), 0.01);
        ok[i] = (c.size() == 1 && std::abs(c[0].depth - (z + 0.01)) < kGeometryTolerance) ? 1 : 0;
      });
    for (auto& t : threads) t.join();
    for (int v : ok) EXPECT_EQ(v, 1);
    EXPECT_EQ(OdeLibrary::init_count(), before + 1);
  }
  EXPECT_FALSE(OdeLibrary::initialised());
}

}  // namespace
}  // namespace kytoon::sim
