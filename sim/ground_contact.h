// Ground contact of the nonlinear simulator: the plane z = 0 of the earth frame (sim/frames.h)
// as Open Dynamics Engine collision geometry, contacts of spheres (tether nodes) and capsules
// (the balloon hull) found by dCollide (no ODE world, no stepping), and the penalty force.
//
// Geometry: ODE's plane a x + b y + c z = d has its normal (a, b, c) pointing to the free
// half-space; ours is z < 0 (above ground), so the plane is (0, 0, -1; 0). dCollide(shape,
// plane) returns contact points with the normal pointing into the first geom (the shape), i.e.
// n = (0, 0, -1) = up, and the penetration depth delta >= 0 (sphere: delta = z + radius).
//
// Penalty force on the shape at one contact point moving with velocity v (earth axes):
//   v_n = n . v   (> 0 separating),   v_t = v - v_n n,
//   N   = max(0, k_c delta - c_c v_n)                  spring-damper, never adhesive,
//   F_t = -mu N v_t / sqrt(|v_t|^2 + v_s^2)            regularised Coulomb friction,
//   F   = N n + F_t.
// The friction is viscous (slope mu N / v_s) below the slip speed v_s and tends to mu N above
// it; it is C-infinity in v, so an implicit integrator sees a smooth right-hand side. N has a
// kink where the contact opens (delta = 0 or k_c delta = c_c v_n); the step size of an
// explicit integrator must resolve the contact period 2 pi sqrt(m / k_c).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "sim/frames.h"

// ODE's opaque geometry handle (ode/common.h), declared here so that users of this header do
// not need ODE's include path.
struct dxGeom;

namespace kytoon::sim {

// Keeps the ODE library initialised (dInitODE2(0)) while at least one handle exists, and
// closes it (dCloseODE) when the last one goes: reference counted under a process-wide mutex,
// so concurrent acquisitions from several threads initialise ODE once.
class OdeLibrary {
 public:
  // Throws NumericalError if dInitODE2 fails.
  static std::shared_ptr<const OdeLibrary> acquire();
  // True while some handle is alive (ODE initialised by this class).
  static bool initialised();
  // How many times this process has called dInitODE2 through this class (for tests).
  static int init_count();

  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
  ~OdeLibrary();

 private:
  OdeLibrary();
};

// Penalty contact law (see the header comment). Defaults are for a node of the LRC tether with
// 20 segments (node weight w l / N = 0.343 * 61 / 20 = 1.05 N, mass 0.107 kg); use for_mass()
// to size the law for another body.
struct ContactParameters {
  double stiffness = 1046.0;  // k_c, N/m: node weight / 1 mm, the static sinking is 1 mm
  double damping = 21.2;      // c_c, N s/m: 2 sqrt(k_c m), critical for the node's mass
  double friction = 0.5;      // mu, Coulomb coefficient of a rope on soil or grass, 0.3-0.6, -
  double slip_speed = 0.01;   // v_s, m/s: friction is viscous below 1 cm/s, small against
                              // the wind-driven cable speeds (m/s) but resolvable by the
                              // integrator (the friction time constant m v_s / (mu m g) = 2 ms)

  // The law for a body of mass m (kg) resting on the ground under gravity g (m/s^2): the
  // stiffness that makes its static sinking `sinking` (m), the damping at `damping_ratio`
  // times critical (2 sqrt(k m)). Throws InputError for non-positive mass, g or sinking, a
  // negative damping ratio, friction or slip speed <= 0.
  static ContactParameters for_mass(double mass, double gravity, double sinking = 1e-3,
                                    double damping_ratio = 1.0, double friction = 0.5,
                                    double slip_speed = 0.01);
};

// One contact point from dCollide, earth axes.
struct ContactPoint {
  Vec3 position = Vec3::Zero();  // the contact point (on the ground plane for our shapes), m
  Vec3 normal = Vec3::Zero();    // unit normal into the shape: (0, 0, -1), up, -
  double depth = 0.0;            // penetration depth delta, >= 0, m
};

// A capsule: a cylinder of radius r closed by two hemispheres (the balloon hull).
struct Capsule {
  Vec3 centre = Vec3::Zero();        // centre of the capsule, earth axes, m
  Vec3 axis = Vec3::UnitX();         // direction of the capsule's axis (normalised inside), -
  double radius = 0.0;               // radius of the cylinder and of the end caps, m (> 0)
  double length = 0.0;               // overall length, tip to tip, m (>= 2 radius)
};

// The ground plane z = 0 and the query shapes. Queries are thread-safe (a mutex guards the
// query geoms, whose poses they set); one instance can be shared by all tether and hull
// models of a simulation.
class GroundContact {
 public:
  GroundContact();
  ~GroundContact();
  GroundContact(const GroundContact&) = delete;
  GroundContact& operator=(const GroundContact&) = delete;

  // Contacts of a sphere of radius `radius` (m, > 0) centred at `centre`: none above the
  // ground, one when it touches. Throws InputError for a non-positive or non-finite radius.
  std::vector<ContactPoint> sphere_contacts(const Vec3& centre, double radius) const;

  // Contacts of a capsule: up to two (one per end cap in the ground; a capsule lying flat
  // gets both ends). Throws InputError for a bad radius, length or axis.
  std::vector<ContactPoint> capsule_contacts(const Capsule& capsule) const;

 private:
  std::shared_ptr<const OdeLibrary> ode_;
  mutable std::mutex mutex_;
  dxGeom* plane_ = nullptr;
  dxGeom* sphere_ = nullptr;
  dxGeom* capsule_ = nullptr;
};

// --- The penalty law, templated on the scalar for automatic differentiation ---------------

// The plain value of a scalar: itself for double, .value() for Eigen's AutoDiffScalar.
inline double scalar_value(double x) { return x; }
template <class S>
  requires requires(const S& s) { s.value(); }
double scalar_value(const S& s) {
  return scalar_value(s.value());
}

// Penalty force on a shape (N, earth axes) at a contact of depth `depth` (m) along `normal`
// (unit, into the shape) whose material point moves with `velocity` (m/s). Zero for
// depth <= 0.
template <class S>
Eigen::Matrix<S, 3, 1> penalty_force(const S& depth, const Vec3& normal,
                                     const Eigen::Matrix<S, 3, 1>& velocity,
                                     const ContactParameters& p) {
  using std::sqrt;
  Eigen::Matrix<S, 3, 1> force = Eigen::Matrix<S, 3, 1>::Zero();
  if (!(scalar_value(depth) > 0.0)) return force;
  const Eigen::Matrix<S, 3, 1> n = normal.cast<S>();
  const S v_n = n.dot(velocity);
  const S N = p.stiffness * depth - p.damping * v_n;
  if (!(scalar_value(N) > 0.0)) return force;  // the damper may not pull the shape down
  const Eigen::Matrix<S, 3, 1> v_t = velocity - v_n * n;
  const S slip = sqrt(v_t.squaredNorm() + p.slip_speed * p.slip_speed);
  force = N * n - (p.friction * N / slip) * v_t;
  return force;
}

// Penalty force for a ContactPoint (double).
inline Vec3 penalty_force(const ContactPoint& c, const Vec3& velocity,
                          const ContactParameters& p) {
  return penalty_force<double>(c.depth, c.normal, velocity, p);
}

}  // namespace kytoon::sim
