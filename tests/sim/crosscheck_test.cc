// Level 2 of the cross-check (DESIGN.md): the nonlinear response to a small perturbation
// along an eigenvector grows or decays at Re(lambda) and oscillates at Im(lambda) of the
// linearized model; and the fit degrades as the amplitude grows.
#include "sim/crosscheck.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/errors.h"

namespace kytoon::sim {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

// Mode names of the reference sweep (from 1 m/s) at these speeds, in SpeedPoint::modes order.
const std::vector<std::string> kLongitudinal30 = {"long-2", "long-2c", "long-1", "long-3"};
const std::vector<std::string> kLateral10 = {"lat-1", "lat-1c", "lat-2", "lat-3"};

const CrosscheckMode& mode(const CrosscheckPoint& p, const std::string& name) {
  for (const auto& m : p.modes)
    if (m.mode == name) return m;
  throw std::runtime_error("no mode " + name);
}

// The contract's 2 % of |lambda| at 0.5 deg, for the unstable longitudinal mode at 30 m/s and a
// stable oscillatory mode of each axis. Measured: 8e-6 (long-1), 1.7e-3 (long-3), 3e-6
// (lat-2 at 10 m/s), each inside the fit's own spread.
TEST(Crosscheck, Level2FittedRootsMatchTheLinearizedOnes) {
  CrosscheckSettings s;
  const auto lon = crosscheck_point(kParams, kAero, linear::Axis::longitudinal, 30.0, {},
                                    kLongitudinal30, {"long-1", "long-3"}, s);
  ASSERT_EQ(lon.modes.size(), 2u);
  const auto& unstable = mode(lon, "long-1");
  EXPECT_GT(unstable.linearized.real(), 0.0);  // it is the unstable one
  for (const auto& m : lon.modes) {
    ASSERT_TRUE(m.fitted_ok) << m.mode << ": " << m.fit_failure;
    EXPECT_TRUE(m.level2_pass) << m.mode << " rel " << m.rel_fitted_linearized;
    EXPECT_TRUE(m.level1_pass) << m.mode << " rel " << m.rel_linearized_consistent;
    // The window respects the amplitude bound.
    EXPECT_LE(m.peak_amplitude_deg, s.max_amplitude_deg);
  }
  const auto lat = crosscheck_point(kParams, kAero, linear::Axis::lateral, 10.0, {}, kLateral10,
                                    {"lat-2"}, s);
  ASSERT_EQ(lat.modes.size(), 1u);
  ASSERT_TRUE(lat.modes[0].fitted_ok) << lat.modes[0].fit_failure;
  EXPECT_GT(lat.modes[0].linearized.imag(), 0.0);
  EXPECT_TRUE(lat.modes[0].level2_pass) << lat.modes[0].rel_fitted_linearized;
  // The report's own root (listing options) differs from the linearized one by the lateral
  // drag term, but the mode is the same.
  EXPECT_GT(lat.modes[0].mac, 0.99);
}

// The amplitude bound is measured: the stable longitudinal oscillation long-3 at 30 m/s, fitted
// after perturbations of 0.5, 5 and 10 deg, moves away from the linearized root as the
// amplitude grows (measured 1.7e-3, 2.6e-2, 7.2e-2 of |lambda|): at 5 deg it already fails
// the 2 % of Level 2.
TEST(Crosscheck, FitDegradesAsTheAmplitudeGrows) {
  std::vector<double> errors;
  for (double a : {0.5, 5.0, 10.0}) {
    CrosscheckSettings s;
    s.amplitude_deg = a;
    s.max_amplitude_deg = 4.0 * a;
    const auto p = crosscheck_point(kParams, kAero, linear::Axis::longitudinal, 30.0, {},
                                    kLongitudinal30, {"long-3"}, s);
    ASSERT_TRUE(p.modes[0].fitted_ok) << p.modes[0].fit_failure;
    errors.push_back(p.modes[0].rel_fitted_linearized);
  }
  EXPECT_LT(errors[0], kLevel2Tolerance / 4);
  EXPECT_GT(errors[1], errors[0] * 4);
  EXPECT_GT(errors[1], kLevel2Tolerance);
  EXPECT_GT(errors[2], errors[1]);
}

TEST(Crosscheck, UnknownModeIsAnInputError) {
  CrosscheckSettings s;
  s.fit = false;
  try {
    crosscheck_point(kParams, kAero, linear::Axis::longitudinal, 30.0, {}, kLongitudinal30,
                     {"long-9"}, s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("long-1"), std::string::npos) << e.what();
  }
}

// The response a table and a plot show: the whole simulation, of which the fit window is
// the first fit.samples samples. For the growing long-1 at 30 m/s the window ends where theta
// first passes the 2 deg bound, before the end of the record; the fitted sum follows the
// response inside it and the selected term's envelope grows at Re(lambda).
TEST(Crosscheck, ResponseHistoryHoldsTheRecordAndTheFitsWindow) {
  CrosscheckSettings s;
  const auto p = crosscheck_point(kParams, kAero, linear::Axis::longitudinal, 30.0, {},
                                  kLongitudinal30, {"long-1"}, s);
  const CrosscheckMode& m = mode(p, "long-1");
  ASSERT_TRUE(m.fitted_ok) << m.fit_failure;
  const ResponseHistory h = response_history(m, linear::Axis::longitudinal);
  EXPECT_EQ(h.coordinates, (std::array<std::string, 3>{"x", "z", "theta"}));
  EXPECT_EQ(h.rotation, (std::array<bool, 3>{false, false, true}));
  ASSERT_EQ(h.window, static_cast<std::size_t>(m.fit.samples));
  ASSERT_GT(h.t.size(), h.window);  // the record goes on past the bound
  EXPECT_DOUBLE_EQ(h.t[h.window - 1], m.window_end);
  const double bound = s.max_amplitude_deg * M_PI / 180.0;
  for (std::size_t k = 0; k < h.window; ++k) EXPECT_LE(std::abs(h.response[2][k]), bound) << k;
  EXPECT_GT(std::abs(h.response[2][h.window]), bound);  // the first sample beyond it
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(h.response[i].size(), h.t.size());
    ASSERT_EQ(h.fitted[i].size(), h.window);
    ASSERT_EQ(h.envelope[i].size(), h.window);
    double rms = 0.0, err = 0.0;
    for (std::size_t k = 0; k < h.window; ++k) {
      rms += h.response[i][k] * h.response[i][k];
      err += std::pow(h.fitted[i][k] - h.response[i][k], 2);
      EXPECT_GE(h.envelope[i][k], 0.0);
    }
    // The fit's residual over all channels is ~1e-5 of the data here; 1e-3 per coordinate
    // leaves room for a coordinate that carries less of the energy.
    EXPECT_LT(std::sqrt(err / rms), 1e-3) << h.coordinates[i];
    // The envelope grows as exp(Re(lambda) t) of the fitted root (to rounding).
    const double ratio = h.envelope[i].back() / h.envelope[i].front();
    EXPECT_NEAR(std::log(ratio), m.fit.root.real() * (h.t[h.window - 1] - h.t[0]), 1e-9)
        << h.coordinates[i];
  }
}

}  // namespace
}  // namespace kytoon::sim
