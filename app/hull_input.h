// The hull a result's pictures draw: the scenario's [hull] table (app/case_config.h) as a
// result's summary.json records it ("inputs": {"hull": ...}), and the drawing
// (render/balloon_outline.h) of a result's balloon from its summary.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "app/case_config.h"
#include "render/balloon_outline.h"

namespace kytoon::app {

// {"profile": [[s, r], ...], "reference_station": s} (m), or null for no table.
nlohmann::json hull_json(const HullTable& hull);

// The drawing of the case `c`: its hull table, else the LRC drawing scaled to its CBAR and S.
render::BalloonDrawing case_drawing(const CaseConfig& c);

// The drawing of the balloon of `p` with the hull table of `inputs` (a summary.json's
// "inputs") when it holds one. InputError naming `file` and inputs.hull for a bad table.
render::BalloonDrawing result_drawing(const nlohmann::json& inputs,
                                      const models::BalloonParameters& p, const std::string& file);

}  // namespace kytoon::app
