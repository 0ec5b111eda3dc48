// Linear lateral models of a rail truck and of a rail car on two trucks (DYNALIST II's
// generated components, IGEN = 2 and IGEN = 1), from the standard linear wheelset model:
// Kalker's linear creep with one coefficient f (CREEP) for the longitudinal and lateral
// creep forces of each wheel, conical wheels of effective conicity lambda (CONE) and rolling
// radius r0 (RAD) on rails a = GAGE/2 either side of the track centre line, no spin creep, no
// gravitational stiffness, small motions about straight running at speed V (VELO).
//
// Each wheelset (lateral displacement y, yaw psi) receives from the rails
//   F_y = -2 f (ydot / V - psi)                           (lateral creep)
//   M_z = -2 f a (a psidot / V + lambda (y - y_r) / r0)    (longitudinal creep)
// where y_r is the lateral rail irregularity under it. The wheelsets are held to their truck
// by lateral and yaw springs and dampers (SLW, SYW, DLW, DYW) at x = +-TWB/2 from the truck
// centre; each truck to the car by lateral and yaw springs and dampers (SLT, SYT, DLT, DYT)
// at x = +-CWB/2 from the car's centre. x points forward; a lateral displacement at x of a
// body with lateral displacement y and yaw psi is y + x psi. Equations: docs/rail-vehicle.md.
//
// Units are the caller's (DYNALIST decks use ft, lb, s: forces in lb, masses in slug, yaw
// inertias in slug ft^2, creep coefficients in lb).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace kytoon::models {

// The rail vehicle data of a DYNALIST COMPO group (the manual's names).
struct RailVehicleParameters {
  double velo = 0;      // VELO: forward speed V (length/s)
  double creep = 0;     // CREEP: creep coefficient f of one wheel (force)
  double rad = 0;       // RAD: wheel rolling radius r0 (length)
  double cone = 0;      // CONE: effective conicity lambda (rad)
  double gage = 0;      // GAGE: track gauge, 2a (length)
  double twb = 0;       // TWB: truck wheelbase, distance between its wheelsets (length)
  double cwb = 0;       // CWB: car wheelbase, distance between truck centres (length)
  double amw = 0;       // AMW: wheelset mass (mass)
  double aiw = 0;       // AIW: wheelset yaw moment of inertia (mass length^2)
  double amt = 0;       // AMT: truck frame mass (mass)
  double ait = 0;       // AIT: truck frame yaw moment of inertia (mass length^2)
  double amc = 0;       // AMC: car body mass (mass)
  double aic = 0;       // AIC: car body yaw moment of inertia (mass length^2)
  double dlw = 0;       // DLW: wheelset-truck lateral damping, per wheelset (force s/length)
  double dyw = 0;       // DYW: wheelset-truck yaw damping, per wheelset (force length s/rad)
  double dlt = 0;       // DLT: truck-car lateral damping, per truck (force s/length)
  double dyt = 0;       // DYT: truck-car yaw damping, per truck (force length s/rad)
  double slw = 0;       // SLW: wheelset-truck lateral stiffness, per wheelset (force/length)
  double syw = 0;       // SYW: wheelset-truck yaw stiffness, per wheelset (force length/rad)
  double slt = 0;       // SLT: truck-car lateral stiffness, per truck (force/length)
  double syt = 0;       // SYT: truck-car yaw stiffness, per truck (force length/rad)
  double asymm = 0.0025;  // ASYMM: relative step of the wheelset and truck masses and
                          // inertias from one to the next, to part repeated roots (-): the
                          // k-th wheelset's AMW and AIW are multiplied by 1 + (k-1) ASYMM and
                          // the j-th truck's AMT and AIT by 1 + (j-1) ASYMM, k and j counted
                          // from the front from 1 (a truck component has wheelsets 1, 2 and
                          // truck 1). Nothing else changes.
};

// Input checks of both generators (InputError naming the key, with the caller's file and
// line): every value used must be finite; VELO, RAD, GAGE, TWB and the masses and inertias
// positive; CREEP and the springs and dampers >= 0 (passive elements); CONE of either sign;
// 1 + (k-1) ASYMM > 0 for every wheelset k. generate_car also needs CWB, AMC and AIC
// positive; generate_truck does not read them.

// The input of one wheelset from a unit lateral rail irregularity y_r under it: the forces
// FORC0 + s FORC1 + s^2 FORC2 (s = i Omega) at its lateral and yaw coordinates.
struct WheelsetInput {
  int lateral = 0;          // coordinate of the wheelset's lateral displacement (0-based)
  int yaw = 0;              // coordinate of its yaw (0-based)
  double lateral_forc0 = 0, lateral_forc1 = 0, lateral_forc2 = 0;  // force per unit y_r
  double yaw_forc0 = 0, yaw_forc1 = 0, yaw_forc2 = 0;              // moment per unit y_r
};

// A generated component: m qddot + c qdot + k q = f, all coordinates free. m and c are
// symmetric; k is symmetric but for the creep terms k(y, psi) = -2f and
// k(psi, y) = 2 f a lambda / r0 of each wheelset.
struct RailComponent {
  Eigen::MatrixXd m, c, k;                // n x n
  std::vector<std::string> coordinates;   // n names, e.g. "wheelset 1 lateral"
  std::vector<WheelsetInput> wheelsets;   // front to rear
};

// IGEN = 2: a truck of two wheelsets under a car body that does not move (the truck-car
// springs and dampers act on the truck frame alone). 6 coordinates: front wheelset lateral,
// yaw; truck frame lateral, yaw; rear wheelset lateral, yaw. Throws InputError (key named)
// on data that fails the checks above.
RailComponent generate_truck(const RailVehicleParameters& p, const std::string& file = {},
                             int line = 0);

// IGEN = 1: a car body on two such trucks. 14 coordinates: wheelset 1 (y, psi), truck 1
// (y, psi), wheelset 2 (y, psi), car body (y, psi), wheelset 3 (y, psi), truck 2 (y, psi),
// wheelset 4 (y, psi); wheelset 1 leads. Truck 1 is tied to the car at x = +CWB/2, truck 2
// at x = -CWB/2. Throws InputError (key named) on data that fails the checks above.
RailComponent generate_car(const RailVehicleParameters& p, const std::string& file = {},
                           int line = 0);

}  // namespace kytoon::models
