// `kytoon crosscheck INPUT --axis A --speed V ...` and `kytoon linearize INPUT --speed V`:
// the linear-versus-nonlinear cross-check (sim/crosscheck.h) of a scenario's balloon, and the
// linearization of the nonlinear model alone (sim/linearization.h). Composition only: the
// mode names come from a tracked linear sweep over the scenario's speeds and the checked ones.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/case_config.h"
#include "app/render_command.h"
#include "sim/crosscheck.h"

namespace kytoon::app {

struct CrosscheckRequest {
  std::string input;                    // scenario (.toml) or card deck
  // "longitudinal", "lateral" or "both" (of the input's axes); default: the input's axes
  // (a $LONGDTA deck longitudinal, a $LATDATA deck lateral, a scenario its `axes`).
  std::optional<std::string> axis;
  std::vector<double> speeds;           // --speed V [V ...]
  std::vector<double> speed_range;      // --speed-range VMIN VMAX DV (instead of --speed)
  std::string mode = "all";             // a tracked name (long-3, lat-1, ...), a root
                                        // "RE+IMi" (the mode nearest it), "least-stable"
                                        // (largest Re at each speed) or "all"
  std::string tether = "quasi-static";  // or "dynamic"
  std::string added_mass = "report";    // or "body"
  std::string aero_axes;                // "stability" | "wind" of the nonlinear model; empty:
                                        // the scenario's [simulation], else its [options]
  std::optional<std::string> out;       // default kytoon-results/<input stem>-crosscheck
  std::vector<std::string> sets;        // NAME=VALUE overrides of NAMELIST variables
  sim::CrosscheckSettings settings;     // nodes, amplitudes, tolerances, fit on or off
  bool render = false;                  // a movie per mode: response solid, prediction ghost
  MovieSettings movie;                  // its frames (render_command.h)
  bool force = false;                   // may replace a kytoon result of another kind in `out`
  // --case N|TITLE|all (app/case_selection.h); default: case 1, with a note when the input
  // has several. `all`: each case into `out`/case-N-<slug>/ and an index summary.json.
  std::optional<std::string> case_choice;
  // Threads for the linearizations and the modes' simulations, 0: the machine's cores. The
  // results do not depend on it (sim::crosscheck_points).
  int threads = 0;
};

// Bound of the command line (docs/outputs.md): the speeds of one run (the tether's segments:
// kMaxTetherSegments of app/simulate_command.h).
inline constexpr std::size_t kMaxCrosscheckSpeeds = 1000;
inline constexpr int kMaxCrosscheckThreads = 4096;  // --threads

// Writes crosscheck.json, crosscheck.csv and the chart crosscheck.png/.svg (roots against V;
// at one speed the complex plane of each axis) of every checked axis into the out folder, per
// mode and speed whose simulation ran the response and its fit (response-<mode>-V<speed>.csv
// and .png/.svg), with `render` a movie per mode in
// movie-<mode>-V<speed>/, (staged: nothing is left half-written) and prints a table with the
// report, consistent and linearized roots and the MAC (a match below sim::kWeakMac flagged).
// A --set of a variable the checked axes do not use is refused (app/parameter_use.h).
// Throws InputError (exit 2) or NumericalError (exit 1).
void run_crosscheck_command(const CrosscheckRequest& request, std::ostream& out,
                            bool show_progress);

// One case of `kytoon crosscheck` computed in memory (no files, no progress, no movie):
// the crosscheck.json document the command writes for it. `c` is a case as load_input reads
// it, before the request's --set; request.input names the input in messages, and
// request.out, force, render, movie and case_choice are not used. Throws InputError or
// NumericalError as the command does.
nlohmann::json crosscheck_case(const CrosscheckRequest& request, CaseConfig c);

// `kytoon linearize`: state matrix, eigenvalues and eigenvectors in report coordinates,
// matched to the linear module's modes of the run's axes (the input's, or --axis), into
// linearization.json, eigenvalues.csv and state_matrix.csv; a match below sim::kWeakMac is
// flagged. `request.speeds` holds one speed; the fit settings are not used.
void run_linearize_command(const CrosscheckRequest& request, std::ostream& out);

// One case of `kytoon linearize` computed in memory (no files): the linearization (state
// matrix, eigenvalues, eigenvectors; sim/linearization.h), the names of its states (the rows
// of state_matrix.csv) and the linearization.json document the command writes for it. `c` as
// for crosscheck_case; `request.speeds` holds one speed. Throws as the command does.
struct LinearizationRun {
  sim::Linearization linearization;
  std::vector<std::string> states;
  nlohmann::json document;
};
LinearizationRun linearization_case(const CrosscheckRequest& request, CaseConfig c);

}  // namespace kytoon::app
