#include "render/balloon_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "render/balloon_outline.h"

namespace kytoon::render {

namespace {

using Vec3 = Eigen::Vector3d;
// Fins and ring vertices share the meridians at 0, 90, 180, 270 deg.
static_assert(kHullSegments % 4 == 0 && kHullSegments >= 48);
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Vec3f to_f(const Vec3& v) { return v.cast<float>(); }
Vec3 to_d(const Vec3f& v) { return v.cast<double>(); }

std::uint32_t index_of(const Mesh& m) { return static_cast<std::uint32_t>(m.positions.size()); }

void push(Mesh& m, const Vec3& p, const Vec3& n) {
  m.positions.push_back(to_f(p));
  m.normals.push_back(to_f(n.normalized()));
}

void triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A unit vector perpendicular to the unit vector a.
Vec3 any_perpendicular(const Vec3& a) {
  const Vec3 other = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(other).normalized();
}

// A flat quad centred at c with outward normal n = e1 x e2 (e1, e2 unit), half sizes h1, h2.
void quad(Mesh& m, const Vec3& c, const Vec3& e1, const Vec3& e2, double h1, double h2) {
  const Vec3 n = e1.cross(e2);
  const std::uint32_t i = index_of(m);
  push(m, c - h1 * e1 - h2 * e2, n);
  push(m, c + h1 * e1 - h2 * e2, n);
  push(m, c + h1 * e1 + h2 * e2, n);
  push(m, c - h1 * e1 + h2 * e2, n);
  triangle(m, i, i + 1, i + 2);
  triangle(m, i, i + 2, i + 3);
}

// An axis-aligned box, flat faces.
void box(Mesh& m, const Vec3& c, const Vec3& half) {
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  quad(m, c + half.x() * X, Y, Z, half.y(), half.z());
  quad(m, c - half.x() * X, Z, Y, half.z(), half.y());
  quad(m, c + half.y() * Y, Z, X, half.z(), half.x());
  quad(m, c - half.y() * Y, X, Z, half.x(), half.z());
  quad(m, c + half.z() * Z, X, Y, half.x(), half.y());
  quad(m, c - half.z() * Z, Y, X, half.y(), half.x());
}

// A flat disc at c facing n (unit), n_seg segments.
void disc(Mesh& m, const Vec3& c, const Vec3& n, double r, int n_seg) {
  const Vec3 e1 = any_perpendicular(n), e2 = n.cross(e1);  // e1 x e2 = n
  const std::uint32_t centre = index_of(m);
  push(m, c, n);
  for (int k = 0; k < n_seg; ++k) {
    const double a = 2.0 * kPi * k / n_seg;
    push(m, c + r * (std::cos(a) * e1 + std::sin(a) * e2), n);
  }
  const auto seg = static_cast<std::uint32_t>(n_seg);
  for (std::uint32_t k = 0; k < seg; ++k)
    triangle(m, centre, centre + 1 + k, centre + 1 + (k + 1) % seg);
}

// A cone from a base disc at `base` to `apex`, smooth side normals, closed by the base.
void cone(Mesh& m, const Vec3& base, const Vec3& apex, double r, int n_seg) {
  const Vec3 axis = (apex - base).normalized();
  const double h = (apex - base).norm();
  const Vec3 e1 = any_perpendicular(axis), e2 = axis.cross(e1);
  auto dir = [&](double a) { return Vec3(std::cos(a) * e1 + std::sin(a) * e2); };
  const std::uint32_t i0 = index_of(m);
  for (int k = 0; k < n_seg; ++k) {
    const double a = 2.0 * kPi * k / n_seg;
    push(m, base + r * dir(a), h * dir(a) + r * axis);
  }
  for (int k = 0; k < n_seg; ++k) {  // one apex vertex per segment, normal at mid-angle
    const double a = 2.0 * kPi * (k + 0.5) / n_seg;
    push(m, apex, h * dir(a) + r * axis);
  }
  const auto seg = static_cast<std::uint32_t>(n_seg);
  for (std::uint32_t k = 0; k < seg; ++k)
    triangle(m, i0 + k, i0 + (k + 1) % seg, i0 + seg + k);
  disc(m, base, -axis, r, n_seg);
}

// A tube of radius r through the points (at least two, consecutive ones distinct), smooth
// radial normals, open ends; the ring frames are carried along by projection (no twist).
Mesh tube(const std::vector<Vec3>& pts, double r, int n_seg) {
  Mesh m;
  const std::size_t n = pts.size();
  std::vector<Vec3> tangent(n);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 t = Vec3::Zero();
    if (i > 0) t += (pts[i] - pts[i - 1]).normalized();
    if (i + 1 < n) t += (pts[i + 1] - pts[i]).normalized();
    // A reversal (t = 0) keeps the incoming direction.
    tangent[i] = t.norm() > 1e-9 ? Vec3(t.normalized()) : Vec3((pts[i] - pts[i - 1]).normalized());
  }
  Vec3 normal = any_perpendicular(tangent[0]);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 projected = normal - normal.dot(tangent[i]) * tangent[i];
    normal = projected.norm() > 1e-6 ? Vec3(projected.normalized()) : any_perpendicular(tangent[i]);
    const Vec3 binormal = tangent[i].cross(normal);
    for (int k = 0; k < n_seg; ++k) {
      const double a = 2.0 * kPi * k / n_seg;
      const Vec3 d = std::cos(a) * normal + std::sin(a) * binormal;
      push(m, pts[i] + r * d, d);
    }
  }
  const auto seg = static_cast<std::uint32_t>(n_seg);
  for (std::uint32_t i = 0; i + 1 < n; ++i)
    for (std::uint32_t k = 0; k < seg; ++k) {
      const std::uint32_t a = i * seg + k, b = i * seg + (k + 1) % seg;
      const std::uint32_t c = a + seg, d = b + seg;
      triangle(m, a, b, c);  // (around) x (along) = outward
      triangle(m, b, d, c);
    }
  return m;
}

Rgb mix(Rgb a, Rgb b) { return {0.5f * (a.r + b.r), 0.5f * (a.g + b.g), 0.5f * (a.b + b.b)}; }

bool finite(const Vec3& v) { return v.allFinite(); }

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("scene: " + what); }

Eigen::Matrix3d rotation(const Eigen::Quaterniond& q_EB, const char* who) {
  const double norm = q_EB.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !q_EB.coeffs().allFinite())
    bad(fmt::format("{}: the attitude quaternion is zero or not finite", who));
  return q_EB.normalized().toRotationMatrix();
}

// ---------------------------------------------------------------------------------------
// The drawing.

using ProfilePoint = HullStation;  // station aft of the nose and radius, m

// The drawing's half-profile, nose to tail, m (for the reference drawing the 23 points of
// XBAL/YBAL).
std::vector<ProfilePoint> data_profile(const BalloonDrawing& d) { return d.profile; }

// Radius and slope dr/ds of the piecewise linear profile at station s (inside its range).
std::pair<double, double> radius_at(const std::vector<ProfilePoint>& prof, double s) {
  std::size_t k = 0;
  while (k + 2 < prof.size() && s > prof[k + 1].s) ++k;
  const ProfilePoint& a = prof[k];
  const ProfilePoint& b = prof[k + 1];
  const double slope = (b.r - a.r) / (b.s - a.s);
  return {a.r + slope * (s - a.s), slope};
}

// Where the piecewise linear profile first and last reaches radius h (the tail's station
// for a tail wider than h).
std::pair<double, double> stations_at_radius(const std::vector<ProfilePoint>& prof, double h) {
  const auto ends = stations_at(prof, h);
  if (!ends) bad("the load band's plane does not cut the hull");
  return *ends;
}

// Volume and centroid station of the profile's surface of revolution (sum of frustums).
std::pair<double, double> volume_and_centroid(const std::vector<ProfilePoint>& prof) {
  double volume = 0.0, moment = 0.0;
  for (std::size_t k = 0; k + 1 < prof.size(); ++k) {
    const double h = prof[k + 1].s - prof[k].s, a = prof[k].r, b = prof[k + 1].r;
    const double q = a * a + a * b + b * b;
    const double v = kPi * h / 3.0 * q;
    volume += v;
    moment += v * (prof[k].s + h * (a * a + 2.0 * a * b + 3.0 * b * b) / (4.0 * q));
  }
  return {volume, moment / volume};
}

// The drawing placed in body axes: R (station XMC on the axis) at the parameters' R.
struct Placement {
  double s_ref = 0.0;       // XMC, m
  Vec3 ref_B = Vec3::Zero();  // the parameters' R from the c.m.
  Vec3 body(double s, double y, double z_below_axis) const {
    return ref_B + Vec3(s_ref - s, y, z_below_axis);
  }
};

Mesh build_hull(const std::vector<ProfilePoint>& data, const Placement& at) {
  // Rings at the DATA's stations, long segments subdivided (same straight lines).
  std::vector<ProfilePoint> prof{data.front()};
  for (std::size_t k = 0; k + 1 < data.size(); ++k) {
    const double len = std::hypot(data[k + 1].s - data[k].s, data[k + 1].r - data[k].r);
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / kHullMaxRingSpacing)));
    for (int j = 1; j <= pieces; ++j) {
      const double u = static_cast<double>(j) / pieces;
      prof.push_back({data[k].s + u * (data[k + 1].s - data[k].s),
                      data[k].r + u * (data[k + 1].r - data[k].r)});
    }
  }
  // Smooth profile normals (n_s, n_r): mean of the adjacent segments' outward normals.
  const std::size_t n = prof.size();
  std::vector<Eigen::Vector2d> seg_normal(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k)
    seg_normal[k] = Eigen::Vector2d(-(prof[k + 1].r - prof[k].r), prof[k + 1].s - prof[k].s).normalized();
  auto normal_at = [&](std::size_t i) -> Eigen::Vector2d {
    if (i == 0) return {-1.0, 0.0};  // the nose pole: along the axis, forward
    if (i + 1 == n) return seg_normal[i - 1];
    return (seg_normal[i - 1] + seg_normal[i]).normalized();
  };

  Mesh m;
  const int N = kHullSegments;
  const auto segs = static_cast<std::uint32_t>(N);
  auto ring_point = [&](std::size_t i, int j) {
    const double phi = 2.0 * kPi * j / N;
    return at.body(prof[i].s, prof[i].r * std::cos(phi), prof[i].r * std::sin(phi));
  };
  // Body x = -s: the profile normal (n_s, n_r) is (-n_s, n_r cos phi, n_r sin phi).
  push(m, at.body(prof[0].s, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));  // nose pole, index 0
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d nn = normal_at(i);
    for (int j = 0; j < N; ++j) {
      const double phi = 2.0 * kPi * j / N;
      push(m, ring_point(i, j), Vec3(-nn.x(), nn.y() * std::cos(phi), nn.y() * std::sin(phi)));
    }
  }
  auto v = [&](std::size_t i, std::uint32_t j) {  // ring i >= 1, segment j (wraps)
    return static_cast<std::uint32_t>(1 + (i - 1) * segs + j % segs);
  };
  for (std::uint32_t j = 0; j < segs; ++j) triangle(m, 0, v(1, j), v(1, j + 1));
  for (std::size_t i = 1; i + 1 < n; ++i)
    for (std::uint32_t j = 0; j < segs; ++j) {
      // (along s) x (along phi) points outward.
      triangle(m, v(i, j), v(i + 1, j), v(i, j + 1));
      triangle(m, v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
    }
  // Tail disc: copies of the last ring facing aft (-x), the centre on the axis.
  const Vec3 aft(-1.0, 0.0, 0.0);
  const std::uint32_t centre = index_of(m);
  push(m, at.body(prof.back().s, 0.0, 0.0), aft);
  for (int j = 0; j < N; ++j) push(m, ring_point(n - 1, j), aft);
  for (std::uint32_t j = 0; j < segs; ++j)
    triangle(m, centre, centre + 1 + (j + 1) % segs, centre + 1 + j);
  m.colour = {0.90f, 0.90f, 0.87f};
  m.cull_back_faces = true;  // closed, wound outward (tested)
  return m;
}

// A closed triangular plate of thickness 2 h about the plane of a, b, c: two faces and three
// edge faces, flat normals.
void plate(Mesh& m, const Vec3& a, const Vec3& b, const Vec3& c, double h) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const std::array<Vec3, 3> p{a, b, c};
  const std::uint32_t top = index_of(m);
  for (const Vec3& q : p) push(m, q + h * n, n);
  triangle(m, top, top + 1, top + 2);
  const std::uint32_t under = index_of(m);
  for (const Vec3& q : p) push(m, q - h * n, -n);
  triangle(m, under, under + 2, under + 1);
  for (std::size_t e = 0; e < 3; ++e) {
    const Vec3& p0 = p[e];
    const Vec3& p1 = p[(e + 1) % 3];
    const Vec3 out = (p1 - p0).cross(n).normalized();  // in the plane, away from the third point
    const std::uint32_t i = index_of(m);
    push(m, p0 - h * n, out);
    push(m, p1 - h * n, out);
    push(m, p1 + h * n, out);
    push(m, p0 + h * n, out);
    triangle(m, i, i + 1, i + 2);
    triangle(m, i, i + 2, i + 3);
  }
}

Mesh build_fins(const PlanOutline& plan, const Placement& at) {
  Mesh m;
  // The half thickness: CALBALM draws the side fins edge on 0.03 ft either side of the axis.
  const double h = 0.03 * kMetresPerFoot;
  for (const auto& fin : plan.fins) {
    // Root points sunk toward the axis so no gap shows against the faceted hull.
    auto sunk = [&](const BodyPoint& q) {
      const double r = std::hypot(q.y, q.z);
      const double f = r > kFinRootSink ? (r - kFinRootSink) / r : 0.0;
      return at.body(q.s, f * q.y, f * q.z);
    };
    plate(m, sunk(fin[0]), at.body(fin[1].s, fin[1].y, fin[1].z), sunk(fin[2]), h);
  }
  m.colour = {0.78f, 0.22f, 0.16f};
  m.cull_back_faces = true;  // closed plates, wound outward (tested)
  return m;
}

// The closed curve where the plane z = depth below the axis meets the hull, sampled with
// stations clustered toward its two ends (where it turns round), and the hull's outward
// normal there.
struct BandPoint {
  Vec3 p, n;
};

std::vector<BandPoint> load_band_curve(const std::vector<ProfilePoint>& prof, double depth,
                                       const Placement& at) {
  const auto [s0, s1] = stations_at_radius(prof, depth);
  constexpr int kPerSide = 60;
  std::vector<BandPoint> side;
  for (int k = 0; k <= kPerSide; ++k) {
    const double u = 0.5 * (1.0 - std::cos(kPi * k / kPerSide));
    const double s = s0 + u * (s1 - s0);
    const auto [r_raw, slope] = radius_at(prof, s);
    const double r = std::max(r_raw, depth);
    const double y = std::sqrt(std::max(0.0, r * r - depth * depth));
    // Profile normal (-dr/ds, 1) / L; body x = -s.
    const double L = std::hypot(slope, 1.0);
    side.push_back({at.body(s, y, depth), Vec3(slope / L, y / r / L, depth / r / L)});
  }
  std::vector<BandPoint> loop(side.begin(), side.end());  // starboard, nose to tail
  for (int k = kPerSide - 1; k >= 1; --k) {                // port, tail to nose
    BandPoint q = side[static_cast<std::size_t>(k)];
    q.p.y() = -q.p.y();
    q.n.y() = -q.n.y();
    loop.push_back(q);
  }
  return loop;
}

// A point p moved onto the hull (radially, at its station) and kLoadBandOffset out, with
// the hull's outward normal there.
BandPoint onto_hull(const std::vector<ProfilePoint>& prof, const Placement& at, const Vec3& p) {
  const double s = std::clamp(at.s_ref - (p.x() - at.ref_B.x()), prof.front().s, prof.back().s);
  const Eigen::Vector2d radial = Eigen::Vector2d(p.y() - at.ref_B.y(), p.z() - at.ref_B.z()).normalized();
  const auto [r, slope] = radius_at(prof, s);
  const double L = std::hypot(slope, 1.0);
  const double out = r + kLoadBandOffset;
  return {at.body(s, out * radial.x(), out * radial.y()),
          Vec3(slope / L, radial.x() / L, radial.y() / L)};
}

Mesh build_load_band(const std::vector<ProfilePoint>& prof, const Placement& at,
                     const std::vector<BandPoint>& loop) {
  Mesh m;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const BandPoint& q = loop[i];
    const Vec3 t = (loop[(i + 1) % n].p - loop[(i + n - 1) % n].p).normalized();
    const Vec3 across = q.n.cross(t).normalized();
    // The strip's edges in the tangent plane, then laid onto the curved hull.
    for (double side : {-0.5, 0.5}) {
      const BandPoint e = onto_hull(prof, at, q.p + side * kLoadBandWidth * across);
      push(m, e.p, e.n);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = static_cast<std::uint32_t>(2 * i);
    const auto b = static_cast<std::uint32_t>(2 * ((i + 1) % n));
    // across = n x t, so (t) x (across) = n: a -> b runs along t, a -> a+1 across.
    triangle(m, a, b, a + 1);
    triangle(m, b, b + 1, a + 1);
  }
  m.colour = {0.36f, 0.30f, 0.24f};
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------

Eigen::Vector3d body_reference_point(const models::BalloonParameters& p) {
  // Mirrors sim::BalloonBody::from (sim/balloon_body.cc): ref_to_cm = (CGL, 0, CGH).
  const Vec3 ref_to_cm(p.CGL, 0.0, p.CGH);
  return -ref_to_cm;
}

Eigen::Vector3d body_confluence_point(const models::BalloonParameters& p) {
  // Mirrors sim::BalloonBody::from: confluence = (TLR, 0, TTR) - ref_to_cm.
  const Vec3 ref_to_cm(p.CGL, 0.0, p.CGH);
  return Vec3(p.TLR, 0.0, p.TTR) - ref_to_cm;
}

BalloonGeometry BalloonGeometry::from(const models::BalloonParameters& p) {
  for (double v : {p.CGL, p.CGH, p.TLR, p.TTR, p.CBAR, p.BLR, p.S})
    if (!std::isfinite(v)) bad("the balloon's placement parameters must be finite");
  return from(p, balloon_drawing(p));
}

BalloonGeometry BalloonGeometry::from(const models::BalloonParameters& p,
                                      const BalloonDrawing& drawing) {
  for (double v : {p.CGL, p.CGH, p.TLR, p.TTR, p.CBAR, p.BLR, p.S})
    if (!std::isfinite(v)) bad("the balloon's placement parameters must be finite");
  if (drawing.profile.size() < 2) bad("the drawing has no hull profile");
  BalloonGeometry g;
  g.reference_point_B = body_reference_point(p);
  g.confluence_B = body_confluence_point(p);

  const SideOutline& side = drawing.side;
  const PlanOutline& plan = drawing.plan;
  const Placement at{plan.reference_point.s, g.reference_point_B};
  const std::vector<ProfilePoint> prof = data_profile(drawing);
  g.source = drawing.source;
  g.description = drawing.description;

  g.hull = build_hull(prof, at);
  g.fins = build_fins(plan, at);
  const double band_depth = plan.load_band.front().z;
  g.load_band = build_load_band(prof, at, load_band_curve(prof, band_depth, at));

  const BodyPoint& drawn_conf = plan.bridle[0][1];
  g.drawing_confluence_B = at.body(drawn_conf.s, drawn_conf.y, drawn_conf.z);
  for (const auto& vee : plan.bridle)
    for (std::size_t end : {std::size_t{0}, std::size_t{2}}) {
      Polyline line;
      line.points = {to_f(at.body(vee[end].s, vee[end].y, vee[end].z)), to_f(g.confluence_B)};
      line.colour = {0.20f, 0.20f, 0.22f};
      line.width_px = 1.5f;
      g.bridle.push_back(line);
    }

  g.nose_B = at.body(prof.front().s, 0.0, 0.0);
  g.tail_B = at.body(prof.back().s, 0.0, 0.0);
  g.hull_length_m = prof.back().s - prof.front().s;
  double r_max = 0.0;
  for (const ProfilePoint& q : prof) r_max = std::max(r_max, q.r);
  g.max_diameter_m = 2.0 * r_max;
  const auto [volume, centroid_s] = volume_and_centroid(prof);
  g.hull_volume_m3 = volume;
  g.drawing_cm_B = at.body(plan.centre_of_mass.s, plan.centre_of_mass.y, plan.centre_of_mass.z);

  // The findings, computed for this parameter set.
  const double ft = kMetresPerFoot;
  const Vec3 cm_off = g.drawing_cm_B;  // the drawing's c.m. seen from the parameters' c.m.
  g.notes.push_back(fmt::format(
      "placement: the drawing's reference point XMC ({:.2f} ft from the nose, on the axis) is put "
      "at the parameters' R = ({:.3f}, 0, {:.3f}) m from the c.m. (-CGL, 0, -CGH)",
      at.s_ref / ft, g.reference_point_B.x(), g.reference_point_B.z()));
  g.notes.push_back(fmt::format(
      "c.m.: the drawing's XCG ({:.2f} ft, {:.2f} ft below the axis) is {:.3f} ft = {:.3f} m ahead "
      "of and {:.3f} m below R, the parameters' c.m. CGL = {:.3f} m ahead and CGH = {:.3f} m "
      "below: the drawing's c.m. lies {:.3f} m {} and {:.3f} m {} the parameters' c.m.",
      plan.centre_of_mass.s / ft, plan.centre_of_mass.z / ft,
      (at.s_ref - plan.centre_of_mass.s) / ft, at.s_ref - plan.centre_of_mass.s,
      plan.centre_of_mass.z, p.CGL, p.CGH, std::abs(cm_off.x()), cm_off.x() < 0 ? "aft of" : "ahead of",
      std::abs(cm_off.z()), cm_off.z() < 0 ? "above" : "below"));
  const Vec3 conf_off = g.drawing_confluence_B - g.confluence_B;
  g.notes.push_back(fmt::format(
      "confluence: the drawing's point ({:.2f} ft, {:.2f} ft below the axis) is {:.4f} m ahead of "
      "and {:.4f} m below R, against TLR = {:.3f} m and TTR = {:.3f} m: {:+.4f} m forward, "
      "{:+.4f} m down ({:.4f} m apart); the bridle lines end at the parameters' point",
      drawn_conf.s / ft, drawn_conf.z / ft, at.s_ref - drawn_conf.s, drawn_conf.z, p.TLR, p.TTR,
      conf_off.x(), conf_off.z(), conf_off.norm()));
  g.notes.push_back(fmt::format(
      "hull: length {:.3f} m ({:.2f} ft) against CBAR = {:.3f} m ({:+.3f} m); largest diameter "
      "{:.3f} m ({:.2f} ft); fins reach {:.3f} m ({:.2f} ft) aft of the nose",
      g.hull_length_m, g.hull_length_m / ft, p.CBAR, g.hull_length_m - p.CBAR, g.max_diameter_m,
      g.max_diameter_m / ft,
      plan.fins[0][1].s, plan.fins[0][1].s / ft));
  g.notes.push_back(fmt::format(
      "volume: the profile's surface of revolution holds {:.2f} m^3 against S^(3/2) = {:.2f} m^3 "
      "({:+.1f} %); its centroid is {:.3f} m ahead of R against BLR = {:.3f} m ({:+.3f} m)",
      volume, std::pow(p.S, 1.5), 100.0 * (volume / std::pow(p.S, 1.5) - 1.0),
      at.s_ref - centroid_s, p.BLR, at.s_ref - centroid_s - p.BLR));
  const auto [band_s0, band_s1] = stations_at_radius(prof, band_depth);
  g.notes.push_back(fmt::format(
      "load band: the plane {:.2f} ft below the axis meets the hull from {:.3f} to {:.3f} ft; "
      "the DATA give {:.2f} to {:.2f} ft (CALBLM2) and {:.2f} to {:.2f} ft (CALBALM)",
      band_depth / ft, band_s0 / ft, band_s1 / ft, plan.load_band.front().s / ft,
      plan.load_band[kHullTail].s / ft, side.load_band.front().s / ft,
      side.load_band.back().s / ft));
  g.notes.push_back(
      "fins: four (upper, starboard, lower, port), as both listings' DATA show");
  if (!drawing.description.empty()) g.notes.push_back(drawing.description);
  return g;
}

// ---------------------------------------------------------------------------------------
// Bounds.

void Bounds::extend(const Eigen::Vector3d& p, double pad) {
  lo = lo.cwiseMin(p - Vec3::Constant(pad));
  hi = hi.cwiseMax(p + Vec3::Constant(pad));
}

void Bounds::extend(const Bounds& other) {
  if (other.empty()) return;
  lo = lo.cwiseMin(other.lo);
  hi = hi.cwiseMax(other.hi);
}

void Bounds::extend(std::span<const Eigen::Vector3d> points, double pad) {
  for (const Vec3& p : points) extend(p, pad);
}

std::array<Eigen::Vector3d, 8> Bounds::corners() const {
  std::array<Vec3, 8> c;
  for (int k = 0; k < 8; ++k)
    c[static_cast<std::size_t>(k)] = Vec3((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                          (k & 4) ? hi.z() : lo.z());
  return c;
}

void extend_by_balloon(Bounds& b, const BalloonGeometry& g, const Eigen::Vector3d& cm_E,
                       const Eigen::Quaterniond& q_EB) {
  const Eigen::Matrix3d R = rotation(q_EB, "extend_by_balloon");
  for (const Mesh* m : g.meshes())
    for (const Vec3f& p : m->positions) b.extend(cm_E + R * to_d(p));
  for (const Polyline& l : g.bridle)
    for (const Vec3f& p : l.points) b.extend(cm_E + R * to_d(p));
}

// ---------------------------------------------------------------------------------------
// Frame building.

void add_balloon(Frame3d& frame, const BalloonGeometry& g, const Eigen::Vector3d& cm_E,
                 const Eigen::Quaterniond& q_EB, float alpha, std::optional<Rgb> tint) {
  if (!finite(cm_E)) bad("add_balloon: the c.m. position is not finite");
  const Eigen::Matrix3d R = rotation(q_EB, "add_balloon");
  for (const Mesh* body : g.meshes()) {
    Mesh m = *body;
    for (Vec3f& p : m.positions) p = to_f(cm_E + R * to_d(p));
    for (Vec3f& n : m.normals) n = to_f((R * to_d(n)).normalized());
    m.alpha = alpha;
    if (tint) m.colour = mix(m.colour, *tint);
    frame.meshes.push_back(std::move(m));
  }
  for (const Polyline& body : g.bridle) {
    Polyline l = body;
    for (Vec3f& p : l.points) p = to_f(cm_E + R * to_d(p));
    l.alpha = alpha;
    if (tint) l.colour = mix(l.colour, *tint);
    frame.lines.push_back(std::move(l));
  }
}

void add_tether(Frame3d& frame, const std::vector<Eigen::Vector3d>& nodes_E, double diameter_m,
                double min_visible_m) {
  if (!(diameter_m >= 0.0) || !std::isfinite(diameter_m) || !(min_visible_m >= 0.0) ||
      !std::isfinite(min_visible_m))
    bad(fmt::format("add_tether: diameter {} m and least visible diameter {} m must be finite "
                    "and not negative", diameter_m, min_visible_m));
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < nodes_E.size(); ++i) {
    if (!finite(nodes_E[i])) bad(fmt::format("add_tether: node {} is not finite", i));
    if (pts.empty() || (nodes_E[i] - pts.back()).norm() > 1e-9) pts.push_back(nodes_E[i]);
  }
  const double r = 0.5 * std::max(diameter_m, min_visible_m);
  if (pts.size() < 2 || !(r > 0.0)) return;
  Mesh m = tube(pts, r, kTubeSegments);
  m.colour = {0.25f, 0.22f, 0.20f};
  frame.meshes.push_back(std::move(m));
}

void add_winch(Frame3d& frame, const Eigen::Vector3d& winch_E, double size_m) {
  if (!finite(winch_E) || !(size_m > 0.0) || !std::isfinite(size_m))
    bad("add_winch: the position must be finite and the size positive");
  const double s = size_m;
  Mesh base;
  // A base 1 x 0.8 x 0.4 size on the ground (z from 0 up to -0.4 s), centred on the winch.
  box(base, winch_E + Vec3(0.0, 0.0, -0.2 * s), Vec3(0.5 * s, 0.4 * s, 0.2 * s));
  base.colour = {0.35f, 0.40f, 0.45f};
  frame.meshes.push_back(std::move(base));
  // The drum across the top, axis along y.
  const Vec3 axis_centre = winch_E + Vec3(0.0, 0.0, -0.65 * s);
  const Vec3 half(0.0, 0.3 * s, 0.0);
  Mesh drum = tube({axis_centre - half, axis_centre + half}, 0.25 * s, 24);
  disc(drum, axis_centre + half, Vec3::UnitY(), 0.25 * s, 24);
  disc(drum, axis_centre - half, -Vec3::UnitY(), 0.25 * s, 24);
  drum.colour = {0.55f, 0.50f, 0.30f};
  frame.meshes.push_back(std::move(drum));
}

void add_ground_grid(Frame3d& frame, const Bounds& motion_bounds, double spacing_m,
                     double margin_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m) || !(margin_m >= 0.0) ||
      !std::isfinite(margin_m))
    bad("add_ground_grid: the spacing must be positive and the margin not negative");
  Bounds area = motion_bounds;
  area.extend(Vec3::Zero());  // the winch
  if (!area.lo.allFinite() || !area.hi.allFinite()) bad("add_ground_grid: the bounds are not finite");
  const double x0 = std::floor((area.lo.x() - margin_m) / spacing_m) * spacing_m;
  const double x1 = std::ceil((area.hi.x() + margin_m) / spacing_m) * spacing_m;
  const double y0 = std::floor((area.lo.y() - margin_m) / spacing_m) * spacing_m;
  const double y1 = std::ceil((area.hi.y() + margin_m) / spacing_m) * spacing_m;

  Mesh ground;  // seen from above (-z): e1 = x, e2 = -y gives x cross (-y) = -z
  quad(ground, Vec3::Zero(), Vec3::UnitX(), -Vec3::UnitY(), kGroundHalfSize, kGroundHalfSize);
  ground.colour = kGroundColour;
  frame.meshes.push_back(std::move(ground));

  // The fade: from the area's edge out to `fade` beyond it.
  const double fade = std::max(kGridFadeMin, kGridFadeScale * std::max(x1 - x0, y1 - y0));
  const double fx0 = std::floor((x0 - fade) / spacing_m) * spacing_m;
  const double fx1 = std::ceil((x1 + fade) / spacing_m) * spacing_m;
  const double fy0 = std::floor((y0 - fade) / spacing_m) * spacing_m;
  const double fy1 = std::ceil((y1 + fade) / spacing_m) * spacing_m;
  const auto alpha_at = [&](double x, double y) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    return static_cast<float>(std::max(0.0, 1.0 - std::hypot(dx, dy) / fade));
  };
  constexpr double kLift = -0.02;  // lines 2 cm above the plane
  const Rgb grid{0.62f, 0.66f, 0.60f}, axis{0.35f, 0.38f, 0.34f};
  // One line from a to b (along x or y), a point every spacing, each with its fade.
  auto line = [&](const Vec3& a, const Vec3& b, bool on_axis) {
    Polyline l;
    const auto steps = std::max(1L, static_cast<long>(std::lround((b - a).norm() / spacing_m)));
    for (long k = 0; k <= steps; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / static_cast<double>(steps));
      l.points.push_back(to_f(Vec3(p.x(), p.y(), kLift)));
      l.point_alpha.push_back(alpha_at(p.x(), p.y()));
    }
    l.colour = on_axis ? axis : grid;
    l.width_px = on_axis ? 2.0f : 1.0f;
    frame.lines.push_back(std::move(l));
  };
  const auto nx = static_cast<long>(std::lround((fx1 - fx0) / spacing_m));
  const auto ny = static_cast<long>(std::lround((fy1 - fy0) / spacing_m));
  for (long i = 0; i <= nx; ++i) {
    const double x = fx0 + static_cast<double>(i) * spacing_m;
    if (alpha_at(x, 0.5 * (y0 + y1)) <= 0.0f) continue;  // wholly faded out
    line(Vec3(x, fy0, 0.0), Vec3(x, fy1, 0.0), std::abs(x) < 0.5 * spacing_m);
  }
  for (long j = 0; j <= ny; ++j) {
    const double y = fy0 + static_cast<double>(j) * spacing_m;
    if (alpha_at(0.5 * (x0 + x1), y) <= 0.0f) continue;
    line(Vec3(fx0, y, 0.0), Vec3(fx1, y, 0.0), std::abs(y) < 0.5 * spacing_m);
  }
}

void add_wind_arrow(Frame3d& frame, const Eigen::Vector3d& cm_E, double length_m,
                    double clearance_m) {
  if (!finite(cm_E) || !(length_m > 0.0) || !std::isfinite(length_m) || !std::isfinite(clearance_m))
    bad("add_wind_arrow: the position must be finite and the length positive");
  const Vec3 tip = cm_E - clearance_m * Vec3::UnitX();
  const Vec3 tail = tip - length_m * Vec3::UnitX();
  const double head = 0.25 * length_m;
  const Vec3 head_base = tip - head * Vec3::UnitX();
  const double shaft_r = 0.025 * length_m;
  Mesh m = tube({tail, head_base}, shaft_r, 16);
  disc(m, tail, -Vec3::UnitX(), shaft_r, 16);
  cone(m, head_base, tip, 0.08 * length_m, 24);
  m.colour = {0.20f, 0.45f, 0.85f};
  frame.meshes.push_back(std::move(m));
}

void add_body_axes(Frame3d& frame, const Eigen::Vector3d& cm_E, const Eigen::Quaterniond& q_EB,
                   double length_m) {
  if (!finite(cm_E)) bad("add_body_axes: the c.m. position is not finite");
  const Eigen::Matrix3d R = rotation(q_EB, "add_body_axes");
  const std::array<Rgb, 3> colours{Rgb{0.85f, 0.15f, 0.10f}, Rgb{0.10f, 0.65f, 0.15f},
                                   Rgb{0.10f, 0.25f, 0.85f}};
  for (int k = 0; k < 3; ++k) {
    Polyline l;
    l.points = {to_f(cm_E), to_f(cm_E + length_m * R.col(k))};
    l.colour = colours[static_cast<std::size_t>(k)];
    l.width_px = 3.0f;
    frame.lines.push_back(std::move(l));
  }
}

void add_trace(Frame3d& frame, const std::vector<Eigen::Vector3d>& cm_history_E, Rgb colour,
               float width_px) {
  if (cm_history_E.size() < 2) return;
  Polyline l;
  for (std::size_t i = 0; i < cm_history_E.size(); ++i) {
    if (!finite(cm_history_E[i])) bad(fmt::format("add_trace: point {} is not finite", i));
    l.points.push_back(to_f(cm_history_E[i]));
  }
  l.colour = colour;
  l.width_px = width_px;
  frame.lines.push_back(std::move(l));
}

// ---------------------------------------------------------------------------------------
// Cameras.

namespace {

struct Fit {
  double tan_x = 0.0, tan_y = 0.0;  // half-field tangents shrunk by the margin
};

// The least distance d such that with the eye at target - d f, every corner c of the box
// projects inside the shrunk field: with r = c - target in the camera's axes (s right, u up,
// f forward), depth r.f + d >= |r.s| / tan_x, >= |r.u| / tan_y and >= min_depth.
double fit_distance(const std::array<Vec3, 8>& corners, const Vec3& target, const Vec3& f,
                    const Vec3& up, const Fit& fit) {
  constexpr double kMinDepth = 1.0;  // m: no corner closer to the eye than this
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  double d = 0.0;
  for (const Vec3& c : corners) {
    const Vec3 r = c - target;
    const double depth = r.dot(f);
    d = std::max({d, std::abs(r.dot(s)) / fit.tan_x - depth, std::abs(r.dot(u)) / fit.tan_y - depth,
                  kMinDepth - depth});
  }
  return d;
}

Camera look(const Vec3& target, const Vec3& f, const Vec3& up, double d,
            const std::array<Vec3, 8>& corners) {
  Camera c;
  const Vec3 eye = target - d * f;
  c.eye = to_f(eye);
  c.target = to_f(target);
  c.up = to_f(up);
  double near = std::numeric_limits<double>::infinity(), far = 0.0;
  for (const Vec3& k : corners) {
    const double depth = (k - eye).dot(f);
    near = std::min(near, depth);
    far = std::max(far, depth);
  }
  c.near_m = static_cast<float>(std::max(0.05, 0.2 * near));
  // Room for the ground plane, which reaches kGroundHalfSize from the winch (the horizon).
  c.far_m = static_cast<float>(std::max(far, 0.0) + 3.0 * kGroundHalfSize);
  return c;
}

// Unit direction from the box centre to the orbiting eye at azimuth psi (rad): psi = 0 on the
// -y side (where side looks from), psi = pi/2 downwind (+x).
Vec3 orbit_offset(double psi) {
  const double el = kOrbitElevationDeg * kDeg;
  return Vec3(std::cos(el) * std::sin(psi), -std::cos(el) * std::cos(psi), -std::sin(el));
}

constexpr std::array<std::string_view, 5> kCameraNames = {"side", "front", "plan", "chase",
                                                          "orbit"};

}  // namespace

double orbit_azimuth_deg(double t, double orbit_deg_per_s) {
  if (!std::isfinite(t) || !std::isfinite(orbit_deg_per_s))
    bad(fmt::format("orbit: t {} s and the orbit speed {} deg/s must be finite", t,
                    orbit_deg_per_s));
  return orbit_deg_per_s * t;
}

Camera frame_camera(CameraKind kind, const Bounds& motion_bounds, int width, int height, double t,
                    double orbit_deg_per_s, const Eigen::Vector3d& cm_E) {
  if (motion_bounds.empty()) bad("frame_camera: the motion bounds are empty");
  if (!motion_bounds.lo.allFinite() || !motion_bounds.hi.allFinite())
    bad("frame_camera: the motion bounds are not finite");
  if (width <= 0 || height <= 0)
    bad(fmt::format("frame_camera: image size {} x {} px must be positive", width, height));
  // A box of no extent (one point) is framed as a box 1 m across.
  const Vec3 mid = motion_bounds.centre();
  const Vec3 half = (0.5 * motion_bounds.size()).cwiseMax(Vec3::Constant(0.5));
  Bounds box;
  box.lo = mid - half;
  box.hi = mid + half;
  const auto corners = box.corners();

  const Camera defaults;
  const double tan_half = std::tan(0.5 * defaults.fov_y_deg * kDeg);
  const double aspect = static_cast<double>(width) / height;
  const Fit fit{tan_half * aspect * (1.0 - 2.0 * kFrameMargin), tan_half * (1.0 - 2.0 * kFrameMargin)};
  const Vec3 up_alt(0.0, 0.0, -1.0);

  auto centred = [&](const Vec3& f, const Vec3& up) {
    const Vec3 target = box.centre();
    return look(target, f, up, fit_distance(corners, target, f, up, fit), corners);
  };
  switch (kind) {
    case CameraKind::side:
      return centred(Vec3::UnitY(), up_alt);
    case CameraKind::front:
      return centred(Vec3::UnitX(), up_alt);
    case CameraKind::plan:
      return centred(Vec3::UnitZ(), Vec3::UnitY());
    case CameraKind::chase: {
      if (!finite(cm_E)) bad("frame_camera: chase: the c.m. position is not finite");
      const double el = kChaseElevationDeg * kDeg, az = kChaseAzimuthDeg * kDeg;
      const Vec3 offset(std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), -std::sin(el));
      const Vec3 f = -offset;
      return look(cm_E, f, up_alt, fit_distance(corners, cm_E, f, up_alt, fit), corners);
    }
    case CameraKind::orbit: {
      const double psi = orbit_azimuth_deg(t, orbit_deg_per_s) * kDeg;
      const Vec3 target = box.centre();
      double d = 0.0;
      for (int k = 0; k < kOrbitSamples; ++k)
        d = std::max(d, fit_distance(corners, target, -orbit_offset(2.0 * kPi * k / kOrbitSamples),
                                     up_alt, fit));
      const Vec3 f = -orbit_offset(std::remainder(psi, 2.0 * kPi));
      d = std::max(d, fit_distance(corners, target, f, up_alt, fit));
      return look(target, f, up_alt, d, corners);
    }
  }
  bad("frame_camera: unknown camera kind");
}

CameraKind inset_camera_kind(CameraKind main) {
  return main == CameraKind::front || main == CameraKind::plan ? main : CameraKind::side;
}

Viewport inset_viewport(int width, int height) {
  if (width <= 0 || height <= 0)
    bad(fmt::format("inset_viewport: image size {} x {} px must be positive", width, height));
  const int margin = std::max(2, static_cast<int>(std::lround(kInsetMargin * height)));
  int w = std::max(1, static_cast<int>(std::lround(kInsetWidth * width)));
  int h = std::max(1, static_cast<int>(std::lround(w / kInsetAspect)));
  // A tall image: the inset no higher than kInsetWidth of its height either.
  if (h > kInsetWidth * height) {
    h = std::max(1, static_cast<int>(std::lround(kInsetWidth * height)));
    w = std::max(1, static_cast<int>(std::lround(h * kInsetAspect)));
  }
  return {std::max(0, width - margin - w), std::max(0, height - margin - h), w, h};
}

std::optional<CameraKind> parse_camera(std::string_view name) {
  for (std::size_t i = 0; i < kCameraNames.size(); ++i) {
    const std::string_view known = kCameraNames[i];
    if (known.size() == name.size() &&
        std::equal(known.begin(), known.end(), name.begin(), [](char a, char b) {
          return a == std::tolower(static_cast<unsigned char>(b));
        }))
      return static_cast<CameraKind>(i);
  }
  return std::nullopt;
}

std::span<const std::string_view> camera_names() { return kCameraNames; }

std::string_view camera_name(CameraKind kind) {
  const auto i = static_cast<std::size_t>(kind);
  if (i >= kCameraNames.size()) bad("camera_name: unknown camera kind");
  return kCameraNames[i];
}

}  // namespace kytoon::render
