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
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "models/balloon_parameters.h"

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

// ---------------------------------------------------------------------------------------
// The balloon that a movie and a mode plot draw: the LRC drawing as the listings give it,
// the LRC drawing scaled to a parameter set, or a hull of the user's around the LRC's fins,
// load band and bridle.

// One station of a hull's half-profile, m.
struct HullStation {
  double s = 0.0;  // distance aft of the nose along the axis, m
  double r = 0.0;  // radius, m
};

// The first and the last station where the piecewise linear profile `prof` reaches radius h
// (nullopt if it never does), the tail's station for a tail wider than h.
std::optional<std::pair<double, double>> stations_at(std::span<const HullStation> prof, double h);

inline constexpr std::size_t kMinHullStations = 4;  // fewest stations of a hull table

// What is wrong with a hull table (stations from the nose, radii), or nullopt if nothing:
// at least kMinHullStations stations, finite, the first at s = 0 with r = 0 (the nose
// closed on the axis), stations strictly increasing, radii >= 0 with one > 0. `index` is
// set to the 0-based station at fault (nullopt for the table as a whole).
std::optional<std::string> hull_table_problem(std::span<const HullStation> table,
                                              std::optional<std::size_t>* index = nullptr);

enum class HullSource {
  reference,  // the listings' DATA as they are (the report's CBAR and S)
  scaled,     // the DATA scaled: length CBAR, volume S^(3/2)
  table,      // the scenario's hull table; fins, load band and bridle scaled to it
};

struct BalloonDrawing {
  HullSource source = HullSource::reference;
  std::vector<HullStation> profile;  // the hull's half-profile, nose (0, 0) to tail, m
  SideOutline side;                  // CALBALM's view of this balloon
  PlanOutline plan;                  // CALBLM2's view of this balloon
  std::size_t tail = kHullTail;      // index of the tail point in side.hull and plan.hull
  double axial = 1.0;                // stations: this balloon / the LRC drawing
  double radial = 1.0;               // radii and depths: this balloon / the LRC drawing
  double length_m = 0.0;             // nose to tail, m
  double max_radius_m = 0.0;         // largest radius of the profile, m
  double volume_m3 = 0.0;            // of the profile's surface of revolution, m^3
  double centroid_s = 0.0;           // station of that volume's centroid, m
  // One line saying which hull is drawn and how (empty for the reference drawing), e.g.
  // "hull: the LRC drawing scaled to length 15 m and volume 140.3 m^3 (x1.97 axially,
  // x1.40 radially)".
  std::string description;
};

// The listings' drawing, unscaled.
const BalloonDrawing& reference_drawing();

// The drawing of the balloon of `p`:
//  - without a table: the reference drawing if p has the report's CBAR and S; else the DATA
//    scaled axially to the hull length CBAR and radially so that the hull's volume is
//    S^(3/2) (S is volume^(2/3)). Fins, load band and bridle scale with the hull; the
//    reference point XMC, at its scaled station, stays on the axis; the c.m. and the
//    bridle's confluence point are the parameters' (CGL, CGH and TLR, TTR from R);
//  - with a table (checked as hull_table_problem says): that hull; the LRC's fins, load band
//    and bridle scaled axially by the table's length over 7.62 m and radially by its largest
//    radius over 1.27 m, the fins' roots and the load band put on the table's hull; R at
//    the station BLR aft of the hull's centroid (the parameters' centre of buoyancy), or at
//    `reference_station` when given; c.m. and confluence point the parameters'.
// Throws std::invalid_argument for a bad table or non-finite CBAR, S, BLR, CGL, CGH, TLR, TTR.
BalloonDrawing balloon_drawing(const models::BalloonParameters& p,
                               std::span<const HullStation> table = {},
                               std::optional<double> reference_station = std::nullopt);

// Volume (m^3) and centroid station (m) of the surface of revolution of a straight-segment
// half-profile (a sum of frustums).
std::pair<double, double> profile_volume_and_centroid(std::span<const HullStation> profile);

}  // namespace kytoon::render
