// `kytoon simulate INPUT`: a time-domain run of the nonlinear model (sim/simulation.h) for
// the balloon of a scenario or card deck, from its static equilibrium at the wind speed,
// with an optional disturbance. Composition only.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <ostream>
#include <string>
#include <vector>

#include "app/case_config.h"
#include "sim/simulation.h"

namespace kytoon::app {

// The wind of a run beyond its mean speed (command line only; docs/simulation.md, "Wind"):
// turbulence, the mean wind's height profile and a discrete gust. Each is checked when the
// case is prepared, and an unused one (a --roughness without --profile log-law, ...) is
// refused.
struct WindRequest {
  std::string turbulence;                 // --turbulence light|moderate|severe ("" none)
  double intensity = 0.0;                 // --intensity SIGMA_U, m/s
  std::string spectrum = "von-karman";    // --spectrum dryden|von-karman|kaimal
  std::uint64_t seed = 1;                 // --seed of the turbulence
  std::string profile = "uniform";        // --profile uniform|power-law|log-law
  double profile_exponent = 1.0 / 7.0;    // --profile-exponent, power law's alpha
  double roughness = 0.03;                // --roughness z0 of the log law, m
  double reference_height = 10.0;         // --reference-height of the speed, m
  std::string gust_shape;                 // --gust-shape step|1-cosine|sine ("" none)
  double gust_u = 0.0, gust_v = 0.0, gust_w = 0.0;  // --gust-u/-v/-w, m/s
  double gust_start = 0.0;                // --gust-start: when it reaches the balloon, s
  double gust_duration = 2.0;             // --gust-duration of the 1-cosine gust, s
  double gust_frequency = 0.1;            // --gust-frequency of the sine gust, Hz
  bool gust_uniform = false;              // --gust-uniform: everywhere at once (not frozen)
};

struct SimulateRequest {
  std::string input;                  // scenario (.toml) or card deck: the balloon
  std::vector<std::string> sets;      // NAME=VALUE overrides of NAMELIST variables
  std::optional<std::string> out;     // default kytoon-results/<input stem>-simulation
  std::string tether = "quasi-static";    // or "dynamic"
  std::string added_mass = "report";      // or "body"
  std::string jacobian = "automatic";     // or "difference-quotient"
  double tether_output_interval = 1.0;    // s between tether.csv samples
  sim::SimulationConfig config;           // the command line's values
  WindRequest wind;                       // the command line's wind options
  // The command-line options given ("--speed", "--pitch", ...): they override the
  // scenario's [simulation] table, which overrides the defaults.
  std::set<std::string> given;
  bool force = false;  // may replace a kytoon result of another kind in `out`
  bool plots = false;  // --plots: also the time-history figures of `kytoon plot` in each
                       // case folder (app/simulation_plot.h)
  // --case N|TITLE|all (app/case_selection.h); default: case 1, with a note when the input
  // has several. `all`: each case into `out`/case-N-<slug>/ and an index summary.json.
  std::optional<std::string> case_choice;
};

// Upper bounds of the settings (docs/simulation.md), besides the simulator's own
// (sim::kMaxDuration, sim::kMaxSamples): the tether rows (duration / tether_interval * nodes)
// and the tether's segments on the command line and in scenarios (linearize and crosscheck
// too).
inline constexpr double kMaxTetherRows = 2e7;
inline constexpr int kMaxTetherSegments = 200;

// Every setting is checked finite and in range where it is read; a bad value is an InputError
// naming the command-line option, or the scenario file, line and key it came from. A --set of
// a variable the nonlinear model does not read is an InputError (app/parameter_use.h).
// Throws InputError (exit 2) or NumericalError (exit 1); writes nothing unless the run
// completed (the result folder is staged from the start). Progress goes to `progress` when it is a terminal.
// After the files, each case prints its response: the mean, peak (largest |value - mean|)
// and RMS about the mean (the standard deviation) of pitch, yaw and the tension at both ends
// over all samples of trajectory.csv, and the final state; summary.json holds the same numbers
// under `response` (docs/simulation.md, "Response summary").
void run_simulate_command(const SimulateRequest& request, std::ostream& out, bool show_progress);

// One case of `kytoon simulate` computed in memory (no files, no progress): the case as
// prepared from the request (--set, [simulation] table, command-line settings, checked as
// the command checks them), the simulator's result, and the summary.json document the
// command writes for it (its "response" block included). `c` is a case as load_input reads
// it, before the request's --set; request.input names the input in messages, and
// request.out, force, plots and case_choice are not used. Throws InputError or
// NumericalError as the command does.
struct SimulationRun {
  CaseConfig config;
  sim::SimulationResult result;
  nlohmann::json summary;
};
SimulationRun simulate_case(const SimulateRequest& request, CaseConfig c);

// The samples whose tether nodes tether.csv holds, by index: those at t = 0, I, 2 I, ... (the
// first sample at or after each), I the tether interval in s.
std::vector<std::size_t> tether_sample_indices(const std::vector<sim::Sample>& samples,
                                               double interval);

// The tether interval of a run, s: --tether-interval if given, else the scenario's
// [simulation] tether_interval, else 1 (checked by simulate_case).
double tether_interval_of(const SimulateRequest& request, const CaseConfig& c);

}  // namespace kytoon::app
