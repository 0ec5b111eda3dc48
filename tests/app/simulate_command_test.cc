// The kytoon executable's simulate with wind: bad turbulence, profile and gust options exit 2
// naming the option and write nothing; the same seed gives the same files; a turbulent run
// has a wind that varies at the balloon, and its summary echoes the wind and the seed; a
// discrete gust and a height profile reach the balloon as asked; the printed response summary
// and summary.json's `response` are the statistics of trajectory.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kReference = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";
// Short runs of a coarse tether: the options' effects, not the physics.
const std::string kRun = " --speed 15 --duration 3 --nodes 6 --output-interval 0.1";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

// The columns of trajectory.csv by name, as numbers.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name)
        for (const auto& r : rows) out.push_back(r.at(i));
    if (out.empty()) ADD_FAILURE() << "no column " << name;
    return out;
  }
};
Table read_table(const fs::path& f) {
  std::ifstream in(f);
  Table t;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

class SimulateCommand : public ::testing::Test {
 protected:
  int status(const std::string& args) { return run_.status("simulate " + kReference + " " + args); }
  std::string err() const { return run_.err(); }
  fs::path at(const std::string& name) const { return dir_.path() / name; }
  std::string out_arg(const std::string& name) const { return " --out " + at(name).string(); }
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
};

TEST_F(SimulateCommand, BadWindOptionsExitTwoNamingTheOption) {
  struct Case {
    std::string args, option;
  };
  const std::vector<Case> cases = {
      {"--turbulence extreme", "--turbulence"},
      {"--intensity -1", "--intensity"},
      {"--intensity nan", "--intensity"},
      {"--turbulence light --intensity 1", "--intensity"},
      {"--turbulence light --spectrum gaussian", "--spectrum"},
      {"--spectrum kaimal", "--spectrum"},      // no turbulence to shape
      {"--seed 3", "--seed"},                   // no turbulence to seed
      {"--turbulence light --seed -2", "--seed"},
      {"--profile cubic", "--profile"},
      {"--profile power-law --profile-exponent 2", "--profile-exponent"},
      {"--profile log-law --roughness 0", "--roughness"},
      {"--profile log-law --roughness 50", "--roughness"},  // above the reference height
      {"--profile power-law --reference-height -5", "--reference-height"},
      {"--roughness 0.1", "--roughness"},                   // not a log law
      {"--reference-height 20", "--reference-height"},      // a uniform wind has none
      {"--gust-shape square --gust-u 1", "--gust-shape"},
      {"--gust-shape step", "--gust-shape"},                // no component
      {"--gust-u 2", "--gust-u"},                           // no shape
      {"--gust-uniform", "--gust-uniform"},
      {"--gust-shape step --gust-w inf", "--gust-w"},
      {"--gust-shape 1-cosine --gust-u 1 --gust-duration 0", "--gust-duration"},
      {"--gust-shape sine --gust-u 1 --gust-frequency -1", "--gust-frequency"},
      {"--gust-shape step --gust-u 1 --gust-frequency 1", "--gust-frequency"},
      {"--gust-shape sine --gust-u 1 --gust-duration 3", "--gust-duration"},
      {"--gust-shape step --gust-u 1 --gust-start nan", "--gust-start"},
      {"--gust-shape sine --gust-u 20", "--gust-u"},        // the wind would reverse
  };
  for (const auto& c : cases) {
    EXPECT_EQ(status(c.args + kRun + out_arg("bad")), 2) << c.args << ": " << err();
    EXPECT_NE(err().find(c.option), std::string::npos) << c.args << ": " << err();
    EXPECT_FALSE(fs::exists(at("bad"))) << c.args;
  }
}

TEST_F(SimulateCommand, SameSeedSameFilesAndTheTurbulenceReachesTheBalloon) {
  const std::string turbulent = " --turbulence light --seed 7" + kRun;
  ASSERT_EQ(status(turbulent + out_arg("a")), 0) << err();
  ASSERT_EQ(status(turbulent + out_arg("b")), 0) << err();
  for (const char* f : {"trajectory.csv", "tether.csv", "summary.json"})
    EXPECT_EQ(slurp(at("a") / f), slurp(at("b") / f)) << f;
  ASSERT_EQ(status(" --turbulence light --seed 8" + kRun + out_arg("c")), 0) << err();
  EXPECT_NE(slurp(at("a") / "trajectory.csv"), slurp(at("c") / "trajectory.csv"));

  // Every component of the wind at the balloon moves: light turbulence at 15 m/s has
  // sigma_u ~ 1.5 m/s, so over 3 s each component's range is far above 1e-3 m/s.
  const Table t = read_table(at("a") / "trajectory.csv");
  for (const char* c : {"u", "v", "w"}) {
    const std::vector<double> x = t.column(c);
    ASSERT_FALSE(x.empty());
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    EXPECT_GT(*hi - *lo, 1e-3) << c;
    EXPECT_NE(x.front(), 0.0) << c;
  }
  for (const char* c : {"tension_top", "tension_winch"}) EXPECT_FALSE(t.column(c).empty());

  const nlohmann::json wind = read_json(at("a") / "summary.json")["simulation"]["wind"];
  EXPECT_EQ(wind["seed"], 7);
  EXPECT_EQ(wind["turbulence"]["severity"], "light");
  EXPECT_EQ(wind["turbulence"]["spectrum"], "von-karman");
  EXPECT_EQ(wind["profile"]["kind"], "uniform");
  EXPECT_TRUE(wind["gust"].is_null());
}

TEST_F(SimulateCommand, SteadyWindIsTheMeanAndAGustArrivesAtTheBalloonWhenAsked) {
  // Without wind options the balloon's wind is the mean along x.
  ASSERT_EQ(status(kRun + out_arg("steady")), 0) << err();
  const Table s = read_table(at("steady") / "trajectory.csv");
  for (const double u : s.column("u")) EXPECT_EQ(u, 15.0);
  for (const double v : s.column("v")) EXPECT_EQ(v, 0.0);
  for (const double w : s.column("w")) EXPECT_EQ(w, 0.0);
  const nlohmann::json steady = read_json(at("steady") / "summary.json")["simulation"]["wind"];
  EXPECT_TRUE(steady["turbulence"].is_null());
  EXPECT_TRUE(steady["gust"].is_null());

  // A 1-cosine side gust of 2 m/s reaching the balloon at 1 s, lasting 1 s: v = 0 before,
  // its peak 2 m/s at 1.5 s (the balloon moves by centimetres in that time, and the frozen
  // gust's front by 15 m/s: v at the balloon is within 1e-2 of its peak), 0 after 2 s.
  ASSERT_EQ(status("--gust-shape 1-cosine --gust-v 2 --gust-start 1 --gust-duration 1" + kRun +
                   out_arg("gust")),
            0)
      << err();
  const Table g = read_table(at("gust") / "trajectory.csv");
  const std::vector<double> t = g.column("t"), v = g.column("v");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.95 || t[i] > 2.05) {
      EXPECT_EQ(v[i], 0.0) << t[i];
    }
    if (std::abs(t[i] - 1.5) < 1e-9) {
      EXPECT_NEAR(v[i], 2.0, 2e-2);
    }
  }
  const nlohmann::json gust = read_json(at("gust") / "summary.json")["simulation"]["wind"]["gust"];
  EXPECT_EQ(gust["shape"], "1-cosine");
  EXPECT_EQ(gust["v"], 2.0);
  EXPECT_EQ(gust["frozen"], true);

  // A power-law profile: the balloon near 47 m sees 15 (47 / 10)^(1/7) = 18.7 m/s.
  ASSERT_EQ(status("--profile power-law" + kRun + out_arg("profile")), 0) << err();
  const double u0 = read_table(at("profile") / "trajectory.csv").column("u").front();
  EXPECT_GT(u0, 18.0);
  EXPECT_LT(u0, 19.5);
  EXPECT_EQ(read_json(at("profile") / "summary.json")["simulation"]["wind"]["profile"]["kind"],
            "power-law");
}

TEST_F(SimulateCommand, TheResponseSummaryIsThatOfTheTrajectory) {
  ASSERT_EQ(status(" --pitch 3 --yaw 2 --tether dynamic" + kRun + out_arg("r")), 0) << err();
  const Table t = read_table(at("r") / "trajectory.csv");
  const nlohmann::json response = read_json(at("r") / "summary.json")["response"];
  EXPECT_EQ(response["about"], "mean");
  EXPECT_EQ(response["samples"], t.rows.size());
  EXPECT_EQ(response["from"], t.column("t").front());
  EXPECT_EQ(response["to"], t.column("t").back());
  const std::string printed = run_.out();
  struct Quantity {
    std::string column, name;
    double printed_unit;  // the last printed digit: 3 decimals of deg, 2 of N
  };
  for (const Quantity& q : {Quantity{"pitch_deg", "pitch", 1e-3}, Quantity{"yaw_deg", "yaw", 1e-3},
                            Quantity{"roll_deg", "roll", 1e-3},
                            Quantity{"tension_winch", "tension at the winch", 1e-2},
                            Quantity{"tension_top", "tension at the balloon", 1e-2}}) {
    SCOPED_TRACE(q.column);
    // The statistics of the column, summed in the order of its rows.
    const std::vector<double> v = t.column(q.column);
    double sum = 0, lo = v.front(), hi = v.front();
    for (double x : v) {
      sum += x;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    const double mean = sum / static_cast<double>(v.size());
    double squares = 0, peak = 0;
    for (double x : v) {
      squares += (x - mean) * (x - mean);
      peak = std::max(peak, std::abs(x - mean));
    }
    const double rms = std::sqrt(squares / static_cast<double>(v.size()));
    ASSERT_GT(peak, 10 * q.printed_unit);  // the disturbance moves every one of them
    // summary.json: the CSV holds the samples' doubles exactly (shortest round-trip form) and
    // they are summed in the same order, so the numbers agree to the last bits (4 ulp).
    const nlohmann::json& s = response[q.column];
    EXPECT_DOUBLE_EQ(s["mean"].get<double>(), mean);
    EXPECT_DOUBLE_EQ(s["rms"].get<double>(), rms);
    EXPECT_DOUBLE_EQ(s["peak"].get<double>(), peak);
    EXPECT_EQ(s["min"].get<double>(), lo);
    EXPECT_EQ(s["max"].get<double>(), hi);
    // The terminal: the same numbers to the printed digits (half a unit of the last one).
    std::smatch m;
    const std::regex line("\\n +" + q.name + " +mean +(\\S+) \\S+ +peak +(\\S+) \\S+ +RMS +(\\S+) ");
    ASSERT_TRUE(std::regex_search(printed, m, line)) << printed;
    EXPECT_NEAR(std::stod(m[1]), mean, 0.5 * q.printed_unit);
    EXPECT_NEAR(std::stod(m[2]), peak, 0.5 * q.printed_unit);
    EXPECT_NEAR(std::stod(m[3]), rms, 0.5 * q.printed_unit);
  }
  // The final state: the last row.
  const nlohmann::json& f = response["final"];
  for (const char* c : {"t", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg", "tension_winch",
                        "tension_top"})
    EXPECT_EQ(f[c].get<double>(), t.column(c).back()) << c;
  EXPECT_EQ(f["altitude"].get<double>(), -t.column("z").back());
  std::smatch m;
  const std::regex final_line(
      "final state at t = (\\S+) s: x (\\S+) m, y (\\S+) m, altitude (\\S+) m; pitch (\\S+), "
      "yaw (\\S+), roll (\\S+) deg; tension (\\S+) N at the winch, (\\S+) N at the balloon");
  ASSERT_TRUE(std::regex_search(printed, m, final_line)) << printed;
  // Printed to 3 decimals (m, deg) and 2 (N): half a unit of the last digit.
  EXPECT_NEAR(std::stod(m[2]), t.column("x").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[3]), t.column("y").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[4]), -t.column("z").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[5]), t.column("pitch_deg").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[6]), t.column("yaw_deg").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[7]), t.column("roll_deg").back(), 0.5e-3);
  EXPECT_NEAR(std::stod(m[8]), t.column("tension_winch").back(), 0.5e-2);
  EXPECT_NEAR(std::stod(m[9]), t.column("tension_top").back(), 0.5e-2);
}

}  // namespace
}  // namespace kytoon::app
