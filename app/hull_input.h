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

// The drawing of the balloon of `p` for a result whose summary.json (`file`) is `summary`:
// the hull table of its "inputs"."hull" when that key is there (null: none); a result that
// does not record the key takes the [hull] table of its case's scenario ("case": "source"
// and "line") if that file still reads and gives the case one, and says so in the drawing's
// description; else the LRC drawing scaled to p. InputError naming `file` and inputs.hull
// for a bad table.
render::BalloonDrawing result_drawing(const nlohmann::json& summary,
                                      const models::BalloonParameters& p, const std::string& file);

}  // namespace kytoon::app
