// The LRC reference balloon as the report's mode-plot programs draw it: the DATA statements
// of CALBALM (longitudinal modes, side view) and CALBLM2 (lateral modes, view from below),
// given in the listings in feet ("DATA FOR LRC BALLOON IN FEET"), here converted to metres.
//
// Station coordinates, as the listings give them: origin at the nose on the hull axis, s the
// distance aft along the axis ("station coordinates in feet from nose with balloon facing to
// the left"). The programs turn the balloon around so that it faces right, into a wind that
// comes from the right; render/mode_shape.h does that turn.
//
//  - CALBALM, side view: points (s, h), h up. h is the report's plotting coordinate y,
//    "which is actually -z for the stability-axis system". The hull is its half-profile
//    reflected about the axis; fins, load band and bridle are their side silhouettes.
//  - CALBLM2, lateral view: points (s, y, z), y lateral, z down. The third coordinate is
//    given so that the trim pitch and the roll can move the points; the programme projects
//    them on the stability x-y plane and looks at the balloon from below (z toward the
//    reader), nose right, starboard (+y) up. Drawn: the hull plan outline (the half-profile
//    reflected, z = 0), the four fins (the upper fin only where it shows behind the hull,
//    see kHullTail), the outline of the load band on the underside (z = 2.33 ft)
//    and the four bridle lines (two V's meeting at the confluence point 12.51 ft below).
//
// The c.m. of these arrays (XCG = 14.32 ft, 1.10 ft ahead of the reference point XMC =
// 15.42 ft, and 0.29 ft below the axis) is the listings' value, kept as printed; it is not
// the c.m. of the parameter set (CGL = 1.10 m, i.e. 3.61 ft, ahead of the reference point;
// CGH = 0.109 m = 0.36 ft below it): the DATA seem to carry the metre value of CGL as feet.
// The confluence point (4.13 ft, 12.51 ft below) does agree with TLR = 3.44 m and TTR =
// 3.82 m from XMC.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace kytoon::render {

inline constexpr double kMetresPerFoot = 0.3048;  // exact; the listings' FTPERM = 1/0.3048

// Index in `hull` of the tail point (XBAL(NB), YBAL(NB)) of both outlines. CALBLM2 hides the
// part of the upper fin that lies ahead of this point in the trimmed view ("the hidden
// portion of the top fin is deleted in approximate fashion"): it moves the fin's root
// leading edge along the leading edge to the tail's x.
inline constexpr std::size_t kHullTail = 22;

// A point of the side view (CALBALM), m.
struct SidePoint {
  double s = 0.0;  // station: distance aft of the nose along the hull axis, m
  double h = 0.0;  // height above the hull axis (= -z), m
};

// A point of the 3-D arrays of CALBLM2, m.
struct BodyPoint {
  double s = 0.0;  // station: distance aft of the nose along the hull axis, m
  double y = 0.0;  // lateral offset from the plane of symmetry, m (the arrays are symmetric)
  double z = 0.0;  // offset below the hull axis, m
};

// CALBALM's arrays (NB = 23, NF = 12, NLB = 2, NT = 3 points), in metres.
struct SideOutline {
  // XBAL/YBAL: the 23 points of the hull half-profile from the nose (0, 0) to the tail
  // (25 ft, 0.33 ft; a cone from the station of largest diameter aft), then the same points
  // reflected below the axis from the tail back to the nose: 46 points, a closed outline.
  std::vector<SidePoint> hull;
  // XFIN/YFIN: one polyline of 12 points: the upper fin (root leading edge at 17.22 ft,
  // tip at 25.93 ft, 4.25 ft above the axis, root trailing edge at 25 ft), the two side fins
  // seen edge on (a strip 0.03 ft either side of the axis, from 17.22 to 25.93 ft) and the
  // lower fin (trailing edge, tip, leading edge).
  std::vector<SidePoint> fins;
  // XLBAND/YLBAND: the load band, a line 2.33 ft below the axis from 0.88 to 15.97 ft.
  std::vector<SidePoint> load_band;
  // XTET/YTET: the bridle: front attachment (2.6 ft, on the load band), confluence point
  // (4.13 ft, 12.51 ft below the axis), rear attachment (13.94 ft).
  std::vector<SidePoint> bridle;
  SidePoint reference_point;  // XMC/YMC: the aerodynamic reference point R (15.42 ft, 0)
  SidePoint centre_of_mass;   // XCG/YCG: the c.m. about which the outline pitches
};

// CALBLM2's arrays (NB = 23, NF = 16, NLB = 23, NT = 6 points), in metres.
struct PlanOutline {
  // XBAL/YBAL/ZBAL: the hull half-profile as in CALBALM, in the plane z = 0, reflected
  // about y = 0: 46 points, the closed plan outline.
  std::vector<BodyPoint> hull;
  // XFIN/YFIN/ZFIN: four closed fins of 4 points each (root leading edge 17.22 ft, tip
  // 25.93 ft, root trailing edge 25 ft, root leading edge again): [0] upper (z < 0),
  // [1] side (y > 0), [2] lower (z > 0), [3] side (y < 0).
  std::array<std::vector<BodyPoint>, 4> fins;
  // XLBAND/YLBAND/ZLBAND: the outline of the load band on the underside, 2.33 ft below the
  // axis: 23 points from 0.89 ft to 16.06 ft on one side, reflected back on the other
  // (46 points, closed).
  std::vector<BodyPoint> load_band;
  // XTET/YTET/ZTET: the bridle as two V's of 3 points: [0] front attachments (2.64 ft,
  // 2.93 ft either side, on the load band) through the confluence point (4.13 ft, on the
  // plane of symmetry, 12.51 ft below the axis); [1] rear attachments (13.79 ft, 1.62 ft
  // either side) through the confluence point.
  std::array<std::vector<BodyPoint>, 2> bridle;
  BodyPoint reference_point;  // XMC/YMC: the aerodynamic reference point R (15.42 ft)
  BodyPoint centre_of_mass;   // XCG/YCG/ZCG: the c.m. (14.32 ft, 0, 0.29 ft below the axis)
};

// The outlines, built once from the listings' feet.
const SideOutline& calbalm_outline();
const PlanOutline& calblm2_outline();

}  // namespace kytoon::render
