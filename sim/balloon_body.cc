#include "sim/balloon_body.h"

namespace kytoon::sim {

BalloonBody BalloonBody::from(const models::BalloonParameters& p) {
  BalloonBody b;
  const Vec3 ref_to_cm(p.CGL, 0.0, p.CGH);  // c.m. seen from the reference point
  b.reference_point = -ref_to_cm;
  b.buoyancy_centre = Vec3(p.BLR, 0.0, p.BHR) - ref_to_cm;
  b.structure_cm = Vec3(-p.SLR, 0.0, p.SHR) - ref_to_cm;  // SLR is positive aft
  b.confluence = Vec3(p.TLR, 0.0, p.TTR) - ref_to_cm;
  b.mass = p.TMASS;
  b.structural_weight = p.WTS;
  b.buoyancy = p.BUOY;
  b.inertia.diagonal() << p.XXOI, p.YYOI, p.ZZOI;
  b.apparent_mass << p.AXMASS, p.AYMASS, p.AZMASS;
  return b;
}

}  // namespace kytoon::sim
