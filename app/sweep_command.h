// `kytoon sweep INPUT`: composition of the readers, the sweep of the chosen model (the 1973
// linear module, or the linearized nonlinear model), the mode tracking and critical-speed
// search and the writers. No physics here.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/case_config.h"
#include "app/sweep_report.h"

namespace kytoon::app {

struct SweepRequest {
  std::string input;                // scenario (.toml) or card deck
  std::optional<std::string> axis;  // "longitudinal", "lateral" or "both"; default: the input's
  std::optional<std::string> out;   // result folder; default kytoon-results/<input stem>
  std::vector<std::string> sets;    // NAME=VALUE overrides of NAMELIST variables
  bool classic = false;             // also write the tape-style listings
  bool plots = false;               // also write the root plots (speed plot, root locus)
  bool force = false;               // may replace a kytoon result of another kind in `out`
  // The model: "report" (the 1973 equations) or "linearized" (the nonlinear model linearized
  // about its static equilibrium at each speed, sim/linearized_sweep.h), with its settings
  // (linearized only; unset: quasi-static, 40 segments, report added mass, the scenario's
  // [simulation] aero_axes or else its [options] aero_axes).
  std::string model = "report";
  std::optional<std::string> tether = std::nullopt;      // "quasi-static" | "dynamic"
  std::optional<std::string> added_mass = std::nullopt;  // "report" | "body"
  std::optional<int> nodes = std::nullopt;               // tether segments N
  std::optional<std::string> aero_axes = std::nullopt;   // "stability" | "wind"
};

// Applies one --set NAME=VALUE to a case (InputError naming the key if NAME is unknown or
// VALUE not a number).
void apply_parameter_override(const std::string& assignment, CaseConfig& c);

// One case through the 1973 model as `kytoon sweep` computes it: the equilibria, roots and
// mode sets of its speeds, their tracking, physical names, stability events and margins
// (what write_case writes). Throws as run_sweep_command does.
CaseRun sweep_report_case(CaseConfig config);
// The same through the model `request` names (its model, tether, added_mass, nodes and
// aero_axes, checked as the command checks them; its input, out and sets are not used).
CaseRun sweep_case(CaseConfig config, const SweepRequest& request);

// Runs the request and prints the summary to `out`. Throws InputError (bad input: exit 2)
// or NumericalError (exit 1); writes nothing unless every case succeeded. The result folder
// is staged from the start, so that an interrupted sweep leaves nothing behind. Returns the
// cases' results as written (the command line keeps them until the process ends rather
// than freeing them: app/process_end.h).
std::vector<CaseRun> run_sweep_command(const SweepRequest& request, std::ostream& out);

}  // namespace kytoon::app
