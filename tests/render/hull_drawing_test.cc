// Tests the balloons that movies and mode plots draw (render/balloon_outline.h): the listings'
// drawing for the report's parameters, the LRC drawing scaled to CBAR and S^(3/2), a hull
// table with the fins, load band and bridle fitted to it, in the 3-D geometry
// (render/balloon_scene.h) and in the 2-D mode plots (render/mode_shape.h) alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "models/balloon_parameters.h"
#include "render/balloon_outline.h"
#include "render/balloon_scene.h"
#include "render/mode_shape.h"

namespace kytoon::render {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Tolerances.
// Lengths computed in double from the DATA by a product or two: rounding is 1e-15 relative.
constexpr double kExact = 1e-12;
// Mesh positions are floats (6e-8 relative): on the scaled balloon's 15 m that is 1e-6 m;
// 1e-5 m leaves room for the placement's additions.
constexpr double kFloatBody = 1e-5;
// The mesh's volume from float positions (each 6e-8 relative, three per triangle): 1e-6
// relative is above their rounding and far below the 0.16 % the polygon removes.
constexpr double kFloatVolume = 1e-6;

models::BalloonParameters scaled_parameters() {
  models::BalloonParameters p;
  p.CBAR = 15.0;
  p.S = 27.0;
  return p;
}

// Volume enclosed by a closed outward mesh (divergence theorem).
double enclosed_volume(const Mesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Vec3 a = m.positions[m.indices[t]].cast<double>();
    const Vec3 b = m.positions[m.indices[t + 1]].cast<double>();
    const Vec3 c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Largest distance of the hull's vertices from the axis through nose and tail.
double max_radius(const BalloonGeometry& g) {
  const Vec3 axis = (g.nose_B - g.tail_B).normalized();
  double r = 0.0;
  for (const Vec3f& p : g.hull.positions) {
    const Vec3 q = p.cast<double>() - g.tail_B;
    r = std::max(r, (q - q.dot(axis) * axis).norm());
  }
  return r;
}

// The share of a circle's area that the hull's regular polygon of kHullSegments sides holds:
// every ring is such a polygon, so the mesh holds exactly this share of the profile's volume.
double polygon_share() {
  const double n = kHullSegments;
  return n / (2.0 * kPi) * std::sin(2.0 * kPi / n);
}

TEST(HullDrawing, ReportParametersDrawTheListingsArrays) {
  const BalloonDrawing d = balloon_drawing(models::BalloonParameters{});
  EXPECT_EQ(d.source, HullSource::reference);
  EXPECT_TRUE(d.description.empty());
  const SideOutline& side = calbalm_outline();
  ASSERT_EQ(d.side.hull.size(), side.hull.size());
  for (std::size_t i = 0; i < side.hull.size(); ++i) {
    EXPECT_EQ(d.side.hull[i].s, side.hull[i].s);
    EXPECT_EQ(d.side.hull[i].h, side.hull[i].h);
  }
  EXPECT_EQ(d.side.centre_of_mass.s, side.centre_of_mass.s);
  EXPECT_EQ(d.plan.bridle[0][1].z, calblm2_outline().bridle[0][1].z);
  EXPECT_EQ(d.tail, kHullTail);
  // The 3-D geometry of the parameters alone is that of the listings' drawing, vertex by vertex.
  const models::BalloonParameters p;
  const BalloonGeometry a = BalloonGeometry::from(p);
  const BalloonGeometry b = BalloonGeometry::from(p, reference_drawing());
  ASSERT_EQ(a.hull.positions.size(), b.hull.positions.size());
  for (std::size_t i = 0; i < a.hull.positions.size(); ++i)
    EXPECT_EQ(a.hull.positions[i], b.hull.positions[i]);
  EXPECT_NEAR(a.hull_length_m, 25.0 * kMetresPerFoot, kExact);
}

TEST(HullDrawing, ScaledToTheLengthCbarAndTheVolumeOfS) {
  const models::BalloonParameters p = scaled_parameters();
  const BalloonDrawing d = balloon_drawing(p);
  const BalloonDrawing& lrc = reference_drawing();
  EXPECT_EQ(d.source, HullSource::scaled);
  EXPECT_NEAR(d.length_m, 15.0, kExact * 15.0);
  EXPECT_NEAR(d.volume_m3, std::pow(27.0, 1.5), kExact * d.volume_m3);  // 140.3 m^3
  EXPECT_NEAR(d.axial, 15.0 / (25.0 * kMetresPerFoot), kExact);
  EXPECT_NEAR(d.max_radius_m, d.radial * lrc.max_radius_m, kExact);
  EXPECT_NE(d.description.find("scaled to length 15 m and volume 140.3 m^3"), std::string::npos)
      << d.description;
  // Fins and load band scale with the hull: the fin tip (25.93 ft, 4.25 ft from the axis).
  EXPECT_NEAR(d.plan.fins[1][1].s, d.axial * 25.93 * kMetresPerFoot, kExact);
  EXPECT_NEAR(d.plan.fins[1][1].y, d.radial * 4.25 * kMetresPerFoot, kExact);
  EXPECT_NEAR(d.plan.load_band.front().z, d.radial * 2.333333333333333 * kMetresPerFoot, kExact);
  // The c.m. and the bridle's confluence point are the parameters', from R on the axis.
  const double s_ref = d.plan.reference_point.s;
  EXPECT_NEAR(s_ref, d.axial * 15.42 * kMetresPerFoot, kExact);
  EXPECT_NEAR(d.plan.centre_of_mass.s, s_ref - p.CGL, kExact);
  EXPECT_NEAR(d.plan.centre_of_mass.z, p.CGH, kExact);
  EXPECT_NEAR(d.side.bridle[1].s, s_ref - p.TLR, kExact);
  EXPECT_NEAR(d.side.bridle[1].h, -p.TTR, kExact);

  // The 3-D hull: its bounds along the axis and across it, and its volume.
  const BalloonGeometry g = BalloonGeometry::from(p);
  EXPECT_EQ(g.source, HullSource::scaled);
  EXPECT_NEAR((g.nose_B - g.tail_B).norm(), 15.0, kFloatBody);
  double x_lo = 1e9, x_hi = -1e9;
  for (const Vec3f& q : g.hull.positions) {
    x_lo = std::min(x_lo, static_cast<double>(q.x()));
    x_hi = std::max(x_hi, static_cast<double>(q.x()));
  }
  EXPECT_NEAR(x_hi - x_lo, 15.0, kFloatBody);
  // Rings have vertices on the meridian of largest radius (phi = 0 is one of the 64).
  EXPECT_NEAR(max_radius(g), d.max_radius_m, kFloatBody);
  EXPECT_NEAR(g.hull_volume_m3, std::pow(27.0, 1.5), kExact * g.hull_volume_m3);
  const double v = enclosed_volume(g.hull);
  EXPECT_NEAR(v, polygon_share() * std::pow(27.0, 1.5), kFloatVolume * v);
  // The bridle lines end at the parameters' confluence point.
  for (const Polyline& l : g.bridle)
    EXPECT_NEAR((l.points.back().cast<double>() - body_confluence_point(p)).norm(), 0.0, kFloatBody);
}

TEST(HullDrawing, ScaledModePlotOutlineIsTheScaledHull) {
  const BalloonDrawing d = balloon_drawing(scaled_parameters());
  const auto side = balloon_outline_at(ModeAxis::longitudinal, 0.0, {0.0, 0.0, 0.0}, d);
  double lo = 1e9, hi = -1e9, top = -1e9;
  for (const PlotPoint& q : side.front().points) {
    lo = std::min(lo, q.x);
    hi = std::max(hi, q.x);
    top = std::max(top, q.y);
  }
  EXPECT_NEAR(hi - lo, 15.0, kExact * 15.0);
  // The c.m. (origin) is CGH below the axis: the top is the largest radius above the axis.
  EXPECT_NEAR(top, d.max_radius_m + scaled_parameters().CGH, kExact * 15.0);
  const auto plan = balloon_outline_at(ModeAxis::lateral, 0.0, {0.0, 0.0, 0.0}, d);
  lo = 1e9, hi = -1e9;
  for (const PlotPoint& q : plan.front().points) lo = std::min(lo, q.x), hi = std::max(hi, q.x);
  EXPECT_NEAR(hi - lo, 15.0, kExact * 15.0);
}

std::vector<HullStation> sample_table() {
  // A 10 m hull: round nose, largest radius 1.5 m at 3 m, closed to a point at the tail.
  return {{0.0, 0.0}, {0.5, 0.8}, {1.5, 1.3}, {3.0, 1.5}, {6.0, 1.2}, {9.0, 0.5}, {10.0, 0.0}};
}

TEST(HullDrawing, TableGivesTheHullAndFitsTheLrcPartsToIt) {
  const models::BalloonParameters p;
  const std::vector<HullStation> t = sample_table();
  const BalloonDrawing d = balloon_drawing(p, t);
  EXPECT_EQ(d.source, HullSource::table);
  EXPECT_NEAR(d.length_m, 10.0, kExact);
  EXPECT_NEAR(d.max_radius_m, 1.5, kExact);
  EXPECT_EQ(d.tail, t.size() - 1);
  ASSERT_EQ(d.side.hull.size(), 2 * t.size());
  EXPECT_EQ(d.side.hull[d.tail].s, 10.0);
  EXPECT_NEAR(d.axial, 10.0 / (25.0 * kMetresPerFoot), kExact);
  EXPECT_NEAR(d.radial, 1.5 / (4.18 * kMetresPerFoot), kExact);
  // R at BLR aft of the centroid (the parameters' centre of buoyancy lies BLR ahead of R).
  EXPECT_NEAR(d.plan.reference_point.s, d.centroid_s + p.BLR, kExact);
  EXPECT_NEAR(balloon_drawing(p, t, 6.5).plan.reference_point.s, 6.5, kExact);
  // Fin roots on the table's hull; the load band on it at the scaled depth.
  for (const auto& fin : d.plan.fins) {
    const double s = fin[0].s, r = std::hypot(fin[0].y, fin[0].z);
    // Linear between the stations at 6 and 9 m.
    EXPECT_NEAR(r, 1.2 + (0.5 - 1.2) * (s - 6.0) / 3.0, kExact);
  }
  const double depth = d.plan.load_band.front().z;
  for (const BodyPoint& q : d.plan.load_band) EXPECT_NEAR(q.z, depth, kExact);
  // The 3-D geometry has the table's bounds.
  const BalloonGeometry g = BalloonGeometry::from(p, d);
  EXPECT_EQ(g.source, HullSource::table);
  EXPECT_NEAR((g.nose_B - g.tail_B).norm(), 10.0, kFloatBody);
  EXPECT_NEAR(max_radius(g), 1.5, kFloatBody);
  EXPECT_NEAR(enclosed_volume(g.hull), polygon_share() * d.volume_m3, kFloatVolume * d.volume_m3);
  EXPECT_NE(d.description.find("table of 7 stations"), std::string::npos) << d.description;
}

TEST(HullDrawing, BadTablesAreRefusedSayingWhy) {
  std::optional<std::size_t> at;
  EXPECT_FALSE(hull_table_problem(sample_table(), &at));
  const auto problem = [&](std::vector<HullStation> t) {
    const auto p = hull_table_problem(t, &at);
    return p.value_or("");
  };
  EXPECT_NE(problem({{0, 0}, {1, 1}, {2, 0}}).find("at least 4"), std::string::npos);
  EXPECT_FALSE(at);
  EXPECT_NE(problem({{0, 0.2}, {1, 1}, {2, 1}, {3, 0}}).find("expected [0, 0]"), std::string::npos);
  EXPECT_EQ(at, 0u);
  EXPECT_NE(problem({{0, 0}, {1, 1}, {1, 1}, {3, 0}}).find("not aft of the station before it"),
            std::string::npos);
  EXPECT_EQ(at, 2u);
  EXPECT_NE(problem({{0, 0}, {1, 1}, {2, -0.1}, {3, 0}}).find("radius >= 0"), std::string::npos);
  EXPECT_EQ(at, 2u);
  EXPECT_NE(problem({{0, 0}, {1, 0}, {2, 0}, {3, 0}}).find("every radius is 0"), std::string::npos);
  EXPECT_NE(problem({{0, 0}, {1, NAN}, {2, 1}, {3, 0}}).find("not finite"), std::string::npos);
  EXPECT_EQ(at, 1u);
  EXPECT_THROW(balloon_drawing(models::BalloonParameters{}, std::vector<HullStation>{{0, 0}, {1, 1}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace kytoon::render
