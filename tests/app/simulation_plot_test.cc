// Tests `kytoon plot` of a simulation result (app/simulation_plot) and `kytoon simulate --plots`: the four time-history figures written into the simulation folder (PNG of the expected size, SVG) and listed by its marker, their series read from trajectory.csv, a second plot replacing the first, the cases of a multi-case result, a plot folder elsewhere with --out, and the refusals (a folder of neither kind, files kytoon did not write, the root-plot options), exit 2 naming the folder or option.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/csv_file.h"
#include "app/simulation_plot.h"
#include "render/chart.h"
#include "render/time_history_plot.h"
#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kReference = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";
const std::string kThreeCases = std::string(KYTOON_TEST_DATA_DIR) + "/three-cases.toml";
// A short run of a coarse tether with a pitch disturbance: the files, not the physics.
const std::string kRun = " --speed 15 --duration 3 --nodes 6 --output-interval 0.1 --pitch 2";

const std::vector<std::string> kStems = {"time_history_attitude", "time_history_position",
                                         "time_history_rates", "time_history_tension"};

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

std::vector<std::string> marker_files(const fs::path& dir) {
  return read_json(dir / ".kytoon-result")["files"].get<std::vector<std::string>>();
}

bool lists(const std::vector<std::string>& files, const std::string& f) {
  return std::find(files.begin(), files.end(), f) != files.end();
}

class SimulationPlot : public ::testing::Test {
 protected:
  int run(const std::string& args) { return run_.status(args); }
  int simulate(const std::string& name, const std::string& extra = "") {
    return run("simulate " + kReference + kRun + extra + " --out " + at(name).string());
  }
  std::string out() const { return run_.out(); }
  std::string err() const { return run_.err(); }
  fs::path at(const std::string& name) const { return dir_.path() / name; }
  void expect_figures(const fs::path& dir) {
    for (const auto& stem : kStems) {
      SCOPED_TRACE((dir / stem).string());
      const render::PngInfo png = render::read_png_info(dir / (stem + ".png"));
      EXPECT_EQ(png.width, 1400);
      EXPECT_EQ(png.height, 1000);
      EXPECT_GT(png.non_white, 10000u);  // lines, axes and text were drawn
      std::ifstream in(dir / (stem + ".svg"));
      std::stringstream ss;
      ss << in.rdbuf();
      EXPECT_NE(ss.str().find("<svg"), std::string::npos);
    }
  }
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
};

TEST_F(SimulationPlot, WritesTheTimeHistoriesIntoTheSimulationFolder) {
  ASSERT_EQ(simulate("sim"), 0) << err();
  ASSERT_EQ(run("plot " + at("sim").string()), 0) << err();
  expect_figures(at("sim"));
  EXPECT_NE(out().find((at("sim") / "time_history_{attitude,position,rates,tension}.{png,svg}").string()),
            std::string::npos)
      << out();
  // The marker lists the simulation's files and the figures; the folder is still the
  // simulation's own result.
  const auto files = marker_files(at("sim"));
  for (const char* f : {"trajectory.csv", "tether.csv", "summary.json"}) EXPECT_TRUE(lists(files, f)) << f;
  for (const auto& stem : kStems) {
    EXPECT_TRUE(lists(files, stem + ".png")) << stem;
    EXPECT_TRUE(lists(files, stem + ".svg")) << stem;
  }
  EXPECT_EQ(files.size(), 11u);
  EXPECT_EQ(read_json(at("sim") / ".kytoon-result")["kind"], "simulate");
  for (const auto& e : fs::directory_iterator(dir_.path()))  // no staging folder left behind
    EXPECT_EQ(e.path().filename().string().find(".sim.partial"), std::string::npos);

  // Again: its own plots are replaced, nothing else changes.
  const std::string trajectory = [&] {
    std::ifstream in(at("sim") / "trajectory.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  ASSERT_EQ(run("plot " + at("sim").string()), 0) << err();
  expect_figures(at("sim"));
  EXPECT_EQ(marker_files(at("sim")).size(), 11u);
  std::ifstream in(at("sim") / "trajectory.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), trajectory);

  // And a later simulate into the folder replaces the whole result, plots included.
  ASSERT_EQ(simulate("sim"), 0) << err();
  EXPECT_FALSE(fs::exists(at("sim") / "time_history_attitude.png"));
}

TEST_F(SimulationPlot, TheSeriesAreTheTrajectorysQuantitiesWithEverySample) {
  ASSERT_EQ(simulate("sim"), 0) << err();
  const CsvFile csv = read_csv(at("sim") / "trajectory.csv", "", "a trajectory");
  const render::TimeHistory h = read_time_history(at("sim") / "trajectory.csv");
  const render::TimeHistoryOptions o =
      time_history_options(read_json(at("sim") / "summary.json"), at("sim") / "summary.json");
  EXPECT_EQ(o.case_title, "LRC balloon - reference configuration");
  EXPECT_EQ(o.run, "V = 15 m/s, quasi-static tether (6 segments)");
  EXPECT_EQ(o.conditions, "pitch +2 deg at t = 0");
  EXPECT_EQ(render::time_history_titles(render::TimeHistoryGroup::attitude, o).first,
            "LRC balloon - reference configuration: V = 15 m/s, quasi-static tether "
            "(6 segments)");
  // 3 s every 0.1 s: 31 samples, each drawn.
  ASSERT_EQ(csv.rows.size(), 31u);
  const auto column = [&](const std::string& name, double scale) {
    std::vector<double> v;
    for (std::size_t i = 0; i < csv.rows.size(); ++i)
      v.push_back(scale * csv_number(csv, i, require_column(csv, name)));
    return v;
  };
  const double deg = 180.0 / std::numbers::pi;
  struct Expected {
    render::TimeHistoryGroup group;
    std::vector<std::vector<double>> series;
    std::vector<std::string> labels;
  };
  const Expected expected[] = {
      {render::TimeHistoryGroup::attitude,
       {column("pitch_deg", 1), column("yaw_deg", 1), column("roll_deg", 1)},
       {"pitch \u03b8 (deg)", "yaw \u03c8 (deg)", "roll \u03c6 (deg)"}},
      {render::TimeHistoryGroup::position,
       {column("x", 1), column("y", 1), column("z", -1)},
       {"x, downwind (m)", "y (m)", "altitude (m)"}},
      {render::TimeHistoryGroup::rates,
       {column("q", deg), column("r", deg), column("p", deg)},
       {"pitch rate q (deg/s)", "yaw rate r (deg/s)", "roll rate p (deg/s)"}},
      {render::TimeHistoryGroup::tension,
       {column("tension_winch", 1), column("tension_top", 1)},
       {"tension (N)", "tension (N)"}}};
  for (const auto& e : expected) {
    SCOPED_TRACE(render::time_history_stem(e.group));
    const render::Figure f = render::time_history_figure(h, e.group, o);
    std::size_t k = 0;
    for (const auto& p : f.panels)
      for (const auto& s : p.series) {
        ASSERT_LT(k, e.series.size());
        EXPECT_EQ(p.y.label, e.labels[k]);
        EXPECT_EQ(p.x.label, "time t (s)");
        ASSERT_EQ(s.x.size(), csv.rows.size());
        ASSERT_EQ(s.y.size(), csv.rows.size());
        // The CSV's numbers exactly (the rates converted to deg/s the same way).
        for (std::size_t i = 0; i < s.y.size(); ++i) EXPECT_EQ(s.y[i], e.series[k][i]) << i;
        ++k;
      }
    EXPECT_EQ(k, e.series.size());
  }
}

TEST_F(SimulationPlot, SimulateWithPlotsWritesTheSameFigures) {
  ASSERT_EQ(simulate("sim", " --plots"), 0) << err();
  expect_figures(at("sim"));
  EXPECT_EQ(marker_files(at("sim")).size(), 11u);
  // The plot line comes after the files, the response after it.
  const std::string o = out();
  const auto wrote = o.find("wrote "), response = o.find("response over");
  ASSERT_NE(wrote, std::string::npos) << o;
  ASSERT_NE(response, std::string::npos) << o;
  EXPECT_LT(wrote, response);
}

TEST_F(SimulationPlot, RefusesAFolderOfNeitherKindAndForeignFiles) {
  // A folder of the user's: neither a sweep nor a simulation.
  fs::create_directories(at("notes"));
  std::ofstream(at("notes") / "notes.txt") << "mine\n";
  EXPECT_EQ(run("plot " + at("notes").string()), 2);
  EXPECT_NE(err().find(at("notes").string()), std::string::npos) << err();
  EXPECT_NE(err().find("neither a sweep result nor a simulation result"), std::string::npos) << err();
  EXPECT_EQ(std::distance(fs::directory_iterator(at("notes")), fs::directory_iterator()), 1);
  EXPECT_EQ(run("plot " + at("absent").string()), 2);
  EXPECT_NE(err().find(at("absent").string()), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(at("absent")));

  // A simulation folder holding a file kytoon did not write: nothing is added to it.
  ASSERT_EQ(simulate("sim"), 0) << err();
  std::ofstream(at("sim") / "notes.txt") << "mine\n";
  EXPECT_EQ(run("plot " + at("sim").string()), 2);
  EXPECT_NE(err().find(at("sim").string()), std::string::npos) << err();
  EXPECT_NE(err().find("notes.txt"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(at("sim") / "time_history_attitude.png"));
  fs::remove(at("sim") / "notes.txt");

  // The root plots' options have no meaning for time histories.
  for (const std::string option : {"--symbols", "--v-range 0 10", "--re-range -1 1",
                                   "--im-range 0 2"}) {
    EXPECT_EQ(run("plot " + at("sim").string() + " " + option), 2) << option;
    EXPECT_NE(err().find(option.substr(0, option.find(' '))), std::string::npos) << err();
  }
  EXPECT_FALSE(fs::exists(at("sim") / "time_history_attitude.png"));
}

TEST_F(SimulationPlot, EveryCaseOrTheChosenOnesOfAMultiCaseResult) {
  const std::vector<std::string> folders = {"case-1-reference-cable", "case-2-short-cable-30-m",
                                            "case-3-long-cable-120-m"};
  ASSERT_EQ(run("simulate " + kThreeCases + " --case all --nodes 6 --out " + at("all").string()), 0)
      << err();
  // --case 2 plots that case only.
  ASSERT_EQ(run("plot " + at("all").string() + " --case 2"), 0) << err();
  EXPECT_FALSE(fs::exists(at("all") / folders[0] / "time_history_attitude.png"));
  expect_figures(at("all") / folders[1]);
  EXPECT_TRUE(lists(marker_files(at("all")), folders[1] + "/time_history_tension.svg"));
  // A case folder given as DIR: that case, into the result (its marker lists them).
  ASSERT_EQ(run("plot " + (at("all") / folders[2]).string()), 0) << err();
  expect_figures(at("all") / folders[2]);
  EXPECT_TRUE(lists(marker_files(at("all")), folders[2] + "/time_history_attitude.png"));
  // No --case: every case.
  ASSERT_EQ(run("plot " + at("all").string()), 0) << err();
  for (const auto& f : folders) expect_figures(at("all") / f);
  EXPECT_NE(out().find("case 3 'Long cable, 120 m'"), std::string::npos) << out();
  // A case that is not there names the cases.
  EXPECT_EQ(run("plot " + at("all").string() + " --case 4"), 2);
  EXPECT_NE(err().find("--case"), std::string::npos) << err();
  EXPECT_NE(err().find("short-cable-30-m"), std::string::npos) << err();
}

TEST_F(SimulationPlot, OutPutsThePlotsInAPlotFolderWithTheSimulationsLayout) {
  ASSERT_EQ(simulate("sim"), 0) << err();
  ASSERT_EQ(run("plot " + at("sim").string() + " --out " + at("figures").string()), 0) << err();
  expect_figures(at("figures"));
  EXPECT_EQ(read_json(at("figures") / ".kytoon-result")["kind"], "plot");
  EXPECT_FALSE(fs::exists(at("sim") / "time_history_attitude.png"));
  EXPECT_EQ(marker_files(at("sim")).size(), 3u);
}

}  // namespace
}  // namespace kytoon::app
