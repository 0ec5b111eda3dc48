// `kytoon sweep INPUT`: composition of the readers, the linear sweep, the critical-speed
// search and the writers. No physics here.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/case_config.h"

namespace kytoon::app {

struct SweepRequest {
  std::string input;                // scenario (.toml) or card deck
  std::optional<std::string> axis;  // "longitudinal", "lateral" or "both"; default: the input's
  std::optional<std::string> out;   // result folder; default kytoon-results/<input stem>
  std::vector<std::string> sets;    // NAME=VALUE overrides of NAMELIST variables
  bool classic = false;             // also write the tape-style listings
  bool plots = false;               // also write the root plots (speed plot, root locus)
  bool force = false;               // may replace a kytoon result of another kind in `out`
};

// Applies one --set NAME=VALUE to a case (InputError naming the key if NAME is unknown or
// VALUE not a number).
void apply_parameter_override(const std::string& assignment, CaseConfig& c);

// Runs the request and prints the summary to `out`. Throws InputError (bad input: exit 2)
// or NumericalError (exit 1); writes nothing unless every case succeeded. The result folder
// is staged from the start, so that an interrupted sweep leaves nothing behind.
void run_sweep_command(const SweepRequest& request, std::ostream& out);

}  // namespace kytoon::app
