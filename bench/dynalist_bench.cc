// Benchmarks of DYNALIST II in kytoon: sample problem 2 end to end (deck to result folder),
// the synthesis of a three-car train, and the frequency response of that 50-coordinate
// system at 500 frequencies. Figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include "app/dynalist_command.h"
#include "linear/component_synthesis.h"
#include "linear/frequency_response.h"
#include "models/rail_vehicle.h"

namespace {

using namespace kytoon;
namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped sample-2 deck, with or without its plots, in a scratch folder.
fs::path sample2_deck(bool plots) {
  std::string text = read(fs::path(KYTOON_SOURCE_DIR) / "scenarios" / "dynalist-sample-2.deck");
  if (!plots) text.replace(text.find("IPLOT=1"), 7, "IPLOT=0");
  const fs::path dir = fs::temp_directory_path() / ("kytoon-bench-dynalist-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path deck = dir / (plots ? "s2-plots.deck" : "s2.deck");
  std::ofstream(deck) << text;
  return deck;
}

void run_sample2(benchmark::State& state, bool plots) {
  const fs::path deck = sample2_deck(plots);
  const fs::path out = deck.parent_path() / "out";
  for (auto _ : state) {
    state.PauseTiming();  // removing the previous iteration's folder is not the command's work
    fs::remove_all(out);
    state.ResumeTiming();
    app::DynalistRequest r;
    r.deck = deck.string();
    r.out = out.string();
    std::ostringstream text;
    app::run_dynalist_command(r, text);
    benchmark::DoNotOptimize(text);
  }
  fs::remove_all(deck.parent_path());
}

// Sample problem 2: read the deck, truck modes, synthesis (28 roots), response at 3
// coordinates x 201 frequencies with PSD and mean squares; roots.csv, modes.csv, frf.csv,
// mean_square.csv, the data file, summary.json, staged and committed.
void BM_DynalistSample2EndToEnd(benchmark::State& state) { run_sample2(state, false); }
BENCHMARK(BM_DynalistSample2EndToEnd)->Unit(benchmark::kMillisecond);

// The same with its three plots (PNG and SVG each).
void BM_DynalistSample2WithPlots(benchmark::State& state) { run_sample2(state, true); }
BENCHMARK(BM_DynalistSample2WithPlots)->Unit(benchmark::kMillisecond);

// Sample problem 3's train (three generated 14-coordinate cars, two 4-coordinate links: 50
// u-coordinates) with every car mode kept: 84 states.
struct Train {
  linear::Component car, link;
  linear::Assembly assembly;
  Train() {
    models::RailVehicleParameters p;
    p.velo = 450, p.creep = 3e6, p.rad = 1.333333, p.cone = 0.025, p.gage = 5, p.twb = 8,
    p.cwb = 83, p.amw = 60, p.aiw = 290, p.amt = 250, p.ait = 2800, p.amc = 1700,
    p.aic = 1.85e6, p.dlt = 1.55e3, p.dyt = 1, p.slw = 5e5, p.syw = 3e7, p.slt = 1.75e4,
    p.syt = 5e6, p.asymm = 0;
    const models::RailComponent c = models::generate_car(p);
    car = linear::make_component(1, 0, 0, 14, c.m, c.c, c.k, Eigen::MatrixXd::Identity(14, 14));
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(4, 4);
    k(0, 0) = k(2, 2) = 1.75e7, k(0, 2) = k(2, 0) = -1.75e7;
    k(1, 1) = k(3, 3) = 1.25e6, k(1, 3) = k(3, 1) = -1.25e6;
    link = linear::make_component(2, 4, 0, 0, Eigen::MatrixXd::Zero(4, 4),
                                  Eigen::MatrixXd::Zero(4, 4), k, Eigen::MatrixXd::Identity(4, 4));
    assembly.parts = {&car, &link, &car, &link, &car};
    Eigen::MatrixXd& g = assembly.g;
    g = Eigen::MatrixXd::Zero(8, 50);
    // Couplers at +-50 ft from each car's centre (car: u7 lateral, u8 yaw).
    g(0, 6) = 1, g(0, 7) = -50, g(0, 14) = -1;
    g(1, 24) = 1, g(1, 25) = 50, g(1, 16) = -1;
    g(2, 7) = 1, g(2, 15) = -1;
    g(3, 25) = 1, g(3, 17) = -1;
    g(4, 24) = 1, g(4, 25) = -50, g(4, 32) = -1;
    g(5, 42) = 1, g(5, 43) = 50, g(5, 34) = -1;
    g(6, 25) = 1, g(6, 33) = -1;
    g(7, 43) = 1, g(7, 35) = -1;
    assembly.kdep = {14, 15, 16, 17, 32, 33, 34, 35};
  }
};

void BM_DynalistSynthesizeTrain84States(benchmark::State& state) {
  const Train t;
  for (auto _ : state) {
    auto sys = linear::synthesize(t.assembly);
    benchmark::DoNotOptimize(sys);
  }
}
BENCHMARK(BM_DynalistSynthesizeTrain84States)->Unit(benchmark::kMillisecond);

// All 50 u-coordinates' response to the 12 wheelset forces at 500 frequencies (Hessenberg
// reduction included).
void BM_DynalistFrf50Coordinates500Frequencies(benchmark::State& state) {
  const Train t;
  const linear::ModalSystem sys = linear::synthesize(t.assembly);
  const std::vector<int> axles = {1, 5, 9, 13, 19, 23, 27, 31, 37, 41, 45, 49};
  linear::HarmonicForces f;
  f.forc0.assign(12, 2.8125e5);
  f.forc1.assign(12, 0);
  f.forc2.assign(12, 0);
  f.phase = {0, .017777, .184444, .202222, .222222, .239999, .406666, .424444, .444444, .462222, .628888, .646666};
  const std::vector<double> hz = linear::log_frequencies(0.01, 100, 499);
  for (auto _ : state) {
    const linear::FrequencyResponse frf(sys.state, {}, axles);
    double sum = 0;
    for (double h : hz) {
      const double w = 2 * std::numbers::pi * h;
      sum += frf.response(w, f.at(w)).squaredNorm();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 500);
}
BENCHMARK(BM_DynalistFrf50Coordinates500Frequencies)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
