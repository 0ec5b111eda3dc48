#include "sim/ground_contact.h"

#include <ode/ode.h>

#include <array>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::sim {
namespace {

std::mutex& ode_mutex() {
  static std::mutex m;
  return m;
}
// Guarded by ode_mutex().
int g_live_handles = 0;
int g_init_count = 0;

// At most this many contacts are asked of dCollide: a capsule against a plane gives two.
constexpr int kMaxContacts = 4;

std::vector<ContactPoint> collide(dxGeom* shape, dxGeom* plane) {
  std::array<dContactGeom, kMaxContacts> geoms{};
  const int n = dCollide(shape, plane, kMaxContacts, geoms.data(), sizeof(dContactGeom));
  std::vector<ContactPoint> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const dContactGeom& g = geoms[static_cast<std::size_t>(i)];
    if (!(g.depth > 0.0)) continue;  // touching without penetration carries no force
    out.push_back({Vec3(g.pos[0], g.pos[1], g.pos[2]), Vec3(g.normal[0], g.normal[1], g.normal[2]),
                   g.depth});
  }
  return out;
}

}  // namespace

OdeLibrary::OdeLibrary() = default;

std::shared_ptr<const OdeLibrary> OdeLibrary::acquire() {
  std::lock_guard lock(ode_mutex());
  if (g_live_handles == 0) {
    if (dInitODE2(0) == 0) throw NumericalError("dInitODE2 failed to initialise ODE");
    // Per-thread data of the initialising thread; the primitive colliders used here (sphere,
    // capsule, plane) need none in other threads (only trimesh colliders do).
    dAllocateODEDataForThread(dAllocateMaskAll);
    ++g_init_count;
  }
  ++g_live_handles;
  return std::shared_ptr<const OdeLibrary>(new OdeLibrary());
}

OdeLibrary::~OdeLibrary() {
  std::lock_guard lock(ode_mutex());
  if (--g_live_handles == 0) dCloseODE();
}

bool OdeLibrary::initialised() {
  std::lock_guard lock(ode_mutex());
  return g_live_handles > 0;
}

int OdeLibrary::init_count() {
  std::lock_guard lock(ode_mutex());
  return g_init_count;
}

ContactParameters ContactParameters::for_mass(double mass, double gravity, double sinking,
                                              double damping_ratio, double friction,
                                              double slip_speed) {
  auto check = [](bool ok, const char* key, double v, const char* expected) {
    if (!ok) throw InputError("", 0, key, fmt::format("got {}, expected {}", v, expected));
  };
  check(mass > 0.0 && std::isfinite(mass), "contact mass", mass, "a positive mass in kg");
  check(gravity > 0.0 && std::isfinite(gravity), "gravity", gravity, "a positive m/s^2");
  check(sinking > 0.0 && std::isfinite(sinking), "contact sinking", sinking,
        "a positive static sinking in m");
  check(damping_ratio >= 0.0 && std::isfinite(damping_ratio), "contact damping ratio",
        damping_ratio, "a non-negative fraction of critical damping");
  check(friction >= 0.0 && std::isfinite(friction), "friction", friction,
        "a non-negative Coulomb coefficient");
  check(slip_speed > 0.0 && std::isfinite(slip_speed), "slip speed", slip_speed,
        "a positive speed in m/s");
  ContactParameters p;
  p.stiffness = mass * gravity / sinking;
  p.damping = 2.0 * damping_ratio * std::sqrt(p.stiffness * mass);
  p.friction = friction;
  p.slip_speed = slip_speed;
  return p;
}

GroundContact::GroundContact() : ode_(OdeLibrary::acquire()) {
  plane_ = dCreatePlane(nullptr, 0.0, 0.0, -1.0, 0.0);  // normal up: free space is z < 0
  sphere_ = dCreateSphere(nullptr, 1.0);
  capsule_ = dCreateCapsule(nullptr, 1.0, 1.0);
  if (plane_ == nullptr || sphere_ == nullptr || capsule_ == nullptr)
    throw NumericalError("ODE could not create the ground collision geoms");
}

GroundContact::~GroundContact() {
  if (capsule_ != nullptr) dGeomDestroy(capsule_);
  if (sphere_ != nullptr) dGeomDestroy(sphere_);
  if (plane_ != nullptr) dGeomDestroy(plane_);
}

std::vector<ContactPoint> GroundContact::sphere_contacts(const Vec3& centre, double radius) const {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw InputError("", 0, "sphere radius", fmt::format("got {}, expected a positive m", radius));
  if (!centre.allFinite())
    throw InputError("", 0, "sphere centre", "expected a finite position");
  std::lock_guard lock(mutex_);
  dGeomSphereSetRadius(sphere_, radius);
  dGeomSetPosition(sphere_, centre.x(), centre.y(), centre.z());
  return collide(sphere_, plane_);
}

std::vector<ContactPoint> GroundContact::capsule_contacts(const Capsule& c) const {
  if (!(c.radius > 0.0) || !std::isfinite(c.radius))
    throw InputError("", 0, "capsule radius", fmt::format("got {}, expected a positive m", c.radius));
  if (!(c.length >= 2.0 * c.radius) || !std::isfinite(c.length))
    throw InputError("", 0, "capsule length",
                     fmt::format("got {}, expected at least twice the radius {}", c.length,
                                 2.0 * c.radius));
  const double axis_norm = c.axis.norm();
  if (!(axis_norm > 0.0) || !std::isfinite(axis_norm))
    throw InputError("", 0, "capsule axis", "expected a non-zero finite direction");
  if (!c.centre.allFinite())
    throw InputError("", 0, "capsule centre", "expected a finite position");
  // ODE's capsule lies along its local z with the cylinder length between the cap centres.
  const Quat q = Quat::FromTwoVectors(Vec3::UnitZ(), c.axis / axis_norm);
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  std::lock_guard lock(mutex_);
  dGeomCapsuleSetParams(capsule_, c.radius, c.length - 2.0 * c.radius);
  dGeomSetPosition(capsule_, c.centre.x(), c.centre.y(), c.centre.z());
  dGeomSetQuaternion(capsule_, dq);
  return collide(capsule_, plane_);
}

}  // namespace kytoon::sim
