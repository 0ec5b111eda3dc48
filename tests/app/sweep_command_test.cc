// Tests `kytoon sweep` end to end: the output contract, scenario files, --set/--axis, the
// report's warnings, and that bad input is an InputError naming file, line and key that
// leaves no result folder behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <set>
#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/scenario_file.h"
#include "app/sweep_command.h"
#include "models/errors.h"
#include "support/command_run.h"
#include "support/reference_table.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios/";

class SweepCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("kytoon-test-{}-{}", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
                       ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::string run(SweepRequest r) {
    std::ostringstream out;
    run_sweep_command(r, out);
    return out.str();
  }
  // Runs a request that must fail as bad input; returns the message.
  std::string bad_input(SweepRequest r) {
    try {
      run(r);
    } catch (const InputError& e) {
      EXPECT_FALSE(fs::exists(*r.out)) << "a failed run left " << *r.out;
      return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return "";
  }
  fs::path dir_;
};

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST_F(SweepCommand, DefaultScenarioWritesTheOutputContract) {
  const fs::path out = dir_ / "res";
  const std::string text = run({kScenarios + "lrc-reference.toml", {}, out.string(), {}, false});
  EXPECT_NE(text.find("critical speed 22.36"), std::string::npos) << text;
  for (const char* axis : {"longitudinal", "lateral"})
    for (const char* f : {"roots.csv", "modes.csv", "tether.csv", "aero.csv", "springs.csv",
                          "uncoupled.csv", "summary.json"})
      EXPECT_TRUE(fs::exists(out / axis / f)) << axis << "/" << f;
  const auto roots = testing::read_reference_table((out / "longitudinal/roots.csv").string());
  EXPECT_EQ(roots.columns, (std::vector<std::string>{"V", "re", "im", "mode", "name"}));
  EXPECT_EQ(roots.rows.size(), 51u * 6u);  // all 2n roots at every speed
  const auto modes = testing::read_reference_table((out / "lateral/modes.csv").string());
  EXPECT_EQ(modes.columns,
            (std::vector<std::string>{"V", "re", "im", "y_re", "y_im", "phi_re", "phi_im", "mode",
                                      "name", "share_sway", "share_roll", "share_yaw"}));
  const auto tether = testing::read_reference_table((out / "lateral/tether.csv").string());
  EXPECT_EQ(tether.columns, (std::vector<std::string>{"V", "x1", "z1", "gamma0_deg", "T0",
                                                      "gamma1_deg", "T1", "cable_drag"}));
  const auto unc = testing::read_reference_table((out / "longitudinal/uncoupled.csv").string());
  EXPECT_EQ(unc.columns, (std::vector<std::string>{"V", "eq", "re", "im"}));
  EXPECT_EQ(unc.text[0][1], "x");
  const auto crit = testing::read_reference_table((out / "longitudinal/critical.csv").string());
  EXPECT_EQ(crit.columns, (std::vector<std::string>{"mode", "V", "re", "im", "kind", "name",
                                                    "direction", "valid", "reason"}));
  ASSERT_EQ(crit.text.size(), 1u);
  EXPECT_EQ(crit.text[0][0], "long-1");
  EXPECT_EQ(crit.text[0][4], "oscillatory");
  EXPECT_EQ(crit.text[0][5], "swing");
  EXPECT_EQ(crit.text[0][6], "unstable above");
  EXPECT_EQ(crit.text[0][7], "yes");
  const auto events = testing::read_reference_table((out / "longitudinal/events.csv").string());
  EXPECT_EQ(events.columns,
            (std::vector<std::string>{"event", "V", "kind", "mode", "name", "re", "im",
                                      "direction", "below_re", "below_im", "above_re", "above_im",
                                      "V_lo", "lo_re", "lo_im", "V_hi", "hi_re", "hi_im", "valid",
                                      "reason", "detail"}));
  ASSERT_EQ(events.text.size(), 1u);  // the crossing alone
  EXPECT_EQ(events.text[0][2], "crossing-oscillatory");
  const auto margins = testing::read_reference_table((out / "lateral/margins.csv").string());
  EXPECT_EQ(margins.columns,
            (std::vector<std::string>{"V", "mode", "name", "re", "im", "damping_ratio",
                                      "time_to_double_s", "time_to_half_s", "nearest_neutral_mode",
                                      "nearest_neutral_name", "nearest_neutral_re",
                                      "nearest_neutral_im", "nearest_neutral_damping_ratio",
                                      "near_neutral", "valid", "reason"}));
  ASSERT_EQ(margins.rows.size(), 51u);
  // At 3 m/s: -Re/|lambda| of the row's own root, and ln 2 / -Re (the numbers are written
  // in their shortest exact form, so the identities hold to rounding of the division).
  const auto& m3 = margins.rows[2];
  EXPECT_EQ(margins.text[2][1], "lat-2");
  EXPECT_EQ(margins.text[2][13], "yes");
  EXPECT_NEAR(m3[5], -m3[3] / std::hypot(m3[3], m3[4]), 1e-15);
  EXPECT_NEAR(m3[7], std::log(2.0) / -m3[3], 1e-9 * m3[7]);
  EXPECT_EQ(margins.text[2][6], "");  // no time to double for a decaying root

  // The report's critical speed, 22.362 m/s at Im = 1.1406 rad/s (README of the reference
  // tables): compared to those printed digits.
  const auto s = read_json(out / "longitudinal/summary.json");
  ASSERT_EQ(s["critical_speeds"].size(), 1u);
  EXPECT_NEAR(s["critical_speeds"][0]["V"].get<double>(), 22.362, 5e-4);
  EXPECT_NEAR(s["critical_speeds"][0]["root"]["im"].get<double>(), 1.1406, 5e-5);
  EXPECT_EQ(s["critical_speeds"][0]["kind"], "oscillatory");
  EXPECT_EQ(s["critical_speeds"][0]["name"], "swing");
  EXPECT_TRUE(s["critical_speeds"][0]["valid"].get<bool>());
  EXPECT_TRUE(s["invalid_regions"].empty());
  ASSERT_EQ(s["instability_intervals"].size(), 1u);
  EXPECT_EQ(s["instability_intervals"][0]["lo"]["end"], "crossing");
  EXPECT_EQ(s["instability_intervals"][0]["hi"]["end"], "sweep-end");
  ASSERT_EQ(s["events"].size(), 1u);
  EXPECT_EQ(s["margins"].size(), 51u);
  EXPECT_EQ(s["near_neutral_damping"].get<double>(), 0.01);
  EXPECT_EQ(s["inputs"]["parameters"]["SHR"]["value"].get<double>(), 0.38);
  EXPECT_TRUE(s["inputs"]["parameters"]["SHR"]["given"].get<bool>());
  // Lateral: stable throughout, closest to neutral at V ~ 3 m/s.
  const auto lat = read_json(out / "lateral/summary.json");
  EXPECT_TRUE(lat["critical_speeds"].empty());
  EXPECT_EQ(lat["least_stable_root"]["lateral"]["V"].get<double>(), 3.0);
  // ... and near neutral there: the terminal says so beside "stable".
  EXPECT_NE(text.find("stable over the whole sweep; near neutral: sway (lat-2) damping ratio "
                      "0.00077 at 3 m/s, below 0.01"),
            std::string::npos)
      << text;
  EXPECT_TRUE(lat["margins"][2]["near_neutral"].get<bool>());
}

// The LRC balloon with 300 m of cable, as a user runs it: most of the sweep has the cable on
// the ground (report limitation 1), the terminal says so first; long-1 is a positive real
// root from the first speed and passes through infinity with long-2 where the tether
// springs' denominator (eq. 17) is 0, which is not a crossing; long-4's three Hopf crossings
// are the critical speeds, the two inside the region marked.
TEST_F(SweepCommand, CableOnTheGroundIsClassifiedOnTheCommandLine) {
  const testing::CommandRun kytoon(KYTOON_EXECUTABLE, dir_);
  const fs::path out = dir_ / "c300";
  ASSERT_EQ(kytoon.status("sweep " + kScenarios + "lrc-reference.toml --axis longitudinal --set "
                          "CLC=300 --out " + out.string()),
            0)
      << kytoon.err();
  const std::string text = kytoon.out();
  const auto at = [&](const std::string& s) {
    const auto p = text.find(s);
    EXPECT_NE(p, std::string::npos) << "no '" << s << "' in\n" << text;
    return p;
  };
  const auto region = at("    model not valid below 29.338");
  EXPECT_NE(text.find("the cable lies on the ground (report limitation 1)", region), std::string::npos);
  EXPECT_LT(region, at("unstable from"));
  EXPECT_LT(region, at("critical speed"));
  EXPECT_LT(at("  longitudinal:\n"), region);
  at("unstable from the first speed (1 m/s) to 28.583116 m/s (a crossing)  [model not valid here]");
  at("swing-aperiodic (long-1), a real root: from the first speed (1 m/s) to 26.515272 m/s "
     "(through infinity)");
  const auto pole = at("26.515272 m/s: pitch-aperiodic-2 (long-1) and pitch-aperiodic-3 (long-2) "
                       "pass through infinity, not a crossing: the tether springs of eq. (16) "
                       "are unbounded");
  EXPECT_NE(text.find("long-1 unstable below, stable above", pole), std::string::npos) << text;
  at("critical speed 25.691682 m/s: swing (long-4), oscillatory (Hopf), Im = 1.2295 rad/s, "
     "unstable above  [model not valid here]");
  at("critical speed 28.583116 m/s: swing (long-4), oscillatory (Hopf), Im = 0.60444 rad/s, "
     "stable above  [model not valid here]");
  at("critical speed 34.357908 m/s: swing (long-4), oscillatory (Hopf), Im = 0.66714 rad/s, "
     "unstable above\n");
  at("unstable from 34.357908 m/s (a crossing) to the last speed (51 m/s): swing (long-4), "
     "oscillatory\n");
  EXPECT_EQ(text.find("critical speed 27"), std::string::npos) << text;
  EXPECT_EQ(text.find("critical speed 26"), std::string::npos) << text;

  const auto crit = testing::read_reference_table((out / "longitudinal/critical.csv").string());
  ASSERT_EQ(crit.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(crit.text[i][0], "long-4");
    EXPECT_GT(std::abs(crit.rows[i][1] - 27.0), 0.5);
    EXPECT_EQ(crit.text[i][7], i < 2 ? "no" : "yes");
  }
  const auto events = testing::read_reference_table((out / "longitudinal/events.csv").string());
  std::vector<std::string> through_infinity;
  for (std::size_t i = 0; i < events.text.size(); ++i)
    if (events.text[i][2] == "through-infinity") {
      through_infinity.push_back(events.text[i][3]);
      EXPECT_EQ(events.text[i][18], "no");  // inside the region
      EXPECT_EQ(events.text[i][5], "");     // no finite root
    }
  EXPECT_EQ(through_infinity, (std::vector<std::string>{"long-1", "long-2"}));
  const auto s = read_json(out / "longitudinal/summary.json");
  ASSERT_EQ(s["invalid_regions"].size(), 1u);
  EXPECT_EQ(s["invalid_regions"][0]["code"], "cable-on-ground");
  EXPECT_TRUE(s["invalid_regions"][0]["from_lowest"].get<bool>());
  ASSERT_EQ(s["instability_intervals"].size(), 2u);
  EXPECT_EQ(s["instability_intervals"][0]["lo"]["end"], "sweep-end");
  EXPECT_FALSE(s["instability_intervals"][0]["lo"]["valid"].get<bool>());
  EXPECT_EQ(s["instability_intervals"][0]["branches"][0]["mode"], "long-1");
  EXPECT_EQ(s["instability_intervals"][0]["branches"][0]["hi"]["end"], "through-infinity");
  EXPECT_FALSE(s["least_stable_root"]["longitudinal"]["valid"].get<bool>());
  EXPECT_EQ(s["least_stable_root"]["longitudinal"]["where_valid"]["mode"], "long-4");
}

TEST_F(SweepCommand, LateralPhiPerPsiIsWrittenInDegreesPerDegree) {
  const fs::path out = dir_ / "res";
  run({kScenarios + "lrc-reference.toml", "lateral", out.string(), {"NVEL=1"}, true});
  const auto modes = testing::read_reference_table((out / "lateral/modes.csv").string());
  // Roll mode at V = 1: tape 8 prints phi/psi = -.12250 (rad/deg) = -7.0187 deg/deg.
  const auto& roll = modes.rows.back();
  EXPECT_NEAR(roll[5], -0.12250 * 180.0 / M_PI, 0.00001 * 180.0 / M_PI);
  // --classic keeps the printed tape-8 number.
  std::ifstream t8(out / "lateral/tape8.txt");
  const std::string text((std::istreambuf_iterator<char>(t8)), {});
  EXPECT_NE(text.find("-.12250"), std::string::npos) << text;
}

TEST_F(SweepCommand, ClassicListingsUseTheReportsFormats) {
  const fs::path out = dir_ / "res";
  run({kScenarios + "lrc-reference.toml", "longitudinal", out.string(), {"NVEL=10"}, true});
  std::ifstream t11(out / "longitudinal/tape11.txt");
  const std::string text((std::istreambuf_iterator<char>(t11)), {});
  // Tape 11, V = 1: -1.269233E-02 .238376 ... as printed in the report.
  EXPECT_NE(text.find("-1.269233E-02"), std::string::npos) << text;
  EXPECT_NE(text.find(".238376"), std::string::npos);
  EXPECT_NE(text.find("CIRCLE"), std::string::npos);  // the tenth speed's symbol
  for (const char* f : {"tape8.txt", "tape30.txt", "tape31.txt", "tape32.txt", "tape33.txt"})
    EXPECT_TRUE(fs::exists(out / "longitudinal" / f)) << f;
}

TEST_F(SweepCommand, CardDeckRunsItsOwnAxis) {
  const fs::path out = dir_ / "res";
  run({kScenarios + "lrc-longitudinal.deck", {}, out.string(), {}, false});
  EXPECT_TRUE(fs::exists(out / "longitudinal/roots.csv"));
  EXPECT_FALSE(fs::exists(out / "lateral"));
  const auto s = read_json(out / "summary.json");
  EXPECT_EQ(s["inputs"]["speeds"].size(), 51u);
}

TEST_F(SweepCommand, SeveralCasesGetOneFolderEach) {
  const fs::path in = write("two.toml", R"(
title = "LRC"
axes = "longitudinal"
speeds = { list = [10.0, 20.0, 30.0] }
[[case]]
title = "short cable"
parameters = { CLC = 30.0 }
[[case]]
parameters = { CLC = 120.0 }
)");
  const fs::path out = dir_ / "res";
  run({in.string(), {}, out.string(), {}, false});
  // The folders are named after the cases' titles: case-N-<slug>.
  EXPECT_TRUE(fs::exists(out / "case-1-short-cable/longitudinal/roots.csv"));
  EXPECT_TRUE(fs::exists(out / "case-2-lrc-case-2/longitudinal/roots.csv"));
  const auto index = read_json(out / "summary.json");
  EXPECT_EQ(index["cases"][0]["title"], "short cable");
  EXPECT_EQ(index["cases"][0]["folder"], "case-1-short-cable");
  EXPECT_EQ(index["cases"][1]["title"], "LRC - case 2");
  EXPECT_EQ(index["cases"][1]["folder"], "case-2-lrc-case-2");
  const auto t1 = testing::read_reference_table((out / "case-1-short-cable/longitudinal/tether.csv").string());
  const auto t2 = testing::read_reference_table((out / "case-2-lrc-case-2/longitudinal/tether.csv").string());
  EXPECT_LT(t1.rows[0][2], 30.0);   // z1 below the cable length
  EXPECT_GT(t2.rows[0][2], 60.0);
}

TEST_F(SweepCommand, UserDefinedCoefficientsReplaceTheCurveFits) {
  // The report's C_D fit given as a table of itself: the roots must not move beyond the
  // interpolation error of a makima table at 0.25 deg spacing.
  std::string alpha, values;
  for (int i = 0; i <= 60; ++i) {
    const double a = (i * 0.25) * M_PI / 180.0, x = a - 0.023;
    alpha += fmt::format("{}{}", i ? ", " : "", i * 0.25);
    values += fmt::format("{}{}", i ? ", " : "", 0.0487 + 186.2 * std::pow(x, 6));
  }
  const fs::path in = write("table.toml", fmt::format(R"(
axes = ["longitudinal"]
speeds = {{ list = [22.0] }}
[aero.CD]
kind = "table"
alpha_deg = [{}]
values = [{}]
[aero.CMR]
kind = "polynomial"
coefficients = [-0.0106, 0.1435]
)", alpha, values));
  const fs::path out = dir_ / "res";
  run({in.string(), {}, out.string(), {}, false});
  const auto s = read_json(out / "summary.json");
  EXPECT_TRUE(s["inputs"]["aero_about_reference_point"]["CD"]["given"].get<bool>());
  const auto aero = testing::read_reference_table((out / "longitudinal/aero.csv").string());
  // Printed C_D at V = 22 is 0.058751 (tape 30): the table reproduces it within 0.75 units
  // of the printed digit, as the curve fit does (makima error at this spacing ~1e-9).
  EXPECT_NEAR(aero.rows[0][2], 0.058751, 0.75e-6);
}

TEST_F(SweepCommand, SetAndAxisOverrideTheInput) {
  const fs::path out = dir_ / "res";
  run({kScenarios + "lrc-reference.toml", "lateral", out.string(), {"CLC=100.", "NVEL=3"}, false});
  EXPECT_FALSE(fs::exists(out / "longitudinal"));
  const auto s = read_json(out / "lateral/summary.json");
  EXPECT_EQ(s["inputs"]["parameters"]["CLC"]["value"].get<double>(), 100.0);
  EXPECT_EQ(s["inputs"]["speeds"].size(), 3u);
}

// --axis chooses among the axes the input has data for: a $LONGDTA deck has no lateral
// data (its lateral variables would be the report's defaults, not the deck's).
TEST_F(SweepCommand, AxisOnlyAmongTheInputsAxes) {
  const std::string out = (dir_ / "res").string();
  const std::string deck = kScenarios + "lrc-longitudinal.deck";
  for (const char* axis : {"lateral", "both"}) {
    const std::string msg = bad_input({deck, axis, out, {}, false});
    EXPECT_NE(msg.find("lrc-longitudinal.deck:1: --axis"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no lateral data ($LATDATA)"), std::string::npos) << msg;
  }
  run({deck, "longitudinal", out, {"NVEL=2"}, false});
  EXPECT_TRUE(fs::exists(dir_ / "res/longitudinal/roots.csv"));
}

// A --set of a variable that no axis of the sweep reads is refused, naming it.
TEST_F(SweepCommand, SetOfAVariableTheSweepDoesNotUse) {
  const std::string out = (dir_ / "res").string();
  std::string msg = bad_input({kScenarios + "lrc-longitudinal.deck", {}, out, {"XXOI=20"}, false});
  EXPECT_NE(msg.find("--set: XXOI: a lateral ($LATDATA) variable; this run "
                     "(lrc-longitudinal.deck, longitudinal) does not use it"),
            std::string::npos)
      << msg;
  msg = bad_input({kScenarios + "lrc-lateral.deck", {}, out, {"CLC=70", "CMQR=-0.2"}, false});
  EXPECT_NE(msg.find("--set: CMQR: a longitudinal ($LONGDTA) variable"), std::string::npos) << msg;
  msg = bad_input({kScenarios + "lrc-reference.toml", "longitudinal", out, {"RATIOKY=2"}, false});
  EXPECT_NE(msg.find("RATIOKY"), std::string::npos) << msg;
  // With both axes of the scenario the lateral variable is used.
  run({kScenarios + "lrc-reference.toml", "both", out, {"XXOI=20", "NVEL=2"}, false});
  const auto s = read_json(dir_ / "res/lateral/summary.json");
  EXPECT_EQ(s["inputs"]["parameters"]["XXOI"]["value"].get<double>(), 20.0);
  // A deck of a longitudinal and a lateral case: the --set applies to both, and the lateral
  // case uses it.
  const fs::path deck = write("both.deck", "LONGITUDINAL\n $LONGDTA VMIN=1., NVEL=2, DELV=1.$\n"
                                           "LATERAL\n $LATDATA VMIN=1., NVEL=2, DELV=1.$\n");
  fs::remove_all(out);
  run({deck.string(), {}, out, {"XXOI=20"}, false});
  EXPECT_EQ(read_json(dir_ / "res/case-2-lateral/lateral/summary.json")["inputs"]["parameters"]
                     ["XXOI"]["value"]
                .get<double>(),
            20.0);
}

TEST_F(SweepCommand, LowSpeedAndCableOnTheGroundAreDiagnostics) {
  const fs::path out = dir_ / "res";
  run({kScenarios + "lrc-reference.toml", "longitudinal", out.string(),
       {"VMIN=.3", "NVEL=1", "CLC=400."}, false});
  const auto s = read_json(out / "summary.json");
  std::set<std::string> codes;
  for (const auto& d : s["diagnostics"]) codes.insert(d["code"].get<std::string>());
  EXPECT_TRUE(codes.count("low-speed"));
  EXPECT_TRUE(codes.count("cable-on-ground"));  // 400 m of cable weighs 137 N > 82 N of lift
}

TEST_F(SweepCommand, BadInputNamesFileLineAndKey) {
  const std::string out = (dir_ / "res").string();
  auto msg = bad_input({write("a.toml", "title = \"x\"\n[parameters]\nSHRR = 0.4\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("a.toml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("SHRR"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'SHR'"), std::string::npos) << msg;

  msg = bad_input({write("b.toml", "title = \"x\"\n[speedz]\nvmin = 1\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("b.toml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'speeds'"), std::string::npos) << msg;

  msg = bad_input({write("c.toml", "[speeds]\nnvel = 0\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("c.toml:2: NVEL"), std::string::npos) << msg;

  msg = bad_input({write("d.toml", "[speeds]\nlist = [1.0, -2.0]\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("speeds.list"), std::string::npos) << msg;

  msg = bad_input({write("e.toml", "[parameters]\nWC = 0.0\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("e.toml:2: WC"), std::string::npos) << msg;
  EXPECT_NE(msg.find("limitation 5"), std::string::npos) << msg;

  msg = bad_input({write("f.toml", "[parameters]\nCDINS = -0.2\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("CD"), std::string::npos) << msg;
  EXPECT_NE(msg.find("limitation 6"), std::string::npos) << msg;

  msg = bad_input({write("g.toml", "[parameters]\nBUOY = 100.0\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("g.toml:2: BUOY"), std::string::npos) << msg;

  // Too heavy to fly at 0.3 m/s: the report's curve fits then "trim" at 219 deg.
  msg = bad_input({write("g2.toml", "[parameters]\nWTS = 200.0\n[speeds]\nvmin = 0.3\n").string(),
                   {}, out, {}, false});
  EXPECT_NE(msg.find("cannot trim"), std::string::npos) << msg;
  EXPECT_NE(msg.find("trim"), std::string::npos) << msg;

  msg = bad_input({write("h.toml", "[parameters\nS = 1\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("h.toml:1"), std::string::npos) << msg;

  msg = bad_input({write("i.deck", "ID CARD\n $LONGDTA CLC=6O.$\n").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("i.deck:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("CLC"), std::string::npos) << msg;

  msg = bad_input({kScenarios + "lrc-reference.toml", {}, out, {"CLQ=1"}, false});
  EXPECT_NE(msg.find("--set"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'CLQR'"), std::string::npos) << msg;

  msg = bad_input({kScenarios + "lrc-reference.toml", {}, out, {"CLC=lots"}, false});
  EXPECT_NE(msg.find("CLC"), std::string::npos) << msg;

  msg = bad_input({(dir_ / "missing.toml").string(), {}, out, {}, false});
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST_F(SweepCommand, NeverReplacesAFolderItDidNotWrite) {
  const fs::path out = dir_ / "precious";
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "...";
  EXPECT_THROW(run({kScenarios + "lrc-reference.toml", {}, out.string(), {"NVEL=2"}, false}),
               InputError);
  EXPECT_TRUE(fs::exists(out / "thesis.tex"));
  // An earlier kytoon result is replaced whole.
  const fs::path res = dir_ / "res";
  run({kScenarios + "lrc-reference.toml", {}, res.string(), {"NVEL=2"}, false});
  run({kScenarios + "lrc-reference.toml", "lateral", res.string(), {"NVEL=2"}, false});
  EXPECT_FALSE(fs::exists(res / "longitudinal"));
  EXPECT_TRUE(fs::exists(res / "lateral/roots.csv"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(SweepCommand, CommandLineExitCodes) {
  const std::string exe = KYTOON_EXECUTABLE;
  const auto status = [&](const std::string& args) {
    const int s = std::system((exe + " " + args + " >" + (dir_ / "o.txt").string() + " 2>" +
                               (dir_ / "e.txt").string())
                                  .c_str());
    return WEXITSTATUS(s);
  };
  EXPECT_EQ(status("--help"), 0);
  EXPECT_EQ(status("sweep --help"), 0);
  std::ifstream help(dir_ / "o.txt");
  const std::string h((std::istreambuf_iterator<char>(help)), {});
  for (const char* word : {"--axis", "--out", "--set", "--classic", "INPUT"})
    EXPECT_NE(h.find(word), std::string::npos) << word;
  EXPECT_EQ(status("sweep " + (dir_ / "nope.toml").string()), 2);
  EXPECT_EQ(status("sweep --axis sideways " + kScenarios + "lrc-reference.toml"), 2);
  EXPECT_EQ(status("frobnicate"), 2);
  EXPECT_EQ(status("sweep " + kScenarios + "lrc-reference.toml --set NVEL=2 --out " +
                   (dir_ / "ok").string()),
            0);
  // The plots of that result, and the mode plot of one of its modes and of the report's cards.
  // The plots go beside the sweep, not into it.
  EXPECT_EQ(status("plot " + (dir_ / "ok").string()), 0);
  EXPECT_TRUE(fs::exists(dir_ / "ok-plots/longitudinal/speed_plot.png"));
  EXPECT_TRUE(fs::exists(dir_ / "ok-plots/lateral/root_locus.svg"));
  EXPECT_FALSE(fs::exists(dir_ / "ok/longitudinal/speed_plot.png"));
  EXPECT_EQ(status("plot " + (dir_ / "nothing").string()), 2);
  EXPECT_EQ(status("plot " + (dir_ / "ok").string() + " --im-range 3 1"), 2);
  EXPECT_EQ(status("modeplot --case " + (dir_ / "ok").string() + " --mode long-1 --speed 2 --out " +
                   (dir_ / "mp/").string()),
            0);
  EXPECT_EQ(status("modeplot --case " + (dir_ / "ok").string() + " --mode long-7 --speed 2"), 2);
  EXPECT_EQ(status("modeplot " + kScenarios + "calbalm-sample.cards --out " + (dir_ / "mp/").string()), 0);
  EXPECT_TRUE(fs::exists(dir_ / "mp/calbalm-sample.png"));
  EXPECT_EQ(status("modeplot"), 2);
  // A short nonlinear run, and its bad inputs.
  EXPECT_EQ(status("simulate " + kScenarios + "lrc-reference.toml --speed 20 --duration 1 --out " +
                   (dir_ / "sim").string()),
            0);
  for (const char* f : {"trajectory.csv", "tether.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_ / "sim" / f)) << f;
  EXPECT_EQ(status("simulate " + kScenarios + "lrc-reference.toml --speed 0 --duration 1 --out " +
                   (dir_ / "sim0").string()),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "sim0"));
  EXPECT_EQ(status("simulate " + kScenarios + "lrc-reference.toml --speed 20 --duration 1 --nodes 0"), 2);
  EXPECT_EQ(status("simulate " + kScenarios + "lrc-reference.toml --duration 1"), 2);
  // The scenario's [simulation] table, overridden by the command line.
  const fs::path sc = write("sim.toml",
                            "[simulation]\nspeed = 15.0\nduration = 0.5\ntether = \"dynamic\"\n"
                            "nodes = 4\ndisturbance = { yaw_deg = 1.0 }\n");
  EXPECT_EQ(status("simulate " + sc.string() + " --nodes 6 --out " + (dir_ / "simsc").string()), 0);
  const auto s = read_json(dir_ / "simsc/summary.json");
  EXPECT_EQ(s["simulation"]["wind_speed"].get<double>(), 15.0);
  EXPECT_EQ(s["simulation"]["segments"].get<int>(), 6);
  EXPECT_EQ(s["simulation"]["tether"], "dynamic");
  EXPECT_EQ(s["simulation"]["disturbance"]["yaw_deg"].get<double>(), 1.0);
  EXPECT_EQ(status("simulate " + write("bad.toml", "[simulation]\nspeeed = 3.0\n").string()), 2);
}

}  // namespace
}  // namespace kytoon::app
