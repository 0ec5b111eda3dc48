// Tests the mode-shape plots of CALBALM / CALBLM2: the balloon outline in metres, the scene (motion Re(A q e^{lambda t}), rotation about the c.m., frame selection), the card decks and their errors, sweep modes, and the PNG/SVG files of the report's two samples.
#include "support/temp_dir.h"
#include "render/mode_shape.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "app/modeplot_command.h"
#include "linear/sweep.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/errors.h"
#include "render/balloon_outline.h"

namespace kytoon {
namespace {

namespace fs = std::filesystem;
using render::ModeAxis;

constexpr double kFt = 0.3048;
constexpr double kDeg = std::numbers::pi / 180.0;
// Geometry and motion are sums and products of a few doubles: 1e-12 m is far above their
// rounding (lengths of 10 m, 1e-15 relative) and far below anything visible.
constexpr double kExact = 1e-12;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path sample(const char* name) { return fs::path(KYTOON_SOURCE_DIR) / "scenarios" / name; }

using kytoon::testing::TempDir;

// ---------------------------------------------------------------------------------------
// The outline of the listings' DATA statements.

TEST(BalloonOutline, SideViewArraysInMetres) {
  const auto& o = render::calbalm_outline();
  ASSERT_EQ(o.hull.size(), 46u);  // NB = 23, reflected
  EXPECT_DOUBLE_EQ(o.hull[0].s, 0.0);
  EXPECT_DOUBLE_EQ(o.hull[render::kHullTail].s, 25.0 * kFt);  // 7.62 m, CBAR = 7.64 m
  EXPECT_DOUBLE_EQ(o.hull[render::kHullTail].h, 0.33 * kFt);
  EXPECT_DOUBLE_EQ(o.hull[23].s, 25.0 * kFt);  // the reflection starts at the tail
  EXPECT_DOUBLE_EQ(o.hull[23].h, -0.33 * kFt);
  EXPECT_DOUBLE_EQ(o.hull[45].s, 0.0);
  EXPECT_DOUBLE_EQ(o.hull[17].h, 4.18 * kFt);  // largest radius, 1.274 m, at 5.33 ft
  for (std::size_t i = 0; i < 23; ++i) {
    EXPECT_DOUBLE_EQ(o.hull[45 - i].s, o.hull[i].s);
    EXPECT_DOUBLE_EQ(o.hull[45 - i].h, -o.hull[i].h);
  }
  ASSERT_EQ(o.fins.size(), 12u);
  EXPECT_DOUBLE_EQ(o.fins[1].s, 25.93 * kFt);
  EXPECT_DOUBLE_EQ(o.fins[1].h, 4.25 * kFt);
  ASSERT_EQ(o.load_band.size(), 2u);
  EXPECT_DOUBLE_EQ(o.load_band[1].s, 15.97 * kFt);
  EXPECT_DOUBLE_EQ(o.load_band[1].h, -2.33 * kFt);
  ASSERT_EQ(o.bridle.size(), 3u);
  EXPECT_DOUBLE_EQ(o.bridle[1].s, 4.13 * kFt);
  EXPECT_DOUBLE_EQ(o.bridle[1].h, -12.51 * kFt);
  EXPECT_DOUBLE_EQ(o.reference_point.s, 15.42 * kFt);
  EXPECT_DOUBLE_EQ(o.centre_of_mass.s, 14.32 * kFt);
  EXPECT_DOUBLE_EQ(o.centre_of_mass.h, -0.29 * kFt);
}

TEST(BalloonOutline, BridleConfluenceAgreesWithTheParameterSet) {
  // The confluence point lies TLR ahead of and TTR below the reference point XMC. The DATA
  // are printed to 0.01 ft and the parameters to 0.01 m; the two agree to 1 cm (TTR = 3.82 m
  // against 12.51 ft = 3.813 m), which is the tolerance.
  const auto& o = render::calbalm_outline();
  const models::BalloonParameters p;
  EXPECT_NEAR(o.reference_point.s - o.bridle[1].s, p.TLR, 0.01);
  EXPECT_NEAR(o.reference_point.h - o.bridle[1].h, p.TTR, 0.01);
}

TEST(BalloonOutline, LateralArraysInMetres) {
  const auto& o = render::calblm2_outline();
  ASSERT_EQ(o.hull.size(), 46u);
  for (const auto& p : o.hull) EXPECT_EQ(p.z, 0.0);
  EXPECT_DOUBLE_EQ(o.hull[17].y, 4.18 * kFt);
  EXPECT_DOUBLE_EQ(o.hull[28].y, -4.18 * kFt);
  for (const auto& fin : o.fins) {
    ASSERT_EQ(fin.size(), 4u);
    EXPECT_DOUBLE_EQ(fin.front().s, fin.back().s);  // closed: root leading edge twice
  }
  EXPECT_DOUBLE_EQ(o.fins[0][1].z, -4.25 * kFt);  // upper fin tip
  EXPECT_DOUBLE_EQ(o.fins[1][1].y, 4.25 * kFt);
  EXPECT_DOUBLE_EQ(o.fins[2][1].z, 4.25 * kFt);  // lower fin tip
  EXPECT_DOUBLE_EQ(o.fins[3][1].y, -4.25 * kFt);
  ASSERT_EQ(o.load_band.size(), 46u);
  for (const auto& p : o.load_band) EXPECT_DOUBLE_EQ(p.z, 2.333333333333333 * kFt);
  EXPECT_DOUBLE_EQ(o.load_band[12].y, 3.47 * kFt);
  EXPECT_DOUBLE_EQ(o.load_band[33].y, -3.47 * kFt);
  for (const auto& v : o.bridle) {
    ASSERT_EQ(v.size(), 3u);
    EXPECT_DOUBLE_EQ(v[1].s, 4.13 * kFt);
    EXPECT_DOUBLE_EQ(v[1].z, 12.51 * kFt);
    EXPECT_DOUBLE_EQ(v[0].y, -v[2].y);
  }
  EXPECT_DOUBLE_EQ(o.centre_of_mass.z, 0.29 * kFt);
}

// ---------------------------------------------------------------------------------------
// Scenes.

render::ModeVector lateral_sample_mode() {
  render::ModeVector m;
  m.axis = ModeAxis::lateral;
  m.root = {-.088919, .40736};
  m.ratios = {std::complex<double>{-.23446, -.80488}, {.21383, -.91627}, {1.0, 0.0}};
  return m;
}

render::ModeFrameOptions options(int frames, bool shift) {
  render::ModeFrameOptions o;
  o.amplitude_deg = 12.0;
  o.trim_deg = 5.98;
  o.time_scale = 30.848;
  o.frames = frames;
  o.shift = shift;
  o.shift_m = 2.5 * render::kReportPlotMetresPerInch;
  o.outline_every = 1;
  return o;
}

void expect_same_outline(const std::vector<render::OutlinePolyline>& a,
                         const std::vector<render::OutlinePolyline>& b, render::PlotPoint shift) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].points.size(), b[i].points.size());
    EXPECT_EQ(a[i].part, b[i].part);
    for (std::size_t j = 0; j < a[i].points.size(); ++j) {
      EXPECT_NEAR(a[i].points[j].x, b[i].points[j].x + shift.x, kExact) << i << " " << j;
      EXPECT_NEAR(a[i].points[j].y, b[i].points[j].y + shift.y, kExact) << i << " " << j;
    }
  }
}

TEST(ModeScene, ZeroAmplitudeDrawsTheTrimmedOutlineAtEveryFrame) {
  for (const ModeAxis axis : {ModeAxis::longitudinal, ModeAxis::lateral}) {
    for (const bool shift : {false, true}) {
      render::ModeVector mode = lateral_sample_mode();
      mode.axis = axis;
      auto o = options(9, shift);
      o.amplitude_deg = 0.0;
      const auto scene = render::build_mode_scene(mode, o);
      const auto trimmed = render::balloon_outline_at(axis, 5.98 * kDeg, {0.0, 0.0, 0.0});
      ASSERT_EQ(scene.frames.size(), 9u);
      for (const auto& f : scene.frames) {
        EXPECT_TRUE(f.outline_drawn);
        EXPECT_DOUBLE_EQ(f.origin.x, shift ? f.index * o.shift_m : 0.0);
        EXPECT_EQ(f.cm.x, f.origin.x);
        EXPECT_EQ(f.cm.y, 0.0);
        expect_same_outline(f.outline, trimmed, f.origin);
      }
    }
  }
}

TEST(ModeScene, EquilibriumOutlineFacesRightWithTheCentreOfMassAtTheOrigin) {
  // Trim 0: the nose (station 0) is XCG ahead of the c.m., the tail 25 ft - XCG behind.
  const auto side = render::balloon_outline_at(ModeAxis::longitudinal, 0.0, {0, 0, 0});
  const auto& o = render::calbalm_outline();
  EXPECT_NEAR(side[0].points[0].x, o.centre_of_mass.s, kExact);
  EXPECT_NEAR(side[0].points[0].y, -o.centre_of_mass.h, kExact);
  EXPECT_NEAR(side[0].points[render::kHullTail].x, o.centre_of_mass.s - 25.0 * kFt, kExact);
  // The bridle hangs below: the confluence point is 12.51 ft below the axis.
  EXPECT_NEAR(side[3].points[1].y, (-12.51 + 0.29) * kFt, kExact);
  // Positive trim raises the nose.
  const auto pitched = render::balloon_outline_at(ModeAxis::longitudinal, 10 * kDeg, {0, 0, 0});
  EXPECT_GT(pitched[0].points[0].y, side[0].points[0].y + 0.5);

  // View from below: the nose to the right, the upper fin only aft of the tail.
  const auto plan = render::balloon_outline_at(ModeAxis::lateral, 0.0, {0, 0, 0});
  EXPECT_NEAR(plan[0].points[0].x, o.centre_of_mass.s, kExact);
  const double x_tail = plan[0].points[render::kHullTail].x;
  ASSERT_EQ(plan[1].points.size(), 4u);
  EXPECT_NEAR(plan[1].points[0].x, x_tail, kExact);
  EXPECT_NEAR(plan[1].points[3].x, x_tail, kExact);
  for (const auto& p : plan[1].points) EXPECT_LE(p.x, x_tail + kExact);
}

TEST(ModeScene, PurePitchRotatesTheOutlineAboutTheCentreOfMass) {
  render::ModeVector mode;  // x/theta = z/theta = 0, theta = 1
  mode.root = {-0.3, 0.8};
  auto o = options(12, false);
  o.amplitude_deg = 10.0;
  o.time_scale = 8.0;
  const auto scene = render::build_mode_scene(mode, o);
  const auto trimmed = render::balloon_outline_at(ModeAxis::longitudinal, o.trim_deg * kDeg, {0, 0, 0});
  for (const auto& f : scene.frames) {
    EXPECT_EQ(f.cm.x, 0.0);
    EXPECT_EQ(f.cm.y, 0.0);
    const double theta = f.coordinates[2];
    EXPECT_NEAR(theta, 10.0 * kDeg * std::exp(-0.3 * f.t) * std::cos(0.8 * f.t), kExact);
    const double c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i < trimmed.size(); ++i)
      for (std::size_t j = 0; j < trimmed[i].points.size(); ++j) {
        const auto p = trimmed[i].points[j];
        EXPECT_NEAR(f.outline[i].points[j].x, p.x * c - p.y * s, kExact);
        EXPECT_NEAR(f.outline[i].points[j].y, p.x * s + p.y * c, kExact);
      }
  }
}

TEST(ModeScene, CentreOfMassTrackFollowsTheRealPartOfTheMode) {
  // Longitudinal: c.m. at (x, -z); x = A |x/theta| e^{re t} cos(im t + arg), as CALBALM.
  render::ModeVector lon;
  lon.root = {-0.05, 1.07};
  lon.ratios = {std::complex<double>{-0.2154, -0.2268}, {0.0939, 0.2065}, {1.0, 0.0}};
  auto o = options(9, false);
  o.amplitude_deg = 7.0;
  o.time_scale = 11.74;
  const auto scene = render::build_mode_scene(lon, o);
  const double dt = 0.0625 * 11.74;
  EXPECT_DOUBLE_EQ(scene.dt, dt);
  for (const auto& f : scene.frames) {
    const double t = f.index * dt, env = 7.0 * std::exp(-0.05 * t);
    const double x = env * std::abs(lon.ratios[0]) * std::cos(1.07 * t + std::arg(lon.ratios[0]));
    const double z = env * std::abs(lon.ratios[1]) * std::cos(1.07 * t + std::arg(lon.ratios[1]));
    EXPECT_NEAR(f.t, t, kExact);
    EXPECT_NEAR(f.cm.x, x, kExact);
    EXPECT_NEAR(f.cm.y, -z, kExact);
    // The outline moves with the c.m.: the hull's points relative to it are those of the
    // pitched, untranslated outline.
    const auto still = render::balloon_outline_at(ModeAxis::longitudinal, o.trim_deg * kDeg,
                                                  {0.0, 0.0, f.coordinates[2]});
    expect_same_outline(f.outline, still, f.cm);
  }

  // Lateral, frames shifted: c.m. at (n XSHIFT, y); psi and phi as CALBLM2 (deg/deg ratio).
  const render::ModeVector lat = lateral_sample_mode();
  const auto o2 = options(9, true);
  const auto s2 = render::build_mode_scene(lat, o2);
  for (const auto& f : s2.frames) {
    const double t = f.index * 0.0625 * 30.848, env = 12.0 * std::exp(-.088919 * t);
    auto along = [&](std::complex<double> r) { return env * std::abs(r) * std::cos(.40736 * t + std::arg(r)); };
    EXPECT_NEAR(f.cm.x, f.index * 2.5 * 11 * kFt, kExact);
    EXPECT_NEAR(f.cm.y, along(lat.ratios[0]), kExact);
    EXPECT_NEAR(f.coordinates[1], along(lat.ratios[1]) * kDeg, kExact);
    EXPECT_NEAR(f.coordinates[2], along(1.0) * kDeg, kExact);
  }
  // One period: the lateral sample's TIME = 30.848 makes 8 intervals of 2 pi / 0.40736 s.
  EXPECT_NEAR(8 * s2.dt, 2 * std::numbers::pi / .40736, 1e-3);  // TIME printed to 5 digits
}

TEST(ModeScene, LateralRollYawAndTranslationSigns) {
  const auto& o = render::calblm2_outline();
  const auto still = render::balloon_outline_at(ModeAxis::lateral, 0.0, {0, 0, 0});
  // Positive yaw turns the nose to starboard (up in the view from below).
  const auto yawed = render::balloon_outline_at(ModeAxis::lateral, 0.0, {0, 0, 0.1});
  EXPECT_NEAR(yawed[0].points[0].y, o.centre_of_mass.s * std::sin(0.1), kExact);
  // Positive roll (starboard down) moves what hangs below to port: the bridle confluence,
  // 12.51 - 0.29 ft below the c.m., goes to y = -z phi.
  const auto rolled = render::balloon_outline_at(ModeAxis::lateral, 0.0, {0, 0.05, 0});
  const auto& v = rolled.back().points[1];
  EXPECT_NEAR(v.y, -(12.51 - 0.29) * kFt * 0.05, kExact);
  EXPECT_NEAR(v.x, still.back().points[1].x, kExact);
  // y translates.
  const auto moved = render::balloon_outline_at(ModeAxis::lateral, 0.0, {2.0, 0, 0});
  expect_same_outline(moved, still, {0.0, 2.0});
}

TEST(ModeScene, OutlineFramesFollowModbalAndInimod) {
  render::ModeFrameOptions o;
  o.frames = 10;
  o.shift = false;
  o.outline_every = 9;  // the longitudinal sample: outline at the first and the last frame
  o.first_outline = 0;
  std::vector<int> drawn;
  for (int n = 0; n < o.frames; ++n)
    if (render::outline_drawn(o, n)) drawn.push_back(n);
  EXPECT_EQ(drawn, (std::vector<int>{0, 9}));
  o.outline_every = 3;
  o.first_outline = 1;  // "= 1, second frame"
  drawn.clear();
  for (int n = 0; n < o.frames; ++n)
    if (render::outline_drawn(o, n)) drawn.push_back(n);
  EXPECT_EQ(drawn, (std::vector<int>{1, 4, 7}));
  o.shift = true;  // ISHIFT = 0: every outline
  for (int n = 0; n < o.frames; ++n) EXPECT_TRUE(render::outline_drawn(o, n));

  auto bad = options(0, false);
  EXPECT_THROW(render::build_mode_scene(lateral_sample_mode(), bad), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Card decks.

TEST(ModeCards, ReportLongitudinalSample) {
  const auto cases = app::read_mode_cards(read_file(sample("calbalm-sample.cards")),
                                          "calbalm-sample.cards", ModeAxis::longitudinal);
  ASSERT_EQ(cases.size(), 1u);
  const auto& c = cases[0];
  EXPECT_EQ(c.title, "LRC BALLOON - REFERENCE CONFIGURATION - MODE 1A AT V=20 M/S, ROOT=-.763+0.*I");
  EXPECT_EQ(c.line, 1);
  EXPECT_EQ(c.mode.root, std::complex<double>(-.76353, 0.0));
  EXPECT_EQ(c.mode.ratios[0], std::complex<double>(-1.3920, 0.0));
  EXPECT_EQ(c.mode.ratios[1], std::complex<double>(1.2549, 0.0));
  EXPECT_EQ(c.mode.ratios[2], std::complex<double>(1.0, 0.0));
  EXPECT_EQ(c.options.amplitude_deg, 7.0);
  EXPECT_EQ(c.options.trim_deg, 5.980);
  EXPECT_EQ(c.options.time_scale, 15.0);
  EXPECT_DOUBLE_EQ(c.options.shift_m, 10.0 * 11.0 * kFt);  // 10 in of the 11 ft/in plot
  EXPECT_EQ(c.options.frames, 10);
  EXPECT_FALSE(c.options.shift);  // ISHIFT = 1
  EXPECT_EQ(c.options.outline_every, 9);
  EXPECT_EQ(c.options.first_outline, 0);
}

TEST(ModeCards, ReportLateralSampleAndThePhiUnit) {
  const std::string text = read_file(sample("calblm2-sample.cards"));
  const auto cases = app::read_mode_cards(text, "calblm2-sample.cards", ModeAxis::lateral);
  ASSERT_EQ(cases.size(), 1u);
  const auto& c = cases[0];
  EXPECT_EQ(c.mode.root, std::complex<double>(-.088919, .40736));
  EXPECT_EQ(c.mode.ratios[0], std::complex<double>(-.23446, -.80488));
  // As CALBLM2 reads it, PREAL/PIMAG is phi/psi in deg/deg.
  EXPECT_EQ(c.mode.ratios[1], std::complex<double>(.003732, -.015992));
  EXPECT_EQ(c.options.amplitude_deg, 12.0);
  EXPECT_EQ(c.options.time_scale, 30.848);
  EXPECT_TRUE(c.options.shift);  // ISHIFT = 0
  EXPECT_DOUBLE_EQ(c.options.shift_m, 2.5 * 11.0 * kFt);
  EXPECT_EQ(c.options.frames, 9);
  EXPECT_EQ(c.options.outline_every, 1);

  // The card's number is tape 8's phi/psi in rad/deg: kytoon's mode at V = 20 m/s gives it.
  // Tolerance 5e-4 relative: kytoon reproduces the report's ratios at this speed to about
  // 1e-4 (and the card is printed to 4-5 digits); a unit mix-up would be a factor 57.3.
  const auto sweep = linear::run_sweep(models::BalloonParameters{},
                                       models::AeroModel::lrc_reference(), {20.0},
                                       {linear::Axis::lateral}, linear::LinearOptions{});
  const auto& modes = sweep.axes.at(0).points.at(0).modes;
  const auto it = std::find_if(modes.begin(), modes.end(), [](const linear::ModalRatio& m) {
    return std::abs(m.root - std::complex<double>(-.088919, .40736)) < 1e-3;
  });
  ASSERT_NE(it, modes.end());
  const std::complex<double> phi_rad_per_deg = it->ratio(1);
  EXPECT_NEAR(std::abs(c.mode.ratios[1] - phi_rad_per_deg), 0.0, 5e-4 * std::abs(phi_rad_per_deg));
  const auto tape8 = app::read_mode_cards(text, "calblm2-sample.cards", ModeAxis::lateral,
                                          app::CardPhiUnit::rad_per_deg);
  EXPECT_NEAR(std::abs(tape8[0].mode.ratios[1] - phi_rad_per_deg / kDeg), 0.0,
              5e-4 * std::abs(phi_rad_per_deg / kDeg));
}

std::string card_f10(std::initializer_list<const char*> fields) {
  std::string s;
  for (const char* f : fields) s += fmt::format("{:>10}", f);
  return s;
}

std::string deck(const std::string& card2, const std::string& card3, const std::string& card4) {
  return "TEST CASE\n" + card2 + "\n" + card3 + "\n" + card4 + "\n";
}

const std::string kCard2 = card_f10({"-.5", ".8", "-1.", "0.", "1.", "0.", "1.", "0."});
const std::string kCard3 = card_f10({"7.", "5.98", "16.", "2.5"});
const std::string kCard4 = "  10   1   1   0";

// Expects an InputError at `line` whose key and message contain the given parts.
void expect_card_error(const std::string& text, int line, const std::string& key_part,
                       const std::string& what_part) {
  try {
    app::read_mode_cards(text, "t.cards", ModeAxis::longitudinal);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.cards");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.key().find(key_part), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find(what_part), std::string::npos) << e.what();
  }
}

TEST(ModeCards, SeveralCasesBlankFieldsAndFortranNumbers) {
  const std::string two = deck(kCard2, kCard3, kCard4) +
                          deck(card_f10({"-5.E-1", "", "15", "1.D-1"}), card_f10({"3", "", "16"}),
                               "   4   0");
  const auto cases = app::read_mode_cards(two, "t.cards", ModeAxis::longitudinal);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].line, 5);
  EXPECT_EQ(cases[1].mode.root, std::complex<double>(-0.5, 0.0));
  EXPECT_EQ(cases[1].mode.ratios[0], std::complex<double>(15.0, 0.1));
  EXPECT_EQ(cases[1].mode.ratios[2], std::complex<double>(0.0, 0.0));  // blank fields are 0
  EXPECT_EQ(cases[1].options.amplitude_deg, 3.0);
  EXPECT_EQ(cases[1].options.frames, 4);
  EXPECT_TRUE(cases[1].options.shift);
}

TEST(ModeCards, ErrorsNameTheCardFieldAndColumns) {
  // The report's sample as the OCR prints it, without its columns.
  expect_card_error(deck("-.76353 0. -1.3920 0. 1.2549 0. 1. 0.", kCard3, kCard4), 2,
                    "card 2 field 1 ROOTR (columns 1-10)", "more than one number");
  expect_card_error(deck(card_f10({"-.5", "abc"}), kCard3, kCard4), 2,
                    "card 2 field 2 ROOTI (columns 11-20)", "not a number");
  expect_card_error(deck(kCard2, card_f10({"7.", "95."}), kCard4), 3, "card 3 field 2 TRIMA",
                    "(-90, 90)");
  expect_card_error(deck(kCard2, card_f10({"7.", "5.", "0."}), kCard4), 3, "card 3 field 3 TIME",
                    "positive");
  expect_card_error(deck(kCard2, kCard3, "   0   1   1   0"), 4,
                    "card 4 field 1 NFRM (columns 1-4)", "1 to");
  expect_card_error(deck(kCard2, kCard3, "  10   1   0   0"), 4, "card 4 field 3 MODBAL",
                    "MODBAL >= 1");
  expect_card_error(deck(kCard2, kCard3, "  1.5   1"), 4, "card 4 field 1 NFRM", "not an integer");
  expect_card_error(deck(kCard2, kCard3, "  10  -1   1  -2"), 4, "card 4 field 4 INIMOD",
                    "0 or more");
  expect_card_error("TEST\n" + kCard2 + "\n" + kCard3 + "\n", 1, "card 4", "3 of its 4 cards");
  expect_card_error(deck(kCard2 + "   9", kCard3, kCard4), 2, "card 2", "84 columns");
  expect_card_error(deck(kCard2, "\t7.", kCard4), 3, "card 3", "tab");
  expect_card_error("", 0, "card 1", "empty");
}

// ---------------------------------------------------------------------------------------
// The command: the report's two samples as PNG and SVG; modes of a sweep.

void expect_png_and_svg(const fs::path& stem) {
  fs::path png = stem, svg = stem;
  png += ".png";
  svg += ".svg";
  const auto size = render::decode_png_size(png);
  ASSERT_TRUE(size.has_value()) << png;
  EXPECT_GE(size->width, 900);
  EXPECT_GE(size->height, 300);
  const std::string s = read_file(svg);
  EXPECT_EQ(s.rfind("<?xml", 0), 0u) << svg;
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
}

TEST(ModeplotCommand, ReportSamplesGivePngAndSvg) {
  TempDir dir("samples");
  for (const char* name : {"calbalm-sample", "calblm2-sample"}) {
    app::ModeplotRequest r;
    r.cards = sample(fmt::format("{}.cards", name).c_str()).string();
    r.out = (dir.path() / "").string();
    std::ostringstream out;
    app::run_modeplot_command(r, out);
    const fs::path stem = dir.path() / name;
    expect_png_and_svg(stem);
    EXPECT_NE(out.str().find("wrote"), std::string::npos);
    fs::path csv = stem, json = stem;
    csv += "-frames.csv";
    json += ".json";
    const std::string table = read_file(csv);
    const int frames = std::string(name) == "calbalm-sample" ? 10 : 9;
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), frames + 1) << table;
    const auto summary = nlohmann::json::parse(read_file(json));
    EXPECT_EQ(summary["options"]["frames"], frames);
    EXPECT_EQ(summary["program"], std::string(name) == "calbalm-sample" ? "CALBALM" : "CALBLM2");
  }
  // Nothing half-written is left behind.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".partial-"), std::string::npos) << e.path();
}

TEST(ModeplotCommand, DeckWithoutProgramNameNeedsAxis) {
  TempDir dir("axis");
  const fs::path deck_file = dir.path() / "mode.cards";
  std::ofstream(deck_file) << deck(kCard2, kCard3, kCard4);
  app::ModeplotRequest r;
  r.cards = deck_file.string();
  r.out = (dir.path() / "plot").string();  // a stem in the deck's own folder
  std::ostringstream out;
  EXPECT_THROW(app::run_modeplot_command(r, out), InputError);
  r.axis = "longitudinal";
  r.frames = 3;  // override of NFRM
  // The deck's folder holds the user's deck: kytoon does not write into it.
  EXPECT_THROW(app::run_modeplot_command(r, out), InputError);
  r.out = (dir.path() / "plots" / "plot").string();
  app::run_modeplot_command(r, out);
  expect_png_and_svg(dir.path() / "plots" / "plot");
  const auto summary = nlohmann::json::parse(read_file(dir.path() / "plots" / "plot.json"));
  EXPECT_EQ(summary["options"]["frames"], 3);
}

// A sweep result folder with the two rows of interest.
void write_case(const fs::path& dir) {
  fs::create_directories(dir / "lateral");
  std::ofstream(dir / "lateral" / "modes.csv")
      << "V,re,im,y_re,y_im,phi_re,phi_im,mode\n"
         "19.5,-0.09,0.41,-0.23,-0.80,0.21,-0.91,lat-3\n"
         "20,-1.2318,0,-0.6449,0,-0.5326,0,lat-1\n"
         "20,-0.08890987965213504,0.4073491664062614,-0.23445153849720207,"
         "-0.8049121730254105,0.21380577410647625,-0.91623668834273,lat-3\n";
  std::ofstream(dir / "lateral" / "aero.csv") << "V,alpha_deg,CD\n19.5,6.1,0.06\n20,5.981,0.06\n";
  std::ofstream(dir / "summary.json") << R"({"case": {"title": "LRC test case"}})";
}

TEST(ModeplotCommand, ModeOfASweep) {
  TempDir dir("sweep");
  write_case(dir.path());
  const auto c = app::read_sweep_mode(dir.path(), "lat-3", 20.0, std::nullopt);
  EXPECT_EQ(c.mode.axis, ModeAxis::lateral);
  EXPECT_EQ(c.line, 4);
  EXPECT_EQ(c.mode.root, std::complex<double>(-0.08890987965213504, 0.4073491664062614));
  EXPECT_EQ(c.mode.ratios[1], std::complex<double>(0.21380577410647625, -0.91623668834273));
  EXPECT_EQ(c.options.trim_deg, 5.981);
  EXPECT_NE(c.title.find("LRC test case"), std::string::npos);
  // Defaults: the report's lateral sample (12 deg, 9 frames over one period, shifted 2.5 in).
  EXPECT_EQ(c.options.amplitude_deg, 12.0);
  EXPECT_EQ(c.options.frames, 9);
  EXPECT_TRUE(c.options.shift);
  EXPECT_NEAR(c.options.shift_m, 2.5 * 11 * kFt, 1e-12);
  EXPECT_NEAR(8 * render::frame_interval(c.options), 2 * std::numbers::pi / 0.4073491664062614,
              1e-12);
  EXPECT_NEAR(c.options.time_scale, 30.848, 5e-3);  // the sample's TIME, printed to 5 digits

  // A real root: superposed frames over 3 time constants, outline first and last.
  const auto r = app::read_sweep_mode(dir.path(), "LAT-1", 20.0, ModeAxis::lateral);
  EXPECT_FALSE(r.options.shift);
  EXPECT_EQ(r.options.frames, 10);
  EXPECT_NEAR(9 * render::frame_interval(r.options), 3.0 / 1.2318, 1e-12);
  EXPECT_EQ(r.options.outline_every, 9);
  // Amplitude capped so that no translation exceeds 12 m: |y/psi| = 0.6449 m/deg.
  EXPECT_NEAR(r.options.amplitude_deg, std::min(12.0, 12.0 / 0.6449), 1e-12);

  app::ModeplotRequest q;
  q.case_dir = dir.path().string();
  q.mode = "lat-3";
  q.speed = 20.0;
  q.out = (dir.path() / "mp" / "").string();
  std::ostringstream out;
  app::run_modeplot_command(q, out);
  expect_png_and_svg(dir.path() / "mp" / "modeplot-lat-3-V20");
  EXPECT_FALSE(fs::exists(dir.path() / "lateral" / "modeplot-lat-3-V20.png"));
}

// A mode is found by its physical name as well as by its tracked alias; its axis follows
// from the name (docs/modes.md).
TEST(ModeplotCommand, ModeOfASweepByItsPhysicalName) {
  TempDir dir("sweep-named");
  fs::create_directories(dir.path() / "lateral");
  std::ofstream(dir.path() / "lateral" / "modes.csv")
      << "V,re,im,y_re,y_im,phi_re,phi_im,mode,name,share_sway,share_roll,share_yaw\n"
         "20,-1.2318,0,-0.6449,0,-0.5326,0,lat-1,sway-aperiodic,0.99,0,0.01\n"
         "20,-0.0889,0.4073,-0.2344,-0.8049,0.2138,-0.9162,lat-2,sway,0.99,0.01,0\n";
  std::ofstream(dir.path() / "lateral" / "aero.csv") << "V,alpha_deg,CD\n20,5.981,0.06\n";
  std::ofstream(dir.path() / "summary.json") << R"({"case": {"title": "LRC test case"}})";
  const auto c = app::read_sweep_mode(dir.path(), "Sway", 20.0, std::nullopt);
  EXPECT_EQ(c.mode.axis, ModeAxis::lateral);
  EXPECT_EQ(c.line, 3);
  EXPECT_NE(c.title.find("sway (lat-2)"), std::string::npos) << c.title;
  EXPECT_EQ(app::read_sweep_mode(dir.path(), "sway-aperiodic", 20.0, std::nullopt).line, 2);
  EXPECT_EQ(app::read_sweep_mode(dir.path(), "lat-2", 20.0, std::nullopt).line, 3);
  try {
    app::read_sweep_mode(dir.path(), "roll", 20.0, std::nullopt);
    ADD_FAILURE() << "no roll mode in the table";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sway-aperiodic"), std::string::npos) << e.what();
  }
  EXPECT_THROW(app::read_sweep_mode(dir.path(), "tether-1", 20.0, std::nullopt), InputError);
}

TEST(ModeplotCommand, SweepErrorsNameWhatIsAvailable) {
  TempDir dir("sweep-errors");
  write_case(dir.path());
  try {
    app::read_sweep_mode(dir.path(), "lat-7", 20.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(e.detail().find("lat-3, lat-1"), std::string::npos) << e.what();
  }
  try {
    app::read_sweep_mode(dir.path(), "lat-3", 25.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--speed");
    EXPECT_NE(e.detail().find("outside the sweep's range"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("19.5, 20 m/s"), std::string::npos) << e.what();
  }
  // Between the rows the mode is solved from summary.json's inputs, which this folder lacks.
  try {
    app::read_sweep_mode(dir.path(), "lat-3", 19.7, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--speed");
    EXPECT_NE(e.detail().find("cannot be solved there"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("inputs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(app::read_sweep_mode(dir.path(), "mode-3", 20.0, std::nullopt), InputError);
  EXPECT_THROW(app::read_sweep_mode(dir.path(), "long-1", 20.0, std::nullopt), InputError);
  // modes.csv of an older sweep without the mode column.
  std::ofstream(dir.path() / "lateral" / "modes.csv") << "V,re,im,y_re,y_im,phi_re,phi_im\n20,-1,0,0,0,0,0\n";
  try {
    app::read_sweep_mode(dir.path(), "lat-3", 20.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "mode");
  }
  app::ModeplotRequest both;
  both.cards = "x.cards";
  both.case_dir = dir.path().string();
  std::ostringstream out;
  EXPECT_THROW(app::run_modeplot_command(both, out), InputError);
}

}  // namespace
}  // namespace kytoon
