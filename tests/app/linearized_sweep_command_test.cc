// `kytoon sweep --model linearized` on the real binary: the files of the full model (dynamic
// tether, body added mass), its tracked modes continuous (a sweep's identities are those of
// a sweep four times finer, as tests/linear/mode_tracking_test.cc checks the 1973 model's),
// its critical speeds (none for the reference balloon), the Level-1 configuration's critical
// speed beside the 1973 model's, and the options it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/crosscheck.h"
#include "support/command_run.h"
#include "support/reference_table.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

// 5 .. 50 m/s in steps of `step`.
std::string speeds(double step) {
  return fmt::format("--set VMIN=5. --set DELV={} --set NVEL={}", step,
                     static_cast<int>(std::lround(45.0 / step)) + 1);
}

// The branch name of each root of roots.csv, by speed and root.
struct Roots {
  std::vector<double> V, re, im;
  std::vector<std::string> mode;
};
Roots read_roots(const fs::path& f) {
  const auto t = testing::read_reference_table(f.string());
  EXPECT_EQ(t.columns, (std::vector<std::string>{"V", "re", "im", "mode", "name"}));
  Roots r;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    r.V.push_back(t.rows[i][0]);
    r.re.push_back(t.rows[i][1]);
    r.im.push_back(t.rows[i][2]);
    r.mode.push_back(t.text[i][3]);
  }
  return r;
}

class LinearizedSweepCommand : public ::testing::Test {
 protected:
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
  std::string out(const char* name) const { return (dir_.path() / name).string(); }
};

TEST_F(LinearizedSweepCommand, FullModelModesAreTrackedContinuously) {
  // N = 10 keeps the test short (66 states); the tracking and the files are those of any N.
  const std::string model =
      "sweep " + kScenario + " --model linearized --tether dynamic --added-mass body --nodes 10 ";
  ASSERT_EQ(run_.status(model + speeds(5.0) + " --plots --out " + out("coarse")), 0) << run_.err();
  const std::string text = run_.out();
  ASSERT_EQ(run_.status(model + speeds(1.25) + " --out " + out("fine")), 0) << run_.err();

  const fs::path coarse = dir_.path() / "coarse", fine = dir_.path() / "fine";
  for (const char* axis : {"longitudinal", "lateral"}) {
    SCOPED_TRACE(axis);
    for (const char* f : {"roots.csv", "modes.csv", "mode_table.csv", "critical.csv",
                          "tether.csv", "summary.json", "speed_plot.png", "root_locus.svg"})
      EXPECT_TRUE(fs::exists(coarse / axis / f)) << f;
    // The linear module's own tables do not apply.
    for (const char* f : {"aero.csv", "springs.csv", "uncoupled.csv", "tape11.txt"})
      EXPECT_FALSE(fs::exists(coarse / axis / f)) << f;
    const auto modes = testing::read_reference_table((coarse / axis / "modes.csv").string());
    EXPECT_EQ(modes.columns.back(), "share_tether");

    // Continuity: at every speed of the coarse sweep, each root carries the name of the same
    // root of the fine sweep (the same model at the same speed: the roots agree to the
    // static solve's tolerance, ~1e-9 of |lambda|; 1e-6 picks the same root).
    const Roots a = read_roots(coarse / axis / "roots.csv");
    const Roots b = read_roots(fine / axis / "roots.csv");
    ASSERT_EQ(a.V.size() * 37, b.V.size() * 10);  // the same roots per speed
    std::size_t compared = 0;
    for (std::size_t i = 0; i < a.V.size(); ++i)
      for (std::size_t j = 0; j < b.V.size(); ++j) {
        if (b.V[j] != a.V[i]) continue;
        const double d = std::hypot(a.re[i] - b.re[j], a.im[i] - b.im[j]);
        if (d > 1e-6 * std::hypot(a.re[i], a.im[i])) continue;
        EXPECT_EQ(a.mode[i], b.mode[j])
            << "V = " << a.V[i] << " root " << a.re[i] << "+" << a.im[i] << "i";
        ++compared;
      }
    EXPECT_EQ(compared, a.V.size());

    // The critical speeds of both sweeps agree (each refined to 1e-6 m/s, the bound 10 times
    // that); the reference
    // balloon's full model has none from 5 to 50 m/s: the moving tether damps the
    // oscillation that the 1973 model has unstable above 22.362 m/s (docs/validation.md).
    const auto sa = read_json(coarse / axis / "summary.json");
    const auto sb = read_json(fine / axis / "summary.json");
    ASSERT_EQ(sa["critical_speeds"].size(), sb["critical_speeds"].size());
    for (std::size_t c = 0; c < sa["critical_speeds"].size(); ++c) {
      EXPECT_EQ(sa["critical_speeds"][c]["mode"], sb["critical_speeds"][c]["mode"]);
      EXPECT_NEAR(sa["critical_speeds"][c]["V"].get<double>(),
                  sb["critical_speeds"][c]["V"].get<double>(), 1e-5);
    }
    EXPECT_TRUE(sa["critical_speeds"].empty()) << sa["critical_speeds"].dump();
    EXPECT_LT(sa["least_stable_root"][axis]["root"]["re"].get<double>(), 0.0);
    EXPECT_EQ(sa["model"]["name"], "linearized");
    EXPECT_EQ(sa["model"]["tether"], "dynamic");
    EXPECT_EQ(sa["model"]["nodes"], 10);
    EXPECT_EQ(sa["model"]["added_mass"], "body");
    EXPECT_EQ(sa["model"]["aero_axes"], "stability");
  }
  EXPECT_NE(text.find("dynamic tether (10 segments"), std::string::npos) << text;
  EXPECT_NE(text.find("stable over the whole sweep"), std::string::npos) << text;
}

// The Level-1 configuration through the command line: a scenario with the consistent options
// (pitch_rate_drag = "reference_point") swept by both models gives one critical speed of
// long-1 each, 22.745 and 22.748 m/s: within a tenth of the 0.3 m/s that the Level-1
// tolerance on the root allows over the slope of Re (derived in
// tests/sim/linearized_sweep_test.cc); 22.745 to the 5e-4 m/s of its printed digits.
TEST_F(LinearizedSweepCommand, QuasiStaticCriticalSpeedIsTheLinearModules) {
  const fs::path scenario = dir_.path() / "consistent.toml";
  {
    std::ifstream in(kScenario);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text += "pitch_rate_drag = \"reference_point\"\n";  // [options] is the scenario's last table
    std::ofstream(scenario) << text;
  }
  const std::string args = "sweep " + scenario.string() + " --axis longitudinal " + speeds(5.0);
  ASSERT_EQ(run_.status(args + " --out " + out("report")), 0) << run_.err();
  ASSERT_EQ(run_.status(args + " --model linearized --out " + out("linearized")), 0) << run_.err();
  const auto r = read_json(dir_.path() / "report/summary.json"),
             l = read_json(dir_.path() / "linearized/summary.json");
  ASSERT_EQ(r["critical_speeds"].size(), 1u);
  ASSERT_EQ(l["critical_speeds"].size(), 1u);
  EXPECT_EQ(l["critical_speeds"][0]["mode"], "long-1");
  EXPECT_EQ(r["model"]["name"], "report");
  EXPECT_EQ(l["model"]["tether"], "quasi-static");
  EXPECT_NEAR(l["critical_speeds"][0]["V"].get<double>(),
              r["critical_speeds"][0]["V"].get<double>(), 0.03);
  EXPECT_NEAR(r["critical_speeds"][0]["V"].get<double>(), 22.745, 5e-4);
}

// The 1973 model's limitations are not the linearized model's: with a 300 m cable at 27 ..
// 30 m/s the report's flying cable touches the ground (cable-on-ground up to 29.3 m/s, an
// invalid region of the 1973 sweep), while the nonlinear model's lumped tether has a
// converged equilibrium there; its sweep has no invalid region and no such diagnostic.
TEST_F(LinearizedSweepCommand, TheReportModelsDiagnosticsDoNotInvalidateIt) {
  const std::string args = "sweep " + kScenario +
                           " --axis longitudinal --set CLC=300 --set VMIN=27 --set NVEL=4";
  ASSERT_EQ(run_.status(args + " --out " + out("report")), 0) << run_.err();
  EXPECT_NE(run_.out().find("model not valid"), std::string::npos) << run_.out();
  ASSERT_EQ(run_.status(args + " --model linearized --out " + out("linearized")), 0) << run_.err();
  EXPECT_EQ(run_.out().find("not valid"), std::string::npos) << run_.out();
  const auto j = read_json(fs::path(out("linearized")) / "longitudinal" / "summary.json");
  EXPECT_TRUE(j["invalid_regions"].empty()) << j["invalid_regions"].dump();
  for (const auto& d : j["diagnostics"]) EXPECT_NE(d["code"], "cable-on-ground") << d.dump();
}

TEST_F(LinearizedSweepCommand, RefusesWhatDoesNotApply) {
  const std::string base = "sweep " + kScenario + " --set NVEL=2 ";
  EXPECT_EQ(run_.status(base + "--model linearized --classic --out " + out("a")), 2);
  EXPECT_NE(run_.err().find("--classic"), std::string::npos) << run_.err();
  EXPECT_EQ(run_.status(base + "--tether dynamic --out " + out("b")), 2);
  EXPECT_NE(run_.err().find("--model linearized"), std::string::npos) << run_.err();
  EXPECT_EQ(run_.status(base + "--model linearized --nodes 1 --out " + out("c")), 2);
  EXPECT_NE(run_.err().find("--nodes"), std::string::npos) << run_.err();
  EXPECT_EQ(run_.status(base + "--model linear --out " + out("d")), 2);
  for (const char* f : {"a", "b", "c", "d"}) EXPECT_FALSE(fs::exists(dir_.path() / f)) << f;
  EXPECT_EQ(run_.status("sweep --help"), 0);
  for (const char* word : {"--model", "--tether", "--nodes", "--added-mass", "--aero-axes"})
    EXPECT_NE(run_.out().find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace kytoon::app
