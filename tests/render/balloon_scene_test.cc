// Tests the 3-D balloon scene (render/balloon_scene): the LRC balloon's meshes against the CALBALM/CALBLM2 DATA (length, diameter, volume, closed outward hull, four fins), its placement against sim::BalloonBody, the world transform, tether/winch/ground/arrow/axes/trace helpers, the cameras' framing and parse_camera.
#include "render/balloon_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/balloon_parameters.h"
#include "render/balloon_outline.h"
#include "render/mode_shape.h"
#include "render/scene.h"
#include "sim/balloon_body.h"
#include "sim/frames.h"

namespace kytoon::render {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kFt = 0.3048;
constexpr double kPi = std::numbers::pi;

// Tolerances.
// Body-axis points computed in double by the same few additions as sim: far above their
// rounding (1e-15 relative on lengths of a few metres).
constexpr double kExact = 1e-12;
// Mesh positions and normals are stored as float (6e-8 relative): on lengths up to 10 m
// (body) that is 6e-7 m; 1e-5 leaves room for one transform.
constexpr double kFloatBody = 1e-5;
// World positions up to ~100 m in float: 6e-6 m rounding; 5e-5 m leaves room.
constexpr double kFloatWorld = 5e-5;
// Unit normals in float, normalised in double then rounded: |n| - 1 is a few 1e-8.
constexpr double kUnit = 1e-6;
// Projected pixels: float eye/target rounding (1e-5 m at 100 m) moves a point by 1e-4 px.
constexpr double kPixel = 0.05;

const BalloonGeometry& geometry() {
  static const BalloonGeometry g = BalloonGeometry::from(models::BalloonParameters{});
  return g;
}

Vec3 d(const Vec3f& v) { return v.cast<double>(); }

void expect_well_formed(const Mesh& m, const std::string& what, bool flat) {
  ASSERT_FALSE(m.positions.empty()) << what;
  ASSERT_EQ(m.normals.size(), m.positions.size()) << what;
  ASSERT_EQ(m.indices.size() % 3, 0u) << what;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    ASSERT_TRUE(m.positions[i].allFinite()) << what << " vertex " << i;
    ASSERT_TRUE(m.normals[i].allFinite()) << what << " normal " << i;
    ASSERT_NEAR(m.normals[i].cast<double>().norm(), 1.0, kUnit) << what << " normal " << i;
  }
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    ASSERT_LT(a, m.positions.size()) << what;
    ASSERT_LT(b, m.positions.size()) << what;
    ASSERT_LT(c, m.positions.size()) << what;
    const Vec3 g = (d(m.positions[b]) - d(m.positions[a])).cross(d(m.positions[c]) - d(m.positions[a]));
    ASSERT_GT(g.norm(), 0.0) << what << ": degenerate triangle " << t / 3;
    // Counter-clockwise seen from outside: the winding's normal agrees with every vertex
    // normal; flat faces agree to float rounding.
    for (std::uint32_t v : {a, b, c}) {
      const double cosine = g.normalized().dot(d(m.normals[v]));
      if (flat)
        ASSERT_GT(cosine, 1.0 - 1e-5) << what << ": triangle " << t / 3;
      else
        ASSERT_GT(cosine, 0.0) << what << ": triangle " << t / 3 << " is inside out";
    }
  }
}

// Welds vertices at equal positions and checks that every directed edge has exactly one
// reverse partner: a closed, consistently oriented surface.
void expect_closed(const Mesh& m, const std::string& what) {
  std::map<std::array<float, 3>, std::uint32_t> weld;
  std::vector<std::uint32_t> id(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const std::array<float, 3> key{m.positions[i].x(), m.positions[i].y(), m.positions[i].z()};
    id[i] = weld.emplace(key, static_cast<std::uint32_t>(weld.size())).first->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = id[m.indices[t + e]], b = id[m.indices[t + (e + 1) % 3]];
      ++edges[{a, b}];
    }
  for (const auto& [edge, count] : edges) {
    ASSERT_EQ(count, 1) << what << ": edge used " << count << " times in one direction";
    ASSERT_EQ(edges.count({edge.second, edge.first}), 1u) << what << ": open edge";
  }
}

// Volume enclosed by a closed outward mesh (divergence theorem).
double enclosed_volume(const Mesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3)
    v += d(m.positions[m.indices[t]]).dot(
             d(m.positions[m.indices[t + 1]]).cross(d(m.positions[m.indices[t + 2]]))) / 6.0;
  return v;
}

Bounds mesh_bounds(const Mesh& m) {
  Bounds b;
  for (const Vec3f& p : m.positions) b.extend(d(p));
  return b;
}

// The report's balloon standing in a wind: c.m. 48 m up and 35 m downwind, pitched 6 deg.
struct Pose {
  Vec3 cm;
  Eigen::Quaterniond q;
};

std::vector<Vec3> straight_tether(const Vec3& confluence_E, int n) {
  std::vector<Vec3> nodes;
  for (int i = 0; i <= n; ++i) nodes.push_back(confluence_E * (static_cast<double>(i) / n));
  return nodes;
}

// A motion: the balloon swinging over a few metres and yawing, with its tether.
Bounds swinging_motion() {
  const BalloonGeometry& g = geometry();
  Bounds b;
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * kPi * k / 16;
    const Pose p{Vec3(35.0 + 3.0 * std::cos(a), 4.0 * std::sin(a), -48.0 + 1.5 * std::sin(2 * a)),
                 sim::balloon_attitude_for(0.1 + 0.05 * std::sin(a), 0.03 * std::cos(a),
                                           0.2 * std::sin(a))};
    extend_by_balloon(b, g, p.cm, p.q);
    const Vec3 conf = p.cm + p.q * g.confluence_B;
    const auto nodes = straight_tether(conf, 20);
    b.extend(nodes, 0.03);
  }
  return b;
}

// ---------------------------------------------------------------------------------------
// Geometry.

TEST(BalloonGeometry, HullLengthAndDiameterAreTheDrawings) {
  const BalloonGeometry& g = geometry();
  // The drawing: XBAL from 0 to 25 ft, YBAL up to 4.18 ft (at 5.33 ft).
  EXPECT_NEAR(g.hull_length_m, 25.0 * kFt, kExact);
  EXPECT_NEAR(g.max_diameter_m, 2.0 * 4.18 * kFt, kExact);
  const Bounds b = mesh_bounds(g.hull);
  EXPECT_NEAR(b.size().x(), 25.0 * kFt, kFloatBody);
  EXPECT_NEAR(b.hi.x(), g.nose_B.x(), kFloatBody);
  EXPECT_NEAR(b.lo.x(), g.tail_B.x(), kFloatBody);
  // Widest in y (a ring vertex lies at phi = 0 on every ring) and in z about the axis.
  EXPECT_NEAR(b.size().y(), 2.0 * 4.18 * kFt, kFloatBody);
  double r_max = 0.0;
  for (const Vec3f& p : g.hull.positions)
    r_max = std::max(r_max, std::hypot(p.y() - g.nose_B.y(), p.z() - g.nose_B.z()));
  EXPECT_NEAR(2.0 * r_max, 2.0 * 4.18 * kFt, kFloatBody);
  // At least 48 segments around: the ring at 5.33 ft has kHullSegments vertices.
  EXPECT_GE(kHullSegments, 48);
  const double x_max_station = g.nose_B.x() - 5.33 * kFt;
  int on_ring = 0;
  for (const Vec3f& p : g.hull.positions)
    if (std::abs(p.x() - x_max_station) < kFloatBody) ++on_ring;
  EXPECT_EQ(on_ring, kHullSegments);
}

TEST(BalloonGeometry, EveryMeshIsWellFormed) {
  const BalloonGeometry& g = geometry();
  expect_well_formed(g.hull, "hull", false);
  expect_well_formed(g.fins, "fins", true);
  expect_well_formed(g.load_band, "load band", false);
  ASSERT_EQ(g.bridle.size(), 4u);
  for (const Polyline& l : g.bridle) {
    ASSERT_EQ(l.points.size(), 2u);
    for (const Vec3f& p : l.points) EXPECT_TRUE(p.allFinite());
  }
}

TEST(BalloonGeometry, HullIsClosedAndHoldsTheProfilesVolume) {
  const BalloonGeometry& g = geometry();
  expect_closed(g.hull, "hull");
  // The profile's surface of revolution as a sum of frustums, from the DATA directly.
  const auto& hull = calbalm_outline().hull;
  double v = 0.0;
  for (std::size_t i = 0; i < kHullTail; ++i) {
    const double h = hull[i + 1].s - hull[i].s, a = hull[i].h, b = hull[i + 1].h;
    v += kPi * h / 3.0 * (a * a + a * b + b * b);
  }
  EXPECT_NEAR(g.hull_volume_m3, v, 1e-12 * v);  // same sum
  // Every ring is a regular kHullSegments-gon inscribed in the circle and the quads between
  // rings are planar, so the mesh holds exactly (N / 2 pi) sin(2 pi / N) of the volume; the
  // float positions (6e-8 relative) leave 1e-6 relative.
  const double n = kHullSegments;
  const double inscribed = n / (2.0 * kPi) * std::sin(2.0 * kPi / n);
  EXPECT_NEAR(enclosed_volume(g.hull), inscribed * v, 1e-6 * v);
}

TEST(BalloonGeometry, FourFinsAsTheDataShow) {
  const BalloonGeometry& g = geometry();
  expect_closed(g.fins, "fins");
  // Four plates of 2 faces + 3 edge quads: 8 triangles each.
  EXPECT_EQ(g.fins.indices.size() / 3, 4u * 8u);
  // Tips at 25.93 ft, 4.25 ft from the axis, above, below and to both sides.
  const double tip_x = g.nose_B.x() - 25.93 * kFt, tip_r = 4.25 * kFt;
  const Vec3 axis = g.nose_B;
  const std::array<Vec3, 4> dirs{-Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitY()};
  const double h = 0.03 * kFt;  // CALBALM's half thickness of the side fins seen edge on
  for (const Vec3& dir : dirs) {
    double best = 0.0;
    for (const Vec3f& p : g.fins.positions) best = std::max(best, (d(p) - axis).dot(dir));
    EXPECT_NEAR(best, tip_r, kFloatBody) << dir.transpose();
  }
  const Bounds b = mesh_bounds(g.fins);
  EXPECT_NEAR(b.lo.x(), tip_x, kFloatBody);
  // The plates are 0.06 ft thick: the upper and lower fins span 2 h in y at the tip.
  double y_at_tip = 0.0;
  for (const Vec3f& p : g.fins.positions)
    if (std::abs(p.z() - (axis.z() - tip_r)) < kFloatBody) y_at_tip = std::max(y_at_tip, double(p.y()));
  EXPECT_NEAR(y_at_tip, h, kFloatBody);
}

TEST(BalloonGeometry, LoadBandLiesOnTheHullAndCarriesTheBridle) {
  const BalloonGeometry& g = geometry();
  const double depth = calblm2_outline().load_band.front().z;  // 2.33 ft below the axis
  // Every vertex of the strip is laid kLoadBandOffset outside the hull (to float storage),
  // within the strip's half width of the plane 2.33 ft below the axis.
  const auto& hull = calbalm_outline().hull;
  auto radius = [&](double s) {
    std::size_t k = 0;
    while (k + 1 < kHullTail && s > hull[k + 1].s) ++k;
    return hull[k].h + (hull[k + 1].h - hull[k].h) * (s - hull[k].s) / (hull[k + 1].s - hull[k].s);
  };
  for (const Vec3f& p : g.load_band.positions) {
    const double s = g.nose_B.x() - p.x();
    const double r = std::hypot(p.y() - g.nose_B.y(), p.z() - g.nose_B.z());
    EXPECT_NEAR(r - radius(s), kLoadBandOffset, kFloatBody) << "station " << s;
    EXPECT_NEAR(p.z() - g.nose_B.z(), depth, 0.5 * kLoadBandWidth + kLoadBandOffset);
  }
  // The bridle's attachments lie on the band's centre line (the strip's mid points): within
  // half the band's width (the DATA's 0.01 ft print steps put them 5 mm off the curve).
  std::vector<Vec3> centre;
  for (std::size_t i = 0; i < g.load_band.positions.size(); i += 2)
    centre.push_back(0.5 * (d(g.load_band.positions[i]) + d(g.load_band.positions[i + 1])));
  for (const Polyline& l : g.bridle) {
    const Vec3 a = d(l.points.front());
    double best = 1e9;
    for (std::size_t i = 0; i < centre.size(); ++i) {
      const Vec3 p = centre[i], q = centre[(i + 1) % centre.size()];
      const double u = std::clamp((a - p).dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p + u * (q - p) - a).norm());
    }
    EXPECT_LT(best, 0.5 * kLoadBandWidth) << a.transpose();
  }
}

// ---------------------------------------------------------------------------------------
// Placement.

TEST(BalloonPlacement, ReferenceAndConfluenceMatchSimBody) {
  models::BalloonParameters changed;
  changed.CGL = 0.4;
  changed.CGH = -0.25;
  changed.TLR = 2.9;
  changed.TTR = 4.4;
  for (const models::BalloonParameters& p : {models::BalloonParameters{}, changed}) {
    const sim::BalloonBody body = sim::BalloonBody::from(p);
    const BalloonGeometry g = BalloonGeometry::from(p);
    EXPECT_NEAR((g.reference_point_B - body.reference_point).norm(), 0.0, kExact);
    EXPECT_NEAR((g.confluence_B - body.confluence).norm(), 0.0, kExact);
    EXPECT_NEAR((body_reference_point(p) - body.reference_point).norm(), 0.0, kExact);
    EXPECT_NEAR((body_confluence_point(p) - body.confluence).norm(), 0.0, kExact);
    // The drawing's R (XMC, on the axis) is at the parameters' R: the axis passes through
    // it and the nose is XMC ahead of it.
    EXPECT_NEAR(g.nose_B.y(), g.reference_point_B.y(), kExact);
    EXPECT_NEAR(g.nose_B.z(), g.reference_point_B.z(), kExact);
    EXPECT_NEAR(g.nose_B.x() - g.reference_point_B.x(), 15.42 * kFt, kExact);
    // The bridle lines end at the parameters' confluence point.
    for (const Polyline& l : g.bridle)
      EXPECT_NEAR((d(l.points.back()) - g.confluence_B).norm(), 0.0, kFloatBody);
  }
}

TEST(BalloonPlacement, DisagreementsWithTheDrawingAreQuantified) {
  const models::BalloonParameters p;
  const BalloonGeometry& g = geometry();
  // The drawing's c.m. (XCG = 14.32 ft, 0.29 ft below the axis) in body axes: 1.10 ft ahead
  // of R where CGL = 1.10 m: 0.765 m aft of and 0.021 m above the parameters' c.m.
  EXPECT_NEAR(g.drawing_cm_B.x(), -p.CGL + (15.42 - 14.32) * kFt, kExact);
  EXPECT_NEAR(g.drawing_cm_B.z(), -p.CGH + 0.29 * kFt, kExact);
  EXPECT_NEAR(g.drawing_cm_B.x(), -0.76472, kExact);
  EXPECT_NEAR(g.drawing_cm_B.z(), -0.020608, kExact);
  // The drawing's confluence point agrees with TLR/TTR as balloon_outline.h says: 7 mm,
  // below a pixel at every framing of the whole motion (about 9 cm per pixel at 720 px).
  const Vec3 off = g.drawing_confluence_B - g.confluence_B;
  EXPECT_NEAR(off.x(), (15.42 - 4.13) * kFt - p.TLR, kExact);
  EXPECT_NEAR(off.z(), 12.51 * kFt - p.TTR, kExact);
  EXPECT_LT(off.norm(), 0.01);
  // The notes say so, with their numbers.
  auto noted = [&](const std::string& word) {
    return std::any_of(g.notes.begin(), g.notes.end(),
                       [&](const std::string& n) { return n.find(word) != std::string::npos; });
  };
  EXPECT_TRUE(noted("0.765 m aft")) << "c.m. disagreement";
  EXPECT_TRUE(noted("0.021 m above"));
  EXPECT_TRUE(noted("0.0071 m apart")) << "confluence disagreement";
  EXPECT_TRUE(noted("CBAR"));
  EXPECT_TRUE(noted("four"));
}

// ---------------------------------------------------------------------------------------
// World transform.

TEST(AddBalloon, YawOf90DegreesTurnsBodyXIntoEarthY) {
  const BalloonGeometry& g = geometry();
  const Vec3 cm(30.0, 5.0, -40.0);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  Frame3d f;
  add_balloon(f, g, cm, q);
  ASSERT_EQ(f.meshes.size(), 3u);
  ASSERT_EQ(f.lines.size(), 4u);
  const auto parts = g.meshes();
  for (std::size_t k = 0; k < 3; ++k) {
    const Mesh& body = *parts[k];
    const Mesh& world = f.meshes[k];
    ASSERT_EQ(world.positions.size(), body.positions.size());
    EXPECT_EQ(world.indices, body.indices);
    for (std::size_t i = 0; i < body.positions.size(); ++i) {
      const Vec3 p = d(body.positions[i]), n = d(body.normals[i]);
      // (x, y, z) -> (-y, x, z): forward becomes +y, starboard becomes -x.
      EXPECT_NEAR((d(world.positions[i]) - (cm + Vec3(-p.y(), p.x(), p.z()))).norm(), 0.0, kFloatWorld);
      EXPECT_NEAR((d(world.normals[i]) - Vec3(-n.y(), n.x(), n.z())).norm(), 0.0, kFloatBody);
    }
  }
  EXPECT_NEAR((d(f.lines[0].points.back()) - (cm + q * g.confluence_B)).norm(), 0.0, kFloatWorld);
}

TEST(AddBalloon, FacingTheWindAndPitchedUp) {
  const BalloonGeometry& g = geometry();
  const Vec3 cm(35.0, 0.0, -48.0);
  // Facing the wind (sim/frames.h): the nose points upwind (-x), the fins downwind.
  Bounds level;
  extend_by_balloon(level, g, cm, sim::balloon_attitude_for(0.0));
  EXPECT_NEAR(level.lo.x(), cm.x() - g.nose_B.x(), kFloatWorld);
  EXPECT_NEAR(level.hi.x(), cm.x() + (25.93 * kFt - g.nose_B.x()), kFloatWorld);  // fin tips
  EXPECT_NEAR(level.hi.z(), cm.z() + g.confluence_B.z(), kFloatWorld);  // the confluence is lowest
  // Pitched 90 deg nose up: the nose is 3.6 m above the c.m., the axis CGH downwind of it.
  Frame3d f;
  add_balloon(f, g, cm, sim::balloon_attitude_for(kPi / 2));
  const Bounds hull = mesh_bounds(f.meshes[0]);
  EXPECT_NEAR(hull.lo.z(), cm.z() - g.nose_B.x(), kFloatWorld);
  EXPECT_NEAR(hull.hi.z(), cm.z() - g.tail_B.x(), kFloatWorld);
  EXPECT_NEAR(hull.centre().x(), cm.x() + models::BalloonParameters{}.CGH, kFloatWorld);
}

TEST(AddBalloon, AlphaAndTint) {
  const BalloonGeometry& g = geometry();
  Frame3d f;
  add_balloon(f, g, Vec3::Zero(), Eigen::Quaterniond::Identity(), 0.4f, Rgb{1.0f, 0.0f, 0.0f});
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(f.meshes[k].alpha, 0.4f);
    EXPECT_FLOAT_EQ(f.meshes[k].colour.r, 0.5f * (g.meshes()[k]->colour.r + 1.0f));
    EXPECT_FLOAT_EQ(f.meshes[k].colour.g, 0.5f * g.meshes()[k]->colour.g);
  }
  for (const Polyline& l : f.lines) EXPECT_FLOAT_EQ(l.alpha, 0.4f);
  // A quaternion that is not unit is normalised; a zero one is refused.
  Frame3d scaled, unit;
  add_balloon(scaled, g, Vec3::Zero(), Eigen::Quaterniond(2.0, 0.0, 0.0, 2.0));
  add_balloon(unit, g, Vec3::Zero(), Eigen::Quaterniond(2.0, 0.0, 0.0, 2.0).normalized());
  for (std::size_t i = 0; i < unit.meshes[0].positions.size(); ++i)
    EXPECT_NEAR((d(scaled.meshes[0].positions[i]) - d(unit.meshes[0].positions[i])).norm(), 0.0,
                kFloatBody);
  EXPECT_THROW(add_balloon(f, g, Vec3::Zero(), Eigen::Quaterniond(0, 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(add_balloon(f, g, Vec3(NAN, 0, 0), Eigen::Quaterniond::Identity()), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Tether, winch, ground, arrow, axes, trace.

TEST(AddTether, TubeOfTheVisibleRadiusThroughTheNodes) {
  const std::vector<Vec3> nodes{{0, 0, 0}, {10, 0, -10}, {18, 2, -22}, {22, 2, -34}, {22, 2, -34}};
  for (const auto& [diameter, min_visible, radius] :
       {std::tuple{0.0141, 0.06, 0.03}, std::tuple{0.2, 0.06, 0.1}}) {
    Frame3d f;
    add_tether(f, nodes, diameter, min_visible);
    ASSERT_EQ(f.meshes.size(), 1u);
    const Mesh& m = f.meshes[0];
    expect_well_formed(m, "tether", false);
    // The coincident last node is skipped: 4 rings, 3 spans of 2 triangles a segment.
    ASSERT_EQ(m.positions.size(), 4u * kTubeSegments);
    EXPECT_EQ(m.indices.size() / 3, 3u * 2u * kTubeSegments);
    for (std::size_t i = 0; i < 4; ++i)
      for (int k = 0; k < kTubeSegments; ++k) {
        const Vec3 p = d(m.positions[i * kTubeSegments + k]);
        EXPECT_NEAR((p - nodes[i]).norm(), radius, kFloatBody);
        // Radial normals.
        EXPECT_NEAR((d(m.normals[i * kTubeSegments + k]) - (p - nodes[i]) / radius).norm(), 0.0, 1e-4);
      }
  }
  Frame3d f;
  add_tether(f, {Vec3::Zero()}, 0.0141);
  add_tether(f, {Vec3::Ones(), Vec3::Ones()}, 0.0141);
  EXPECT_TRUE(f.meshes.empty());
  EXPECT_THROW(add_tether(f, {Vec3::Zero(), Vec3(NAN, 0, 0)}, 0.0141), std::invalid_argument);
  EXPECT_THROW(add_tether(f, nodes, -1.0), std::invalid_argument);
}

TEST(AddWinch, StandsOnTheGroundAtTheWinch) {
  Frame3d f;
  add_winch(f, Vec3(1.0, 2.0, 0.0), 1.0);
  ASSERT_FALSE(f.meshes.empty());
  Bounds b;
  for (const Mesh& m : f.meshes) {
    expect_well_formed(m, "winch", false);
    b.extend(mesh_bounds(m));
  }
  EXPECT_NEAR(b.hi.z(), 0.0, kFloatBody);  // base on the ground (z = 0), nothing below
  EXPECT_LT(b.lo.z(), -0.5);               // a metre-sized machine
  EXPECT_NEAR(b.centre().x(), 1.0, kFloatBody);
  EXPECT_NEAR(b.centre().y(), 2.0, kFloatBody);
}

TEST(AddGroundGrid, PlaneToTheHorizonAndLinesEveryTenMetresFadingPastTheMotion) {
  const Bounds motion = swinging_motion();
  Frame3d f;
  add_ground_grid(f, motion);
  ASSERT_EQ(f.meshes.size(), 1u);
  const Mesh& ground = f.meshes[0];
  expect_well_formed(ground, "ground", true);
  for (std::size_t i = 0; i < ground.positions.size(); ++i) {
    EXPECT_EQ(ground.positions[i].z(), 0.0f);
    EXPECT_NEAR((d(ground.normals[i]) - Vec3(0, 0, -1)).norm(), 0.0, kUnit);  // facing up
  }
  // The plane reaches kGroundHalfSize from the winch every way (float rounding of 1e6 m:
  // 0.06 m; 1 m is far below anything a camera could tell at that distance).
  const Bounds plane = mesh_bounds(ground);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(plane.lo[k], -kGroundHalfSize, 1.0);
    EXPECT_NEAR(plane.hi[k], kGroundHalfSize, 1.0);
  }
  ASSERT_GE(f.lines.size(), 8u);
  int through_origin = 0;
  // The full-strength area: the motion and the winch grown by the 15 m margin.
  const double x0 = std::min(motion.lo.x(), 0.0) - 15.0, x1 = motion.hi.x() + 15.0;
  const double y0 = motion.lo.y() - 15.0, y1 = motion.hi.y() + 15.0;
  double reach = 0.0;
  for (const Polyline& l : f.lines) {
    ASSERT_GE(l.points.size(), 2u);
    ASSERT_EQ(l.point_alpha.size(), l.points.size());
    const Vec3 a = d(l.points.front()), b = d(l.points.back());
    EXPECT_NEAR(a.z(), -0.02, kFloatBody);  // 2 cm above the plane
    const bool along_y = a.x() == b.x();
    const double at = along_y ? a.x() : a.y();
    EXPECT_NEAR(std::remainder(at, 10.0), 0.0, kFloatBody) << "a line off the 10 m grid";
    if (std::abs(at) < kFloatBody) ++through_origin;
    // Full strength over the area, fading to nothing at both ends.
    EXPECT_EQ(l.point_alpha.front(), 0.0f);
    EXPECT_EQ(l.point_alpha.back(), 0.0f);
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      const Vec3 p = d(l.points[i]);
      const bool inside = p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
      if (inside) {
        EXPECT_EQ(l.point_alpha[i], 1.0f) << p.transpose();
      }
      EXPECT_GE(l.point_alpha[i], 0.0f);
      EXPECT_LE(l.point_alpha[i], 1.0f);
      reach = std::max(reach, p.x() - x1);
    }
  }
  EXPECT_EQ(through_origin, 2);  // the x and y axes through the winch
  EXPECT_GE(reach, kGridFadeMin);  // the fade is at least kGridFadeMin long
}

TEST(AddWindArrow, AlongPlusXUpwindOfTheBalloonAtItsAltitude) {
  const Vec3 cm(35.0, 1.0, -48.0);
  Frame3d f;
  add_wind_arrow(f, cm, 5.0, 6.0);
  ASSERT_EQ(f.meshes.size(), 1u);
  const Mesh& m = f.meshes[0];
  expect_well_formed(m, "wind arrow", false);
  const Bounds b = mesh_bounds(m);
  EXPECT_NEAR(b.hi.x(), cm.x() - 6.0, kFloatWorld);  // tip, upwind of the c.m.
  EXPECT_NEAR(b.lo.x(), cm.x() - 11.0, kFloatWorld);  // tail
  EXPECT_NEAR(b.centre().y(), cm.y(), kFloatWorld);
  EXPECT_NEAR(b.centre().z(), cm.z(), kFloatWorld);
  // The head is at +x: the widest cross-section lies in the downwind quarter.
  double widest_x = 0.0, widest = 0.0;
  for (const Vec3f& p : m.positions) {
    const double r = std::hypot(p.y() - cm.y(), p.z() - cm.z());
    if (r > widest) widest = r, widest_x = p.x();
  }
  EXPECT_GT(widest_x, cm.x() - 6.0 - 0.25 * 5.0 - kFloatWorld);
}

TEST(AddBodyAxes, ThreeColouredLinesAlongTheBodyAxes) {
  const Vec3 cm(10.0, -2.0, -30.0);
  const Eigen::Quaterniond q = sim::balloon_attitude_for(0.3, 0.1, -0.2);
  Frame3d f;
  add_body_axes(f, cm, q, 2.0);
  ASSERT_EQ(f.lines.size(), 3u);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    const Polyline& l = f.lines[static_cast<std::size_t>(k)];
    EXPECT_NEAR((d(l.points[0]) - cm).norm(), 0.0, kFloatWorld);
    EXPECT_NEAR((d(l.points[1]) - (cm + 2.0 * R.col(k))).norm(), 0.0, kFloatWorld);
  }
  EXPECT_GT(f.lines[0].colour.r, f.lines[0].colour.g);  // x red
  EXPECT_GT(f.lines[1].colour.g, f.lines[1].colour.r);  // y green
  EXPECT_GT(f.lines[2].colour.b, f.lines[2].colour.r);  // z blue
}

TEST(AddTrace, PolylineOfPastPositions) {
  Frame3d f;
  add_trace(f, {Vec3(1, 2, -3)});
  EXPECT_TRUE(f.lines.empty());
  const std::vector<Vec3> past{{1, 2, -3}, {2, 2, -3.5}, {3, 1, -4}};
  add_trace(f, past);
  ASSERT_EQ(f.lines.size(), 1u);
  ASSERT_EQ(f.lines[0].points.size(), past.size());
  for (std::size_t i = 0; i < past.size(); ++i)
    EXPECT_NEAR((d(f.lines[0].points[i]) - past[i]).norm(), 0.0, kFloatWorld);
}

// ---------------------------------------------------------------------------------------
// Bounds.

TEST(Bounds, ExtendAndCorners) {
  Bounds b;
  EXPECT_TRUE(b.empty());
  b.extend(Vec3(1, 2, 3));
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.size(), Vec3::Zero());
  b.extend(Vec3(-1, 0, 5), 0.5);
  EXPECT_EQ(b.lo, Vec3(-1.5, -0.5, 3.0));
  EXPECT_EQ(b.hi, Vec3(1.0, 2.0, 5.5));
  Bounds other;
  b.extend(other);  // an empty box changes nothing
  EXPECT_EQ(b.lo, Vec3(-1.5, -0.5, 3.0));
  const auto c = b.corners();
  Bounds again;
  again.extend(std::span<const Vec3>(c.data(), c.size()));
  EXPECT_EQ(again.lo, b.lo);
  EXPECT_EQ(again.hi, b.hi);
}

TEST(Bounds, PosedBalloonBoundsAreTight) {
  const BalloonGeometry& g = geometry();
  const Vec3 cm(35.0, 0.0, -48.0);
  const Eigen::Quaterniond q = sim::balloon_attitude_for(0.2, 0.1, 0.3);
  Bounds b;
  extend_by_balloon(b, g, cm, q);
  Frame3d f;
  add_balloon(f, g, cm, q);
  Bounds drawn;
  for (const Mesh& m : f.meshes) drawn.extend(mesh_bounds(m));
  for (const Polyline& l : f.lines)
    for (const Vec3f& p : l.points) drawn.extend(d(p));
  EXPECT_NEAR((b.lo - drawn.lo).norm(), 0.0, kFloatWorld);
  EXPECT_NEAR((b.hi - drawn.hi).norm(), 0.0, kFloatWorld);
}

// ---------------------------------------------------------------------------------------
// Cameras.

constexpr int kWidth = 1280, kHeight = 720;
constexpr double kOrbitSpeed = 20.0;          // deg/s
constexpr double kTurn = 360.0 / kOrbitSpeed;  // s a turn

struct Share {
  double x = 0.0, y = 0.0;  // share of the image width / height the box's projection spans
};

// Every corner projects in front of the camera and inside the image less the margin.
Share expect_framed(const Camera& c, const Bounds& b, int w, int h, const std::string& what) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec3& corner : b.corners()) {
    const Projected p = project(c, w, h, corner.cast<float>());
    EXPECT_GT(p.depth, c.near_m) << what;
    EXPECT_LT(p.depth, c.far_m) << what;
    EXPECT_GE(p.x, kFrameMargin * w - kPixel) << what;
    EXPECT_LE(p.x, (1.0 - kFrameMargin) * w + kPixel) << what;
    EXPECT_GE(p.y, kFrameMargin * h - kPixel) << what;
    EXPECT_LE(p.y, (1.0 - kFrameMargin) * h + kPixel) << what;
    x0 = std::min(x0, double(p.x)), x1 = std::max(x1, double(p.x));
    y0 = std::min(y0, double(p.y)), y1 = std::max(y1, double(p.y));
  }
  return {(x1 - x0) / w, (y1 - y0) / h};
}

TEST(FrameCamera, EveryCornerInsideForEveryKindAndTheBoxFillsTheImage) {
  Bounds cube, flat, tall;
  cube.extend(Vec3(-5, -5, -10));
  cube.extend(Vec3(5, 5, 0));
  flat.extend(Vec3(0, -30, -2));
  flat.extend(Vec3(80, 30, 0));
  tall.extend(Vec3(-1, -1, -90));
  tall.extend(Vec3(1, 1, 0));
  const Bounds motion = swinging_motion();
  const std::vector<std::pair<std::string, Bounds>> boxes{
      {"motion", motion}, {"cube", cube}, {"flat", flat}, {"tall", tall}};
  for (const auto& [name, box] : boxes)
    for (const auto& [w, h] : {std::pair{kWidth, kHeight}, std::pair{480, 640}})
      for (std::string_view kind_name : camera_names()) {
        const CameraKind kind = *parse_camera(kind_name);
        // The c.m. for chase: the box centre, a top corner (a balloon at the top of its
        // tether) and outside the box.
        const std::array<Vec3, 3> cms{box.centre(), Vec3(box.hi.x(), box.hi.y(), box.lo.z()),
                                      Vec3(box.lo.x() - 5.0, 0.0, box.lo.z())};
        for (std::size_t i = 0; i < cms.size(); ++i)
          for (double t : {0.0, 0.3 * kTurn, 0.77 * kTurn, 3.1 * kTurn}) {
            const Vec3& cm = cms[i];
            const bool cm_in_box = i < 2;
            const std::string what = std::string(kind_name) + " " + name + " " +
                                     std::to_string(w) + "x" + std::to_string(h) + " c.m. " +
                                     std::to_string(i) + " t " + std::to_string(t);
            const Camera c = frame_camera(kind, box, w, h, t, kOrbitSpeed, cm);
            const Share share = expect_framed(c, box, w, h, what);
            const double best = std::max(share.x, share.y);
            if (kind == CameraKind::side || kind == CameraKind::front || kind == CameraKind::plan)
              // Looking along an axis at the centre the box is symmetric on the image: the
              // limiting corners reach the margins on both sides, 1 - 2 margin = 0.88.
              EXPECT_NEAR(best, 1.0 - 2.0 * kFrameMargin, 1e-4) << what;
            else if (kind == CameraKind::chase) {
              // The c.m. is on the image centre and the limiting corner on a margin; a c.m.
              // in the box projects inside the box's image, so that spans at least from the
              // centre to the margin, 0.5 - margin. (Outside the box: framed, no share.)
              if (cm_in_box) {
                EXPECT_GE(best, 0.5 - kFrameMargin - 1e-4) << what;
              }
            }
            else
              // Orbit keeps its worst azimuth's distance, so away from that azimuth the box
              // is smaller: 0.61 is the least seen over a revolution of these boxes.
              EXPECT_GE(best, 0.5) << what;
          }
      }
}

TEST(FrameCamera, ViewDirectionsAsDocumented) {
  const Bounds box = swinging_motion();
  const Vec3 c = box.centre();
  auto at = [&](const Camera& cam, const Vec3& p) { return project(cam, kWidth, kHeight, p.cast<float>()); };
  // side: from -y, the wind (+x) blowing right to left, altitude up.
  const Camera side = frame_camera(CameraKind::side, box, kWidth, kHeight, 0, kOrbitSpeed, c);
  EXPECT_LT(side.eye.y(), box.lo.y());
  EXPECT_LT(at(side, c + Vec3::UnitX()).x, at(side, c).x);
  EXPECT_LT(at(side, c - Vec3::UnitZ()).y, at(side, c).y);
  // front: from upwind, +y to the right, altitude up.
  const Camera front = frame_camera(CameraKind::front, box, kWidth, kHeight, 0, kOrbitSpeed, c);
  EXPECT_LT(front.eye.x(), box.lo.x());
  EXPECT_GT(at(front, c + Vec3::UnitY()).x, at(front, c).x);
  EXPECT_LT(at(front, c - Vec3::UnitZ()).y, at(front, c).y);
  // plan: from above, +y up on the image, +x (downwind) to the left.
  const Camera plan = frame_camera(CameraKind::plan, box, kWidth, kHeight, 0, kOrbitSpeed, c);
  EXPECT_LT(plan.eye.z(), box.lo.z());
  EXPECT_LT(at(plan, c + Vec3::UnitY()).y, at(plan, c).y);
  EXPECT_LT(at(plan, c + Vec3::UnitX()).x, at(plan, c).x);
}

TEST(FrameCamera, ChaseFollowsTheCm) {
  const Bounds box = swinging_motion();
  Vec3 first_direction = Vec3::Zero();
  for (const Vec3& cm : {Vec3(35, 0, -48), Vec3(38, 4, -49.5), Vec3(32, -4, -46.5)}) {
    const Camera c = frame_camera(CameraKind::chase, box, kWidth, kHeight, 0, kOrbitSpeed, cm);
    EXPECT_NEAR((d(c.target) - cm).norm(), 0.0, kFloatWorld);
    const Projected p = project(c, kWidth, kHeight, cm.cast<float>());
    EXPECT_NEAR(p.x, 0.5 * kWidth, kPixel);
    EXPECT_NEAR(p.y, 0.5 * kHeight, kPixel);
    // Behind (downwind of) and above the c.m., always from the same direction.
    const Vec3 offset = d(c.eye) - cm;
    EXPECT_GT(offset.x(), 0.0);
    EXPECT_LT(offset.z(), 0.0);
    if (first_direction.isZero()) first_direction = offset.normalized();
    EXPECT_NEAR((offset.normalized() - first_direction).norm(), 0.0, 1e-6);
  }
}

TEST(FrameCamera, OrbitStartsAtTheSideAndTurnsTowardDownwind) {
  const Bounds box = swinging_motion();
  const Vec3 cm = box.centre();
  constexpr double kSpeed = 30.0;  // deg/s: a quarter turn in 3 s
  const Camera start = frame_camera(CameraKind::orbit, box, kWidth, kHeight, 0.0, kSpeed, cm);
  for (double t : {12.0, 24.0, -12.0}) {  // whole turns
    const Camera again = frame_camera(CameraKind::orbit, box, kWidth, kHeight, t, kSpeed, cm);
    EXPECT_NEAR((d(again.eye) - d(start.eye)).norm(), 0.0, kFloatWorld) << t;
    EXPECT_NEAR((d(again.target) - d(start.target)).norm(), 0.0, kFloatWorld) << t;
  }
  // It starts where side looks from, turns toward downwind, is opposite at half a turn
  // and keeps its distance.
  EXPECT_LT(start.eye.y(), box.lo.y());
  const Camera quarter = frame_camera(CameraKind::orbit, box, kWidth, kHeight, 3.0, kSpeed, cm);
  EXPECT_GT(quarter.eye.x(), box.hi.x());
  const Camera half = frame_camera(CameraKind::orbit, box, kWidth, kHeight, 6.0, kSpeed, cm);
  EXPECT_GT(half.eye.y(), box.hi.y());
  const double r0 = (d(start.eye) - box.centre()).norm();
  EXPECT_NEAR((d(quarter.eye) - box.centre()).norm(), r0, kFloatWorld);
  EXPECT_NEAR((d(half.eye) - box.centre()).norm(), r0, kFloatWorld);
  EXPECT_LT(start.eye.z(), box.centre().z());  // above
  // Speed 0 stays where it starts.
  const Camera still = frame_camera(CameraKind::orbit, box, kWidth, kHeight, 7.3, 0.0, cm);
  EXPECT_NEAR((d(still.eye) - d(start.eye)).norm(), 0.0, kFloatWorld);
}

// The azimuth advances by speed x dt between frames whatever the movie's length: the eye's
// horizontal direction from the target turns by exactly that angle between consecutive
// frames of a 30 frames/s movie, at the same frame times for a movie of 10 frames or 1000.
TEST(FrameCamera, OrbitAzimuthAdvancesBySpeedTimesDtIndependentOfTheFrameCount) {
  const Bounds box = swinging_motion();
  const Vec3 cm = box.centre();
  constexpr double kFps = 30.0;
  for (double speed : {10.0, 25.0, -7.5}) {
    const auto azimuth = [&](int frame) {
      const double t = frame / kFps;
      const Camera c = frame_camera(CameraKind::orbit, box, kWidth, kHeight, t, speed, cm);
      const Vec3 off = d(c.eye) - d(c.target);
      return std::atan2(off.x(), -off.y()) * 180.0 / kPi;  // 0 on -y, +90 downwind
    };
    for (int frames : {10, 1000}) {
      for (int k = 0; k + 1 < std::min(frames, 40); ++k) {
        // Float eye/target (6e-6 relative at ~30 m): 1e-3 deg is far above that rounding
        // and far below a frame's turn (0.25 deg at 7.5 deg/s).
        EXPECT_NEAR(std::remainder(azimuth(k + 1) - azimuth(k), 360.0), speed / kFps, 1e-3)
            << "speed " << speed << " frames " << frames << " frame " << k;
      }
      EXPECT_NEAR(orbit_azimuth_deg((frames - 1) / kFps, speed), speed * (frames - 1) / kFps,
                  1e-9 * std::abs(speed) * frames);  // one multiplication's rounding
    }
  }
}

TEST(FrameCamera, BadInputIsRefused) {
  const Bounds box = swinging_motion();
  const Vec3 cm = box.centre();
  EXPECT_THROW(frame_camera(CameraKind::side, Bounds{}, kWidth, kHeight, 0, kOrbitSpeed, cm), std::invalid_argument);
  EXPECT_THROW(frame_camera(CameraKind::side, box, 0, kHeight, 0, kOrbitSpeed, cm), std::invalid_argument);
  EXPECT_THROW(frame_camera(CameraKind::orbit, box, kWidth, kHeight, 0, NAN, cm), std::invalid_argument);
  EXPECT_THROW(frame_camera(CameraKind::orbit, box, kWidth, kHeight, 0, INFINITY, cm),
               std::invalid_argument);
  EXPECT_THROW(frame_camera(CameraKind::orbit, box, kWidth, kHeight, NAN, kOrbitSpeed, cm), std::invalid_argument);
  EXPECT_THROW(frame_camera(CameraKind::chase, box, kWidth, kHeight, 0, kOrbitSpeed, Vec3(NAN, 0, 0)),
               std::invalid_argument);
  // A box of one point is framed as a metre across.
  Bounds point;
  point.extend(Vec3(3, 4, -5));
  const Camera c = frame_camera(CameraKind::front, point, kWidth, kHeight, 0, kOrbitSpeed, cm);
  const Projected p = project(c, kWidth, kHeight, Vec3f(3, 4, -5));
  EXPECT_NEAR(p.x, 0.5 * kWidth, kPixel);
  EXPECT_NEAR(p.y, 0.5 * kHeight, kPixel);
}

// ---------------------------------------------------------------------------------------
// Which way the pictures look: the 3-D cameras against the report's 2-D mode plots
// (render/mode_shape.h): nose to the right, wind from the right.

// The direction from the tail to the nose of the hull outline of a 2-D mode plot, unit: the
// outline's first point is the nose (station 0), its points kHullTail and kHullTail + 1 the
// tail's edge (the half-profile and its reflection).
Eigen::Vector2d plot_axis(ModeAxis axis, double trim_rad, const std::array<double, 3>& q) {
  for (const OutlinePolyline& l : balloon_outline_at(axis, trim_rad, q))
    if (l.part == OutlinePart::hull) {
      const Eigen::Vector2d nose(l.points.at(0).x, l.points.at(0).y);
      const PlotPoint& a = l.points.at(kHullTail);
      const PlotPoint& b = l.points.at(kHullTail + 1);
      const Eigen::Vector2d tail(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
      return (nose - tail).normalized();
    }
  ADD_FAILURE() << "no hull outline";
  return Eigen::Vector2d::Zero();
}

// The direction from the tail to the nose on the image of `kind` framing the balloon posed
// at (cm, q), unit, x to the right and y UP (the image's rows run down).
Eigen::Vector2d image_axis(CameraKind kind, const BalloonGeometry& g, const Vec3& cm,
                           const Eigen::Quaterniond& q) {
  Bounds b;
  extend_by_balloon(b, g, cm, q);
  const Camera c = frame_camera(kind, b, kWidth, kHeight, 0.0, 0.0, cm);
  const Projected nose = project(c, kWidth, kHeight, (cm + q * g.nose_B).cast<float>());
  const Projected tail = project(c, kWidth, kHeight, (cm + q * g.tail_B).cast<float>());
  return Eigen::Vector2d(nose.x - tail.x, tail.y - nose.y).normalized();
}

// Angles between unit directions on the image and on the plot: the side camera looks along
// y at the balloon's plane of symmetry, which is parallel to the image, so the perspective
// is a uniform scaling there and the directions agree to float rounding (1e-6 rad); the
// plan looks along z at a balloon whose axis is tilted out of the image plane only by the
// trim, 0 here. 1e-4 rad (0.006 deg) leaves room for the float eye and target.
constexpr double kSameDirection = 1e-4;

TEST(ViewOrientation, SideViewHasTheNoseRightAsTheLongitudinalModePlot) {
  const BalloonGeometry g = BalloonGeometry::from(models::BalloonParameters{});
  const Vec3 cm(40.0, 0.0, -45.0);
  for (double pitch_deg : {0.0, 8.0, -12.0, 30.0}) {
    const double pitch = pitch_deg * kPi / 180.0;
    const Eigen::Vector2d image = image_axis(CameraKind::side, g, cm, sim::balloon_attitude_for(pitch));
    const Eigen::Vector2d plot = plot_axis(ModeAxis::longitudinal, pitch, {0.0, 0.0, 0.0});
    EXPECT_GT(image.x(), 0.8) << pitch_deg;  // the nose to the right (cos 30 deg = 0.87)
    EXPECT_NEAR((image - plot).norm(), 0.0, kSameDirection) << pitch_deg;
    // A nose-up pitch lifts the nose on both.
    if (pitch_deg > 0) {
      EXPECT_GT(image.y(), 0.0) << pitch_deg;
    }
  }
  // The wind, +x, blows from the right: downwind is to the left of the image.
  Bounds b;
  extend_by_balloon(b, g, cm, sim::balloon_attitude_for(0.0));
  const Camera side = frame_camera(CameraKind::side, b, kWidth, kHeight, 0.0, 0.0, cm);
  EXPECT_LT(project(side, kWidth, kHeight, (cm + Vec3::UnitX()).cast<float>()).x,
            project(side, kWidth, kHeight, cm.cast<float>()).x);
}

TEST(ViewOrientation, PlanHasTheNoseRightAndStarboardDownTheLateralPlotSeenFromAbove) {
  const BalloonGeometry g = BalloonGeometry::from(models::BalloonParameters{});
  const Vec3 cm(40.0, 3.0, -45.0);
  for (double yaw_deg : {0.0, 10.0, -25.0}) {
    const double yaw = yaw_deg * kPi / 180.0;
    const Eigen::Quaterniond q = sim::balloon_attitude_for(0.0, 0.0, yaw);
    const Eigen::Vector2d image = image_axis(CameraKind::plan, g, cm, q);
    const Eigen::Vector2d plot = plot_axis(ModeAxis::lateral, 0.0, {0.0, 0.0, yaw});
    EXPECT_GT(image.x(), 0.8) << yaw_deg;  // the nose to the right
    // The report's lateral plot looks from below with starboard up; the plan looks from
    // above with starboard down: the same picture mirrored top to bottom.
    EXPECT_NEAR((image - Eigen::Vector2d(plot.x(), -plot.y())).norm(), 0.0, kSameDirection)
        << yaw_deg;
    // Starboard (body +y) is down on the image, below the c.m.
    Bounds b;
    extend_by_balloon(b, g, cm, q);
    const Camera plan = frame_camera(CameraKind::plan, b, kWidth, kHeight, 0.0, 0.0, cm);
    const Projected centre = project(plan, kWidth, kHeight, cm.cast<float>());
    const Projected starboard =
        project(plan, kWidth, kHeight, (cm + q * Vec3(0.0, 1.0, 0.0)).cast<float>());
    EXPECT_GT(starboard.y, centre.y + 10.0) << yaw_deg;  // rows run down; a metre is > 10 px
  }
}

TEST(ViewOrientation, EveryLevelCameraShowsTheNoseRightOrTowardTheCamera) {
  const BalloonGeometry g = BalloonGeometry::from(models::BalloonParameters{});
  const Vec3 cm(40.0, 0.0, -45.0);
  const Eigen::Quaterniond q = sim::balloon_attitude_for(0.05);
  // side, plan, chase and orbit at t = 0 put the nose right of the tail; front looks at the
  // nose, which is nearer the camera than the tail.
  for (CameraKind kind : {CameraKind::side, CameraKind::plan, CameraKind::chase, CameraKind::orbit})
    EXPECT_GT(image_axis(kind, g, cm, q).x(), 0.3) << camera_name(kind);
  Bounds b;
  extend_by_balloon(b, g, cm, q);
  const Camera front = frame_camera(CameraKind::front, b, kWidth, kHeight, 0.0, 0.0, cm);
  EXPECT_LT(project(front, kWidth, kHeight, (cm + q * g.nose_B).cast<float>()).depth,
            project(front, kWidth, kHeight, (cm + q * g.tail_B).cast<float>()).depth);
}

// ---------------------------------------------------------------------------------------
// The inset beside a close-up.

TEST(InsetViewport, BottomRightInsideTheImageForWideAndTallImages) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{480, 640}, std::pair{160, 96},
                             std::pair{16, 16}, std::pair{8192, 256}}) {
    const Viewport v = inset_viewport(w, h);
    const std::string what = std::to_string(w) + "x" + std::to_string(h);
    EXPECT_GT(v.width, 0) << what;
    EXPECT_GT(v.height, 0) << what;
    EXPECT_GE(v.x, 0) << what;
    EXPECT_GE(v.y, 0) << what;
    EXPECT_LE(v.x + v.width, w) << what;
    EXPECT_LE(v.y + v.height, h) << what;
    EXPECT_GE(v.x, w / 2) << what;  // in the right half ...
    EXPECT_GE(v.y, h / 2) << what;  // ... and the bottom half: clear of the heads-up display
  }
  EXPECT_THROW(inset_viewport(0, 720), std::invalid_argument);
  EXPECT_EQ(inset_camera_kind(CameraKind::side), CameraKind::side);
  EXPECT_EQ(inset_camera_kind(CameraKind::orbit), CameraKind::side);
  EXPECT_EQ(inset_camera_kind(CameraKind::chase), CameraKind::side);
  EXPECT_EQ(inset_camera_kind(CameraKind::plan), CameraKind::plan);
  EXPECT_EQ(inset_camera_kind(CameraKind::front), CameraKind::front);
}

// ---------------------------------------------------------------------------------------
// The ground reaches the horizon in every camera: the plane's corners, seen from any camera
// that frames a tethered balloon's motion, lie outside the image or behind the eye, and the
// plane's edge is less than a tenth of a pixel below the true horizon.

TEST(GroundToTheHorizon, NoEdgeOfThePlaneInAnyCamera) {
  const Bounds motion = swinging_motion();
  Frame3d f;
  add_ground_grid(f, motion);
  const Mesh& ground = f.meshes.at(0);
  for (std::string_view name : camera_names())
    for (double t : {0.0, 4.0, 9.0, 13.0}) {
      const CameraKind kind = *parse_camera(name);
      const Camera c = frame_camera(kind, motion, kWidth, kHeight, t, 20.0, motion.centre());
      EXPECT_GT(c.far_m, 2.0 * kGroundHalfSize) << name;  // the whole plane drawn
      for (const Vec3f& corner : ground.positions) {
        const Projected p = project(c, kWidth, kHeight, corner);
        const bool outside = p.depth <= 0 || p.x < 0 || p.x > kWidth || p.y < 0 || p.y > kHeight;
        EXPECT_TRUE(outside) << name << " t " << t << ": a ground corner at (" << p.x << ", "
                             << p.y << ")";
      }
      // The nearest point of the plane's edge straight ahead, against the horizon there.
      const Vec3 eye = d(c.eye);
      Vec3 ahead = d(c.target) - eye;
      ahead.z() = 0.0;
      if (ahead.norm() < 1e-6) continue;  // plan looks straight down: no horizon in view
      ahead.normalize();
      const double reach = kGroundHalfSize / std::max(std::abs(ahead.x()), std::abs(ahead.y()));
      const Vec3 edge = Vec3(eye.x(), eye.y(), 0.0) + reach * ahead;
      const Vec3 horizon = eye + reach * ahead;
      const double gap = project(c, kWidth, kHeight, edge.cast<float>()).y -
                         project(c, kWidth, kHeight, horizon.cast<float>()).y;
      EXPECT_GE(gap, -1e-3) << name;  // below (or on) the horizon ...
      EXPECT_LT(gap, 0.1) << name;    // ... by less than a tenth of a pixel
    }
}

// ---------------------------------------------------------------------------------------
// Camera names.

TEST(ParseCamera, NamesRoundTripAndUnknownNamesAreRefused) {
  ASSERT_EQ(camera_names().size(), 5u);
  for (CameraKind k : {CameraKind::side, CameraKind::front, CameraKind::plan, CameraKind::chase,
                       CameraKind::orbit}) {
    const std::string_view name = camera_name(k);
    EXPECT_EQ(parse_camera(name), k) << name;
    EXPECT_EQ(camera_names()[static_cast<std::size_t>(k)], name);
  }
  EXPECT_EQ(parse_camera("Orbit"), CameraKind::orbit);
  EXPECT_EQ(parse_camera("SIDE"), CameraKind::side);
  for (std::string_view bad : {"", "sid", "side ", " side", "sides", "top", "orbit2", "ch ase"})
    EXPECT_FALSE(parse_camera(bad).has_value()) << "'" << bad << "'";
}

}  // namespace
}  // namespace kytoon::render
