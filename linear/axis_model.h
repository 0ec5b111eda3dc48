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

struct LinearOptions {
  CmAlphadotFactor cm_alphadot = CmAlphadotFactor::listing;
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
