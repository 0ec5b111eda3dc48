// What the scenario reader says about a TOML text read as "s.toml": "" if it reads, else the
// InputError's message (file, line, key and what was expected).
#pragma once

#include <string>

#include "app/scenario_file.h"
#include "models/errors.h"

namespace kytoon::testing {

inline std::string scenario_error(const std::string& text) {
  try {
    app::read_scenario(text, "s.toml");
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

}  // namespace kytoon::testing
