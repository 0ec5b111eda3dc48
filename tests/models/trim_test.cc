// Tests the static trim (models/trim.h): the residual of the report's eq. (7) at the
// returned angle, tape 30's ALPHAD, non-convergence reporting, and the constant increments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <string>

#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/trim.h"
#include "support/reference_table.h"

namespace kytoon::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStepTolerance = 1e-6;  // rad, the report's ERR (trim.h)

// Eq. (7) written out from the report, independently of trim.cc, with its terms kept so
// that the residual can be judged against their size.
struct Eq7 {
  double residual = 0.0;  // left-hand side of (7), N m
  double scale = 0.0;     // sum of the magnitudes of its terms, N m
};

Eq7 eq7(const BalloonParameters& p, const AeroModel& aero, double V, double alpha) {
  const double qS = 0.5 * p.RHO * V * V * p.S;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double hk1 = (p.TLR - p.CGL) * ca + (p.TTR - p.CGH) * sa;  // (8a)
  const double hk2 = (p.TTR - p.CGH) * ca - (p.TLR - p.CGL) * sa;  // (8b)
  const double ms2 = ((p.BLR - p.CGL) * p.BUOY + (p.SLR + p.CGL) * p.WTS) * ca -
                     ((p.CGH - p.BHR) * p.BUOY + (p.SHR - p.CGH) * p.WTS) * sa;  // (9)
  // c.m. relative to the reference point in stability axes (body CGL forward, CGH below,
  // rotated by alpha), for the transfer (10b).
  const double xt = (p.CGL * ca + p.CGH * sa) / p.CBAR;
  const double zt = (p.CGH * ca - p.CGL * sa) / p.CBAR;
  const double cl_r = aero.CL(alpha).value, cd_r = aero.CD(alpha).value;
  const double cm = aero.CMR(alpha).value - xt * cl_r + zt * cd_r + p.DELCM;  // (10b)
  const double CL = cl_r + p.DELCL, CD = cd_r + p.DELCD + p.CDINS;
  const double t1 = hk1 * (CL * qS + p.BUOY - p.WTS), t2 = -ms2, t3 = -hk2 * CD * qS,
               t4 = -p.CBAR * cm * qS;
  return {t1 + t2 + t3 + t4, std::abs(t1) + std::abs(t2) + std::abs(t3) + std::abs(t4)};
}

// Checks that the returned angle satisfies eq. (7) as well as the stopping rule allows.
void expect_trimmed(const BalloonParameters& p, const AeroModel& aero, double V,
                    const TrimResult& r) {
  ASSERT_TRUE(r.converged);
  const Eq7 at = eq7(p, aero, V, r.alpha);
  // The iteration stops when the Newton step |FUN/DFUN| <= ERR = 1e-6 rad at the returned
  // alpha, so |FUN(alpha)| <= 1e-6 |dFUN/dalpha|. dFUN/dalpha is a central difference of
  // eq7 with step 1e-5 rad (relative error ~1e-10); the factor 1.01 covers it.
  const double h = 1e-5;
  const double slope =
      (eq7(p, aero, V, r.alpha + h).residual - eq7(p, aero, V, r.alpha - h).residual) / (2 * h);
  EXPECT_LE(std::abs(at.residual), 1.01 * kStepTolerance * std::abs(slope))
      << "FUN = " << at.residual << " N m, dFUN/dalpha = " << slope << " N m/rad";
  // Relative to the terms of (7), the residual is at the Newton-step level: with
  // |dFUN/dalpha| at most a few times the terms' scale, 1e-5 of it is a generous bound.
  EXPECT_LE(std::abs(at.residual), 1e-5 * at.scale);
  // The next iterate is within ERR of the returned one (the convergence test).
  EXPECT_LE(std::abs(r.next_alpha - r.alpha), kStepTolerance);
}

TEST(Trim, SatisfiesEquation7AtTheReturnedAngle) {
  const BalloonParameters p;
  const AeroModel aero = AeroModel::lrc_reference();
  for (double V : {0.5, 1.0, 5.0, 10.0, 22.0, 35.0, 51.0}) {
    SCOPED_TRACE(fmt::format("V = {} m/s", V));
    const TrimResult r = trim(p, aero, V);
    expect_trimmed(p, aero, V, r);
    EXPECT_GE(r.iterations, 1);
    EXPECT_LE(r.iterations, 100);
    EXPECT_DOUBLE_EQ(r.sin_alpha, std::sin(r.alpha));
    EXPECT_DOUBLE_EQ(r.cos_alpha, std::cos(r.alpha));
  }
}

TEST(Trim, MatchesTape30AlphaAtOneAndFiftyOneMetresPerSecond) {
  const auto table = testing::read_reference_table(testing::reference_dir() +
                                                   "/balloon/long_aero.csv");
  const BalloonParameters p;
  const AeroModel aero = AeroModel::lrc_reference();
  int compared = 0;
  for (const auto& row : table.rows) {
    const double V = row[table.column("V")];
    if (V != 1.0 && V != 51.0) continue;
    SCOPED_TRACE(fmt::format("V = {} m/s", V));
    const TrimResult r = trim(p, aero, V);
    ASSERT_TRUE(r.converged);
    // Printed with 4 significant digits (G format): within half a unit of the last digit
    // for the print rounding plus a quarter for the 1973 program's own tolerances (the
    // 1e-6 rad stopping rule is 6e-5 deg, below a unit of 1e-3 deg).
    auto expect_printed = [&](const char* column, double value) {
      const double printed = row[table.column(column)];
      EXPECT_NEAR(value, printed, 0.75 * testing::g4_last_digit_unit(printed)) << column;
    };
    expect_printed("ALPHAD", r.alpha / kDeg);
    // The coefficients printed beside it are those returned (about the c.m., with CDINS).
    expect_printed("CD", r.CD);
    expect_printed("CL", r.CL);
    expect_printed("CM", r.CM);
    expect_printed("CDA", r.CDA);
    expect_printed("CLA", r.CLA);
    expect_printed("CMA", r.CMA);
    ++compared;
  }
  EXPECT_EQ(compared, 2);
}

TEST(Trim, ReportsNonConvergenceWithoutThrowing) {
  // A pitching moment that never balances: C_m,R = 10 (constant), C_L = 0, C_D = 0.05. At
  // V = 10 m/s the aerodynamic moment cbar C_m q S ~ 3.3e4 N m while the other terms of
  // (7) are sinusoids in alpha of amplitude < 2e3 N m, so eq. (7) has no root at all.
  BalloonParameters p;
  AeroModel aero = AeroModel::lrc_reference();
  aero.CL = Coefficient::polynomial(0.0, {0.0});
  aero.CD = Coefficient::polynomial(0.0, {0.05});
  aero.CMR = Coefficient::polynomial(0.0, {10.0});
  const double V = 10.0;
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 3600; ++i)
    smallest = std::min(smallest,
                        std::abs(eq7(p, aero, V, -std::numbers::pi + i * std::numbers::pi / 1800)
                                     .residual));
  ASSERT_GT(smallest, 1e4) << "the configuration must have no trim";

  TrimResult r;
  EXPECT_NO_THROW(r = trim(p, aero, V));
  EXPECT_FALSE(r.converged);
  // The listing stops when ITC > ITCMAX = 100, i.e. after the 101st Newton step.
  EXPECT_GE(r.iterations, 100);
  EXPECT_LE(r.iterations, 101);
  EXPECT_TRUE(std::isfinite(r.alpha));
  EXPECT_TRUE(std::isfinite(r.next_alpha));
}

TEST(Trim, ConstantIncrementsEnterTheReturnedCoefficients) {
  BalloonParameters p;
  p.DELCL = 0.03;
  p.DELCD = 0.005;
  p.CDINS = 0.02;
  p.DELCM = 0.002;
  // The alpha-derivative increments are not part of the trim (trim.h): set them to make
  // sure they stay out of CLA, CDA, CMA.
  p.DELCLA = 0.5;
  p.DELCDA = 0.1;
  p.DELCMA = 0.3;
  const AeroModel aero = AeroModel::lrc_reference();
  const double V = 15.0;
  const TrimResult r = trim(p, aero, V);
  // The trim equation includes the increments as constants.
  expect_trimmed(p, aero, V, r);
  const TrimResult plain = trim(BalloonParameters{}, aero, V);
  EXPECT_GT(std::abs(r.alpha - plain.alpha), 100 * kStepTolerance)
      << "the increments must move the trim";

  const double a = r.alpha, ca = std::cos(a), sa = std::sin(a);
  const CoefficientValue cl = aero.CL(a), cd = aero.CD(a), cmr = aero.CMR(a);
  const double xt = (p.CGL * ca + p.CGH * sa) / p.CBAR;
  const double zt = (p.CGH * ca - p.CGL * sa) / p.CBAR;
  // Same quantities from the same inputs: equal to rounding (a few ulp of O(0.1) values).
  constexpr double kRounding = 1e-15;
  EXPECT_NEAR(r.CL, cl.value + p.DELCL, kRounding);
  EXPECT_NEAR(r.CD, cd.value + p.DELCD + p.CDINS, kRounding);
  // C_m is formed with C_L and C_D before their increments (10b), then DELCM is added.
  EXPECT_NEAR(r.CM, cmr.value - xt * cl.value + zt * cd.value + p.DELCM, kRounding);
  EXPECT_NEAR(r.CLA, cl.d_alpha, kRounding);
  EXPECT_NEAR(r.CDA, cd.d_alpha, kRounding);
  EXPECT_NEAR(r.CMA, cmr.d_alpha - xt * (cl.d_alpha + cd.value) - zt * (cl.value - cd.d_alpha),
              kRounding);  // (10d)
  EXPECT_NEAR(r.xoc, xt, kRounding);
  EXPECT_NEAR(r.zoc, zt, kRounding);
  EXPECT_NEAR(r.hk1, (p.TLR - p.CGL) * ca + (p.TTR - p.CGH) * sa, 1e-14);  // (8a), O(1) m
  EXPECT_NEAR(r.hk2, (p.TTR - p.CGH) * ca - (p.TLR - p.CGL) * sa, 1e-14);  // (8b)
}

}  // namespace
}  // namespace kytoon::models
