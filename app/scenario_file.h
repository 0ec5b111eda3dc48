// Scenario files in TOML (schema: docs/scenario.md). A scenario gives a title, the axes,
// the wind speeds, any NAMELIST variable of the report by its name, options of the linear
// model, user-defined aerodynamic coefficients, and optionally several [[case]] variants
// of the top-level settings. An unknown key is an error that names the key, its line and
// the nearest valid key.
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "app/case_config.h"

namespace kytoon::app {

// Parses a scenario; `file` names the source in messages. Throws InputError.
std::vector<CaseConfig> read_scenario(std::string_view text, const std::string& file);

// A value given to a key of a scenario from outside the file (a parameter study's case):
// `key` a path of the scenario's tables, "parameters.CLC", "options.aero_axes",
// "speeds.vmin", "simulation.duration", "aero.CD.coefficients[0]", "aero.CLB.amplitude".
struct KeyOverride {
  std::string key;
  std::variant<double, std::string> value;
};

// Case `case_index` (from 0; 0 for a scenario without [[case]]) of a scenario with each
// override set in that case's table before it is read, so that every check and message is
// the file's: a value out of range is an InputError naming the key. A key that a scenario
// cannot have, or an aero coefficient whose table the scenario does not give (its form must
// be known to change one of its numbers), is an InputError with an empty file, naming the
// key. Throws what read_scenario throws.
CaseConfig read_scenario_case(std::string_view text, const std::string& file,
                              std::size_t case_index, const std::vector<KeyOverride>& overrides);

// Reads INPUT: a TOML scenario if its name ends in .toml, else a card deck of the report.
// Throws InputError if the file cannot be read or parsed. The cases are not yet checked
// with validate_case(): command-line overrides come first.
std::vector<CaseConfig> load_input(const std::string& path);

}  // namespace kytoon::app
