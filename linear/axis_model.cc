#include "linear/axis_model.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "models/neumark_cable.h"

namespace kytoon::linear {

using models::AeroModel;
using models::BalloonParameters;
using models::Equilibrium;

std::string_view axis_name(Axis axis) {
  return axis == Axis::longitudinal ? "longitudinal" : "lateral";
}

const std::vector<std::string_view>& aero_columns(Axis axis) {
  static const std::vector<std::string_view> lon = {"alpha_deg", "CD",  "CL",  "CM",
                                                    "CDA",       "CLA", "CMA", "CLQ",
                                                    "CMAD",      "CMQ"};
  static const std::vector<std::string_view> lat = {
      "alpha_deg", "CD",  "CL",  "CLB", "CLBD", "CLP", "CLR", "CNB",
      "CNBD",      "CNP", "CNR", "CYB", "CYBD", "CYP", "CYR"};
  return axis == Axis::longitudinal ? lon : lat;
}

const std::vector<std::string_view>& spring_columns(Axis axis) {
  static const std::vector<std::string_view> lon = {"SKXX", "SKXZ", "SKXT",  "SKZX",
                                                    "SKZZ", "SKZT", "SKTX",  "SKTZ",
                                                    "SKTTD", "SKTTT"};
  static const std::vector<std::string_view> lat = {"SKYY", "SKYP", "SKYS",
                                                    "SKPP", "SKPS", "SKSS"};
  return axis == Axis::longitudinal ? lon : lat;
}

const std::vector<std::string_view>& coordinates(Axis axis) {
  static const std::vector<std::string_view> lon = {"x", "z", "theta"};
  static const std::vector<std::string_view> lat = {"y", "phi", "psi"};
  return axis == Axis::longitudinal ? lon : lat;
}

std::string_view option_name(CmAlphadotFactor v) {
  return v == CmAlphadotFactor::listing ? "listing" : "equation";
}
std::string_view option_name(AeroAxes v) {
  return v == AeroAxes::stability ? "stability" : "wind";
}
std::string_view option_name(PitchRateDrag v) {
  return v == PitchRateDrag::listing ? "listing" : "reference_point";
}

namespace {

// Weight-buoyancy moments about the c.m.: M_s1 of eq. (6) and M_s2 of eq. (9).
struct StaticMoments {
  double ms1, ms2;
};
StaticMoments static_moments(const BalloonParameters& p, double sa, double ca) {
  const double sl = p.SLR + p.CGL, sh = p.SHR - p.CGH, bl = p.BLR - p.CGL, bh = p.CGH - p.BHR;
  const double d = bl * p.BUOY + sl * p.WTS, e = bh * p.BUOY + sh * p.WTS;
  return {d * sa + e * ca, d * ca - e * sa};
}

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

AxisModel longitudinal_model(const BalloonParameters& p, const AeroModel&, const Equilibrium& eq,
                             const LinearOptions& options) {
  const auto& t = eq.trim;
  const double V = eq.V, rho = p.RHO, S = p.S, cbar = p.CBAR;
  const double sa = t.sin_alpha, ca = t.cos_alpha;
  const double CD = t.CD, CL = t.CL, CM = t.CM;
  const double CDA = t.CDA + p.DELCDA, CLA = t.CLA + p.DELCLA, CMA = t.CMA + p.DELCMA;

  // Rate derivatives transferred to the c.m., eqs. (10a), (10c), (10e), (10f).
  const double x = t.xoc, z = t.zoc;
  const bool rate_drag = options.pitch_rate_drag == PitchRateDrag::reference_point;
  const double CLQ = p.CLQR + 2.0 * (x * (CLA + (rate_drag ? CD : 0.0)) - z * (2.0 * CL + p.CLU));
  const double CDQ = rate_drag ? 2.0 * (x * (CDA - CL) - z * (2.0 * CD + p.CDU)) : 0.0;
  const double CMU = p.CMUR + z * p.CDU - x * p.CLU;
  const double CMAD = p.CMADR - x * p.CLAD;
  const double CMQ = p.CMQR - x * (p.CLQR - 2.0 * CMA) - 2.0 * z * (2.0 * CM + CMU);

  // Tether springs at the attachment (16) and about the c.m. (18).
  const auto k = models::longitudinal_springs(eq.cable, eq.tether);
  const double hk1 = t.hk1, hk2 = t.hk2;
  const double T1 = eq.tether.T1, s1 = std::sin(eq.tether.gamma1), c1 = std::cos(eq.tether.gamma1);
  const double kxt = hk2 * k.kxx - hk1 * k.kxz;                                       // (18c)
  const double ktx = hk2 * k.kxx - hk1 * k.kzx;                                       // (18a)
  const double kzt = hk2 * k.kzx - hk1 * k.kzz;                                       // (18d)
  const double ktz = hk2 * k.kxz - hk1 * k.kzz;                                       // (18b)
  const double kttd = hk2 * hk2 * k.kxx - hk2 * hk1 * (k.kxz + k.kzx) + hk1 * hk1 * k.kzz;  // (18f)
  const double kttt = hk2 * T1 * s1 + hk1 * T1 * c1;                                  // (18g)

  // Masses in stability axes, eqs. (4)-(5).
  const double mx = p.TMASS + p.AXMASS * ca * ca + p.AZMASS * sa * sa;
  const double mz = p.TMASS + p.AXMASS * sa * sa + p.AZMASS * ca * ca + 0.25 * rho * S * cbar * p.CLAD;
  const double Iy = p.YYOI;
  const double ms1 = static_moments(p, sa, ca).ms1;

  const double fx = rho * V * S / (2.0 * mx), fz = rho * V * S / (2.0 * mz);
  const double fm = rho * V * S * cbar / (2.0 * Iy);
  const double qS = eq.q * S;
  const double alphadot_divisor = options.cm_alphadot == CmAlphadotFactor::listing ? 2.0 : 4.0;

  AxisModel m;
  auto& s = m.system;
  s.A.setIdentity();
  s.A(2, 1) = -rho * S * cbar * cbar * CMAD / (alphadot_divisor * Iy);
  s.B << fx * (2.0 * CD + p.CDU), fx * (CDA - CL), 0.5 * cbar * fx * CDQ,                                 //
      fz * (2.0 * CL + p.CLU), fz * (CLA + CD), 0.5 * cbar * fz * (p.CLAD + CLQ),          //
      -fm * (2.0 * CM + CMU), -fm * CMA, -0.5 * cbar * fm * (CMAD + CMQ);
  s.C << k.kxx / mx, k.kxz / mx, (kxt + qS * CDA) / mx,                                   //
      k.kzx / mz, k.kzz / mz, (kzt + qS * CLA) / mz,                                       //
      ktx / Iy, ktz / Iy, (ms1 + kttd + kttt) / Iy - qS * cbar * CMA / Iy;

  m.leading_determinant = mx * mz * Iy * s.A.determinant();
  m.aero = {t.alpha * kDeg, CD, CL, CM, CDA, CLA, CMA, CLQ, CMAD, CMQ};
  m.springs = {k.kxx, k.kxz, kxt, k.kzx, k.kzz, kzt, ktx, ktz, kttd, kttt};
  return m;
}

AxisModel lateral_model(const BalloonParameters& p, const AeroModel& aero, const Equilibrium& eq,
                        const LinearOptions& options) {
  const auto& t = eq.trim;
  const double V = eq.V, rho = p.RHO, S = p.S, cbar = p.CBAR, a = t.alpha;
  const double sa = t.sin_alpha, ca = t.cos_alpha;

  // Lateral derivatives about the reference point, transferred to the c.m. by the transfer
  // equations of the text, then the constant increments of LATDATA.
  const double x = t.xoc, z = t.zoc;
  const double CD = t.CD, CL = t.CL;
  // Wind-axis data: the side component of the drag, -C_D beta, in the stability-axis
  // derivatives; at the reference point its share C_D - CDINS - DELCD (eq. 10's transfer
  // carries it to the moments and rates), at the c.m. the increments (force only).
  const bool wind = options.aero_axes == AeroAxes::wind;
  const double cd_ref = wind ? CD - p.CDINS - p.DELCD : 0.0;
  const double cd_cm = wind ? p.CDINS + p.DELCD : 0.0;
  const double cyb = aero.CYB(a).value - cd_ref, cybd = aero.CYBD(a).value;
  const double cypr = aero.CYP(a).value, cyrr = aero.CYR(a).value;
  const double cyp = cypr + 2.0 * z * cyb - 2.0 * z * cd_cm;
  const double cyr = cyrr - 2.0 * x * cyb + 2.0 * x * cd_cm;
  const double cnb = aero.CNB(a).value - x * cyb;
  const double cnbd = aero.CNBD(a).value - x * cybd;
  const double cnp = aero.CNP(a).value - x * cypr + 2.0 * z * cnb;
  const double cnr = aero.CNR(a).value - x * (cyrr + 2.0 * cnb);
  const double clb = aero.CLB(a).value + z * cyb;
  const double clbd = aero.CLBD(a).value + z * cybd;
  const double clp = aero.CLP(a).value + z * (cypr + 2.0 * clb);
  const double clr = aero.CLR(a).value + z * cyrr - 2.0 * x * clb;
  const double CLB = clb + p.DELCLB, CLBD = clbd + p.DELCLBD, CLP = clp + p.DELCLP;
  const double CLR = clr + p.DELCLR, CNB = cnb + p.DELCNB, CNBD = cnbd + p.DELCNBD;
  const double CNP = cnp + p.DELCNP, CNR = cnr + p.DELCNR;
  const double CYB = cyb - cd_cm + p.DELCYB;
  const double CYBD = cybd + p.DELCYBD, CYP = cyp + p.DELCYP, CYR = cyr + p.DELCYR;

  // Tether springs about the c.m., eqs. (22).
  const double hk1 = t.hk1, hk2 = t.hk2;
  const double kyy = p.RATIOKY * models::lateral_spring(eq.cable, eq.tether);
  const double kyp = -hk2 * kyy, kys = hk1 * kyy, kpp = hk2 * hk2 * kyy;
  const double kps = -hk1 * hk2 * kyy, kss = hk1 * hk1 * kyy;
  const double T1s1 = eq.tether.T1 * std::sin(eq.tether.gamma1);

  // Mass and inertias in stability axes.
  const double my = p.TMASS + p.AYMASS - 0.25 * rho * S * cbar * CYBD;
  const double Ix = p.XXOI * ca * ca + p.ZZOI * sa * sa;
  const double Iz = p.ZZOI * ca * ca + p.XXOI * sa * sa;
  const double Ixz = (p.XXOI - p.ZZOI) * sa * ca;
  const auto ms = static_moments(p, sa, ca);

  const double qS = eq.q * S;
  const double f1 = rho * V * S / 2.0, f2 = rho * V * S * cbar / 4.0;
  const double f3 = rho * V * S * cbar / 2.0, f4 = rho * V * S * cbar * cbar / 4.0;
  const double acc = rho * S * cbar * cbar / 4.0;

  AxisModel m;
  auto& s = m.system;
  s.A << 1.0, 0.0, 0.0,               //
      -acc * CLBD / Ix, 1.0, -Ixz / Ix,  //
      -acc * CNBD / Iz, -Ixz / Iz, 1.0;
  s.B << -f1 * CYB / my, -f2 * CYP / my, f2 * (CYBD - CYR) / my,          //
      -f3 * CLB / Ix, -f4 * CLP / Ix, f4 * (CLBD - CLR) / Ix,              //
      -f3 * CNB / Iz, -f4 * CNP / Iz, f4 * (CNBD - CNR) / Iz;
  s.C << kyy / my, (kyp - qS * CL) / my, (kys + qS * (CYB + CD)) / my,    //
      kyp / Ix, (kpp + hk2 * T1s1 + ms.ms1) / Ix, (kps + qS * (cbar * CLB - hk2 * CD)) / Ix,  //
      kys / Iz, (kps + ms.ms2 - hk1 * T1s1) / Iz, (kss + qS * (cbar * CNB + hk1 * CD)) / Iz;

  m.leading_determinant = my * Ix * Iz * s.A.determinant();
  m.aero = {a * kDeg, CD, CL, CLB, CLBD, CLP, CLR, CNB, CNBD, CNP, CNR, CYB, CYBD, CYP, CYR};
  m.springs = {kyy, kyp, kys, kpp, kps, kss};
  return m;
}

}  // namespace kytoon::linear
