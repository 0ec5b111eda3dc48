// `kytoon crosscheck` and `kytoon linearize` end to end: files, fields, bad input.
#include "app/crosscheck_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "models/errors.h"
#include "render/chart.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

const std::string kScenario = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";

nlohmann::json read_json(const std::filesystem::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

// A CSV file as its header and rows of cells (no quoting: kytoon's tables have none here).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
Csv read_csv(const std::filesystem::path& f) {
  std::ifstream in(f);
  Csv csv;
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

TEST(CrosscheckCommand, WritesOneRowPerModeAndSpeed) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.axis = "lateral";
  r.speeds = {10.0, 30.0};
  r.settings.fit = false;
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  const auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 8u);  // 4 lateral modes with Im >= 0 at each speed
  for (const auto& m : j["modes"]) {
    EXPECT_EQ(m["level1"], "pass") << m.dump();
    EXPECT_TRUE(m["fitted"].is_null());
    EXPECT_EQ(m["level2"], "n/a");
  }
  EXPECT_EQ(j["options"]["aero_axes"], "stability");
  EXPECT_EQ(j["model"]["aero_axes"], "stability");
  std::ifstream csv(tmp.path() / "cc" / "crosscheck.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 8);
  EXPECT_NE(out.str().find("lat-1"), std::string::npos) << out.str();
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "cc" / "crosscheck.png"));
  // A second run replaces its own earlier result.
  r.speeds = {20.0};
  run_crosscheck_command(r, out, false);
  EXPECT_EQ(read_json(tmp.path() / "cc" / "crosscheck.json")["modes"].size(), 4u);
}

// The report's lateral equations are its stability-axis model: with the default options
// the consistent column is the report's own root. With --aero-axes wind the nonlinear model
// reads the same C_Ybeta as wind-axis data: Level 1 still passes (against the linear module
// in wind axes) and lat-1 moves 13 % from the report's (-0.68131 to -0.77169 at 10 m/s,
// tests/linear/axis_model_test.cc).
TEST(CrosscheckCommand, AerodynamicAxesOfTheNonlinearModel) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.axis = "lateral";
  r.speeds = {10.0};
  r.settings.fit = false;
  r.out = (tmp.path() / "stability").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  const auto stability = read_json(tmp.path() / "stability" / "crosscheck.json");
  for (const auto& m : stability["modes"]) EXPECT_EQ(m["consistent"], m["report"]) << m.dump();
  r.aero_axes = "wind";
  r.out = (tmp.path() / "wind").string();
  run_crosscheck_command(r, out, false);
  const auto j = read_json(tmp.path() / "wind" / "crosscheck.json");
  EXPECT_EQ(j["model"]["aero_axes"], "wind");
  EXPECT_EQ(j["options"]["aero_axes"], "stability");
  for (const auto& m : j["modes"]) {
    EXPECT_EQ(m["level1"], "pass") << m.dump();
    if (m["mode"] == "lat-1") {
      EXPECT_NEAR(m["report"]["re"].get<double>(), -0.68131, 5e-6);
      EXPECT_NEAR(m["consistent"]["re"].get<double>(), -0.77169, 5e-6);
      EXPECT_GT(m["relative_difference"]["linearized_vs_report"].get<double>(), 0.13);
    }
  }
}

TEST(CrosscheckCommand, LeastStableAndFit) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.mode = "least-stable";
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  const auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 1u);
  const auto& m = j["modes"][0];
  EXPECT_EQ(m["mode"], "long-1");
  EXPECT_GT(m["report"]["re"].get<double>(), 0.0);
  EXPECT_EQ(m["level2"], "pass");
  EXPECT_EQ(m["fitted"]["window"].size(), 2u);
}

// A mode chosen by the root nearest to a given one.
TEST(CrosscheckCommand, ModeByNearestRoot) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.settings.fit = false;
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  for (const auto& [given, name] : {std::pair{"0.1+1.4i", "long-1"}, std::pair{"-1.6-3.9i", "long-3"},
                                    std::pair{"-5.7", "long-2c"}}) {
    r.mode = given;
    run_crosscheck_command(r, out, false);
    const auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
    ASSERT_EQ(j["modes"].size(), 1u) << given;
    EXPECT_EQ(j["modes"][0]["mode"], name) << given;
  }
}

// A scenario of both axes is checked on both by default, into one table; a name picks its
// own axis, least-stable the largest Re over both.
TEST(CrosscheckCommand, BothAxesOfAScenarioByDefault) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.settings.fit = false;
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
  EXPECT_EQ(j["axes"], nlohmann::json({"longitudinal", "lateral"}));
  ASSERT_EQ(j["modes"].size(), 8u);
  for (const auto& m : j["modes"]) {
    const std::string mode = m["mode"];
    EXPECT_EQ(m["axis"], mode.rfind("long-", 0) == 0 ? "longitudinal" : "lateral") << mode;
    EXPECT_FALSE(m["weak_mac"].get<bool>()) << mode;  // MAC > 0.998 quasi-static
    EXPECT_EQ(m["level1"], "pass") << mode;
  }
  r.mode = "lat-3";
  run_crosscheck_command(r, out, false);
  j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 1u);
  EXPECT_EQ(j["modes"][0]["axis"], "lateral");
  r.mode = "least-stable";  // long-1, unstable at 30 m/s (+0.106)
  run_crosscheck_command(r, out, false);
  j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 1u);
  EXPECT_EQ(j["modes"][0]["mode"], "long-1");
  // A lateral mode on a longitudinal check.
  r.axis = "longitudinal";
  r.mode = "lat-3";
  r.out = (tmp.path() / "cc2").string();
  try {
    run_crosscheck_command(r, out, false);
    FAIL() << "lat-3 accepted on the longitudinal axis";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--mode");
    EXPECT_NE(std::string(e.what()).find("lat-3 is a lateral mode"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "cc2"));
}

TEST(CrosscheckCommand, BadInputWritesNothing) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.settings.fit = false;
  r.out = (tmp.path() / "cc").string();
  r.mode = "long-9";
  std::ostringstream out;
  EXPECT_THROW(run_crosscheck_command(r, out, false), InputError);
  r.mode = "all";
  r.speeds = {};
  EXPECT_THROW(run_crosscheck_command(r, out, false), InputError);
  r.speeds = {30.0};
  r.settings.segments = 0;
  EXPECT_THROW(run_crosscheck_command(r, out, false), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "cc"));
}

// The linearizations and the modes' simulations run in parallel, each mode from its own copy
// of its point's system: the tables (with every mode's response table), the summary and the
// printed report are the same byte for byte for any number of threads (both axes at one speed: two linearizations, eight fits; ten
// segments keep it short).
TEST(CrosscheckCommand, ResultsDoNotDependOnTheThreads) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.axis = "both";
  r.speeds = {30.0};
  r.settings.segments = 10;
  const auto read = [](const std::filesystem::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::string csv, json, printed;
  std::vector<std::string> response_csv;
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    r.threads = threads;
    const std::string name = "cc" + std::to_string(threads);
    r.out = (tmp.path() / name).string();
    std::ostringstream out;
    run_crosscheck_command(r, out, false);
    std::string text = out.str();
    for (std::size_t at; (at = text.find(name)) != std::string::npos;) text.replace(at, name.size(), "cc");
    const std::string c = read(tmp.path() / name / "crosscheck.csv"),
                      j = read(tmp.path() / name / "crosscheck.json");
    const auto modes = read_json(tmp.path() / name / "crosscheck.json")["modes"];
    ASSERT_EQ(modes.size(), 8u);
    std::vector<std::string> responses;  // every mode's response.csv
    for (const auto& m : modes) {
      ASSERT_TRUE(m.contains("response")) << m["mode"];
      responses.push_back(read(tmp.path() / name / m["response"]["csv"].get<std::string>()));
      EXPECT_GT(responses.back().size(), 100u) << m["mode"];
    }
    if (threads == 1) {
      csv = c, json = j, printed = text, response_csv = responses;
      continue;
    }
    EXPECT_EQ(c, csv);
    EXPECT_EQ(j, json);
    EXPECT_EQ(text, printed);
    EXPECT_EQ(responses, response_csv);
  }
  r.threads = -1;
  r.out = (tmp.path() / "bad").string();
  std::ostringstream out;
  try {
    run_crosscheck_command(r, out, false);
    FAIL() << "a negative thread count accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--threads");
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "bad"));
}

// The response a user judges the fit by: response-<mode>-V<speed>.csv with its header (the
// units in the names: t in s, lengths in m, angles _deg), one row per output time of the
// simulation, the window flags on the fit's window, the fitted sum equal to the sum of the
// fitted terms of crosscheck.json, no NaN; and its plot.
TEST(CrosscheckCommand, WritesTheResponseAndItsFit) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.axis = "longitudinal";
  r.speeds = {30.0};
  r.mode = "long-1";  // growing: the window ends before the record (at the 2 deg bound)
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  EXPECT_NE(out.str().find("response-<mode>-V<speed>.csv"), std::string::npos) << out.str();
  const auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 1u);
  const auto& m = j["modes"][0];
  const auto& response = m["response"];
  EXPECT_EQ(response["csv"], "response-long-1-V30.csv");
  EXPECT_EQ(response["plot"], "response-long-1-V30.png");
  const std::filesystem::path file = tmp.path() / "cc" / "response-long-1-V30.csv";
  const Csv csv = read_csv(file);
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "in_window", "x", "x_fitted", "x_envelope",
                                                  "z", "z_fitted", "z_envelope", "theta_deg",
                                                  "theta_fitted_deg", "theta_envelope_deg"}));
  const auto samples = response["samples"].get<std::size_t>();
  const auto window = response["window_samples"].get<std::size_t>();
  ASSERT_EQ(csv.rows.size(), samples);
  EXPECT_EQ(window, m["fitted"]["samples"].get<std::size_t>());
  ASSERT_LT(window, samples);
  const double dt = response["dt"].get<double>();
  for (std::size_t k = 0; k < samples; ++k) {
    const auto& row = csv.rows[k];
    ASSERT_EQ(row.size(), csv.header.size()) << k;
    // The output times are k dt, the same product, written in the shortest form that reads
    // back to the same double: equal.
    EXPECT_DOUBLE_EQ(std::stod(row[0]), static_cast<double>(k) * dt) << k;
    const bool in = k < window;
    EXPECT_EQ(row[1], in ? "1" : "0") << k;
    for (std::size_t c = 2; c < row.size(); ++c) {
      const bool fit_column = (c - 2) % 3 != 0;
      EXPECT_EQ(row[c].empty(), fit_column && !in) << k << " " << csv.header[c];
      if (!row[c].empty()) {
        EXPECT_TRUE(std::isfinite(std::stod(row[c]))) << k << " " << c;
      }
    }
  }
  // The window of the json is the first and last in-window time.
  EXPECT_DOUBLE_EQ(std::stod(csv.rows[window - 1][0]), m["fitted"]["window"][1].get<double>());
  EXPECT_EQ(response["window"], m["fitted"]["window"]);
  // theta passes the 2 deg bound on the first row after the window, not before.
  EXPECT_LE(std::abs(std::stod(csv.rows[window - 1][8])), 2.0);
  EXPECT_GT(std::abs(std::stod(csv.rows[window][8])), 2.0);
  // The fitted columns are the sum of the json's terms exp(re (t - t_ref)) (cos cos(im t) +
  // sin sin(im t)). Both files read back exactly; the fit evaluates its basis in another
  // order (normalised columns, powers of the sample index) and the terms (up to 16, which
  // partly cancel) each carry a few ulp of rounding: 1e-9 of the column's largest value.
  for (const std::string coordinate : {"x", "z", "theta_deg"}) {
    const auto col = static_cast<std::size_t>(
        std::find(csv.header.begin(), csv.header.end(), coordinate) - csv.header.begin());
    double scale = 0.0;
    for (std::size_t k = 0; k < window; ++k)
      scale = std::max(scale, std::abs(std::stod(csv.rows[k][col])));
    for (std::size_t k : {std::size_t{0}, window / 3, window / 2, window - 1}) {
      const double t = std::stod(csv.rows[k][0]);
      double sum = 0.0;
      for (const auto& pole : m["fitted"]["poles"]) {
        const auto& term = pole["terms"][coordinate];
        const double im = pole["im"].get<double>();
        sum += std::exp(pole["re"].get<double>() * (t - pole["t_ref"].get<double>())) *
               (term["cos"].get<double>() * std::cos(im * t) +
                term["sin"].get<double>() * std::sin(im * t));
      }
      EXPECT_NEAR(std::stod(csv.rows[k][col + 1]), sum, 1e-9 * scale) << coordinate << " " << k;
    }
  }
  int selected = 0;
  for (const auto& pole : m["fitted"]["poles"]) selected += pole["selected"].get<bool>() ? 1 : 0;
  EXPECT_EQ(selected, 1);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  // The plot, in both formats.
  const auto png = render::read_png_info(tmp.path() / "cc" / "response-long-1-V30.png");
  EXPECT_EQ(png.width, 1400);
  EXPECT_EQ(png.height, 1000);
  EXPECT_GT(png.non_white, 10000u);  // three panels of curves and text, not a blank page
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "cc" / "response-long-1-V30.svg"));
  // Without the simulation there is no response.
  r.settings.fit = false;
  run_crosscheck_command(r, out, false);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(read_json(tmp.path() / "cc" / "crosscheck.json")["modes"][0].contains("response"));
}

// Speeds that agree to six digits are still two speeds: each has its own response files,
// named by the speed's shortest exact text, also when written on two threads at once.
TEST(CrosscheckCommand, CloseSpeedsKeepTheirOwnResponses) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.axis = "longitudinal";
  r.speeds = {10.1234561, 10.1234562};
  r.mode = "long-1";
  r.threads = 2;
  r.out = (tmp.path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  const auto j = read_json(tmp.path() / "cc" / "crosscheck.json");
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_EQ(j["modes"][0]["response"]["csv"], "response-long-1-V10.1234561.csv");
  EXPECT_EQ(j["modes"][1]["response"]["csv"], "response-long-1-V10.1234562.csv");
  for (const char* stem : {"response-long-1-V10.1234561", "response-long-1-V10.1234562"})
    for (const char* ext : {".csv", ".png", ".svg"})
      EXPECT_TRUE(std::filesystem::exists(tmp.path() / "cc" / (std::string(stem) + ext)))
          << stem << ext;
}

TEST(LinearizeCommand, MatchesEveryModeOfBothAxes) {
  testing::TempDir tmp;
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.out = (tmp.path() / "lin").string();
  std::ostringstream out;
  run_linearize_command(r, out);
  const auto j = read_json(tmp.path() / "lin" / "linearization.json");
  EXPECT_EQ(j["state"].size(), 12u);
  int matched = 0;
  for (const auto& e : j["eigenvalues"]) matched += e.contains("mode") ? 1 : 0;
  EXPECT_EQ(matched, 8);  // 4 longitudinal + 4 lateral roots with Im >= 0
  EXPECT_LT(j["equilibrium"]["residual"].get<double>(), 1e-6);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "lin" / "state_matrix.csv"));
  run_linearize_command(r, out);  // replaces its own result
}

}  // namespace
}  // namespace kytoon::app
