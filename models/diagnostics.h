// Diagnostic messages collected during a computation (the report's tape-11 messages and
// kytoon's own warnings). They never stop a run; they are written to summary.json.
#pragma once

#include <string>
#include <vector>

namespace kytoon {

struct Diagnostic {
  std::string code;     // stable identifier, e.g. "trim-not-converged", "cable-on-ground"
  std::string axis;     // "longitudinal", "lateral" or "" when it applies to both
  double speed = 0.0;   // wind speed V, m/s (0 when not tied to a speed)
  std::string message;  // the full sentence shown to the user
};

using Diagnostics = std::vector<Diagnostic>;

}  // namespace kytoon
