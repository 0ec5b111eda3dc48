// Benchmarks of the writing of a sweep's result files (app/sweep_report.h): write_case of
// the 1000-speed longitudinal and lateral decks (about 3.5 MB each), of the report's sample
// (both axes), the summary's text alone, and the tables' number format.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <random>
#include <unistd.h>

#include "app/input_text.h"
#include "app/namelist_deck.h"
#include "app/number_text.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "linear/mode_tracking.h"

namespace {

using namespace kytoon;
namespace fs = std::filesystem;

// The 1973 model's sweep of the deck's first case with VMIN = 1, NVEL = 1000, DELV = .05
// (or its own speeds), with its tracking, names, events and margins: what `kytoon sweep`
// hands to write_case.
app::CaseRun deck_run(const std::string& deck, bool thousand_speeds) {
  const std::string file = std::string(KYTOON_SOURCE_DIR) + "/scenarios/" + deck;
  app::CaseConfig c = app::read_card_deck(app::read_input_file(file, "", "a card deck"), file).at(0);
  if (thousand_speeds)
    for (const char* s : {"VMIN=1.", "NVEL=1000", "DELV=.05"}) app::apply_parameter_override(s, c);
  return app::sweep_report_case(std::move(c));
}

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / fmt::format("kytoon-output-bench-{}", ::getpid());
  fs::create_directories(dir);
  return dir;
}

// Into a new folder each time, as a command writes into its new staging folder (the files
// replaced are removed outside the timing).
void write_case_bench(benchmark::State& state, const app::CaseRun& run) {
  const fs::path root = scratch_dir();
  const fs::path dir = root / "case";
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    fs::create_directories(dir);
    state.ResumeTiming();
    app::write_case(run, dir, false);
  }
  fs::remove_all(root);
}

void BM_WriteCaseLongitudinal1000(benchmark::State& state) {
  static const app::CaseRun run = deck_run("lrc-longitudinal.deck", true);
  write_case_bench(state, run);
}
BENCHMARK(BM_WriteCaseLongitudinal1000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_WriteCaseLateral1000(benchmark::State& state) {
  static const app::CaseRun run = deck_run("lrc-lateral.deck", true);
  write_case_bench(state, run);
}
BENCHMARK(BM_WriteCaseLateral1000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_SummaryTextLongitudinal1000(benchmark::State& state) {
  static const app::CaseRun run = deck_run("lrc-longitudinal.deck", true);
  for (auto _ : state) benchmark::DoNotOptimize(app::summary_text(run, nullptr));
}
BENCHMARK(BM_SummaryTextLongitudinal1000)->Unit(benchmark::kMillisecond);

void BM_SummaryDumpLongitudinal1000(benchmark::State& state) {
  static const app::CaseRun run = deck_run("lrc-longitudinal.deck", true);
  for (auto _ : state) benchmark::DoNotOptimize(app::case_summary(run, nullptr).dump(2));
}
BENCHMARK(BM_SummaryDumpLongitudinal1000)->Unit(benchmark::kMillisecond);

// The numbers of a table: a spread of magnitudes like the roots' and coefficients'.
std::vector<double> table_numbers() {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-6, 4);
  std::vector<double> v(4096);
  for (double& x : v) x = mantissa(gen) * std::pow(10.0, exponent(gen));
  return v;
}

void BM_NumberShortest(benchmark::State& state) {
  const auto v = table_numbers();
  char buf[64];
  for (auto _ : state)
    for (double x : v) benchmark::DoNotOptimize(app::write_shortest(buf, x));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_NumberShortest);

void BM_NumberFmt(benchmark::State& state) {
  const auto v = table_numbers();
  char buf[64];
  for (auto _ : state)
    for (double x : v) benchmark::DoNotOptimize(fmt::format_to(buf, FMT_COMPILE("{}"), x));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_NumberFmt);

}  // namespace

BENCHMARK_MAIN();
