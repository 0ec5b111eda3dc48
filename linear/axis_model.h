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

// The drag in the lateral equations (docs/validation.md, "Level 1"):
//   listing:       as the report's eqs. (19)-(21) and program: the side-force equation has
//                  q S C_D psi (the drag turning with the body's yaw) and no drag term in the
//                  rates, and the moment equations none;
//   relative_wind: the drag follows the air velocity at the reference point, as any
//                  consistent rigid-body model has it: the side force gets -D v_y,ref / V
//                  (v_y,ref = y' + x_r psi' - z_r phi') instead of -D psi, and the part of the
//                  drag acting at the reference point, D_ref = q S (C_D - CDINS - DELCD), turns
//                  with the sideslip in body axes and has a moment about the c.m. through the
//                  arm r_ref = -cbar (x_t, 0, z_t).
enum class LateralDrag { listing, relative_wind };

// The drag's share of the pitch-rate terms (the longitudinal equations):
//   listing:         eq. (10a) transfers C_Lq to the c.m. with C_L,alpha alone and the
//                    x-equation has no pitch-rate term;
//   reference_point: the pitch rate's air velocity at the reference point, q x r_ref, moves
//                    drag and lift as the same velocity of the c.m. would: C_Lq gets
//                    2 x_t C_D, and the x-equation a C_Dq = 2 [x_t (C_D,alpha - C_L)
//                    - z_t (2 C_D + C_Du)] (per unit of q cbar / 2V).
enum class PitchRateDrag { listing, reference_point };

// The option's value as scenario files spell it ("listing", "equation", "relative_wind", ...).
std::string_view option_name(CmAlphadotFactor v);
std::string_view option_name(LateralDrag v);
std::string_view option_name(PitchRateDrag v);

struct LinearOptions {
  CmAlphadotFactor cm_alphadot = CmAlphadotFactor::listing;
  LateralDrag lateral_drag = LateralDrag::listing;
  PitchRateDrag pitch_rate_drag = PitchRateDrag::listing;

  // Both drag options consistent with a rigid-body model (the Level-1 configuration of the
  // cross-check; docs/validation.md).
  static LinearOptions consistent(CmAlphadotFactor cm_alphadot = CmAlphadotFactor::listing) {
    return {cm_alphadot, LateralDrag::relative_wind, PitchRateDrag::reference_point};
  }
};

struct AxisModel {
  std::vector<double> aero;     // tape 30 values after V, in aero_columns() order
  std::vector<double> springs;  // tape 31 values after V, in spring_columns() order
  SecondOrderSystem system;     // rows: x, z, theta or y, phi, psi equations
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
