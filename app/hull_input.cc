#include "app/hull_input.h"

#include <fmt/format.h>

#include <stdexcept>

#include "app/scenario_file.h"
#include "models/errors.h"

namespace kytoon::app {

nlohmann::json hull_json(const HullTable& hull) {
  if (hull.empty()) return nullptr;
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& [s, r] : hull.profile) profile.push_back({s, r});
  nlohmann::json j = {{"profile", profile}};
  if (hull.reference_station) j["reference_station"] = *hull.reference_station;
  return j;
}

render::BalloonDrawing case_drawing(const CaseConfig& c) {
  std::vector<render::HullStation> table;
  for (const auto& [s, r] : c.hull.profile) table.push_back({s, r});
  try {
    return render::balloon_drawing(c.params, table, c.hull.reference_station);
  } catch (const std::invalid_argument& e) {
    throw InputError(c.source, c.hull.line, c.hull.empty() ? "parameters" : "hull.profile",
                     e.what());
  }
}

render::BalloonDrawing result_drawing(const nlohmann::json& summary,
                                      const models::BalloonParameters& p, const std::string& file) {
  std::vector<render::HullStation> table;
  std::optional<double> reference_station;
  const nlohmann::json inputs =
      summary.is_object() ? summary.value("inputs", nlohmann::json()) : nlohmann::json();
  if (!(inputs.is_object() && inputs.contains("hull"))) {
    // Not recorded: the case's scenario, if it still gives the case a table.
    const nlohmann::json c = summary.is_object() ? summary.value("case", nlohmann::json()) : nlohmann::json();
    const std::string source = c.is_object() ? c.value("source", std::string()) : std::string();
    const int line = c.is_object() ? c.value("line", 0) : 0;
    if (source.size() > 5 && source.compare(source.size() - 5, 5, ".toml") == 0) {
      try {
        for (const CaseConfig& cc : load_input(source))
          if (cc.line == line && !cc.hull.empty()) {
            for (const auto& [s, r] : cc.hull.profile) table.push_back({s, r});
            reference_station = cc.hull.reference_station;
            render::BalloonDrawing d = render::balloon_drawing(p, table, reference_station);
            d.description += fmt::format(" (the [hull] of {})", source);
            return d;
          }
      } catch (const InputError&) {
        // The scenario no longer reads: no table.
      } catch (const std::invalid_argument&) {
        // A table that does not fit these parameters: none.
      }
      table.clear();
      reference_station.reset();
    }
  } else if (!inputs["hull"].is_null()) {
    const nlohmann::json& h = inputs["hull"];
    const auto bad = [&](const std::string& what) -> void {
      throw InputError(file, 0, "inputs.hull", what);
    };
    if (!h.is_object() || !h.contains("profile") || !h["profile"].is_array())
      bad("expected {\"profile\": [[s, r], ...]} (m)");
    for (const auto& pair : h["profile"]) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number())
        bad("expected each station of the profile as a pair of numbers [s, r] (m)");
      table.push_back({pair[0].get<double>(), pair[1].get<double>()});
    }
    if (h.contains("reference_station")) {
      if (!h["reference_station"].is_number()) bad("expected reference_station as a number (m)");
      reference_station = h["reference_station"].get<double>();
    }
  }
  try {
    return render::balloon_drawing(p, table, reference_station);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, table.empty() ? "inputs.parameters" : "inputs.hull", e.what());
  }
}

}  // namespace kytoon::app
