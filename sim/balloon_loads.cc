#include "sim/balloon_loads.h"

#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::sim {

AirData air_data(const BalloonBody& body, const BalloonMotion& m, double wind_speed) {
  const Eigen::Matrix3d R = m.attitude.toRotationMatrix();
  const Vec3 v_ref = m.velocity + R * m.rates.cross(body.reference_point);
  AirData a;
  a.velocity_B = R.transpose() * (v_ref - Vec3(wind_speed, 0.0, 0.0));
  a.speed = a.velocity_B.norm();
  a.alpha = std::atan2(a.velocity_B.z(), a.velocity_B.x());
  a.beta = a.speed > 0.0 ? std::asin(std::clamp(a.velocity_B.y() / a.speed, -1.0, 1.0)) : 0.0;
  return a;
}

Loads balloon_loads(const models::BalloonParameters& p, const models::AeroModel& aero,
                    const BalloonBody& body, const BalloonMotion& m, double wind_speed) {
  const AirData air = air_data(body, m, wind_speed);
  if (!(air.speed > 0.0))
    throw NumericalError("balloon loads: the airspeed at the reference point is zero");
  const double V = air.speed, a = air.alpha, b = air.beta;
  const double qS = 0.5 * p.RHO * V * V * p.S, k = p.CBAR / (2.0 * V);
  const double ca = std::cos(a), sa = std::sin(a);
  // Rates and axes in stability axes (body axes turned by alpha about y).
  const double ps = m.rates.x() * ca + m.rates.z() * sa;
  const double rs = m.rates.z() * ca - m.rates.x() * sa;
  const double q = m.rates.y();
  const double speed_ratio = wind_speed > 0.0 ? V / wind_speed - 1.0 : 0.0;

  const double CD = aero.CD(a).value + p.CDU * speed_ratio;
  const double CL = aero.CL(a).value + k * (p.CLQR * q + p.CLAD * m.alpha_dot);
  const double CY = aero.CYB(a).value * b + k * (aero.CYP(a).value * ps + aero.CYR(a).value * rs +
                                                 aero.CYBD(a).value * m.beta_dot);
  const double Cl = aero.CLB(a).value * b + k * (aero.CLP(a).value * ps + aero.CLR(a).value * rs +
                                                 aero.CLBD(a).value * m.beta_dot);
  const double Cm = aero.CMR(a).value + k * (p.CMQR * q + p.CMADR * m.alpha_dot) +
                    p.CMUR * speed_ratio;
  const double Cn = aero.CNB(a).value * b + k * (aero.CNP(a).value * ps + aero.CNR(a).value * rs +
                                                 aero.CNBD(a).value * m.beta_dot);

  const Vec3 e_u = air.velocity_B / V;   // direction of the body's motion through the air
  const Vec3 e_lift(sa, 0.0, -ca);       // normal to it in the body x-z plane, "up"
  const Vec3 e_side = Vec3::UnitY();
  const Vec3 f_transfer = qS * (-CD * e_u + CL * e_lift + CY * e_side);
  // Stability-axis moments back to body axes.
  const Vec3 m_ref = qS * p.CBAR * Vec3(Cl * ca - Cn * sa, Cm, Cl * sa + Cn * ca);

  Loads out;
  out.force_B = f_transfer + qS * (-(p.CDINS + p.DELCD) * e_u + p.DELCL * e_lift);
  out.moment_B = m_ref + body.reference_point.cross(f_transfer);
  // Increments about the c.m., stability axes (DELCM; DELCLB ... DELCYR on the derivatives).
  const double dCl = p.DELCLB * b + k * (p.DELCLP * ps + p.DELCLR * rs + p.DELCLBD * m.beta_dot);
  const double dCn = p.DELCNB * b + k * (p.DELCNP * ps + p.DELCNR * rs + p.DELCNBD * m.beta_dot);
  const double dCY = p.DELCYB * b + k * (p.DELCYP * ps + p.DELCYR * rs + p.DELCYBD * m.beta_dot);
  out.force_B += qS * dCY * e_side;
  out.moment_B += qS * p.CBAR * Vec3(dCl * ca - dCn * sa, p.DELCM, dCl * sa + dCn * ca);

  // Weight and buoyancy, earth z down.
  const Eigen::Matrix3d Rt = m.attitude.toRotationMatrix().transpose();
  const Vec3 weight_B = Rt * Vec3(0.0, 0.0, body.structural_weight);
  const Vec3 buoyancy_B = Rt * Vec3(0.0, 0.0, -body.buoyancy);
  out.force_B += weight_B + buoyancy_B;
  out.moment_B += body.structure_cm.cross(weight_B) + body.buoyancy_centre.cross(buoyancy_B);
  if (!out.force_B.allFinite() || !out.moment_B.allFinite())
    throw NumericalError(fmt::format(
        "balloon loads are not finite (V = {} m/s, alpha = {} rad, beta = {} rad)", V, a, b));
  return out;
}

}  // namespace kytoon::sim
