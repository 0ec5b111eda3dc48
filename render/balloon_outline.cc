#include "render/balloon_outline.h"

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

}  // namespace kytoon::render
