// The result files of a sweep (a contract: later tools and users read them; docs/outputs.md)
// and the short summary printed for the user.
#pragma once

#include <complex>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/case_config.h"
#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/stability_events.h"
#include "linear/stability_margins.h"
#include "linear/sweep.h"

namespace kytoon::app {

struct CaseRun {
  CaseConfig config;                              // as used (after --set)
  std::vector<double> speeds;                     // m/s
  // The model swept (summary.json "model"): {"name": "report"}, the 1973 equations, or the
  // linearized nonlinear model with its settings (sim/linearized_sweep.h).
  nlohmann::json model = nlohmann::json::object({{"name", "report"}});
  // What both models share: equilibria (trim and tether at each speed: tether.csv, the
  // trim range), the axes computed, diagnostics. The axes' points, the 1973 model's own
  // (aero.csv, springs.csv, uncoupled.csv, the tape listings), are empty for another model.
  linear::SweepResult sweep;
  // Each speed's roots and mode vectors as tracked: modes[axis][speed], parallel to
  // sweep.axes (the roots written; modal ratios of a model without points from the vectors'
  // balloon rows).
  std::vector<std::vector<linear::ModeSet>> modes;
  std::vector<linear::ModeTracking> tracking;     // parallel to sweep.axes
  // Physical name of each root of each speed (linear/mode_names.h): names[axis][speed][k].
  std::vector<std::vector<std::vector<std::string>>> names;
  // Classified stability events, instability intervals and invalid regions, and the margins
  // at every speed (linear/stability_events.h, linear/stability_margins.h).
  std::vector<linear::AxisStability> stability;           // parallel to sweep.axes
  std::vector<std::vector<linear::SpeedMargin>> margins;  // parallel to sweep.axes
};

// Writes `dir`/longitudinal/ and `dir`/lateral/ (those computed), each with roots.csv,
// modes.csv, tether.csv, critical.csv, events.csv, margins.csv, mode_table.csv, summary.json,
// and for the 1973 model aero.csv, springs.csv, uncoupled.csv and with `classic` the
// tape-style listings (tape11.txt, tape8.txt, tape30.txt ... tape33.txt).
// `dir` exists. Throws NumericalError if a value to be written is not finite.
void write_case(const CaseRun& run, const std::filesystem::path& dir, bool classic);

// summary.json of one axis (or of the whole case when axis is null): inputs as used,
// versions, speeds, diagnostics, trim range, least-stable root, critical speeds, events,
// instability intervals, invalid regions and margins; as a JSON value, for a program that
// takes it as data (summary_text writes the same document's text faster).
nlohmann::json case_summary(const CaseRun& run, const linear::Axis* axis);
// The text of summary.json: case_summary(run, axis).dump(2) and a line break, written without
// building the tree of its largest part (the margins, an entry a speed).
std::string summary_text(const CaseRun& run, const linear::Axis* axis);

// Every NAMELIST variable of the case: {NAME: {value, unit, given}} (summary.json
// "inputs.parameters").
nlohmann::json parameters_json(const CaseConfig& c);
// Reads such an object back into `p`; false (p partly set) if a variable is missing.
bool read_parameters_json(const nlohmann::json& params, models::BalloonParameters& p);

// {"re": Re z, "im": Im z}.
nlohmann::json complex_json(std::complex<double> z);

// The linear module's options as scenario files spell them (summary.json "options").
nlohmann::json options_json(const linear::LinearOptions& options);

// A few lines for the terminal: where the results went, trim range; per axis the speeds where
// the model does not hold (first), the instability intervals, the events, the least-stable
// root and the near-neutral margin; the diagnostics by code.
std::string terminal_summary(const CaseRun& run, const std::filesystem::path& dir);

}  // namespace kytoon::app
