// The balloon as a rigid body for the nonlinear simulator: where its points are, its mass
// and inertia, built from the report's NAMELIST parameters (models/balloon_parameters.h).
//
// Body axes at the centre of mass (sim/frames.h): x forward, y starboard, z down. The
// report gives every point from the aerodynamic reference point (figure 2): the c.m. CGL
// forward and CGH below it, the buoyancy centre BLR forward and BHR below, the structure's
// c.m. SLR aft and SHR below, the tether confluence TLR forward and TTR below.
#pragma once

#include "models/balloon_parameters.h"
#include "sim/frames.h"

namespace kytoon::sim {

struct BalloonBody {
  // Points in body axes relative to the c.m., m.
  Vec3 reference_point;  // aerodynamic reference point (moment centre of the coefficients)
  Vec3 buoyancy_centre;  // where the net buoyancy BUOY acts
  Vec3 structure_cm;     // where the structural weight WTS acts
  Vec3 confluence;       // tether attachment (bridle confluence point)
  double mass = 0.0;             // TMASS, structure and contained gas, kg
  double structural_weight = 0;  // WTS, N (down)
  double buoyancy = 0.0;         // BUOY, net buoyancy, N (up)
  // Inertia about the c.m. in body axes incl. apparent inertia (the report's I_xx = XXOI,
  // I_yy = YYOI, I_zz = ZZOI; the body reference axes are principal at alpha = 0), kg m^2.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  // Apparent (added) masses along body x, y, z at alpha = 0: AXMASS, AYMASS, AZMASS, kg.
  Vec3 apparent_mass = Vec3::Zero();

  static BalloonBody from(const models::BalloonParameters& p);
};

}  // namespace kytoon::sim
