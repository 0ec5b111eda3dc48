// Tests the generated rail components (models/rail_vehicle.h): the DYNALIST II manual's
// sample problem 2 (Appendix A) term by term and root by root, sample 3's car, the rigid-car
// limit, the symmetries of the matrices, ASYMM and the input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>

#include "models/errors.h"
#include "models/rail_vehicle.h"

namespace kytoon::models {
namespace {

using Eigen::MatrixXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The parameters that sample problem 2's hand-entered truck implies (docs/rail-vehicle.md):
// 2f/V = 1.333e4 and 2 f a^2/V = 8.333e4 at V = 450 give f = 3e6, a = 2.5; the yaw term
// 2 f a lambda/r0 = 2.8125e5 gives lambda/r0 = 0.01875 (lambda = 0.025 at r0 = 4/3).
RailVehicleParameters sample2() {
  RailVehicleParameters p;
  p.velo = 450;
  p.creep = 3e6;
  p.rad = 4.0 / 3.0;
  p.cone = 0.025;
  p.gage = 5;
  p.twb = 8;
  p.cwb = 83;
  p.amw = 60;
  p.aiw = 290;
  p.amt = 250;
  p.ait = 2800;
  p.amc = 1700;    // the car body, component 2 of sample 2
  p.aic = 1.85e6;
  p.dlw = 0;
  p.dyw = 0;
  p.dlt = 1.55e3;
  p.dyt = 0;
  p.slw = 5e5;
  p.syw = 3e7;
  p.slt = 1.75e4;
  p.syt = 5e6;
  p.asymm = 0;
  return p;
}

// Sample 3's car as corrected (the deck's OCR-damaged AMW, AMT, AIT restored from sample 2's
// printed matrices), with the conicity that sample 2's yaw term implies.
RailVehicleParameters sample3() {
  RailVehicleParameters p = sample2();
  p.rad = 1.333333;
  p.dyt = 1;
  return p;
}

struct Matrices {
  MatrixXd m, c, k;
};

// Fills column `col` (1-based) from row `first_row` on, as a FORTRAN NAMELIST entry
// STIFF(first_row, col) = v1, v2, ... does.
void column(MatrixXd& a, int first_row, int col, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    a(first_row - 1 + static_cast<int>(i), col - 1) = values[i];
  }
}

// Sample problem 2's component 1 as its deck enters it (Appendix A): 8 p-coordinates,
// 1, 2 the car attachment's lateral displacement and yaw, 3..8 the front wheelset (y, psi),
// the truck frame (y, psi), the rear wheelset (y, psi). ISYMC = 1 mirrors DAMP.
Matrices sample2_truck_deck() {
  Matrices d{MatrixXd::Zero(8, 8), MatrixXd::Zero(8, 8), MatrixXd::Zero(8, 8)};
  d.m(2, 2) = 60;
  d.m(3, 3) = 290;
  d.m(4, 4) = 250;
  d.m(5, 5) = 2800;
  d.m(6, 6) = 60;
  d.m(7, 7) = 290;
  d.c(0, 0) = 1.55E3;
  d.c(0, 4) = -1.55E3;
  d.c(2, 2) = 1.333333333333E4;
  d.c(3, 3) = 8.333333333333E4;
  d.c(4, 4) = 1.55E3;
  d.c(6, 6) = 1.333333333333E4;
  d.c(7, 7) = 8.333333333333E4;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < i; ++j) {
      if (d.c(j, i) != 0.0) d.c(i, j) = d.c(j, i);
    }
  }
  column(d.k, 1, 1, {1.75E4, 0, 0, 0, -1.75E4});
  column(d.k, 1, 2, {0, 5E6, 0, 0, 0, -5E6});
  column(d.k, 1, 3, {0, 0, 5E5, 2.8125E5, -5E5, -2E6});
  column(d.k, 1, 4, {0, 0, -6E6, 3E7, 0, -3E7});
  column(d.k, 1, 5, {-1.75E4, 0, -5E5, 0, 1.0175E6, 0, -5E5});
  column(d.k, 1, 6, {0, -5E6, -2E6, -3E7, 0, 8.1E7, 2E6, -3E7});
  column(d.k, 1, 7, {0, 0, 0, 0, -5E5, 2E6, 5E5, 2.8125E5});
  column(d.k, 1, 8, {0, 0, 0, 0, 0, -3E7, -6E6, 3E7});
  return d;
}

// The deck's entries are exact decimals or, for 2f/V and 2 f a^2/V, 13 significant digits
// (a truncation of at most 1e-12 relative); a generated entry is a few roundings of one
// product or sum (a few eps). 1e-12 of the entry covers both; a zero must come out zero.
void expect_terms_equal(const MatrixXd& expected, const MatrixXd& actual, const char* what) {
  ASSERT_EQ(expected.rows(), actual.rows());
  ASSERT_EQ(expected.cols(), actual.cols());
  for (int i = 0; i < expected.rows(); ++i) {
    for (int j = 0; j < expected.cols(); ++j) {
      EXPECT_NEAR(actual(i, j), expected(i, j), 1e-12 * std::abs(expected(i, j)))
          << what << "(" << i + 1 << "," << j + 1 << "): expected " << expected(i, j)
          << ", got " << actual(i, j);
    }
  }
}

// The roots of m qddot + c qdot + k q = 0: the eigenvalues of [[0, I], [-m^-1 k, -m^-1 c]].
std::vector<std::complex<double>> roots(const MatrixXd& m, const MatrixXd& c,
                                        const MatrixXd& k) {
  const int n = static_cast<int>(m.rows());
  MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n) = MatrixXd::Identity(n, n);
  a.bottomLeftCorner(n, n) = -m.ldlt().solve(k);
  a.bottomRightCorner(n, n) = -m.ldlt().solve(c);
  Eigen::EigenSolver<MatrixXd> es(a, false);
  EXPECT_EQ(es.info(), Eigen::Success);
  std::vector<std::complex<double>> out(es.eigenvalues().data(),
                                        es.eigenvalues().data() + 2 * n);
  return out;
}

// Each printed root matched to the nearest computed root not yet taken. The manual prints
// 7 significant digits of each part: a half unit of the last digit is at most 5e-7 of the
// part's magnitude; 1e-6 (|re| + |im|) allows that and the 1973 program's own last digit.
void expect_roots_match(const std::vector<std::complex<double>>& printed,
                        std::vector<std::complex<double>> computed) {
  ASSERT_EQ(printed.size(), computed.size());
  for (const auto& r : printed) {
    auto best = std::min_element(computed.begin(), computed.end(),
                                 [&](auto x, auto y) { return std::abs(x - r) < std::abs(y - r); });
    const double tol = 1e-6 * (std::abs(r.real()) + std::abs(r.imag()));
    EXPECT_LE(std::abs(*best - r), tol)
        << "printed root " << r << ", nearest computed " << *best;
    computed.erase(best);
  }
}

TEST(GenerateTruck, ReproducesSample2FreePartitionTermByTerm) {
  const RailComponent t = generate_truck(sample2());
  const Matrices d = sample2_truck_deck();
  ASSERT_EQ(t.m.rows(), 6);
  expect_terms_equal(d.m.bottomRightCorner(6, 6), t.m, "AMASS");
  expect_terms_equal(d.c.bottomRightCorner(6, 6), t.c, "DAMP");
  expect_terms_equal(d.k.bottomRightCorner(6, 6), t.k, "STIFF");
}

TEST(GenerateTruck, RootsMatchSample2ComponentRoots) {
  // Appendix A, component 1: the 12 roots of its free partition (attachment held).
  const std::vector<std::complex<double>> printed = {
      {-1.129011E+02, -3.131278E+02}, {-1.129011E+02, 3.131278E+02},
      {-1.441037E+02, 2.858556E+02},  {-1.441037E+02, -2.858556E+02},
      {-1.723900E+02, -7.359159E+00}, {-1.723900E+02, 7.359159E+00},
      {-5.234277E+01, 6.872360E+01},  {-5.234277E+01, -6.872360E+01},
      {-2.542517E+01, 7.870714E+01},  {-2.542517E+01, -7.870714E+01},
      {-5.515824E+00, 2.234654E+01},  {-5.515824E+00, -2.234654E+01}};
  const RailComponent t = generate_truck(sample2());
  expect_roots_match(printed, roots(t.m, t.c, t.k));
}

TEST(GenerateTruck, RailInputAtTheYawCoordinatesOnly) {
  // Sample 2 applies FORC0 = 2.8125e5 at the wheelsets' yaw coordinates (LAXLE 4, 8 of the
  // component, 1 and 5 of the free partition) and nothing at the lateral ones.
  const RailComponent t = generate_truck(sample2());
  ASSERT_EQ(t.wheelsets.size(), 2u);
  const int lateral[2] = {0, 4};
  for (int i = 0; i < 2; ++i) {
    const WheelsetInput& w = t.wheelsets[i];
    EXPECT_EQ(w.lateral, lateral[i]);
    EXPECT_EQ(w.yaw, lateral[i] + 1);
    EXPECT_NEAR(w.yaw_forc0, 2.8125e5, 4 * kEps * 2.8125e5);  // a few roundings of 2 f a lambda/r0
    EXPECT_EQ(w.yaw_forc1, 0.0);
    EXPECT_EQ(w.yaw_forc2, 0.0);
    EXPECT_EQ(w.lateral_forc0, 0.0);
    EXPECT_EQ(w.lateral_forc1, 0.0);
    EXPECT_EQ(w.lateral_forc2, 0.0);
    // The input is the yaw-lateral creep term: k(psi, y) y = forc0 y_r when y = y_r.
    EXPECT_EQ(w.yaw_forc0, t.k(w.yaw, w.lateral));
  }
  EXPECT_EQ(t.coordinates,
            (std::vector<std::string>{"wheelset 1 lateral", "wheelset 1 yaw", "truck frame lateral",
                                      "truck frame yaw", "wheelset 2 lateral", "wheelset 2 yaw"}));
}

// Sample 2's synthesis (Appendix A): components 1 (the truck deck), 2 (the car body's mass
// only) and 1 again, 18 coordinates, tied by the deck's G with dependent coordinates
// 1, 2, 11, 12. Eliminating them (p_dep = -G_dep^-1 G_ind p_ind) leaves coordinates
// 3..10, 13..18: exactly generate_car's order.
Matrices sample2_system() {
  const Matrices t = sample2_truck_deck();
  Matrices u{MatrixXd::Zero(18, 18), MatrixXd::Zero(18, 18), MatrixXd::Zero(18, 18)};
  for (int off : {0, 10}) {
    u.m.block(off, off, 8, 8) = t.m;
    u.c.block(off, off, 8, 8) = t.c;
    u.k.block(off, off, 8, 8) = t.k;
  }
  u.m(8, 8) = 1700;
  u.m(9, 9) = 1.85E6;

  MatrixXd g = MatrixXd::Zero(4, 18);
  auto set = [&](int r, int c, double v) { g(r - 1, c - 1) = v; };
  set(1, 1, 1), set(1, 9, -1), set(1, 10, -41.5), set(2, 2, 1), set(2, 10, -1);
  set(3, 11, 1), set(3, 9, -1), set(3, 10, 41.5), set(4, 12, 1), set(4, 10, -1);

  const std::vector<int> dep = {0, 1, 10, 11};
  std::vector<int> ind;
  for (int i = 0; i < 18; ++i) {
    if (std::find(dep.begin(), dep.end(), i) == dep.end()) ind.push_back(i);
  }
  MatrixXd g_dep(4, 4), g_ind(4, 14);
  for (int r = 0; r < 4; ++r) {
    for (int j = 0; j < 4; ++j) g_dep(r, j) = g(r, dep[j]);
    for (int j = 0; j < 14; ++j) g_ind(r, j) = g(r, ind[j]);
  }
  const MatrixXd dep_of_ind = -g_dep.lu().solve(g_ind);
  MatrixXd s = MatrixXd::Zero(18, 14);
  for (int j = 0; j < 14; ++j) s(ind[j], j) = 1.0;
  for (int r = 0; r < 4; ++r) s.row(dep[r]) = dep_of_ind.row(r);
  return {s.transpose() * u.m * s, s.transpose() * u.c * s, s.transpose() * u.k * s};
}

TEST(GenerateCar, ReproducesSample2SynthesizedSystem) {
  // With the car body held, the car's truck blocks are the truck component; the attachment
  // rows and columns 1, 2 of the deck enter through attachment lateral = car y + 41.5 car
  // psi for the front truck (G(1,10) = -41.5: the truck at x = +CWB/2) and car y - 41.5 car
  // psi for the rear one. Every entry is a sum of a few products of exact decimals (and the
  // 13-digit damping terms), so 1e-12 of the matrix's largest entry bounds the rounding.
  const RailComponent car = generate_car(sample2());
  const Matrices sys = sample2_system();
  for (const auto& [name, expected, actual] :
       {std::tuple<const char*, const MatrixXd&, const MatrixXd&>{"M", sys.m, car.m},
        {"C", sys.c, car.c},
        {"K", sys.k, car.k}}) {
    const double tol = 1e-12 * expected.cwiseAbs().maxCoeff();
    for (int i = 0; i < 14; ++i) {
      for (int j = 0; j < 14; ++j) {
        EXPECT_NEAR(actual(i, j), expected(i, j), tol)
            << name << "(" << car.coordinates[i] << ", " << car.coordinates[j] << ")";
      }
    }
  }
  // The held-body statement itself: the front truck's 6 x 6 block is the truck component.
  const RailComponent truck = generate_truck(sample2());
  EXPECT_EQ(car.k.topLeftCorner(6, 6), truck.k);
  EXPECT_EQ(car.c.topLeftCorner(6, 6), truck.c);
  EXPECT_EQ(car.m.topLeftCorner(6, 6), truck.m);
  // Truck 1 lateral against car yaw: -SLT times the lever +CWB/2.
  EXPECT_EQ(car.k(2, 7), -1.75e4 * 41.5);
  EXPECT_EQ(car.k(10, 7), +1.75e4 * 41.5);
}

TEST(GenerateCar, RootsMatchSample2SystemRoots) {
  // Appendix A, the final system: the 28 roots of the synthesized car (all component modes
  // kept, so the synthesis is exact and the generated car must have the same roots).
  const std::vector<std::complex<double>> printed = {
      {-1.129011E+02, 3.131278E+02},  {-1.129011E+02, -3.131278E+02},
      {-1.129010E+02, -3.131278E+02}, {-1.129010E+02, 3.131278E+02},
      {-1.441037E+02, 2.858556E+02},  {-1.441037E+02, -2.858556E+02},
      {-1.441037E+02, 2.858556E+02},  {-1.441037E+02, -2.858556E+02},
      {-1.723923E+02, -7.359930E+00}, {-1.723923E+02, 7.359930E+00},
      {-1.723913E+02, -7.359550E+00}, {-1.723913E+02, 7.359550E+00},
      {-5.236166E+01, 6.871717E+01},  {-5.236166E+01, -6.871717E+01},
      {-5.236538E+01, 6.869108E+01},  {-5.236538E+01, -6.869108E+01},
      {-2.549597E+01, 7.870218E+01},  {-2.549597E+01, -7.870218E+01},
      {-2.546465E+01, 7.869530E+01},  {-2.546465E+01, -7.869530E+01},
      {-5.483558E+00, 2.229387E+01},  {-5.483558E+00, -2.229387E+01},
      {-5.595369E+00, -2.220291E+01}, {-5.595369E+00, 2.220291E+01},
      {-1.298562E+00, -5.918908E+00}, {-1.298562E+00, 5.918908E+00},
      {-8.534915E-01, 4.405891E+00},  {-8.534915E-01, -4.405891E+00}};
  const RailComponent car = generate_car(sample2());
  expect_roots_match(printed, roots(car.m, car.c, car.k));
}

// The rigid-body kinematics of the car: body b at x_b (x forward from the car's centre)
// moves by y_b = Y + x_b Psi, psi_b = Psi.
MatrixXd rigid_car_transform(const RailVehicleParameters& p) {
  const double l = 0.5 * p.cwb, b = 0.5 * p.twb;
  const double x[7] = {l + b, l, l - b, 0.0, -l + b, -l, -l - b};
  MatrixXd t = MatrixXd::Zero(14, 2);
  for (int i = 0; i < 7; ++i) {
    t(2 * i, 0) = 1.0;
    t(2 * i, 1) = x[i];
    t(2 * i + 1, 1) = 1.0;
  }
  return t;
}

TEST(GenerateCar, RigidBodyTransformGivesTotalsAndNoInternalStiffness) {
  RailVehicleParameters p = sample2();
  p.creep = 0;
  p.dyw = 7e3;  // every damper present, so that T^T C T = 0 is not trivially true
  p.dlw = 2e3;
  p.dyt = 5e2;
  const RailComponent car = generate_car(p);
  const MatrixXd t = rigid_car_transform(p);
  const double l = 0.5 * p.cwb, b = 0.5 * p.twb;
  MatrixXd totals(2, 2);
  totals << p.amc + 2 * p.amt + 4 * p.amw, 0.0, 0.0,
      p.aic + 2 * (p.ait + p.amt * l * l) +
          2 * (2 * p.aiw + p.amw * ((l + b) * (l + b) + (l - b) * (l - b)));
  // Sums of 14 products of exact data: 1e-12 of the yaw total bounds the rounding.
  const double m_tol = 1e-12 * totals(1, 1);
  EXPECT_TRUE((t.transpose() * car.m * t).isApprox(totals, 1e-12))
      << "T^T M T =\n" << t.transpose() * car.m * t << "\nexpected\n" << totals;
  EXPECT_NEAR((t.transpose() * car.m * t)(0, 1), 0.0, m_tol);
  // All springs and dampers are internal: a rigid motion stretches none of them. Entries of
  // K reach 8.1e7 (a truck's yaw); the cancellation leaves a few eps of that.
  EXPECT_LE((car.k * t).cwiseAbs().maxCoeff(), 1e-12 * car.k.cwiseAbs().maxCoeff());
  EXPECT_LE((car.c * t).cwiseAbs().maxCoeff(), 1e-12 * car.c.cwiseAbs().maxCoeff());
  // With creep the rails hold the car: K T is then exactly the creep terms.
  const RailComponent crept = generate_car(sample2());
  const MatrixXd kt = crept.k * t;
  for (const WheelsetInput& w : crept.wheelsets) {
    EXPECT_NEAR(kt(w.lateral, 1), -2 * 3e6, 1e-12 * crept.k.cwiseAbs().maxCoeff());
    EXPECT_NEAR(kt(w.yaw, 0), w.yaw_forc0, 1e-12 * crept.k.cwiseAbs().maxCoeff());
  }
}

TEST(GenerateCar, StiffSuspensionTendsToTheRigidCar) {
  // Zero creep and damping, springs of 1e10 lb/ft (lb ft/rad), a weak ground spring on the
  // car body in lateral and in yaw: the two lowest frequencies tend to sqrt(k/total mass)
  // and sqrt(k/total yaw inertia) of the whole car (AMC + 2 AMT + 4 AMW in lateral).
  RailVehicleParameters p = sample2();
  p.creep = 0;
  p.dlt = 0;
  p.slw = p.syw = p.slt = p.syt = 1e10;
  RailComponent car = generate_car(p);
  const double mass = p.amc + 2 * p.amt + 4 * p.amw;
  const MatrixXd totals = rigid_car_transform(p).transpose() * car.m * rigid_car_transform(p);
  const double inertia = totals(1, 1);
  const double k_lat = 1.0 * mass, k_yaw = 2.0 * inertia;  // ground springs: omega^2 = 1, 2
  car.k(6, 6) += k_lat;
  car.k(7, 7) += k_yaw;
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(car.k, car.m);
  ASSERT_EQ(es.info(), Eigen::Success);
  // The elastic correction is about omega^2/omega_internal^2 ~ 1e-7 (the softest internal
  // modes, the car body on its secondary springs, have omega^2 ~ 1e7); the rounding of the
  // lowest eigenvalues is eps times the largest omega^2 ~ 3e8, again ~ 1e-7.
  EXPECT_NEAR(es.eigenvalues()(0), 1.0, 1e-6);
  EXPECT_NEAR(es.eigenvalues()(1), 2.0, 2e-6);
  EXPECT_GT(es.eigenvalues()(2), 1e6);
}

TEST(GenerateCar, MassAndDampingSymmetricStiffnessNonSymmetricByCreepOnly) {
  RailVehicleParameters p = sample2();
  p.dlw = 2e3;
  p.dyw = 7e3;
  p.dyt = 5e2;
  p.asymm = 0.0025;
  for (const RailComponent& r : {generate_car(p), generate_truck(p)}) {
    EXPECT_EQ(r.m, r.m.transpose());
    EXPECT_EQ(r.c, r.c.transpose());
    // The creep terms sit on entries no spring touches (a wheelset's own lateral-yaw pair),
    // so they can be taken out exactly.
    MatrixXd creep = MatrixXd::Zero(r.k.rows(), r.k.cols());
    for (const WheelsetInput& w : r.wheelsets) {
      EXPECT_EQ(r.k(w.lateral, w.yaw), -2 * p.creep);
      EXPECT_EQ(r.k(w.yaw, w.lateral), 2 * p.creep * (0.5 * p.gage) * p.cone / p.rad);
      creep(w.lateral, w.yaw) = -2 * p.creep;
      creep(w.yaw, w.lateral) = w.yaw_forc0;
    }
    const MatrixXd springs = r.k - creep;
    EXPECT_EQ(springs, springs.transpose());
    EXPECT_NE(r.k, r.k.transpose());
  }
  p.creep = 0;
  const RailComponent dry = generate_car(p);
  EXPECT_EQ(dry.k, dry.k.transpose());
}

// Front and rear exchanged: body i of n goes to n - 1 - i, lateral kept, yaw reversed (a
// point at x goes to -x, so y + x psi stays y + x psi only if psi changes sign).
MatrixXd fore_aft_mirror(int bodies) {
  MatrixXd q = MatrixXd::Zero(2 * bodies, 2 * bodies);
  for (int i = 0; i < bodies; ++i) {
    const int j = bodies - 1 - i;
    q(2 * i, 2 * j) = 1.0;
    q(2 * i + 1, 2 * j + 1) = -1.0;
  }
  return q;
}

TEST(GenerateCar, ForeAftMirrorMapsMatricesOntoThemselves) {
  // With ASYMM = 0 the vehicle is built symmetric fore and aft. The mirror maps M, C and the
  // springs onto themselves; the two creep stiffness terms change sign, because the
  // mirrored vehicle runs backwards (both depend on the sign of V, while the creep damping
  // 2f/V, 2 f a^2/V depends on |V| only). Entries are the same sums in the same order for
  // the two ends; 1e-14 of the largest entry allows a reordered rounding.
  RailVehicleParameters p = sample2();
  p.dlw = 2e3;
  p.dyw = 7e3;
  p.dyt = 5e2;
  for (const RailComponent& r : {generate_car(p), generate_truck(p)}) {
    const MatrixXd q = fore_aft_mirror(static_cast<int>(r.m.rows()) / 2);
    MatrixXd creep = MatrixXd::Zero(r.k.rows(), r.k.cols());
    for (const WheelsetInput& w : r.wheelsets) {
      creep(w.lateral, w.yaw) = r.k(w.lateral, w.yaw);
      creep(w.yaw, w.lateral) = r.k(w.yaw, w.lateral);
    }
    auto near = [](const MatrixXd& a, const MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() <= 1e-14 * b.cwiseAbs().maxCoeff();
    };
    EXPECT_TRUE(near(q.transpose() * r.m * q, r.m));
    EXPECT_TRUE(near(q.transpose() * r.c * q, r.c));
    EXPECT_TRUE(near(q.transpose() * r.k * q, r.k - 2 * creep));
    EXPECT_FALSE(near(q.transpose() * r.k * q, r.k));
  }
  p.asymm = 0.01;
  const RailComponent uneven = generate_car(p);
  const MatrixXd q = fore_aft_mirror(7);
  EXPECT_NE(q.transpose() * uneven.m * q, uneven.m);
}

TEST(GenerateCar, AsymmScalesOnlyTheWheelsetAndTruckMasses) {
  RailVehicleParameters p = sample2();
  const RailComponent even = generate_car(p);
  p.asymm = 0.01;
  const RailComponent uneven = generate_car(p);
  EXPECT_EQ(uneven.c, even.c);
  EXPECT_EQ(uneven.k, even.k);
  // Factor 1 + (k - 1) ASYMM of wheelset k = 1..4 and truck j = 1, 2; the car body unchanged.
  const double factor[7] = {1.0, 1.0, 1.01, 1.0, 1.02, 1.01, 1.03};
  MatrixXd expected = even.m;
  for (int i = 0; i < 7; ++i) expected.block(2 * i, 2 * i, 2, 2) *= factor[i];
  EXPECT_TRUE(uneven.m.isApprox(expected, 4 * kEps)) << uneven.m.diagonal().transpose();
  EXPECT_EQ(uneven.m, MatrixXd(uneven.m.diagonal().asDiagonal()));

  const RailComponent truck = generate_truck(p);  // wheelset 2 alone is scaled
  EXPECT_DOUBLE_EQ(truck.m(0, 0), 60.0);
  EXPECT_DOUBLE_EQ(truck.m(2, 2), 250.0);
  EXPECT_DOUBLE_EQ(truck.m(4, 4), 60.0 * 1.01);
  EXPECT_DOUBLE_EQ(truck.m(5, 5), 290.0 * 1.01);
}

TEST(GenerateCar, Sample3CarIsStableAtItsSpeedWithSample2YawInputs) {
  // At 450 ft/s the manual's runs of this car are stable: sample 2's 28 system roots all lie
  // in the left half-plane (the least damped -0.85 +- 4.41i). Sample 3 adds DYT = 1, a
  // damper four orders below the others, so the same must hold.
  const RailComponent car = generate_car(sample3());
  double max_re = -std::numeric_limits<double>::infinity();
  for (auto r : roots(car.m, car.c, car.k)) max_re = std::max(max_re, r.real());
  EXPECT_LT(max_re, 0.0);
  // DYT = 1 and RAD = 1.333333 move sample 2's least damped root by about 1e-9, far below
  // its printed 7 digits (a half unit: 5e-8).
  EXPECT_NEAR(max_re, -8.534915E-01, 1e-7);
  // Sample 4 enters FORC0 = 2.8125e5 at the 12 wheelset yaws (LAXLE 2, 6, 10, 14 of each
  // car): 2 f a lambda/r0 with RAD = 1.333333 for 4/3 differs by 2.5e-7 relative.
  ASSERT_EQ(car.wheelsets.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const WheelsetInput& w = car.wheelsets[i];
    EXPECT_EQ(w.yaw, 4 * i + 1);  // 0-based: coordinates 2, 6, 10, 14
    EXPECT_EQ(w.lateral, 4 * i);
    EXPECT_NEAR(w.yaw_forc0, 2.8125e5, 3e-7 * 2.8125e5);
    EXPECT_EQ(w.lateral_forc0, 0.0);
  }
}

TEST(GenerateCar, BadInputNamesTheKey) {
  struct Case {
    const char* key;
    std::function<void(RailVehicleParameters&)> set;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"VELO", [](auto& p) { p.velo = 0; }},     {"VELO", [](auto& p) { p.velo = -450; }},
      {"CREEP", [&](auto& p) { p.creep = nan; }}, {"CREEP", [](auto& p) { p.creep = -1; }},
      {"RAD", [](auto& p) { p.rad = 0; }},        {"CONE", [&](auto& p) { p.cone = inf; }},
      {"GAGE", [&](auto& p) { p.gage = inf; }},   {"GAGE", [](auto& p) { p.gage = 0; }},
      {"TWB", [](auto& p) { p.twb = 0; }},        {"CWB", [](auto& p) { p.cwb = -83; }},
      {"AMW", [](auto& p) { p.amw = 0; }},        {"AIW", [](auto& p) { p.aiw = -290; }},
      {"AMT", [](auto& p) { p.amt = 0; }},        {"AIT", [&](auto& p) { p.ait = nan; }},
      {"AMC", [](auto& p) { p.amc = 0; }},        {"AIC", [](auto& p) { p.aic = 0; }},
      {"DLW", [](auto& p) { p.dlw = -1; }},       {"DYW", [&](auto& p) { p.dyw = nan; }},
      {"DLT", [](auto& p) { p.dlt = -1; }},       {"DYT", [](auto& p) { p.dyt = -1; }},
      {"SLW", [](auto& p) { p.slw = -1; }},       {"SYW", [](auto& p) { p.syw = -1; }},
      {"SLT", [&](auto& p) { p.slt = -inf; }},    {"SYT", [](auto& p) { p.syt = -1; }},
      {"ASYMM", [](auto& p) { p.asymm = -0.4; }}, {"ASYMM", [&](auto& p) { p.asymm = nan; }},
  };
  for (const Case& c : cases) {
    RailVehicleParameters p = sample2();
    c.set(p);
    try {
      generate_car(p, "train.dyn", 12);
      ADD_FAILURE() << c.key << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), c.key);
      EXPECT_EQ(e.file(), "train.dyn");
      EXPECT_EQ(e.line(), 12);
      EXPECT_NE(std::string(e.what()).find(std::string("train.dyn:12: ") + c.key + ": "),
                std::string::npos)
          << e.what();
    }
  }
  // The truck uses neither the car body nor CWB; ASYMM = -0.4 leaves its two wheelsets'
  // factors 1 and 0.6 positive; a negative conicity is allowed.
  RailVehicleParameters p = sample2();
  p.amc = p.aic = p.cwb = 0;
  p.asymm = -0.4;
  p.cone = -0.01;
  EXPECT_NO_THROW(generate_truck(p));
  p.velo = 0;
  EXPECT_THROW(generate_truck(p), InputError);
}

}  // namespace
}  // namespace kytoon::models
