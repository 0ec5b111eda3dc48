// Benchmarks of the computation of a 1000-speed sweep of one axis (the report's case from
// 1 m/s in steps of 0.05 m/s), part by part on one thread, and the whole of it on every
// core: the equilibria, the speed points (model, roots, modal ratios), the mode sets, the
// physical names, the tracking, the classification of the stability events and the
// margins.
#include <benchmark/benchmark.h>

#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/stability_events.h"
#include "linear/stability_margins.h"
#include "linear/sweep.h"
#include "models/equilibrium.h"

namespace {

using namespace kytoon;

std::vector<double> fine_speeds() {
  std::vector<double> v(1000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1.0 + 0.05 * static_cast<double>(i);
  return v;
}

linear::Axis axis_of(const benchmark::State& state) {
  return state.range(0) == 0 ? linear::Axis::longitudinal : linear::Axis::lateral;
}

// One axis's sweep with its mode sets, names and tracking, solved once for the benchmarks
// of the parts that follow them.
struct Sample {
  models::BalloonParameters p;
  models::AeroModel aero = models::AeroModel::lrc_reference();
  linear::SweepResult sweep;
  linear::TrackingProblem problem;
  std::vector<linear::ModeSet> modes;
  std::vector<std::vector<std::string>> names;
  linear::ModeTracking tracking;
  linear::AxisStability stability;

  explicit Sample(linear::Axis axis) {
    sweep = linear::run_sweep(p, aero, fine_speeds(), {axis}, {});
    problem = linear::balloon_tracking_problem(axis, p, aero, {});
    modes = linear::sweep_modes(sweep.axes[0], sweep.equilibria, linear::balloon_mode_weights(axis, p));
    names = linear::physical_names(axis, modes);
    tracking = linear::track_modes(modes, problem, 1);
    stability = linear::classify_stability(modes, tracking, problem, sweep.diagnostics, names, 1);
  }
};

const Sample& sample(linear::Axis axis) {
  static const Sample lon(linear::Axis::longitudinal), lat(linear::Axis::lateral);
  return axis == linear::Axis::longitudinal ? lon : lat;
}

void BM_Equilibria(benchmark::State& state) {
  const Sample& s = sample(axis_of(state));
  const auto speeds = fine_speeds();
  for (auto _ : state) {
    Diagnostics d;
    for (const double V : speeds) benchmark::DoNotOptimize(models::solve_equilibrium(s.p, s.aero, V, d));
  }
}
BENCHMARK(BM_Equilibria)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_SpeedPoints(benchmark::State& state) {
  const linear::Axis axis = axis_of(state);
  const Sample& s = sample(axis);
  for (auto _ : state) {
    Diagnostics d;
    for (const auto& eq : s.sweep.equilibria)
      benchmark::DoNotOptimize(linear::solve_speed_point(axis, s.p, s.aero, eq, {}, d));
  }
}
BENCHMARK(BM_SpeedPoints)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_QuadraticEigen(benchmark::State& state) {
  const Sample& s = sample(axis_of(state));
  for (auto _ : state)
    for (const auto& pt : s.sweep.axes[0].points)
      benchmark::DoNotOptimize(linear::solve_quadratic_eigen(pt.model.system));
}
BENCHMARK(BM_QuadraticEigen)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ModeSets(benchmark::State& state) {
  const linear::Axis axis = axis_of(state);
  const Sample& s = sample(axis);
  const Eigen::Vector3d w = linear::balloon_mode_weights(axis, s.p);
  for (auto _ : state)
    benchmark::DoNotOptimize(linear::sweep_modes(s.sweep.axes[0], s.sweep.equilibria, w));
}
BENCHMARK(BM_ModeSets)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PhysicalNames(benchmark::State& state) {
  const linear::Axis axis = axis_of(state);
  const Sample& s = sample(axis);
  for (auto _ : state) benchmark::DoNotOptimize(linear::physical_names(axis, s.modes));
}
BENCHMARK(BM_PhysicalNames)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Tracking(benchmark::State& state) {
  const Sample& s = sample(axis_of(state));
  for (auto _ : state) benchmark::DoNotOptimize(linear::track_modes(s.modes, s.problem, 1));
}
BENCHMARK(BM_Tracking)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_StabilityEvents(benchmark::State& state) {
  const Sample& s = sample(axis_of(state));
  for (auto _ : state)
    benchmark::DoNotOptimize(linear::classify_stability(s.modes, s.tracking, s.problem,
                                                        s.sweep.diagnostics, s.names, 1));
}
BENCHMARK(BM_StabilityEvents)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Margins(benchmark::State& state) {
  const Sample& s = sample(axis_of(state));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        linear::stability_margins(s.modes, s.tracking, s.names, s.stability.invalid_regions));
}
BENCHMARK(BM_Margins)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The whole computation as the sweep command runs it, on every core (real time: the work of
// both threads).
void BM_WholeComputation(benchmark::State& state) {
  const linear::Axis axis = axis_of(state);
  const Sample& s = sample(axis);
  const auto speeds = fine_speeds();
  const Eigen::Vector3d w = linear::balloon_mode_weights(axis, s.p);
  for (auto _ : state) {
    std::vector<linear::ModeSet> modes(speeds.size());
    std::vector<std::vector<std::string>> names(speeds.size());
    auto r = linear::run_sweep(s.p, s.aero, speeds, {axis}, {}, 0,
                               [&](const linear::SweepResult& sweep, std::size_t i) {
                                 modes[i] = linear::point_modes(axis, sweep.axes[0].points[i],
                                                                &sweep.equilibria[i], w);
                                 names[i] = linear::physical_names(axis, modes[i]);
                               });
    const auto problem = linear::balloon_tracking_problem(axis, s.p, s.aero, {});
    const auto t = linear::track_modes(modes, problem);
    const auto st = linear::classify_stability(modes, t, problem, r.diagnostics, names);
    benchmark::DoNotOptimize(linear::stability_margins(modes, t, names, st.invalid_regions));
  }
}
BENCHMARK(BM_WholeComputation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
