// The frames of the nonlinear simulator, defined once (drawing: docs/frames.md).
//
// Earth frame E: origin at the ground winch, x downwind (the wind blows along +x), z down,
// y = z cross x (to the right of an observer looking downwind); altitude = -z. The ground is
// the plane z = 0 (z > 0 is below ground).
//
// Body frame B of the balloon: origin at the centre of mass, x forward (towards the nose,
// into the wind at trim), y to starboard, z down (the report's body axes). The attitude is
// the unit quaternion q_EB that rotates body components into earth components:
// v_E = R(q_EB) v_B. At zero attitude the balloon faces the wind: body x = earth -x, body
// y = earth -y, body z = earth z (a yaw of 180 deg), see balloon_attitude_for().
//
// The report's longitudinal coordinates (x, z, theta) and lateral (y, phi, psi) are
// perturbations in the body-fixed stability axes at the c.m.: x forward, z down; theta is
// nose-up pitch, psi nose-right yaw, phi right-wing-down roll.
#pragma once

#include <Eigen/Geometry>

namespace kytoon::sim {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

// Unit vectors of the earth frame.
inline Vec3 earth_downwind() { return Vec3::UnitX(); }
inline Vec3 earth_down() { return Vec3::UnitZ(); }

// Altitude above the ground of an earth-frame position.
inline double altitude(const Vec3& r_E) { return -r_E.z(); }

// The attitude of a balloon facing the wind, pitched nose-up by `pitch` (rad), rolled by
// `roll` and yawed right by `yaw` relative to facing the wind (Euler 3-2-1 about body axes
// after the 180 deg turn to face upwind).
inline Quat balloon_attitude_for(double pitch, double roll = 0.0, double yaw = 0.0) {
  const Quat face_wind(Eigen::AngleAxisd(M_PI, Vec3::UnitZ()));
  return face_wind * Eigen::AngleAxisd(yaw, Vec3::UnitZ()) *
         Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX());
}

}  // namespace kytoon::sim
