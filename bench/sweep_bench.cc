// Benchmarks of the linear sweep: the report's full sample case (51 speeds, both axes),
// its parts, and mode tracking with the classification of its stability events. Figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <numeric>
#include <sstream>

#include "app/plot_command.h"
#include "app/render_command.h"
#include "app/sweep_command.h"

#include "linear/mode_tracking.h"
#include "linear/stability_events.h"
#include "models/equilibrium.h"
#include "sim/crosscheck.h"
#include "sim/lumped_tether.h"
#include "sim/linearized_sweep.h"
#include "sim/simulation.h"
#include "linear/sweep.h"

namespace {

using namespace kytoon;

std::vector<double> sample_speeds() {
  std::vector<double> v(51);
  std::iota(v.begin(), v.end(), 1.0);
  return v;
}

void BM_SampleCaseBothAxes(benchmark::State& state) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  const auto speeds = sample_speeds();
  for (auto _ : state) {
    auto r = linear::run_sweep(p, aero, speeds, {linear::Axis::longitudinal, linear::Axis::lateral},
                               {});
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * 51);
}
BENCHMARK(BM_SampleCaseBothAxes)->Unit(benchmark::kMillisecond);

void BM_EquilibriumOnly(benchmark::State& state) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  const auto speeds = sample_speeds();
  for (auto _ : state) {
    Diagnostics d;
    for (double V : speeds) benchmark::DoNotOptimize(models::solve_equilibrium(p, aero, V, d));
  }
}
BENCHMARK(BM_EquilibriumOnly)->Unit(benchmark::kMicrosecond);

// Neumark's flying cable alone (eqs. 12-15, 23) at the top conditions of the 1000 speeds of
// the 1000-speed sweeps (1 to 50.95 m/s by 0.05), found once by the equilibrium beforehand.
void BM_FlyingCable1000Speeds(benchmark::State& state) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  std::vector<models::Equilibrium> equilibria;
  Diagnostics d;
  for (int k = 0; k < 1000; ++k) equilibria.push_back(models::solve_equilibrium(p, aero, 1.0 + 0.05 * k, d));
  for (auto _ : state)
    for (const auto& eq : equilibria)
      benchmark::DoNotOptimize(models::solve_flying_cable(eq.cable, eq.tether.T1, eq.tether.gamma1));
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_FlyingCable1000Speeds)->Unit(benchmark::kMicrosecond);

void BM_TrackingAndCrossingsBothAxes(benchmark::State& state) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  const auto r = linear::run_sweep(p, aero, sample_speeds(),
                                   {linear::Axis::longitudinal, linear::Axis::lateral}, {});
  for (auto _ : state)
    for (const auto& ax : r.axes) {
      const auto problem = linear::balloon_tracking_problem(ax.axis, p, aero, {});
      const auto modes = linear::sweep_modes(ax, r.equilibria, linear::balloon_mode_weights(ax.axis, p));
      const auto t = linear::track_modes(modes, problem);
      benchmark::DoNotOptimize(linear::classify_stability(modes, t, problem, r.diagnostics));
    }
}
BENCHMARK(BM_TrackingAndCrossingsBothAxes)->Unit(benchmark::kMicrosecond);

// The four plot files (speed plot and root locus, PNG and SVG) of both axes, from the tables
// of a sweep result (read and drawn each iteration).
void BM_PlotsBothAxes(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "kytoon-bench-plots";
  std::filesystem::remove_all(dir);
  std::ostringstream quiet;
  app::run_sweep_command({KYTOON_SOURCE_DIR "/scenarios/lrc-reference.toml", {}, dir.string(),
                          {}, false, false},
                         quiet);
  for (auto _ : state)
    for (const char* axis : {"longitudinal", "lateral"})
      app::write_axis_plots(dir / axis, app::PlotRequest{}, quiet);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_PlotsBothAxes)->Unit(benchmark::kMillisecond);

// 60 s of simulated time at V = 30 m/s with a 20-segment tether, from the equilibrium with
// a 1 deg pitch disturbance; the counter is the real-time factor.
void simulate_60s_at_30(benchmark::State& state, sim::TetherKind tether,
                        sim::LinearSolverKind solver = sim::LinearSolverKind::banded) {
  sim::SimulationConfig c;
  c.wind_speed = 30.0;
  c.duration = 60.0;
  c.tether = tether;
  c.segments = 20;
  c.disturbance.pitch_deg = 1.0;
  c.linear_solver = solver;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        sim::simulate(models::BalloonParameters{}, models::AeroModel::lrc_reference(), c));
  state.counters["real_time_factor"] = benchmark::Counter(
      60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The nonlinear simulator with the dynamic tether (127 states, banded Newton matrix).
void BM_Simulate60sDynamicTether20AtV30(benchmark::State& state) {
  simulate_60s_at_30(state, sim::TetherKind::dynamic);
}
BENCHMARK(BM_Simulate60sDynamicTether20AtV30)->Unit(benchmark::kMillisecond);

// The same with the dense Newton matrix (SUNDIALS' dense LU), for comparison.
void BM_Simulate60sDynamicTether20AtV30Dense(benchmark::State& state) {
  simulate_60s_at_30(state, sim::TetherKind::dynamic, sim::LinearSolverKind::dense);
}
BENCHMARK(BM_Simulate60sDynamicTether20AtV30Dense)->Unit(benchmark::kMillisecond);

// The quasi-static tether: a Newton solve of the node equilibrium in every right-hand side.
void BM_Simulate60sQuasiStaticTether20AtV30(benchmark::State& state) {
  simulate_60s_at_30(state, sim::TetherKind::quasi_static);
}
BENCHMARK(BM_Simulate60sQuasiStaticTether20AtV30)->Unit(benchmark::kMillisecond);

// One quasi-static tether solve (N = 40, the cross-check's) at the report's equilibrium
// attachment for 30 m/s, with the spring matrix: from the cold first guess, and warm-started
// from the solution 1 mm away (as from one right-hand side to the next in a simulation).
struct QuasiStaticCase {
  sim::LumpedTether tether{sim::TetherParameters::from(models::BalloonParameters{}, 40)};
  Eigen::Vector3d top;
  QuasiStaticCase() {
    Diagnostics diagnostics;
    const auto eq = models::solve_equilibrium(models::BalloonParameters{},
                                              models::AeroModel::lrc_reference(), 30.0, diagnostics);
    top = Eigen::Vector3d(eq.tether.x1, 0.0, -eq.tether.z1);
  }
};
void BM_QuasiStaticSolveCold40AtV30(benchmark::State& state) {
  const QuasiStaticCase c;
  for (auto _ : state) benchmark::DoNotOptimize(sim::solve_quasi_static(c.tether, c.top, 30.0));
}
BENCHMARK(BM_QuasiStaticSolveCold40AtV30)->Unit(benchmark::kMicrosecond);
void BM_QuasiStaticSolveWarm40AtV30(benchmark::State& state) {
  const QuasiStaticCase c;
  const sim::QuasiStaticSolution near =
      sim::solve_quasi_static(c.tether, c.top + Eigen::Vector3d(1e-3, 0.0, 0.0), 30.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(sim::solve_quasi_static(c.tether, c.top, 30.0, &near));
}
BENCHMARK(BM_QuasiStaticSolveWarm40AtV30)->Unit(benchmark::kMicrosecond);

// The linearization of the nonlinear model at 30 m/s: equilibrium, AD Jacobian, eigenvalues.
void linearize_at_30(benchmark::State& state, sim::TetherKind tether, int segments) {
  sim::SystemConfig c;
  c.wind_speed = 30.0;
  c.tether = tether;
  c.segments = segments;
  for (auto _ : state) {
    sim::TetheredSystem system(models::BalloonParameters{}, models::AeroModel::lrc_reference(), c);
    benchmark::DoNotOptimize(sim::linearize(system));
  }
}
void BM_LinearizeQuasiStatic40AtV30(benchmark::State& state) {
  linearize_at_30(state, sim::TetherKind::quasi_static, 40);
}
BENCHMARK(BM_LinearizeQuasiStatic40AtV30)->Unit(benchmark::kMillisecond);
void BM_LinearizeDynamic20AtV30(benchmark::State& state) {
  linearize_at_30(state, sim::TetherKind::dynamic, 20);
}
BENCHMARK(BM_LinearizeDynamic20AtV30)->Unit(benchmark::kMillisecond);

// The full model's sweep unit: one speed of `kytoon sweep --model linearized --tether dynamic
// --added-mass body` (N = 40): static equilibrium, Jacobian, state matrix, the eigenproblems
// of the longitudinal (162 states) and lateral (84) blocks, the tracked mode sets.
void BM_LinearizedSpeedDynamic40BodyAtV30(benchmark::State& state) {
  sim::LinearizedModel m;
  m.tether = sim::TetherKind::dynamic;
  m.added_mass = sim::AddedMass::body;
  for (auto _ : state) {
    sim::LinearizedSolver solver(models::BalloonParameters{}, models::AeroModel::lrc_reference(), m,
                                 {linear::Axis::longitudinal, linear::Axis::lateral});
    benchmark::DoNotOptimize(solver.solve(30.0));
  }
}
BENCHMARK(BM_LinearizedSpeedDynamic40BodyAtV30)->Unit(benchmark::kMillisecond);

// The whole full-model sweep of the reference balloon without the files: 51 speeds, both
// axes, tracking (with its re-solved speeds) and critical speeds.
void BM_LinearizedSweepDynamic40Body51Speeds(benchmark::State& state) {
  sim::LinearizedModel m;
  m.tether = sim::TetherKind::dynamic;
  m.added_mass = sim::AddedMass::body;
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  for (auto _ : state) {
    const auto sweep = sim::run_linearized_sweep(
        p, aero, sample_speeds(), {linear::Axis::longitudinal, linear::Axis::lateral}, m);
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const auto problem = sim::tracking_problem(sweep, sweep.axes[a]);
      const auto t = linear::track_modes(sweep.modes[a], problem);
      benchmark::DoNotOptimize(linear::classify_stability(sweep.modes[a], t, problem, sweep.diagnostics));
    }
  }
}
BENCHMARK(BM_LinearizedSweepDynamic40Body51Speeds)->Unit(benchmark::kMillisecond);

// The main job's cross-check: long-1 at 30 m/s, linearized, perturbed, simulated, fitted.
void BM_CrosscheckLeastStableLongitudinalAtV30(benchmark::State& state) {
  const std::vector<std::string> names = {"long-2", "long-2c", "long-1", "long-3"};
  for (auto _ : state)
    benchmark::DoNotOptimize(sim::crosscheck_point(
        models::BalloonParameters{}, models::AeroModel::lrc_reference(),
        linear::Axis::longitudinal, 30.0, {}, names, {"long-1"}, sim::CrosscheckSettings{}));
}
BENCHMARK(BM_CrosscheckLeastStableLongitudinalAtV30)->Unit(benchmark::kMillisecond);

// The movie of a linear mode as `kytoon render` makes it: 60 frames of the LRC balloon
// (long-1 at 30 m/s, side camera) at 1280 x 720 with 2 x 2 supersampling, PNG-encoded on the
// worker threads; the counter is frames per second, rendered and encoded.
void BM_RenderLinearMode60Frames1280x720(benchmark::State& state) {
  const models::BalloonParameters p;
  const auto aero = models::AeroModel::lrc_reference();
  const auto sweep = linear::run_sweep(p, aero, {30.0}, {linear::Axis::longitudinal}, {});
  const auto& eq = sweep.equilibria.front();
  const auto& mode = sweep.axes.front().points.front().modes[2];  // long-1
  app::LinearModeInput m;
  m.root = mode.root;
  m.ratios = {mode.ratio(0), mode.ratio(1), mode.ratio(2)};
  m.V = 30.0;
  m.alpha = eq.trim.alpha;
  m.x1 = eq.tether.x1;
  m.z1 = eq.tether.z1;
  m.T1 = eq.tether.T1;
  m.gamma1 = eq.tether.gamma1;
  std::vector<double> times;
  for (int k = 0; k < 60; ++k) times.push_back(k / 30.0);
  const app::Motion motion = app::linear_mode_motion(p, m, "long-1", 5.0, false, times);
  const auto dir = std::filesystem::temp_directory_path() / "kytoon_bench_render";
  app::MovieSettings s;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    benchmark::DoNotOptimize(app::write_movie(dir, p, motion, nullptr, s, {}, false));
  }
  std::filesystem::remove_all(dir);
  state.counters["fps"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderLinearMode60Frames1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
