#include "render/balloon_outline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kytoon::render {

namespace {

// The DATA statements of the two listings, in feet, with the listings' names.

// Hull half-profile, both programs (NB = 23): station from the nose, radius.
constexpr std::array<double, 23> kXBAL = {0.,   .01,  .07,  .2,   .33,  .5,   .67,  1.,
                                          1.33, 1.67, 2.,   2.33, 2.67, 3.,   3.33, 4.,
                                          4.67, 5.33, 6.67, 8.,   9.33, 10.51, 25.};
constexpr std::array<double, 23> kYBAL = {0.,   .12,  .45,  .95,  1.33, 1.72, 2.03, 2.52,
                                          2.88, 3.18, 3.42, 3.63, 3.77, 3.87, 3.95, 4.06,
                                          4.14, 4.18, 4.13, 3.99, 3.78, 3.57, .33};

// CALBALM (side view; y up).
constexpr std::array<double, 12> kXFIN_side = {17.22, 25.93, 25.,    25., 17.22, 17.22,
                                               25.93, 25.93, 25.,    25., 25.93, 17.22};
constexpr std::array<double, 12> kYFIN_side = {2.07, 4.25, .3,  .03,  .03,   -.03,
                                               -.03, .03,  .03, -.33, -4.25, -2.07};
constexpr std::array<double, 2> kXLBAND_side = {.88, 15.97};
constexpr std::array<double, 2> kYLBAND_side = {-2.33, -2.33};
constexpr std::array<double, 3> kXTET_side = {2.6, 4.13, 13.94};
constexpr std::array<double, 3> kYTET_side = {-2.33, -12.51, -2.33};
constexpr double kXMC = 15.42, kYMC = 0.0;            // both programs
constexpr double kXCG = 14.32, kYCG_side = -.29;      // CALBALM (y up)

// CALBLM2 (y lateral, z down).
constexpr std::array<double, 16> kXFIN = {17.22, 25.93, 25., 17.22, 17.22, 25.93, 25., 17.22,
                                          17.22, 25.93, 25., 17.22, 17.22, 25.93, 25., 17.22};
constexpr std::array<double, 16> kYFIN = {0., 0., 0., 0., 2.07,  4.25,  .33,  2.08,
                                          0., 0., 0., 0., -2.07, -4.25, -.33, -2.07};
constexpr std::array<double, 16> kZFIN = {-2.07, -4.25, -.33, -2.07, 0., 0., 0., 0.,
                                          2.07,  4.25,  .33,  2.07,  0., 0., 0., 0.};
constexpr std::array<double, 23> kXLBAND = {.89,  .92,  1.,   1.23, 1.67,  2.,  2.33, 2.67,
                                            3.,   3.23, 4.,   4.67, 5.33,  6.67, 8.,  9.33,
                                            10.51, 12., 14.,  15.,  15.73, 15.98, 16.06};
constexpr std::array<double, 23> kYLBAND = {0.,   .25,  .95,  1.69, 2.16, 2.5,  2.78, 2.96,
                                            3.09, 3.19, 3.32, 3.42, 3.47, 3.41, 3.23, 2.97,
                                            2.7,  2.25, 1.53, 1.07, .63,  .27,  0.};
constexpr double kZLBAND = 2.333333333333333;
constexpr std::array<double, 6> kXTET = {2.64, 4.13, 2.64, 13.79, 4.13, 13.79};
constexpr std::array<double, 6> kYTET = {2.93, 0., -2.93, 1.62, 0., -1.62};
constexpr std::array<double, 6> kZTET = {2.33, 12.51, 2.33, 2.33, 12.51, 2.33};
constexpr double kYCG = 0.0, kZCG = .29;              // CALBLM2 (z down)

constexpr double m(double feet) { return feet * kMetresPerFoot; }

template <std::size_t N>
std::vector<SidePoint> side(const std::array<double, N>& xs, const std::array<double, N>& ys) {
  std::vector<SidePoint> v;
  for (std::size_t i = 0; i < N; ++i) v.push_back({m(xs[i]), m(ys[i])});
  return v;
}

// The listings' reflection: points 1..N, then N..1 with the lateral (or vertical) coordinate
// negated.
template <typename Point, typename Make>
std::vector<Point> reflected(std::size_t n, Make make) {
  std::vector<Point> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(make(i, 1.0));
  for (std::size_t i = n; i-- > 0;) v.push_back(make(i, -1.0));
  return v;
}

SideOutline make_side() {
  SideOutline o;
  o.hull = reflected<SidePoint>(kXBAL.size(), [](std::size_t i, double sign) {
    return SidePoint{m(kXBAL[i]), sign * m(kYBAL[i])};
  });
  o.fins = side(kXFIN_side, kYFIN_side);
  o.load_band = side(kXLBAND_side, kYLBAND_side);
  o.bridle = side(kXTET_side, kYTET_side);
  o.reference_point = {m(kXMC), m(kYMC)};
  o.centre_of_mass = {m(kXCG), m(kYCG_side)};
  return o;
}

PlanOutline make_plan() {
  PlanOutline o;
  o.hull = reflected<BodyPoint>(kXBAL.size(), [](std::size_t i, double sign) {
    return BodyPoint{m(kXBAL[i]), sign * m(kYBAL[i]), 0.0};
  });
  for (std::size_t f = 0; f < 4; ++f)
    for (std::size_t j = 0; j < 4; ++j) {
      const std::size_t i = 4 * f + j;
      o.fins[f].push_back({m(kXFIN[i]), m(kYFIN[i]), m(kZFIN[i])});
    }
  o.load_band = reflected<BodyPoint>(kXLBAND.size(), [](std::size_t i, double sign) {
    return BodyPoint{m(kXLBAND[i]), sign * m(kYLBAND[i]), m(kZLBAND)};
  });
  for (std::size_t v = 0; v < 2; ++v)
    for (std::size_t j = 0; j < 3; ++j) {
      const std::size_t i = 3 * v + j;
      o.bridle[v].push_back({m(kXTET[i]), m(kYTET[i]), m(kZTET[i])});
    }
  o.reference_point = {m(kXMC), m(kYMC), 0.0};
  o.centre_of_mass = {m(kXCG), m(kYCG), m(kZCG)};
  return o;
}

}  // namespace

const SideOutline& calbalm_outline() {
  static const SideOutline outline = make_side();
  return outline;
}

const PlanOutline& calblm2_outline() {
  static const PlanOutline outline = make_plan();
  return outline;
}

// ---------------------------------------------------------------------------------------
// Drawings of other balloons.

namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void bad_drawing(const std::string& what) {
  throw std::invalid_argument("balloon drawing: " + what);
}

std::vector<HullStation> lrc_profile() {
  std::vector<HullStation> v;
  for (std::size_t i = 0; i < kXBAL.size(); ++i) v.push_back({m(kXBAL[i]), m(kYBAL[i])});
  return v;
}

// Radius of the straight-segment profile at station s (clamped to its range).
double radius_at(std::span<const HullStation> prof, double s) {
  s = std::clamp(s, prof.front().s, prof.back().s);
  std::size_t k = 0;
  while (k + 2 < prof.size() && s > prof[k + 1].s) ++k;
  const HullStation& a = prof[k];
  const HullStation& b = prof[k + 1];
  return a.r + (b.r - a.r) * (s - a.s) / (b.s - a.s);
}

void fill_sizes(BalloonDrawing& d) {
  d.length_m = d.profile.back().s - d.profile.front().s;
  d.max_radius_m = 0.0;
  for (const HullStation& q : d.profile) d.max_radius_m = std::max(d.max_radius_m, q.r);
  std::tie(d.volume_m3, d.centroid_s) = profile_volume_and_centroid(d.profile);
}

// The hull outlines of both views from the half-profile (the listings' reflection).
void set_hull_outlines(BalloonDrawing& d) {
  const std::size_t n = d.profile.size();
  d.side.hull = reflected<SidePoint>(n, [&](std::size_t i, double sign) {
    return SidePoint{d.profile[i].s, sign * d.profile[i].r};
  });
  d.plan.hull = reflected<BodyPoint>(n, [&](std::size_t i, double sign) {
    return BodyPoint{d.profile[i].s, sign * d.profile[i].r, 0.0};
  });
  d.tail = n - 1;
}

// Every point of the LRC drawing scaled: stations by `ax`, heights and offsets by `rad`.
void scale_outlines(BalloonDrawing& d, double ax, double rad) {
  const SideOutline& side = calbalm_outline();
  const PlanOutline& plan = calblm2_outline();
  auto sp = [&](const SidePoint& q) { return SidePoint{ax * q.s, rad * q.h}; };
  auto bp = [&](const BodyPoint& q) { return BodyPoint{ax * q.s, rad * q.y, rad * q.z}; };
  auto all_side = [&](const std::vector<SidePoint>& v) {
    std::vector<SidePoint> out;
    for (const auto& q : v) out.push_back(sp(q));
    return out;
  };
  auto all_body = [&](const std::vector<BodyPoint>& v) {
    std::vector<BodyPoint> out;
    for (const auto& q : v) out.push_back(bp(q));
    return out;
  };
  d.side.hull = all_side(side.hull);
  d.side.fins = all_side(side.fins);
  d.side.load_band = all_side(side.load_band);
  d.side.bridle = all_side(side.bridle);
  d.side.reference_point = sp(side.reference_point);
  d.side.centre_of_mass = sp(side.centre_of_mass);
  d.plan.hull = all_body(plan.hull);
  for (std::size_t f = 0; f < 4; ++f) d.plan.fins[f] = all_body(plan.fins[f]);
  d.plan.load_band = all_body(plan.load_band);
  for (std::size_t v = 0; v < 2; ++v) d.plan.bridle[v] = all_body(plan.bridle[v]);
  d.plan.reference_point = bp(plan.reference_point);
  d.plan.centre_of_mass = bp(plan.centre_of_mass);
  d.profile.clear();
  for (const HullStation& q : lrc_profile()) d.profile.push_back({ax * q.s, rad * q.r});
}

// The parameters' c.m. (CGL ahead of and CGH below R) and confluence point (TLR ahead of
// and TTR below R), R on the axis at the drawing's reference station.
void place_parameters_points(BalloonDrawing& d, const models::BalloonParameters& p) {
  const double s_ref = d.plan.reference_point.s;
  d.side.centre_of_mass = {s_ref - p.CGL, -p.CGH};
  d.plan.centre_of_mass = {s_ref - p.CGL, 0.0, p.CGH};
  d.side.bridle[1] = {s_ref - p.TLR, -p.TTR};
  for (auto& vee : d.plan.bridle) vee[1] = {s_ref - p.TLR, 0.0, p.TTR};
}

std::string number(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

std::optional<std::pair<double, double>> stations_at(std::span<const HullStation> prof, double h) {
  std::optional<double> first, last;
  for (std::size_t k = 0; k + 1 < prof.size(); ++k) {
    const HullStation& a = prof[k];
    const HullStation& b = prof[k + 1];
    if ((a.r - h) * (b.r - h) > 0.0 || a.r == b.r) continue;
    const double s = a.s + (h - a.r) / (b.r - a.r) * (b.s - a.s);
    if (!first) first = s;
    last = s;
  }
  if (!first) return std::nullopt;
  // A tail wider than h: the plane meets the tail's disc, the band ends at the tail.
  if (prof.back().r > h) last = prof.back().s;
  if (!(*last > *first)) return std::nullopt;
  return std::pair{*first, *last};
}

std::optional<std::string> hull_table_problem(std::span<const HullStation> t,
                                              std::optional<std::size_t>* index) {
  auto at = [&](std::size_t i, std::string what) -> std::optional<std::string> {
    if (index) *index = i;
    return what;
  };
  if (index) index->reset();
  if (t.size() < kMinHullStations)
    return fmt::format("{} station{}; a hull table needs at least {} [s, r] pairs, nose to tail",
                       t.size(), t.size() == 1 ? "" : "s", kMinHullStations);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i].s) || !std::isfinite(t[i].r))
      return at(i, fmt::format("the station [{}, {}] is not finite", t[i].s, t[i].r));
  if (t[0].s != 0.0 || t[0].r != 0.0)
    return at(0, fmt::format("the first station is [{}, {}]; expected [0, 0]: stations are "
                             "measured from the nose, where the hull closes on the axis",
                             t[0].s, t[0].r));
  double r_max = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && !(t[i].s > t[i - 1].s))
      return at(i, fmt::format("s = {} m is not aft of the station before it (s = {} m); "
                               "expected stations increasing from the nose to the tail",
                               t[i].s, t[i - 1].s));
    if (t[i].r < 0.0)
      return at(i, fmt::format("radius {} m at s = {} m; expected a radius >= 0", t[i].r, t[i].s));
    r_max = std::max(r_max, t[i].r);
  }
  if (!(r_max > 0.0)) return std::string("every radius is 0; expected a hull with some volume");
  return std::nullopt;
}

std::pair<double, double> profile_volume_and_centroid(std::span<const HullStation> prof) {
  double volume = 0.0, moment = 0.0;
  for (std::size_t k = 0; k + 1 < prof.size(); ++k) {
    const double h = prof[k + 1].s - prof[k].s, a = prof[k].r, b = prof[k + 1].r;
    const double q = a * a + a * b + b * b;
    if (q == 0.0) continue;
    const double v = kPi * h / 3.0 * q;
    volume += v;
    moment += v * (prof[k].s + h * (a * a + 2.0 * a * b + 3.0 * b * b) / (4.0 * q));
  }
  return {volume, volume > 0.0 ? moment / volume : 0.0};
}

const BalloonDrawing& reference_drawing() {
  static const BalloonDrawing d = [] {
    BalloonDrawing r;
    r.source = HullSource::reference;
    r.side = calbalm_outline();
    r.plan = calblm2_outline();
    r.profile = lrc_profile();
    r.tail = kHullTail;
    fill_sizes(r);
    return r;
  }();
  return d;
}

BalloonDrawing balloon_drawing(const models::BalloonParameters& p,
                               std::span<const HullStation> table,
                               std::optional<double> reference_station) {
  for (double v : {p.CGL, p.CGH, p.TLR, p.TTR, p.CBAR, p.BLR, p.S})
    if (!std::isfinite(v)) bad_drawing("the balloon's parameters must be finite");
  const BalloonDrawing& lrc = reference_drawing();
  const models::BalloonParameters report{};
  if (table.empty()) {
    if (p.CBAR == report.CBAR && p.S == report.S) return lrc;
    if (!(p.CBAR > 0.0) || !(p.S > 0.0))
      bad_drawing(fmt::format("CBAR = {} m and S = {} m^2 must be positive", p.CBAR, p.S));
    BalloonDrawing d;
    d.source = HullSource::scaled;
    d.axial = p.CBAR / lrc.length_m;
    // The volume of a surface of revolution scales with the stations times the radii squared.
    d.radial = std::sqrt(std::pow(p.S, 1.5) / (lrc.volume_m3 * d.axial));
    scale_outlines(d, d.axial, d.radial);
    d.tail = kHullTail;
    place_parameters_points(d, p);
    fill_sizes(d);
    d.description = fmt::format(
        "hull: the LRC drawing scaled to length {} m and volume {} m^3 (x{:.3g} axially, "
        "x{:.3g} radially), from CBAR = {} m and S = {} m^2",
        number(d.length_m), number(d.volume_m3), d.axial, d.radial, number(p.CBAR), number(p.S));
    return d;
  }

  if (auto problem = hull_table_problem(table)) bad_drawing("hull table: " + *problem);
  BalloonDrawing d;
  d.source = HullSource::table;
  d.profile.assign(table.begin(), table.end());
  fill_sizes(d);
  d.axial = d.length_m / lrc.length_m;
  d.radial = d.max_radius_m / lrc.max_radius_m;
  const std::vector<HullStation> prof = d.profile;
  scale_outlines(d, d.axial, d.radial);  // fins, load band, bridle; the hull replaced below
  d.profile = prof;
  set_hull_outlines(d);
  const double s_ref = reference_station.value_or(d.centroid_s + p.BLR);
  if (!std::isfinite(s_ref))
    bad_drawing(fmt::format("the reference station {} m is not finite", s_ref));
  d.side.reference_point = {s_ref, 0.0};
  d.plan.reference_point = {s_ref, 0.0, 0.0};

  // Fin roots on the table's hull: points 0 and 2 of each plan fin (leading and trailing
  // edge at the root) moved radially to the hull's radius at their stations.
  for (auto& fin : d.plan.fins)
    for (std::size_t j : {std::size_t{0}, std::size_t{2}, std::size_t{3}}) {
      BodyPoint& q = fin[j];
      const double r = std::hypot(q.y, q.z), hull_r = radius_at(d.profile, q.s);
      if (r > 0.0) {
        q.y *= hull_r / r;
        q.z *= hull_r / r;
      }
    }
  // The side silhouette (points as kYFIN_side orders them): the upper fin's root leading
  // edge (0) and trailing edge (2), the lower fin's trailing edge (9) and leading edge (11).
  for (std::size_t j : {std::size_t{0}, std::size_t{2}, std::size_t{9}, std::size_t{11}}) {
    SidePoint& q = d.side.fins[j];
    q.h = std::copysign(radius_at(d.profile, q.s), q.h);
  }
  // The load band: where the plane at the scaled depth meets the table's hull.
  const double depth = d.plan.load_band.front().z;
  if (const auto ends = stations_at(d.profile, depth)) {
    // (Named, not a structured binding: the lambda below captures them.)
    const double s0 = ends->first, s1 = ends->second;
    d.side.load_band = {{s0, -depth}, {s1, -depth}};
    const std::size_t n = kXLBAND.size();
    d.plan.load_band = reflected<BodyPoint>(n, [&](std::size_t i, double sign) {
      const double u = 0.5 * (1.0 - std::cos(kPi * static_cast<double>(i) / static_cast<double>(n - 1)));
      const double s = s0 + u * (s1 - s0), r = radius_at(d.profile, s);
      return BodyPoint{s, sign * std::sqrt(std::max(0.0, r * r - depth * depth)), depth};
    });
    // The bridle's attachments on the band, at their scaled stations within it.
    for (auto& vee : d.plan.bridle)
      for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {
        BodyPoint& q = vee[j];
        q.s = std::clamp(q.s, s0, s1);
        const double r = radius_at(d.profile, q.s);
        q.y = std::copysign(std::sqrt(std::max(0.0, r * r - depth * depth)), q.y);
        q.z = depth;
      }
    for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {
      d.side.bridle[j].s = std::clamp(d.side.bridle[j].s, s0, s1);
      d.side.bridle[j].h = -depth;
    }
  } else {
    bad_drawing(fmt::format("the hull table's hull never reaches the load band's depth {} m "
                            "below the axis",
                            number(depth)));
  }
  place_parameters_points(d, p);
  const double vol_param = std::pow(p.S, 1.5);
  d.description = fmt::format(
      "hull: the scenario's table of {} stations, length {} m and volume {} m^3 (S^(3/2) = {} "
      "m^3, CBAR = {} m); fins, load band and bridle of the LRC drawing x{:.3g} axially, x{:.3g} "
      "radially",
      d.profile.size(), number(d.length_m), number(d.volume_m3), number(vol_param),
      number(p.CBAR), d.axial, d.radial);
  return d;
}

}  // namespace kytoon::render
