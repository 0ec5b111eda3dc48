#include "sim/balloon_dynamics.h"

#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::sim {

BodyState BalloonState::pack() const {
  BodyState y;
  y << position_E, attitude.w(), attitude.x(), attitude.y(), attitude.z(), velocity_E, rates_B;
  return y;
}

BalloonState BalloonState::unpack(const double* y) {
  BalloonState s;
  s.position_E = Vec3(y[0], y[1], y[2]);
  s.attitude = Quat(y[3], y[4], y[5], y[6]);
  const double n = s.attitude.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw NumericalError("the attitude quaternion is degenerate");
  s.attitude.normalize();
  s.velocity_E = Vec3(y[7], y[8], y[9]);
  s.rates_B = Vec3(y[10], y[11], y[12]);
  return s;
}

Vec3 confluence_position(const BalloonBody& body, const BalloonState& s) {
  return s.position_E + s.attitude * body.confluence;
}

Vec3 confluence_velocity(const BalloonBody& body, const BalloonState& s) {
  return s.velocity_E + s.attitude * s.rates_B.cross(body.confluence);
}

namespace {

Eigen::Matrix3d skew(const Vec3& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

}  // namespace

BodyDerivatives balloon_derivatives(const models::BalloonParameters& p,
                                    const models::AeroModel& aero, const BalloonBody& body,
                                    const DynamicsOptions& options, double wind_speed,
                                    const BalloonState& s, const Vec3& tether_force_E) {
  const Eigen::Matrix3d R = s.attitude.toRotationMatrix();
  const Vec3& w = s.rates_B;
  const Vec3 wind(wind_speed, 0.0, 0.0);
  const Vec3 u_cm = R.transpose() * (s.velocity_E - wind);  // c.m. velocity through the air

  BalloonMotion m{s.attitude, s.velocity_E, w, 0.0, 0.0};
  BodyDerivatives d;
  d.air = air_data(body, m, wind_speed);
  const double a = d.air.alpha;

  // Loads and their (linear) dependence on alphadot and betadot.
  Loads l0, la, lb;
  if (options.aerodynamics) {
    l0 = balloon_loads(p, aero, body, m, wind_speed);
    m.alpha_dot = 1.0;
    la = balloon_loads(p, aero, body, m, wind_speed);
    m.alpha_dot = 0.0;
    m.beta_dot = 1.0;
    lb = balloon_loads(p, aero, body, m, wind_speed);
    la.force_B -= l0.force_B, la.moment_B -= l0.moment_B;
    lb.force_B -= l0.force_B, lb.moment_B -= l0.moment_B;

  } else {
    const Vec3 weight_B = R.transpose() * Vec3(0.0, 0.0, body.structural_weight);
    const Vec3 buoyancy_B = R.transpose() * Vec3(0.0, 0.0, -body.buoyancy);
    l0.force_B = weight_B + buoyancy_B;
    l0.moment_B = body.structure_cm.cross(weight_B) + body.buoyancy_centre.cross(buoyancy_B);
  }
  d.loads = l0;

  // alphadot, betadot from the rate of the body components of the air velocity at the point
  // P (the c.m., or the reference point), u_P = u_cm + omega x r_P:
  //   d(u_P)/dt = R^T dv/dt - omega x u_cm + domega/dt x r_P  (+ omega x (omega x r_P)... the
  // last is a velocity-only term, neglected as second order in the rates).
  const Vec3 u = d.air.velocity_B;
  const double V = d.air.speed;
  const double uxz2 = u.x() * u.x() + u.z() * u.z();
  const Vec3 g_alpha = uxz2 > 0.0 ? Vec3(Vec3(-u.z(), 0.0, u.x()) / uxz2) : Vec3(Vec3::Zero());
  const double cb = std::cos(d.air.beta);
  const Vec3 g_beta = (V > 0.0 && cb > 0.0)
                          ? Vec3((Vec3::UnitY() / V - u.y() * u / (V * V * V)) / cb)
                          : Vec3(Vec3::Zero());
  const Vec3 known_rate = -w.cross(u_cm);                  // part not from accelerations
  const Eigen::Matrix3d rref_x = options.rates_at_reference_point
                                     ? skew(body.reference_point)  // domega x r = -[r]x domega
                                     : Eigen::Matrix3d::Zero();

  // Translational mass, earth axes.
  Eigen::Matrix3d Ma_B;
  if (options.added_mass == AddedMass::body) {
    Ma_B = body.apparent_mass.asDiagonal();
  } else {
    const double ca = std::cos(a), sa = std::sin(a);
    const double mxa = body.apparent_mass.x() * ca * ca + body.apparent_mass.z() * sa * sa;
    const double mza = body.apparent_mass.z() * ca * ca + body.apparent_mass.x() * sa * sa;
    Eigen::Matrix3d S;  // stability axes in body axes
    S << ca, 0, -sa, 0, 1, 0, sa, 0, ca;
    Ma_B = S * Vec3(mxa, body.apparent_mass.y(), mza).asDiagonal() * S.transpose();
  }
  const Eigen::Matrix3d mass_E = body.mass * Eigen::Matrix3d::Identity() + R * Ma_B * R.transpose();
  Vec3 coupling_E = Vec3::Zero();
  if (options.added_mass == AddedMass::body)
    coupling_E = -R * (w.cross(Ma_B * u_cm) - Ma_B * w.cross(u_cm));

  // Unknowns x = (dv/dt (earth), domega/dt (body)).
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs;
  const Eigen::Matrix3d& I = body.inertia;
  // d(u_ref)/dt = R^T dv - rref_x domega + known_rate.
  const Eigen::Matrix<double, 1, 3> av = g_alpha.transpose() * R.transpose();
  const Eigen::Matrix<double, 1, 3> aw = -g_alpha.transpose() * rref_x;
  const Eigen::Matrix<double, 1, 3> bv = g_beta.transpose() * R.transpose();
  const Eigen::Matrix<double, 1, 3> bw = -g_beta.transpose() * rref_x;
  const double a0 = g_alpha.dot(known_rate), b0 = g_beta.dot(known_rate);
  const Vec3 Fa_E = R * la.force_B, Fb_E = R * lb.force_B;
  A.topLeftCorner<3, 3>() = mass_E - Fa_E * av - Fb_E * bv;
  A.topRightCorner<3, 3>() = -Fa_E * aw - Fb_E * bw;
  A.bottomLeftCorner<3, 3>() = -la.moment_B * av - lb.moment_B * bv;
  // The listing's A(3,2) = -rho S cbar^2 Cm_alphadot / (2 I_y) is twice eq. (3)'s term: it
  // doubles the alpha-rate moment about the c.m. (C_m,alphadot,R - x_t/cbar C_L,alphadot)
  // where alphadot comes from the translational acceleration (the z-double-dot term), not
  // from the pitch rate (B(3,3) has the single C_m,alphadot).
  if (options.aerodynamics && options.cm_alphadot == linear::CmAlphadotFactor::listing)
    A.bottomLeftCorner<3, 3>() -= Vec3(0.0, la.moment_B.y(), 0.0) * av;
  A.bottomRightCorner<3, 3>() = I - la.moment_B * aw - lb.moment_B * bw;
  const Vec3 tether_B = R.transpose() * tether_force_E;
  Vec3 moment = l0.moment_B + body.confluence.cross(tether_B) - w.cross(I * w);
  if (options.munk_moment && options.added_mass == AddedMass::body)
    moment += u_cm.cross(Ma_B * u_cm);
  rhs.head<3>() = R * l0.force_B + tether_force_E + coupling_E + Fa_E * a0 + Fb_E * b0;
  rhs.tail<3>() = moment + la.moment_B * a0 + lb.moment_B * b0;
  const Eigen::Matrix<double, 6, 1> x = A.partialPivLu().solve(rhs);
  if (!x.allFinite())
    throw NumericalError("the balloon's mass matrix (with the alpha- and beta-rate terms) is singular");

  const Vec3 dv = x.head<3>(), dw = x.tail<3>();
  const Vec3 du_ref = R.transpose() * dv - rref_x * dw + known_rate;
  d.alpha_dot = g_alpha.dot(du_ref);
  d.beta_dot = g_beta.dot(du_ref);
  const Quat qd = s.attitude * Quat(0.0, w.x(), w.y(), w.z());
  d.dy << s.velocity_E, 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z(), dv, dw;
  return d;
}

}  // namespace kytoon::sim
