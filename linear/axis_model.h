// The report's two linear models of the tethered balloon at one wind speed, about the
// centre of mass in body-fixed stability axes:
//  - longitudinal, coordinates (x, z, theta): eqs. (1)-(6) with the derivative transfers (10)
//    and the tether springs (16)-(18);
//  - lateral, coordinates (y, phi, psi): eqs. (19)-(22) with the lateral transfer equations
//    and the spring k_yy of the listing's YSUBY.
// Each gives the coefficient matrices A, B, C and the quantities the report prints on
// tapes 30 (coefficients about the c.m.) and 31 (tether springs).
#pragma once

#include <string_view>
#include <vector>

#include "linear/quadratic_eigen.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/equilibrium.h"

namespace kytoon::linear {

enum class Axis { longitudinal, lateral };

std::string_view axis_name(Axis axis);  // "longitudinal" / "lateral"

// The Cm,alphadot term of the pitching-moment equation's z-acceleration, A(3,2):
//   listing:  -rho S cbar^2 Cm_alphadot / (2 I_y)   (the program that printed the tables)
//   equation: -rho S cbar^2 Cm_alphadot / (4 I_y)   (eq. 3 as printed in the text)
enum class CmAlphadotFactor { listing, equation };

// The axes the aerodynamic force coefficients are given in (docs/model.md, "Aerodynamic
// axes"):
//   stability: the report's. C_D and C_L act along and normal to x_s, the projection of the
//              relative wind on the plane of symmetry, C_Y along y_body: under a sideslip the
//              drag stays in the plane of symmetry and turns with the body's yaw, which gives
//              the report's side-force equation, q S (C_Ybeta + C_D) psi (eqs. 19-22).
//   wind:      drag along the whole relative wind and side force normal to it (wind-axis
//              tunnel data). To first order the stability-axis side-force derivative is then
//              C_Ybeta - C_D: the reference point's drag, C_D - CDINS - DELCD, enters
//              C_Ybeta before the transfer to the c.m. (and so the moments and the rate
//              derivatives), the drag increments CDINS + DELCD that act at the c.m. enter
//              the side force only (with the rate terms of the reference point's sideslip).
enum class AeroAxes { stability, wind };

// The drag's share of the pitch-rate terms (the longitudinal equations):
//   listing:         eq. (10a) transfers C_Lq to the c.m. with C_L,alpha alone and the
//                    x-equation has no pitch-rate term;
//   reference_point: the pitch rate's air velocity at the reference point, q x r_ref, moves
//                    drag and lift as the same velocity of the c.m. would: C_Lq gets
//                    2 x_t C_D, and the x-equation a C_Dq = 2 [x_t (C_D,alpha - C_L)
//                    - z_t (2 C_D + C_Du)] (per unit of q cbar / 2V).
enum class PitchRateDrag { listing, reference_point };

// The option's value as scenario files spell it ("listing", "equation", "stability", ...).
std::string_view option_name(CmAlphadotFactor v);
std::string_view option_name(AeroAxes v);
std::string_view option_name(PitchRateDrag v);

struct LinearOptions {
  CmAlphadotFactor cm_alphadot = CmAlphadotFactor::listing;
  AeroAxes aero_axes = AeroAxes::stability;
  PitchRateDrag pitch_rate_drag = PitchRateDrag::listing;

  // The linear module as a rigid-body model with these aerodynamic axes has it: the pitch
  // rate's drag at the reference point included (the Level-1 configuration of the
  // cross-check; docs/validation.md).
  static LinearOptions consistent(CmAlphadotFactor cm_alphadot = CmAlphadotFactor::listing,
                                  AeroAxes aero_axes = AeroAxes::stability) {
    return {cm_alphadot, aero_axes, PitchRateDrag::reference_point};
  }
};

struct AxisModel {
  std::vector<double> aero;     // tape 30 values after V, in aero_columns() order
  std::vector<double> springs;  // tape 31 values after V, in spring_columns() order
  SecondOrderSystem system;     // rows: x, z, theta or y, phi, psi equations
  // Determinant of the equations' leading (mass) matrix before each row is divided by its
  // mass or inertia: m_x m_z I_y det A (longitudinal), m_y I_x I_z det A (lateral), with the
  // aerodynamic apparent masses in m_z and m_y; kg^2 kg m^2. Where it is 0 a root passes
  // through infinity.
  double leading_determinant = 0.0;
};

// Column names (after V) of aero.csv and springs.csv: the tape 30 and 31 headings.
const std::vector<std::string_view>& aero_columns(Axis axis);
const std::vector<std::string_view>& spring_columns(Axis axis);
// The three coordinates, e.g. {"x", "z", "theta"}.
const std::vector<std::string_view>& coordinates(Axis axis);

AxisModel longitudinal_model(const models::BalloonParameters& p, const models::AeroModel& aero,
                             const models::Equilibrium& eq, const LinearOptions& options);
AxisModel lateral_model(const models::BalloonParameters& p, const models::AeroModel& aero,
                        const models::Equilibrium& eq, const LinearOptions& options);

inline AxisModel axis_model(Axis axis, const models::BalloonParameters& p,
                            const models::AeroModel& aero, const models::Equilibrium& eq,
                            const LinearOptions& options) {
  return axis == Axis::longitudinal ? longitudinal_model(p, aero, eq, options)
                                    : lateral_model(p, aero, eq, options);
}

}  // namespace kytoon::linear
