// Tests modes between a sweep's rows (app/mode_at_speed.h) as `kytoon modeplot --case` and
// `kytoon render --sweep` read them: the mode solved at the speed equals the linear module's
// mode there (root and tape-8 ratios, trim and tether), it is the one the sweep's tracking
// names, a speed outside the rows is refused, and the case's hull reaches the pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "app/mode_at_speed.h"
#include "app/modeplot_command.h"
#include "app/render_motion.h"
#include "app/scenario_file.h"
#include "app/sweep_command.h"
#include "linear/mode_tracking.h"
#include "linear/sweep.h"
#include "models/errors.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;
using Complex = std::complex<double>;

// Tolerances.
// The solve runs the same functions on the same inputs and the same speed list as the
// reference below: equal to rounding; 1e-12 relative leaves room for none but the last bits.
constexpr double kSame = 1e-12;

constexpr const char* kScenario = R"(title = "between rows"
axes = ["longitudinal", "lateral"]
[speeds]
list = [20.0, 22.0]
[parameters]
SHR = 0.38
)";

struct Sweep {
  testing::TempDir dir{"sweep"};
  fs::path result;
  CaseConfig config;
  Sweep(const std::string& text = kScenario) {
    const fs::path input = dir.path() / "case.toml";
    std::ofstream(input) << text;
    result = dir.path() / "result";
    SweepRequest r;
    r.input = input.string();
    r.out = result.string();
    std::ostringstream out;
    run_sweep_command(r, out);
    config = load_input(input.string()).front();
  }
};

// The linear module's mode of branch `name` at V, from a sweep of {20, V, 22} tracked as the
// sweep command tracks it.
struct Reference {
  Complex root;
  Eigen::Vector3cd ratio;
  models::Equilibrium eq;
};

Reference reference(const CaseConfig& c, linear::Axis axis, const std::string& name, double V) {
  const std::vector<double> speeds{20.0, V, 22.0};
  const auto sweep = linear::run_sweep(c.params, c.aero, speeds, {axis}, c.options, 1);
  const Eigen::Vector3d w = linear::balloon_mode_weights(axis, c.params);
  std::vector<linear::ModeSet> sets;
  for (std::size_t i = 0; i < 3; ++i)
    sets.push_back(linear::point_modes(axis, sweep.axes[0].points[i], &sweep.equilibria[i], w));
  const auto tracking = linear::track_modes(
      sets, linear::balloon_tracking_problem(axis, c.params, c.aero, c.options), 1);
  Reference r;
  r.eq = sweep.equilibria[1];
  for (std::size_t k = 0; k < tracking.branch_of[1].size(); ++k)
    if (tracking.names[static_cast<std::size_t>(tracking.branch_of[1][k])] == name)
      r.root = sets[1].roots(static_cast<Eigen::Index>(k));
  if (r.root.imag() < 0.0) r.root = std::conj(r.root);
  for (const auto& m : sweep.axes[0].points[1].modes)
    if (m.root == r.root) r.ratio = m.ratio;
  return r;
}

void expect_same(Complex a, Complex b) {
  EXPECT_NEAR(a.real(), b.real(), kSame * std::max(1.0, std::abs(b)));
  EXPECT_NEAR(a.imag(), b.imag(), kSame * std::max(1.0, std::abs(b)));
}

TEST(ModeAtSpeed, ModeplotSolvesBetweenRowsAsTheLinearModule) {
  const Sweep s;
  for (const char* name : {"long-1", "long-2", "long-3"}) {
    const ModeplotCase c = read_sweep_mode(s.result, name, 21.0, std::nullopt);
    ASSERT_TRUE(c.solved) << name;
    const Reference r = reference(s.config, linear::Axis::longitudinal, name, 21.0);
    ASSERT_NE(r.ratio.norm(), 0.0) << name;
    expect_same(c.mode.root, r.root);
    expect_same(c.mode.ratios[0], r.ratio(0));  // x/theta, m/deg
    expect_same(c.mode.ratios[1], r.ratio(1));  // z/theta, m/deg
    EXPECT_EQ(c.solved->branch, name);
    EXPECT_NEAR(c.options.trim_deg, r.eq.trim.alpha * 180.0 / std::numbers::pi, kSame);
    EXPECT_NE(c.notes.front().find("solved at V = 21 m/s, not read from a row"), std::string::npos)
        << c.notes.front();
  }
}

TEST(ModeAtSpeed, RenderSolvesBetweenRowsAsTheLinearModule) {
  const Sweep s;
  models::BalloonParameters p;
  const LinearModeInput m = read_case_mode(s.result, "lat-1", 20.75, p);
  const Reference r = reference(s.config, linear::Axis::lateral, "lat-1", 20.75);
  expect_same(m.root, r.root);
  expect_same(m.ratios[0], r.ratio(0));                             // y/psi, m/deg
  expect_same(m.ratios[1], r.ratio(1) * (180.0 / std::numbers::pi));  // phi/psi, deg/deg
  EXPECT_NEAR(m.x1, r.eq.tether.x1, kSame * r.eq.tether.x1);
  EXPECT_NEAR(m.z1, r.eq.tether.z1, kSame * r.eq.tether.z1);
  EXPECT_NEAR(m.T1, r.eq.tether.T1, kSame * r.eq.tether.T1);
  EXPECT_NEAR(m.alpha, r.eq.trim.alpha, kSame);
  EXPECT_FALSE(m.solved_note.empty());
  EXPECT_EQ(m.drawing.source, render::HullSource::reference);
}

TEST(ModeAtSpeed, CoefficientsGivenByTheScenarioAreReadFromIt) {
  // summary.json describes a given coefficient in words: the solve reads the scenario again.
  const Sweep s(std::string(kScenario) +
                "[aero.CD]\nkind = \"polynomial\"\ncoefficients = [0.06, 0, 0.5]\n");
  ASSERT_FALSE(s.config.aero_overrides.empty());
  const ModeplotCase c = read_sweep_mode(s.result, "long-2", 21.0, std::nullopt);
  const Reference r = reference(s.config, linear::Axis::longitudinal, "long-2", 21.0);
  expect_same(c.mode.root, r.root);
  expect_same(c.mode.ratios[0], r.ratio(0));
  // A scenario changed since the sweep no longer gives the rows: refused, rows still read.
  std::ofstream(s.dir.path() / "case.toml")
      << kScenario << "[aero.CD]\nkind = \"polynomial\"\ncoefficients = [0.09, 0, 0.5]\n";
  try {
    read_sweep_mode(s.result, "long-2", 21.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(e.detail().find("cannot be solved between its rows"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(read_sweep_mode(s.result, "long-2", 20.0, std::nullopt).solved);
}

TEST(ModeAtSpeed, OutsideTheRowsIsRefused) {
  const Sweep s;
  for (double v : {19.0, 22.5}) {
    try {
      read_sweep_mode(s.result, "long-1", v, std::nullopt);
      ADD_FAILURE() << v;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "--speed");
      EXPECT_NE(e.detail().find("outside the sweep's range"), std::string::npos) << e.what();
    }
  }
  // A row's own speed is read from the row.
  EXPECT_FALSE(read_sweep_mode(s.result, "long-1", 22.0, std::nullopt).solved);
}

TEST(ModeAtSpeed, InputsThatDoNotReproduceTheRowsAreRefused) {
  const Sweep s;
  // Another balloon's parameters in summary.json: the rows no longer come out of them.
  const fs::path summary = s.result / "summary.json";
  std::ifstream in(summary);
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["inputs"]["parameters"]["CLC"]["value"] = 2.0 * j["inputs"]["parameters"]["CLC"]["value"].get<double>();
  std::ofstream(summary) << j.dump(2);
  for (const char* axis : {"longitudinal", "lateral"}) fs::remove(s.result / axis / "summary.json");
  try {
    read_sweep_mode(s.result, "long-1", 21.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--speed");
    EXPECT_NE(e.detail().find("cannot be solved between its rows"), std::string::npos) << e.what();
  }
}

TEST(ModeAtSpeed, TheCaseHullReachesTheModePlot) {
  const Sweep s;
  // A hull table in summary.json's inputs, as a sweep of a scenario with [hull] records it.
  const fs::path summary = s.result / "summary.json";
  std::ifstream in(summary);
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["inputs"]["hull"] = {{"profile", {{0, 0}, {1, 1}, {5, 1.2}, {9, 0.3}}}};
  std::ofstream(summary) << j.dump(2);
  for (const char* axis : {"longitudinal", "lateral"}) fs::remove(s.result / axis / "summary.json");
  const ModeplotCase c = read_sweep_mode(s.result, "long-1", 22.0, std::nullopt);
  EXPECT_EQ(c.drawing.source, render::HullSource::table);
  EXPECT_NEAR(c.drawing.length_m, 9.0, 1e-12);  // the table's last station, exactly
  j["inputs"]["hull"] = {{"profile", {{0, 0}, {1, 1}}}};
  std::ofstream(summary) << j.dump(2);
  try {
    read_sweep_mode(s.result, "long-1", 22.0, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "inputs.hull");
  }
}

}  // namespace
}  // namespace kytoon::app
