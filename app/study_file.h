// Parameter studies (`kytoon study STUDY.toml`, docs/studies.md): the study file, a base
// scenario or card deck and the parameters to vary (lists, ranges, grids, seeded random
// draws), expanded into its cases, each a CaseConfig read through the scenario reader.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "app/case_config.h"
#include "app/scenario_file.h"

namespace kytoon::app {

// Largest number of cases of one study (the expanded grid times the samples), checked
// before the cases are made.
inline constexpr std::size_t kMaxStudyCases = 1000000;

using StudyValue = std::variant<double, std::string>;

// A random draw of one parameter (seeded; docs/studies.md, "Random draws").
struct StudyDraw {
  enum class Kind { uniform, normal, truncated_normal } kind = Kind::uniform;
  double low = 0, high = 0;  // uniform; truncated normal's bounds
  double mean = 0, sd = 0;   // normal, truncated normal
};

struct StudyParameter {
  std::string name;  // as the study writes it: "CLC", "options.aero_axes", "aero.CD.coefficients[0]"
  std::string key;   // the scenario key it sets: "parameters.CLC", ...
  bool namelist = false;         // a NAMELIST variable (the only kind a card deck takes)
  int line = 0;                  // of the study file
  std::string where;             // its table, "parameter[2]", for messages
  std::vector<StudyValue> values;  // a list or range; empty for a draw
  std::optional<StudyDraw> draw;
};

// What each case computes.
struct StudyCompute {
  enum class Kind { critical_speeds, crosscheck, simulation } kind = Kind::critical_speeds;
  std::vector<linear::Axis> axes;   // critical speeds, crosscheck: empty: the base's axes
  // critical speeds: the model swept, "report" (the 1973 equations) or "linearized" (the
  // nonlinear model linearized at each speed, `kytoon sweep --model linearized`).
  std::string model = "report";
  std::vector<double> speeds;       // crosscheck: the speeds, m/s
  std::string mode = "least-stable";  // crosscheck: a tracked name or least-stable
  // crosscheck, simulation; unset: quasi-static and report (crosscheck), the base's
  // [simulation] table, then those (simulation).
  std::optional<std::string> tether, added_mass;
  std::optional<int> nodes;
  // simulation: settings of `kytoon simulate` (its [simulation] table's names), unset: the
  // base scenario's [simulation] table, then simulate's defaults.
  std::optional<double> speed, duration, pitch_deg, yaw_deg, roll_deg, gust;
  std::string turbulence;           // light | moderate | severe, "" none
  std::uint64_t seed = 1;           // of the turbulence
  int line = 0;                     // of [compute]
};

struct StudyPlot {
  std::vector<std::string> results;  // result columns to draw; empty: the kind's default
  std::string x;                     // parameter along x (default: the first)
  std::string series;                // parameter of the curves (default: the second, if any)
  int line = 0;                      // of [plot]
};

struct StudyDefinition {
  std::string file;                // the study file as given
  std::string title;
  std::string base;                // the base input's path (relative to the current folder)
  std::string base_text;           // its text, read once
  bool base_is_scenario = false;
  std::size_t base_case = 0;       // 0-based
  std::vector<StudyParameter> parameters;
  bool zip = false;                // list parameters taken together rather than as a grid
  std::size_t samples = 1;         // random draws per grid point
  std::uint64_t seed = 1;
  StudyCompute compute;
  StudyPlot plot;
  // The axes the cases compute: compute.axes, else the base case's (no parameter changes
  // them).
  std::vector<linear::Axis> axes;
};

// One case: a value for each parameter, in the study's order.
struct StudyCase {
  std::vector<StudyValue> values;
};

// Reads a study file (TOML; docs/studies.md). Throws InputError naming the file, line and key
// for anything it cannot run: an unknown key, a parameter that is not a key of a scenario
// (or, for a card deck, not a NAMELIST variable), an empty or oversized range, a distribution
// without its numbers, more than kMaxStudyCases cases, a base that cannot be read.
StudyDefinition read_study(const std::string& path);
// The same for the text of a study file; `path` names it in messages and places the base.
StudyDefinition parse_study(std::string_view text, const std::string& path);

// The cases in their order: the grid of the list parameters (the first varying slowest), or
// with `zip` the lists side by side; each grid point `samples` times, with the random
// parameters drawn in order from a 64-bit Mersenne Twister seeded with `seed` (the same
// values on every machine: uniform u in (0, 1), inverse normal distribution function).
std::vector<StudyCase> study_cases(const StudyDefinition& study);

// A case that holds each parameter's first listed value, and for a draw the centre of its
// distribution: what every case has in common (its keys), for checks before any case runs.
StudyCase probe_case(const StudyDefinition& study);

// The case's balloon: the base with the case's values set. Throws InputError naming the study
// file, the parameter's line and its name when a value is out of its range.
CaseConfig study_case_config(const StudyDefinition& study, const StudyCase& c);

// A value as study.csv writes it: a number in its shortest round-trip form, a string as is.
std::string study_value_text(const StudyValue& v);

}  // namespace kytoon::app
