// `kytoon plot DIR` of a simulation result (and `kytoon simulate --plots`): the time
// histories of the run (render/time_history_plot.h) from its trajectory.csv and summary.json,
// written into the simulation folder itself (docs/simulation.md, "Time histories").
// Composition only.
//
// Inputs, per case folder (docs/simulation.md, "Outputs"):
//   trajectory.csv  t, x, y, z, roll_deg, pitch_deg, yaw_deg, p, q, r (rad/s), tension_top,
//                   tension_winch (other columns are not read)
//   summary.json    case.title and simulation.{wind_speed, tether, segments, disturbance,
//                   wind}: the figures' title and subtitle
// Outputs: time_history_attitude, time_history_position, time_history_rates,
// time_history_tension (.png and .svg) in each case folder. The simulation folder's marker
// lists them; a later `kytoon plot` replaces them, a later `kytoon simulate` into the folder
// replaces the whole result.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "app/plot_command.h"
#include "render/time_history_plot.h"

namespace kytoon::app {

// Whether `dir` is a `kytoon simulate` result (by its marker, or by its summary.json and
// trajectory.csv for results of versions before the marker) or a case folder of one.
bool is_simulation_folder(const std::filesystem::path& dir);

// Throws InputError(dir, 0, "DIR", ...) unless `dir` is a folder that holds a sweep result
// (roots.csv in longitudinal/ or lateral/, or in an axis folder of a case folder, or `dir`
// an axis folder itself) or a simulation result: the message names both kinds expected.
void check_plot_folder(const std::string& dir);

// The samples of a trajectory.csv for the plots: the rates in deg/s, altitude = -z. Throws
// InputError naming the file, line and column for a missing column or a cell that is not a
// finite number, and for times that decrease.
render::TimeHistory read_time_history(const std::filesystem::path& trajectory_csv);

// The figures' case title, run (the speed and the tether model) and conditions (the
// disturbance and the wind beyond the mean) from a simulation's summary.json; `file` names it
// in messages (InputError for a missing or mistyped key).
render::TimeHistoryOptions time_history_options(const nlohmann::json& summary,
                                                const std::filesystem::path& file);

// Writes the four figures of `h` into `plot_dir`; returns the line to print, naming
// `shown_dir` (the folder the figures will have once committed).
std::string write_time_history_files(const render::TimeHistory& h,
                                     const render::TimeHistoryOptions& o,
                                     const std::filesystem::path& plot_dir,
                                     const std::filesystem::path& shown_dir);

// `kytoon plot DIR [--case N|TITLE|all]` for a simulation result or one of its case folders:
// the figures of every case (or of the chosen ones; `case_choice` as app/case_selection.h's
// choose_cases), each into its case folder, all staged and moved into the result only when
// every one succeeded (the marker then lists them). With `request.out`, into that folder
// instead, a `kytoon plot` result, with the simulation's layout. Prints what it wrote to
// `out`. Throws InputError for the root-plot options (--symbols, --v-range, --re-range,
// --im-range), a folder that is not a simulation result, a --case with a case folder, a
// malformed table and what check_output_folder refuses.
void run_simulation_plot_command(const PlotRequest& request,
                                 const std::optional<std::string>& case_choice,
                                 std::ostream& out);

}  // namespace kytoon::app
