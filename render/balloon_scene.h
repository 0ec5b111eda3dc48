// The 3-D scene of a tethered balloon, built as plain frame data (render/scene.h) without GL
// (STYLE.md item 11): the balloon's geometry in body axes, the helpers that pose it and the
// tether, winch, ground, wind arrow, body axes and trace in world (earth) coordinates, and
// the cameras that frame the whole motion.
//
// Frames (sim/frames.h, docs/frames.md; render does not depend on sim, poses come in as
// plain data): world = earth frame E, origin at the winch, x downwind, y = z x x, z DOWN
// (altitude = -z), m. Body frame B: origin at the c.m., x forward (to the nose), y starboard,
// z down. A pose is the c.m. position cm_E and the unit quaternion q_EB that rotates body
// components into earth components: p_E = cm_E + R(q_EB) p_B.
//
// The geometry is a BalloonDrawing (render/balloon_outline.h): the LRC balloon of the
// report's mode-plot programs as described below for the report's CBAR and S, else that
// drawing scaled to the length CBAR and the volume S^(3/2), or a scenario's hull table with
// the LRC's fins, load band and bridle scaled to it. The LRC drawing (the DATA statements of
// CALBALM and CALBLM2, metres, stations s aft of the nose):
//  - hull: the surface of revolution of the 23-point half-profile XBAL/YBAL (nose (0, 0) to
//    tail (25 ft, 0.33 ft)), closed at the tail by a flat disc of radius 0.33 ft;
//  - fins: FOUR, not three: both listings show a cruciform tail. CALBALM's side silhouette
//    has an upper fin, the two side fins seen edge on and a lower fin; CALBLM2 gives four
//    closed fins at 90 deg (upper, starboard, lower, port), each the triangle root leading
//    edge (17.22 ft, on the hull) - tip (25.93 ft, 4.25 ft from the axis) - root trailing
//    edge (25 ft, on the tail). A description with three fins disagrees with the DATA; the
//    DATA win. The plates are 0.06 ft thick: CALBALM draws the side fins edge on as a strip
//    0.03 ft either side of the axis;
//  - load band: CALBLM2's outline of the load band is where the plane 2.33 ft below the axis
//    meets the hull (checked: at the 13 of its 23 stations that are also XBAL stations,
//    y = sqrt(r(s)^2 - 2.33^2) reproduces it to 0.007 ft; between them the listing's smooth
//    hull and the straight-segment profile differ, by up to 0.33 ft at the nose end where
//    the curve turns round). Drawn as a strip kLoadBandWidth wide laid on the drawn
//    (straight-segment) hull along that closed curve;
//  - bridle: CALBLM2's four lines, from the attachments on the load band (2.64 ft, 2.93 ft
//    either side; 13.79 ft, 1.62 ft either side) to the confluence point.
// Placement: the drawing's reference point XMC (15.42 ft from the nose, on the axis) is put
// at the parameters' reference point R, i.e. at (-CGL, 0, -CGH) from the c.m.; the hull axis
// is then CGH above the c.m. The drawing's own c.m. (XCG) and confluence point do not move
// the drawing; where they disagree with the parameters is written to BalloonGeometry::notes.
// For the report's parameters (models::BalloonParameters{}):
//  - the drawing's c.m. (14.32 ft, 0.29 ft below the axis) lies 0.765 m aft of and 0.021 m
//    above the parameters' c.m.: the DATA have XMC - XCG = 1.10 ft where CGL = 1.10 m (the
//    metre value written as feet, see render/balloon_outline.h), and 0.088 m below R where
//    CGH = 0.109 m;
//  - the drawing's confluence point (4.13 ft, 12.51 ft below the axis) is 3.441 m ahead of
//    and 3.813 m below R, against TLR = 3.44 m and TTR = 3.82 m: 1 mm and 7 mm (0.004 and
//    0.023 ft), so they agree as balloon_outline.h says, to a few of the listings' 0.01 ft
//    print steps. The bridle lines end at the parameters' point, where the simulated tether
//    attaches;
//  - hull length 25 ft = 7.620 m against CBAR = 7.64 m; the hull's volume 18.95 m^3 against
//    S^(3/2) = 18.68 m^3 (1.4 %); its centroid 2.09 m ahead of R against BLR = 2.15 m.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/balloon_parameters.h"
#include "render/balloon_outline.h"
#include "render/scene.h"

namespace kytoon::render {

// Drawn sizes that the DATA do not give.
inline constexpr int kHullSegments = 64;          // segments around the hull (a multiple of 4)
inline constexpr double kHullMaxRingSpacing = 0.15;  // longest step between hull rings, m
inline constexpr double kLoadBandWidth = 0.10;    // width of the load band strip, m
inline constexpr double kFinRootSink = 0.02;      // fin roots sunk into the hull (no gap), m
inline constexpr double kLoadBandOffset = 0.004;  // load band strip above the true hull, m
inline constexpr int kTubeSegments = 12;          // segments around the tether tube
inline constexpr double kDefaultTetherMinVisible = 0.06;  // least drawn tether diameter, m

// Points of the parameter set in body axes from the c.m., m. These mirror
// sim::BalloonBody::from() (sim/balloon_body.cc): the c.m. lies CGL forward of and CGH below
// the reference point R, the confluence point TLR forward of and TTR below R.
Eigen::Vector3d body_reference_point(const models::BalloonParameters& p);
Eigen::Vector3d body_confluence_point(const models::BalloonParameters& p);

// The balloon's shape in body axes about the c.m., built once from a parameter set.
struct BalloonGeometry {
  Mesh hull;       // closed surface of revolution, smooth normals, kHullSegments around
  Mesh fins;       // four closed thin plates, flat normals
  Mesh load_band;  // one-sided strip lying kLoadBandOffset outside the hull
  std::vector<Polyline> bridle;  // four lines, attachment -> confluence point

  Eigen::Vector3d reference_point_B = Eigen::Vector3d::Zero();  // R from the parameters, m
  Eigen::Vector3d confluence_B = Eigen::Vector3d::Zero();   // TLR/TTR from the parameters, m
  Eigen::Vector3d nose_B = Eigen::Vector3d::Zero();         // hull nose on the axis, m
  Eigen::Vector3d tail_B = Eigen::Vector3d::Zero();         // hull tail on the axis, m
  Eigen::Vector3d drawing_cm_B = Eigen::Vector3d::Zero();   // the DATA's XCG/ZCG, m
  Eigen::Vector3d drawing_confluence_B = Eigen::Vector3d::Zero();  // the DATA's XTET/ZTET, m
  double hull_length_m = 0.0;     // nose to tail along the axis (the drawing's 25 ft), m
  double max_diameter_m = 0.0;    // twice the profile's largest radius (4.18 ft), m
  double hull_volume_m3 = 0.0;    // volume of the profile's surface of revolution, m^3
  // Where the drawing and the parameter set disagree, one finding a line, with numbers.
  std::vector<std::string> notes;

  HullSource source = HullSource::reference;  // which hull (render/balloon_outline.h)
  std::string description;  // the drawing's one line (empty for the reference drawing)

  // The drawing of balloon_drawing(p): the LRC drawing, scaled to CBAR and S unless they
  // are the report's.
  static BalloonGeometry from(const models::BalloonParameters& p);
  // The given drawing (a hull table's, balloon_drawing(p, table)) placed for p.
  static BalloonGeometry from(const models::BalloonParameters& p, const BalloonDrawing& drawing);

  std::array<const Mesh*, 3> meshes() const { return {&hull, &fins, &load_band}; }
};

// ---------------------------------------------------------------------------------------
// Bounds: an axis-aligned box in world coordinates; empty until extended.

struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(lo.array() <= hi.array()).all(); }
  void extend(const Eigen::Vector3d& p, double pad = 0.0);  // a point grown by pad (m)
  void extend(const Bounds& other);
  void extend(std::span<const Eigen::Vector3d> points, double pad = 0.0);
  Eigen::Vector3d centre() const { return 0.5 * (lo + hi); }
  Eigen::Vector3d size() const { return hi - lo; }
  std::array<Eigen::Vector3d, 8> corners() const;
};

// Extends b by every vertex of the balloon's meshes and bridle posed at (cm_E, q_EB).
void extend_by_balloon(Bounds& b, const BalloonGeometry& g, const Eigen::Vector3d& cm_E,
                       const Eigen::Quaterniond& q_EB);

// ---------------------------------------------------------------------------------------
// Frame building: each helper appends meshes and lines in world coordinates.

// The balloon posed at (cm_E, q_EB): hull, fins, load band, bridle. alpha < 1 draws it
// translucent; a tint mixes every part's colour half and half with the tint (ghosts,
// comparison runs). q_EB is normalised; a zero or non-finite quaternion throws
// std::invalid_argument.
void add_balloon(Frame3d& frame, const BalloonGeometry& g, const Eigen::Vector3d& cm_E,
                 const Eigen::Quaterniond& q_EB, float alpha = 1.0f,
                 std::optional<Rgb> tint = {});

// The tether as a tube through nodes_E (winch first or last, either), smooth normals, open
// ends. The drawn radius is max(diameter_m, min_visible_m) / 2: the real 14 mm cable is
// below a pixel at the distances that frame the whole motion. Coincident consecutive nodes
// are skipped; fewer than two distinct nodes draw nothing. Non-finite nodes or sizes throw
// std::invalid_argument. Scale: framing a 61 m tether's whole motion at 720 px puts the eye
// about 90 m away, where a pixel is about 8 cm; pass 0.15-0.2 m there for a visible line.
void add_tether(Frame3d& frame, const std::vector<Eigen::Vector3d>& nodes_E, double diameter_m,
                double min_visible_m = kDefaultTetherMinVisible);

// The winch: a base box standing on the ground at winch_E with a drum across (axis along y),
// size_m long in x.
void add_winch(Frame3d& frame, const Eigen::Vector3d& winch_E = Eigen::Vector3d::Zero(),
               double size_m = 1.0);

// The ground: the plane z = 0 as one quad kGroundHalfSize (1000 km) either way of the winch,
// so that in every camera it reaches the horizon (its edge lies under a tenth of a pixel
// below the true horizon at 720 px for an eye up to 100 m high), and grid lines every
// spacing_m at multiples of spacing_m (drawn 2 cm above the plane so the depth test keeps
// them) over the x-y extent of motion_bounds and the winch (origin) grown by margin_m and
// rounded out to the spacing, continued beyond it with their alpha fading linearly to zero
// over max(kGridFadeMin, kGridFadeScale x the area's larger side) from the area's edge, so
// that no edge of the grid shows either. The lines through the origin (the x and y axes) are
// drawn darker.
inline constexpr double kGroundHalfSize = 1.0e6;  // m
inline constexpr double kGridFadeMin = 150.0;     // m
inline constexpr double kGridFadeScale = 2.0;
inline constexpr Rgb kGroundColour{0.80f, 0.85f, 0.76f};
void add_ground_grid(Frame3d& frame, const Bounds& motion_bounds, double spacing_m = 10.0,
                     double margin_m = 15.0);

// An arrow along +x (the wind) at the altitude and y of cm_E, its tip clearance_m upwind of
// the c.m. (the nose is 3.6 m ahead of the c.m. for the report's balloon), length_m long.
// In the front view it stands between the camera and the balloon: leave it out there.
void add_wind_arrow(Frame3d& frame, const Eigen::Vector3d& cm_E, double length_m = 5.0,
                    double clearance_m = 6.0);

// Body axes at the c.m.: x (forward) red, y (starboard) green, z (down) blue, length_m long.
void add_body_axes(Frame3d& frame, const Eigen::Vector3d& cm_E, const Eigen::Quaterniond& q_EB,
                   double length_m = 2.0);

// A polyline through past c.m. positions (oldest first); fewer than two draw nothing.
void add_trace(Frame3d& frame, const std::vector<Eigen::Vector3d>& cm_history_E,
               Rgb colour = {0.15f, 0.35f, 0.75f}, float width_px = 2.0f);

// ---------------------------------------------------------------------------------------
// Cameras. Each frames the box it is given (normally the bounds of the balloon's own motion,
// for a close-up, or of everything that moves, for the whole system) so that every corner
// projects inside the image with kFrameMargin of its width and height to spare on each
// side, at the least distance that does so along the camera's direction (fov_y of
// render::Camera, 35 deg). Up on the image is altitude except for plan.
//
// Which way the pictures look (docs/frames.md): as the report's mode plots (CALBALM,
// CALBLM2; render/mode_shape.h), the balloon's nose points to the RIGHT of the image with
// the wind coming from the right.
//  - side: from the -y side looking along +y, level: the balloon's starboard side (body y at
//    zero yaw is -y_E) toward the camera, the nose to the right, the wind (+x) blowing right
//    to left, the winch to the right of the balloon, altitude up: CALBALM's side view. Target
//    the box centre.
//  - front: from upwind looking downwind along +x, level: +y to the right, the balloon's
//    nose toward the camera (its starboard side on the left of the image).
//  - plan: from ABOVE looking down (+z), up on the image = +y, so the nose (upwind, -x) points
//    right and the wind blows right to left, as in the side view; the balloon's starboard
//    side (-y) is DOWN on the image. CALBLM2's lateral view, nose right and starboard up, is
//    drawn from BELOW: the plan is that view seen from the other side of the page (a yaw
//    that turns the nose up there turns it down here).
//  - chase: behind (downwind of) and above the c.m., kChaseElevationDeg up and
//    kChaseAzimuthDeg round toward -y (the side camera's side, so the nose points right of
//    the image centre), looking at the c.m.; the distance is the least that keeps the whole
//    box in view with the c.m. on the image centre, so it changes smoothly as the c.m. moves.
//  - orbit: circling the box centre at kOrbitElevationDeg and orbit_deg_per_s degrees per
//    second (orbit_azimuth_deg), starting at t = 0 where side looks from (-y) and, for a
//    positive speed, turning toward downwind (behind the balloon); the distance is the same
//    for every t (the worst of kOrbitSamples azimuths and the current one).
// Every camera's far plane lies beyond the ground's edge (kGroundHalfSize).
enum class CameraKind { side, front, plan, chase, orbit };

inline constexpr double kFrameMargin = 0.06;      // free share of the image on each side
inline constexpr double kChaseElevationDeg = 25.0;
inline constexpr double kChaseAzimuthDeg = 30.0;
inline constexpr double kOrbitElevationDeg = 20.0;
inline constexpr double kDefaultOrbitDegPerS = 10.0;  // 36 s a revolution
inline constexpr int kOrbitSamples = 72;

// The orbit camera's azimuth at t (s) for orbit_deg_per_s: orbit_deg_per_s * t degrees from
// the side camera's direction, whatever the movie's length. Non-finite inputs throw
// std::invalid_argument.
double orbit_azimuth_deg(double t, double orbit_deg_per_s);

// t (s) and orbit_deg_per_s (any finite value; 0 keeps the orbit camera where side is, a
// negative one turns it the other way) are used by orbit, cm_E (world, m) by chase. An empty
// box, a non-positive image size or non-finite inputs throw std::invalid_argument.
Camera frame_camera(CameraKind kind, const Bounds& motion_bounds, int width, int height,
                    double t, double orbit_deg_per_s, const Eigen::Vector3d& cm_E);

// The inset that shows the whole system beside a close-up: a rectangle kInsetWidth of the
// image's width (and at most kInsetWidth of its height), kInsetAspect wide to high, in the
// bottom-right corner kInsetMargin of the height from the edges; and the camera it uses for a
// close-up of `main`: front and plan keep their own view, the others (side, chase, orbit)
// show the side view, where the tether's shape reads best.
inline constexpr double kInsetWidth = 0.28;
inline constexpr double kInsetAspect = 4.0 / 3.0;
inline constexpr double kInsetMargin = 0.02;
Viewport inset_viewport(int width, int height);
CameraKind inset_camera_kind(CameraKind main);

// Camera names: "side", "front", "plan", "chase", "orbit" (case-insensitive on parsing).
std::optional<CameraKind> parse_camera(std::string_view name);
std::span<const std::string_view> camera_names();
std::string_view camera_name(CameraKind kind);

}  // namespace kytoon::render
