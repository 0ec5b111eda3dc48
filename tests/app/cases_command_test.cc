// The kytoon executable on inputs with several cases and on single-axis decks: --case by
// number, title, slug and all for simulate, linearize, crosscheck and render, the line that
// names the default case, a bad --case; the input's axis honoured (the lateral deck's
// cross-check is lateral, --axis lateral on a $LONGDTA deck refused); a --set of a variable
// the run does not use refused; a weak MAC flagged.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios/";
// Three cases: the reference cable (61 m), 30 m and 120 m; [simulation] 0.2 s at 20 m/s.
const std::string kThree = std::string(KYTOON_TEST_DATA_DIR) + "/three-cases.toml";
const char* const kFolders[] = {"case-1-reference-cable", "case-2-short-cable-30-m",
                                "case-3-long-cable-120-m"};

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

// The rows of a CSV file as text cells, the header first.
std::vector<std::vector<std::string>> read_cells(const fs::path& f) {
  std::ifstream in(f);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  for (std::size_t i = 0; i < rows.at(0).size(); ++i)
    if (rows[0][i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class CasesCommand : public ::testing::Test {
 protected:
  int status(const std::string& args) { return run_.status(args); }
  std::string out() const { return run_.out(); }
  std::string err() const { return run_.err(); }
  fs::path at(const std::string& name) const { return dir_.path() / name; }
  std::string out_arg(const std::string& name) const { return " --out " + at(name).string(); }
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
};

// simulate: the scenario's [simulation] table gives speed and duration.
TEST_F(CasesCommand, SimulateChoosesACaseByNumberTitleSlugOrAll) {
  ASSERT_EQ(status("simulate " + kThree + out_arg("default")), 0) << err();
  EXPECT_NE(out().find(kThree + " has 3 cases; using case 1 'Reference cable' (choose with "
                                "--case N|TITLE|all)\n"),
            std::string::npos)
      << out();
  EXPECT_EQ(read_json(at("default") / "summary.json")["case"]["title"], "Reference cable");

  // The same case by its number, its title in another letter case and its slug; the balloon
  // flies below the length of its cable (30 m), or well above half of it (120 m).
  for (const std::string& choice : {std::string("2"), std::string("\"SHORT cable (30 m)\"")}) {
    ASSERT_EQ(status("simulate " + kThree + " --case " + choice + out_arg("short")), 0) << err();
    EXPECT_EQ(out().find("has 3 cases"), std::string::npos) << out();
    const auto s = read_json(at("short") / "summary.json");
    EXPECT_EQ(s["case"]["title"], "Short cable (30 m)") << choice;
    EXPECT_EQ(s["parameters"]["CLC"]["value"].get<double>(), 30.0);
    EXPECT_LT(-s["equilibrium"]["cm"][2].get<double>(), 30.0);
  }
  ASSERT_EQ(status("simulate " + kThree + " --case long-cable-120-m" + out_arg("long")), 0) << err();
  const auto s = read_json(at("long") / "summary.json");
  EXPECT_EQ(s["parameters"]["CLC"]["value"].get<double>(), 120.0);
  EXPECT_GT(-s["equilibrium"]["cm"][2].get<double>(), 60.0);

  ASSERT_EQ(status("simulate " + kThree + " --case all" + out_arg("all")), 0) << err();
  const auto index = read_json(at("all") / "summary.json");
  ASSERT_EQ(index["cases"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto& e = index["cases"][i];
    EXPECT_EQ(e["folder"], kFolders[i]);
    EXPECT_EQ(e["source"], kThree);
    EXPECT_GT(e["line"].get<int>(), 0);
    EXPECT_TRUE(fs::exists(at("all") / kFolders[i] / "trajectory.csv")) << kFolders[i];
    EXPECT_EQ(read_json(at("all") / kFolders[i] / "summary.json")["case"]["title"], e["title"]);
  }
  EXPECT_EQ(index["cases"][2]["title"], "Long cable, 120 m");
  EXPECT_FALSE(fs::exists(at("all") / "trajectory.csv"));
}

// A shorter tether is a stiffer spring: the swing mode long-1 is faster on the 30 m cable.
TEST_F(CasesCommand, LinearizeAndCrosscheckChooseACase) {
  ASSERT_EQ(status("linearize " + kThree + " --speed 20" + out_arg("lin")), 0) << err();
  EXPECT_NE(out().find("has 3 cases; using case 1 'Reference cable'"), std::string::npos) << out();
  ASSERT_EQ(status("linearize " + kThree + " --speed 20 --case SHORT-CABLE-30-M" + out_arg("lin2")),
            0)
      << err();
  EXPECT_EQ(read_json(at("lin2") / "linearization.json")["case"]["title"], "Short cable (30 m)");

  ASSERT_EQ(status("crosscheck " + kThree + " --speed 20 --no-fit --mode long-1 --case all" +
                   out_arg("cc")),
            0)
      << err();
  EXPECT_EQ(read_json(at("cc") / "summary.json")["cases"].size(), 3u);
  std::vector<double> frequency;
  for (const char* folder : kFolders) {
    const auto j = read_json(at("cc") / folder / "crosscheck.json");
    ASSERT_EQ(j["modes"].size(), 1u) << folder;
    EXPECT_EQ(j["modes"][0]["level1"], "pass") << folder;
    frequency.push_back(j["modes"][0]["linearized"]["im"].get<double>());
  }
  EXPECT_GT(frequency[1], frequency[0] * 1.1);  // 1.257 against 1.071 rad/s
  EXPECT_LT(frequency[2], frequency[0]);

  ASSERT_EQ(status("crosscheck " + kThree + " --speed 20 --no-fit --case \"Long cable, 120 m\"" +
                   out_arg("cc3")),
            0)
      << err();
  const auto j = read_json(at("cc3") / "crosscheck.json");
  EXPECT_EQ(j["case"]["title"], "Long cable, 120 m");
  // The scenario has both axes: both are checked, into one table.
  EXPECT_EQ(j["axes"], nlohmann::json({"longitudinal", "lateral"}));
  EXPECT_EQ(j["modes"].size(), 8u);  // 4 + 4 roots with Im >= 0 at 20 m/s
}

TEST_F(CasesCommand, RenderChoosesACaseOfASweepResult) {
  ASSERT_EQ(status("sweep " + kThree + out_arg("sweep")), 0) << err();
  for (const char* folder : kFolders)
    EXPECT_TRUE(fs::exists(at("sweep") / folder / "longitudinal/modes.csv")) << folder;
  const std::string small = " --mode long-1 --speed 20 --frames 2 --width 32 --height 32 --antialias 1";
  // Default: case 1, and the line that says so.
  ASSERT_EQ(status("render --sweep " + at("sweep").string() + small + out_arg("r1")), 0) << err();
  EXPECT_NE(out().find("has 3 cases; using case 1 'Reference cable'"), std::string::npos) << out();
  // By title, slug or number: the mode of that case (long-1 at 20 m/s: -0.0497 + 1.0705i on
  // the reference cable, -0.2789 + 1.2535i on the 30 m cable, as the sweep's modes.csv).
  for (const std::string& choice : {std::string("'Short cable (30 m)'"), std::string("short-cable-30-m"),
                                    std::string("2")}) {
    ASSERT_EQ(status("render --sweep " + at("sweep").string() + " --case " + choice + small +
                     out_arg("r2")),
              0)
        << err();
    const auto m = read_json(at("r2") / "manifest.json");
    ASSERT_EQ(m["frames"].size(), 2u);
    EXPECT_NEAR(m["frames"][0]["lambda"]["im"].get<double>(), 1.25353, 5e-6) << choice;
  }
  EXPECT_NEAR(read_json(at("r1") / "manifest.json")["frames"][0]["lambda"]["im"].get<double>(),
              1.07045, 5e-6);
  ASSERT_EQ(status("render --sweep " + at("sweep").string() + " --case all" + small + out_arg("r3")),
            0)
      << err();
  for (const char* folder : kFolders)
    EXPECT_TRUE(fs::exists(at("r3") / folder / "frame_00001.png")) << folder;
  EXPECT_EQ(read_json(at("r3") / "summary.json")["cases"][1]["folder"], kFolders[1]);
  // The documented use with one case folder keeps working; the whole result is refused
  // there, with the way to choose.
  ASSERT_EQ(status("render --case " + (at("sweep") / kFolders[1]).string() + small + out_arg("r4")),
            0)
      << err();
  EXPECT_NEAR(read_json(at("r4") / "manifest.json")["frames"][0]["lambda"]["im"].get<double>(),
              1.25353, 5e-6);
  EXPECT_EQ(status("render --case " + at("sweep").string() + small + out_arg("r5")), 2);
  EXPECT_NE(err().find("--sweep " + at("sweep").string() + " --case N|TITLE|all"), std::string::npos)
      << err();
  EXPECT_FALSE(fs::exists(at("r5")));
  // A simulation of every case: its trajectories by case.
  ASSERT_EQ(status("simulate " + kThree + " --case all" + out_arg("sim")), 0) << err();
  ASSERT_EQ(status("render --trajectory " + at("sim").string() +
                   " --case 3 --frames 2 --width 32 --height 32 --antialias 1" + out_arg("r6")),
            0)
      << err();
  EXPECT_NE(out().find("case 3 'Long cable, 120 m'"), std::string::npos) << out();
}

TEST_F(CasesCommand, BadCaseIsRefusedListingTheCases) {
  for (const std::string& cmd : {"simulate " + kThree, "linearize " + kThree + " --speed 20",
                                 "crosscheck " + kThree + " --speed 20 --no-fit"})
    for (const char* choice : {"4", "0", "medium-cable"}) {
      EXPECT_EQ(status(cmd + " --case " + choice + out_arg("bad")), 2) << cmd << " " << choice;
      EXPECT_NE(err().find("--case"), std::string::npos) << err();
      EXPECT_NE(err().find("  1  reference-cable   'Reference cable'"), std::string::npos) << err();
      EXPECT_NE(err().find("  3  long-cable-120-m  'Long cable, 120 m'"), std::string::npos) << err();
      EXPECT_FALSE(fs::exists(at("bad")));
    }
  // A single-case input has case 1 only.
  EXPECT_EQ(status("simulate " + kScenarios + "lrc-reference.toml --speed 20 --duration 0.1 --case 2" +
                   out_arg("bad")),
            2);
  EXPECT_NE(err().find("from 1 to 1"), std::string::npos) << err();
}

// The report's lateral deck: the cross-check runs the lateral axis, and its report roots are
// the lateral program's (tape 11 at 10 m/s: lat-1 = -0.68131, printed to 6 digits).
TEST_F(CasesCommand, TheLateralDeckIsCheckedOnItsAxis) {
  ASSERT_EQ(status("crosscheck " + kScenarios + "lrc-lateral.deck --speed 10 --no-fit" +
                   out_arg("cc")),
            0)
      << err();
  const auto j = read_json(at("cc") / "crosscheck.json");
  EXPECT_EQ(j["axes"], nlohmann::json({"lateral"}));
  ASSERT_EQ(j["modes"].size(), 4u);
  for (const auto& m : j["modes"]) {
    EXPECT_EQ(m["axis"], "lateral");
    EXPECT_EQ(m["mode"].get<std::string>().rfind("lat-", 0), 0u) << m.dump();
    EXPECT_EQ(m["level1"], "pass");
  }
  EXPECT_NEAR(j["modes"][0]["report"]["re"].get<double>(), -0.68131, 5e-6);
  // The console table: report, consistent (what Level 1 compares with), linearized, MAC.
  for (const char* word : {"lateral axis", "report (1/s)", "consistent (1/s)", "linearized (1/s)", "MAC"})
    EXPECT_NE(out().find(word), std::string::npos) << word << "\n" << out();
  // And the longitudinal deck's, the longitudinal.
  ASSERT_EQ(status("crosscheck " + kScenarios + "lrc-longitudinal.deck --speed 10 --no-fit" +
                   out_arg("cc2")),
            0)
      << err();
  EXPECT_EQ(read_json(at("cc2") / "crosscheck.json")["axes"], nlohmann::json({"longitudinal"}));
}

TEST_F(CasesCommand, AnAxisTheInputHasNoDataForIsRefused) {
  const std::string deck = kScenarios + "lrc-longitudinal.deck";
  for (const std::string& cmd : {"crosscheck " + deck + " --speed 10 --no-fit --axis lateral",
                                 "crosscheck " + deck + " --speed 10 --no-fit --axis both",
                                 "linearize " + deck + " --speed 10 --axis lateral",
                                 "sweep " + deck + " --axis lateral"}) {
    EXPECT_EQ(status(cmd + out_arg("bad")), 2) << cmd;
    EXPECT_NE(err().find("lrc-longitudinal.deck:1: --axis"), std::string::npos) << err();
    EXPECT_NE(err().find("has no lateral data ($LATDATA)"), std::string::npos) << err();
    EXPECT_FALSE(fs::exists(at("bad")));
  }
  // linearize matches only the deck's axis; the other axis's eigenvalues are written
  // unmatched.
  ASSERT_EQ(status("linearize " + deck + " --speed 10" + out_arg("lin")), 0) << err();
  const auto lin = read_json(at("lin") / "linearization.json");
  for (const auto& e : lin["eigenvalues"])
    if (e.contains("mode")) {
      EXPECT_EQ(e["axis"], "longitudinal") << e.dump();
    }
  EXPECT_NE(out().find("the lateral axis's (not matched"), std::string::npos) << out();
}

TEST_F(CasesCommand, SetOfAVariableTheRunDoesNotUseIsRefused) {
  const std::string deck = kScenarios + "lrc-longitudinal.deck";
  for (const std::string& cmd : {"sweep " + deck, "crosscheck " + deck + " --speed 10 --no-fit"}) {
    EXPECT_EQ(status(cmd + " --set XXOI=20" + out_arg("bad")), 2) << cmd;
    EXPECT_NE(err().find("--set: XXOI: a lateral ($LATDATA) variable; this run "
                         "(lrc-longitudinal.deck, longitudinal) does not use it"),
              std::string::npos)
        << cmd << "\n" << err();
    EXPECT_FALSE(fs::exists(at("bad")));
  }
  // simulate runs the nonlinear model, which has no RATIOKY and takes its own speed.
  for (const char* set : {"RATIOKY=2", "VMIN=3"}) {
    EXPECT_EQ(status("simulate " + deck + " --speed 20 --duration 0.1 --set " + set + out_arg("bad")), 2);
    EXPECT_NE(err().find(std::string("--set: ") + std::string(set).substr(0, std::string(set).find('='))),
              std::string::npos)
        << err();
  }
  // The nonlinear model's roll inertia is XXOI, on any deck: simulate and linearize (which
  // writes both axes' eigenvalues) use it.
  EXPECT_EQ(status("simulate " + deck + " --speed 20 --duration 0.1 --set XXOI=20" + out_arg("sim")), 0)
      << err();
  EXPECT_EQ(status("linearize " + deck + " --speed 20 --set XXOI=20" + out_arg("lin")), 0) << err();
}

// At 5 m/s with the dynamic tether, the linear module's long-3 (-0.170 + 4.233i) is matched
// to the nonlinear model's -1.052 + 1.720i, whose shape differs: MAC 0.86 (N = 40). It is
// flagged in the console and in every output; the other matches have MAC > 0.997.
TEST_F(CasesCommand, AWeakMacIsFlagged) {
  const std::string input = kScenarios + "lrc-reference.toml --speed 5 --tether dynamic";
  ASSERT_EQ(status("linearize " + input + out_arg("lin")), 0) << err();
  EXPECT_NE(out().find("! weak match: pitch-2 (long-3), MAC 0.8"), std::string::npos) << out();
  int weak = 0;
  const auto lin = read_json(at("lin") / "linearization.json");
  for (const auto& e : lin["eigenvalues"]) {
    if (!e.contains("mode")) continue;
    const double mac = e["mac"].get<double>();
    EXPECT_EQ(e["weak_mac"].get<bool>(), mac < 0.9) << e.dump();
    if (e["mode"] == "long-3") {
      EXPECT_LT(mac, 0.9);
      EXPECT_GT(mac, 0.8);
      ++weak;
    } else {
      EXPECT_GT(mac, 0.99) << e.dump();
    }
  }
  EXPECT_EQ(weak, 1);
  const auto ev = read_cells(at("lin") / "eigenvalues.csv");
  const std::size_t cm = column(ev, "mode"), cw = column(ev, "weak_mac");
  for (std::size_t i = 1; i < ev.size(); ++i)
    EXPECT_EQ(ev[i][cw], ev[i][cm] == "long-3" ? "true" : ev[i][cm].empty() ? "" : "false") << i;

  ASSERT_EQ(status("crosscheck " + input + " --axis longitudinal --no-fit" + out_arg("cc")), 0)
      << err();
  EXPECT_NE(out().find("! weak match: pitch-2 (long-3) at 5 m/s, MAC 0.8"), std::string::npos) << out();
  const auto cc = read_cells(at("cc") / "crosscheck.csv");
  const std::size_t mode = column(cc, "mode"), flag = column(cc, "weak_mac");
  ASSERT_EQ(cc.size(), 4u);  // 3 longitudinal modes at 5 m/s
  for (std::size_t i = 1; i < cc.size(); ++i)
    EXPECT_EQ(cc[i][flag], cc[i][mode] == "long-3" ? "true" : "false") << i;
  const auto j = read_json(at("cc") / "crosscheck.json");
  for (const auto& m : j["modes"])
    EXPECT_EQ(m["weak_mac"].get<bool>(), m["mode"] == "long-3") << m.dump();
}

// --mode takes a physical name (docs/modes.md) as well as a tracked alias: the swing of the
// reference balloon at 30 m/s is long-1; the outputs carry both names.
TEST_F(CasesCommand, AModeIsChosenByItsPhysicalName) {
  ASSERT_EQ(status("crosscheck " + kScenarios +
                   "lrc-reference.toml --axis longitudinal --speed 30 --mode swing --no-fit" +
                   out_arg("cc")),
            0)
      << err();
  EXPECT_NE(out().find("swing (long-1)"), std::string::npos) << out();
  const auto cc = read_cells(at("cc") / "crosscheck.csv");
  ASSERT_EQ(cc.size(), 2u);
  EXPECT_EQ(cc[1][column(cc, "mode")], "long-1");
  EXPECT_EQ(cc[1][column(cc, "name")], "swing");
  // A lateral name picks the lateral axis of a run that checks both.
  ASSERT_EQ(status("crosscheck " + kScenarios + "lrc-reference.toml --speed 30 --mode roll --no-fit" +
                   out_arg("roll")),
            0)
      << err();
  const auto roll = read_cells(at("roll") / "crosscheck.csv");
  ASSERT_EQ(roll.size(), 2u);
  EXPECT_EQ(roll[1][column(roll, "mode")], "lat-3");
  EXPECT_EQ(roll[1][column(roll, "axis")], "lateral");
}

TEST_F(CasesCommand, HelpNamesTheOptions) {
  for (const auto& [cmd, words] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"simulate", {"--case", "N|TITLE|all", "case-N-<slug>"}},
           {"linearize", {"--case", "--axis", "0.9"}},
           {"crosscheck", {"--case", "--axis", "both", "consistent", "MAC"}},
           {"render", {"--sweep", "--case", "N|TITLE|all", "alone: a case folder"}},
           {"sweep", {"case-N-<slug>", "--set"}}}) {
    ASSERT_EQ(status(cmd + " --help"), 0) << cmd;
    for (const auto& w : words) EXPECT_NE(out().find(w), std::string::npos) << cmd << ": " << w;
  }
}

}  // namespace
}  // namespace kytoon::app
