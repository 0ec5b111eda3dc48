// Scenario files in TOML (schema: docs/scenario.md). A scenario gives a title, the axes,
// the wind speeds, any NAMELIST variable of the report by its name, options of the linear
// model, user-defined aerodynamic coefficients, and optionally several [[case]] variants
// of the top-level settings. An unknown key is an error that names the key, its line and
// the nearest valid key.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "app/case_config.h"

namespace kytoon::app {

// Parses a scenario; `file` names the source in messages. Throws InputError.
std::vector<CaseConfig> read_scenario(std::string_view text, const std::string& file);

// Reads INPUT: a TOML scenario if its name ends in .toml, else a card deck of the report.
// Throws InputError if the file cannot be read or parsed. The cases are not yet checked
// with validate_case(): command-line overrides come first.
std::vector<CaseConfig> load_input(const std::string& path);

}  // namespace kytoon::app
