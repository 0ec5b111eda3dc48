// The kytoon command line. Exit codes: 0 success, 2 bad input, 1 numerical failure. No
// exception's own text reaches a user unexplained: bad input and numerical failures carry
// kytoon's messages; a file-system error names its path; anything else is reported as an
// internal error of the command that was running.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include "app/crosscheck_command.h"
#include "app/dynalist_command.h"
#include "app/gust_command.h"
#include "app/heap_tuning.h"
#include "app/modeplot_command.h"
#include "app/output_files.h"
#include "app/plot_command.h"
#include "app/process_end.h"
#include "app/render_command.h"
#include "app/simulate_command.h"
#include "app/simulation_plot.h"
#include "app/study_command.h"
#include "app/sweep_command.h"
#include "app/version.h"
#include "models/errors.h"
#include "render/lazy_library.h"

int main(int argc, char** argv) {
  kytoon::app::tune_heap();
  kytoon::app::install_staging_cleanup_handlers();
  CLI::App app{
      "kytoon: stability of a balloon tethered in a wind. The linear analysis of the 1973 NASA\n"
      "report (Bennett, Bland, Redd: programs STABTY/STBLTY2, VPLOT, RTLOCUS, CALBALM, CALBLM2)\n"
      "with Neumark's flying-cable tether, a nonlinear time-domain simulator, the check of the\n"
      "one against the other (linearize, crosscheck), and off-screen movies (render); and\n"
      "DYNALIST II (dynalist): complex component modes, synthesis, frequency and random\n"
      "response of damped non-symmetric systems such as rail vehicles, from its decks.\n"};
  app.set_version_flag("--version", std::string("kytoon ") + kytoon::app::kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 2 bad input (the message names file, line and key), 1 numerical\n"
      "failure (the message says what failed and at which speed). A command writes only into a\n"
      "new or empty folder or one holding its own earlier result of the same kind (marked by\n"
      ".kytoon-result); --force replaces kytoon's results of another kind, never other files.\n"
      "Documentation: docs/ (result folders: docs/outputs.md).");
  const char* force_help =
      "replace a kytoon result of another kind in the output folder (never files kytoon did\n"
      "not write)";
  const char* case_help =
      "N|TITLE|all: the case of an input with several ([[case]] tables, stacked\n"
      "deck cases): its number (1 ..), title (any letter case) or slug; all: each\n"
      "into DIR/case-N-<slug>/ with an index DIR/summary.json (default: case 1,\n"
      "and the run says so)";
  // A subcommand's options are added only when its name is among the arguments: it cannot
  // be chosen otherwise (CLI11 takes a subcommand by its exact name), so the options of the
  // others are never read, and adding those of all ten was a fifth of the time of a short
  // command such as `kytoon --version`. The top-level help lists the subcommands by name and
  // description only.
  const auto named = [&](const CLI::App* sub) {
    return std::any_of(argv + 1, argv + argc,
                       [&](const char* arg) { return sub->get_name() == arg; });
  };

  kytoon::app::SweepRequest sweep;
  std::string axis;
  auto* cmd = app.add_subcommand(
      "sweep",
      "Longitudinal and/or lateral stability over a range of wind speeds: trim, tether,\n"
      "all 2n characteristic roots, modal ratios, uncoupled roots, critical speeds.");
  if (named(cmd)) {
    cmd->add_option("INPUT", sweep.input,
                    "scenario file (.toml, see docs/scenario.md) or a card deck of the report\n"
                    "(identification card + $LONGDTA/$LATDATA NAMELIST, any other extension)")
        ->required();
    cmd->add_option("--axis", axis,
                    "longitudinal, lateral or both, of the axes the input has data for (default:\n"
                    "the input's: a $LONGDTA deck is longitudinal, a $LATDATA deck lateral, a\n"
                    "scenario its axes)")
        ->check(CLI::IsMember({"longitudinal", "lateral", "both"}));
    cmd->add_option("--out", sweep.out,
                    "result folder (default kytoon-results/<input name>); replaced only if it\n"
                    "is new, empty or an earlier kytoon sweep result");
    cmd->add_flag("--force", sweep.force, force_help);
    cmd->add_option("--set", sweep.sets,
                    "NAME=VALUE: override a NAMELIST variable of the report for every case,\n"
                    "e.g. --set CLC=100. --set SHR=.36 (repeatable); a variable of an axis the\n"
                    "sweep does not run (XXOI on a longitudinal sweep) is refused")
        ->allow_extra_args(false);
    cmd->add_flag("--classic", sweep.classic,
                  "also write the report's tape-style listings (tape11.txt, tape8.txt,\n"
                  "tape30.txt ... tape33.txt) in each axis folder");
    cmd->add_flag("--plots", sweep.plots,
                  "also write the root plots of `kytoon plot` (speed_plot, root_locus) in each\n"
                  "axis folder");
    cmd->add_option("--model", sweep.model,
                    "report (the 1973 equations with Neumark's cable, default) or linearized (the\n"
                    "nonlinear model linearized about its static equilibrium at each speed, as\n"
                    "kytoon linearize does; its modes tracked alike; without the 1973 model's\n"
                    "own aero.csv, springs.csv, uncoupled.csv and --classic listings)")
        ->check(CLI::IsMember({"report", "linearized"}));
    cmd->add_option("--tether", sweep.tether,
                    "with --model linearized: quasi-static (default) or dynamic (node masses, EA,\n"
                    "drag on the moving cable; its lowest tether modes are tracked too)")
        ->check(CLI::IsMember({"quasi-static", "dynamic"}));
    cmd->add_option("--nodes", sweep.nodes,
                    "with --model linearized: tether segments N, 2 .. 200 (default 40)");
    cmd->add_option("--added-mass", sweep.added_mass,
                    "with --model linearized: report (eqs. 4-5, default) or body (body-axis\n"
                    "tensor with Kirchhoff coupling)")
        ->check(CLI::IsMember({"report", "body"}));
    cmd->add_option("--aero-axes", sweep.aero_axes,
                    "with --model linearized: axes of the nonlinear model's force coefficients,\n"
                    "stability or wind (default: aero_axes of the scenario's [simulation], else of\n"
                    "its [options])")
        ->check(CLI::IsMember({"stability", "wind"}));
    cmd->footer(
        "Writes, per case and axis: roots.csv, modes.csv, critical.csv, events.csv, margins.csv,\n"
        "mode_table.csv, tether.csv, aero.csv, springs.csv, uncoupled.csv, summary.json (columns\n"
        "and units: docs/outputs.md). Modes are tracked across the sweep (names long-1, long-1c,\n"
        "lat-2 ...) and named after their shapes (swing, pitch, sway, ...; docs/modes.md).\n"
        "Several cases: DIR/case-N-<slug>/ each (slug: the case's title) and an index\n"
        "DIR/summary.json.");
  }

  kytoon::app::PlotRequest plot;
  std::vector<double> v_range, re_range, im_range;
  std::optional<std::string> plot_case;
  auto* plot_cmd = app.add_subcommand(
      "plot",
      "The report's root plots of a sweep result (programs VPLOT and RTLOCUS): speed_plot\n"
      "(frequency Im above, growth rate Re below, against wind speed) and root_locus (Im\n"
      "against Re, with a zoom panel on the least-stable roots when they are small on the\n"
      "main one), as PNG and SVG, in each axis folder. Of a simulation result: the time\n"
      "histories of attitude, c.m. position, body rates and tether tension\n"
      "(time_history_attitude, _position, _rates, _tension, PNG and SVG), written into the\n"
      "simulation folder (each case folder).");
  if (named(plot_cmd)) {
    plot_cmd->add_option("DIR", plot.dir,
                         "result folder of kytoon sweep (or one axis or case folder of it), or of\n"
                         "kytoon simulate (or one case folder of it)")
        ->required();
    plot_cmd->add_option("--case", plot_case,
                         "N|TITLE|all: with a simulation result of several cases, the case(s) to\n"
                         "plot (default: all)");
    plot_cmd->add_flag("--symbols", plot.symbol_cycling,
                       "the report's symbol cycling: NASA symbols (circle, square, diamond, ...) at\n"
                       "every tenth speed, plus signs elsewhere (default: dots at round speeds)");
    plot_cmd->add_option("--v-range", v_range, "LO HI: wind-speed axis, m/s (default: the sweep)")
        ->expected(2)->allow_extra_args(false);
    plot_cmd->add_option("--re-range", re_range,
                         "LO HI: Re(lambda) axis, 1/s (default: the bulk of the data, as --im-range)")
        ->expected(2)->allow_extra_args(false);
    plot_cmd->add_option("--im-range", im_range,
                         "LO HI: frequency axis, rad/s (default: the bulk of the data; the\n"
                         "points beyond are counted off scale on the plot)")
        ->expected(2)->allow_extra_args(false);
    plot_cmd->add_option("--out", plot.out,
                         "plot folder (default <sweep folder>-plots, beside the sweep: its next\n"
                         "run replaces the sweep folder whole); the sweep's layout is kept\n"
                         "(longitudinal/, case-N-<slug>/lateral/, ...) and earlier plots there are\n"
                         "kept. A simulation's time histories go into the simulation folder\n"
                         "unless --out names another");
    plot_cmd->add_flag("--force", plot.force, force_help);
  }

  kytoon::app::ModeplotRequest modeplot;
  auto* modeplot_cmd = app.add_subcommand(
      "modeplot",
      "Mode-shape plots as the report's CALBALM (longitudinal, side view) and CALBLM2 (lateral,\n"
      "view from below): the balloon outline displaced by one mode at a sequence of times,\n"
      "with the c.m. track, as PNG and SVG (plus a frame table and a JSON summary).");
  if (named(modeplot_cmd)) {
    modeplot_cmd->add_option("CARDS", modeplot.cards,
                             "a card deck in the CALBALM / CALBLM2 input format (4 cards per case;\n"
                             "scenarios/calbalm-sample.cards and calblm2-sample.cards are the\n"
                             "report's samples)");
    modeplot_cmd->add_option("--case", modeplot.case_dir,
                             "instead of CARDS: a result folder of kytoon sweep");
    modeplot_cmd->add_option("--mode", modeplot.mode,
                             "with --case: the mode, a physical name (swing, pitch, sway, ...) or a\n"
                             "tracked one (long-1, lat-2)");
    modeplot_cmd->add_option("--speed", modeplot.speed,
                             "with --case: the wind speed, m/s: a row of the sweep, or between two "
                             "rows of the mode (solved at that speed)");
    modeplot_cmd->add_option("--axis", modeplot.axis,
                             "longitudinal or lateral (default: from the mode name, or from a\n"
                             "deck's file name calbalm / calblm2)")
        ->check(CLI::IsMember({"longitudinal", "lateral"}));
    modeplot_cmd->add_option("--out", modeplot.out,
                             "output folder (existing or ending in /) or file stem in its folder\n"
                             "(default: kytoon-results/<deck name>/, or <sweep folder>-modeplots/\n"
                             "beside the sweep with --case); the folder must be new, empty or hold\n"
                             "earlier mode plots, which are kept");
    modeplot_cmd->add_flag("--force", modeplot.force, force_help);
    modeplot_cmd->add_option("--amplitude", modeplot.amplitude_deg,
                             "initial amplitude of theta or psi, deg (overrides AMPL)");
    modeplot_cmd->add_option("--time-scale", modeplot.time_scale,
                             "TIME: frames are 0.0625*TIME s apart (overrides card 3)");
    modeplot_cmd->add_option("--frames", modeplot.frames, "number of time increments (NFRM)");
    modeplot_cmd->add_option("--card-phi", modeplot.card_phi_unit,
                             "unit of phi/psi on a CALBLM2 card: deg/deg (as CALBLM2 reads it,\n"
                             "default) or rad/deg (the number tape 8 prints)")
        ->check(CLI::IsMember({"deg/deg", "rad/deg"}));
  }

  kytoon::app::SimulateRequest simulate;
  std::vector<double> offset;
  bool no_hull_contact = false;
  auto& sc = simulate.config;
  // CLI11 reads "-2" as a large unsigned number: a seed's sign is refused outright.
  const auto unsigned_seed = [](const std::string& v) {
    return v.find('-') == std::string::npos ? std::string()
                                            : "expected a whole number, 0 or more, got " + v;
  };
  const auto aero_axes_help =
      "axes of the aerodynamic force coefficients: stability (the report's: drag along the\n"
      "projection of the relative wind on the plane of symmetry, side force along y_body) or\n"
      "wind (drag along the whole relative wind, side force normal to it: wind-axis tunnel\n"
      "data). Default: aero_axes of the scenario's [simulation], else of its [options]";
  std::string sim_aero_axes;
  auto* sim_cmd = app.add_subcommand(
      "simulate",
      "Time-domain run of the nonlinear model: 6-DOF balloon on a lumped-mass tether (quasi-\n"
      "static or dynamic), ground contact, CVODE integration, from the static equilibrium at\n"
      "the wind speed with an optional disturbance. Writes trajectory.csv, tether.csv,\n"
      "summary.json (with the response: peak and RMS about the mean, final state), and with\n"
      "--plots the time histories of `kytoon plot`.");
  if (named(sim_cmd)) {
    sim_cmd->add_option("INPUT", simulate.input, "scenario (.toml) or card deck: the balloon")
        ->required();
    sim_cmd->add_option("--speed", sc.wind_speed,
                        "wind speed V, m/s (or speed in the scenario's [simulation] table)");
    sim_cmd->add_option("--duration", sc.duration, "simulated time, s (or duration in [simulation])");
    sim_cmd->add_option("--tether", simulate.tether,
                        "quasi-static (massless nodes in equilibrium at every instant, default) or\n"
                        "dynamic (node masses, EA, axial damping, drag on the moving cable)")
        ->check(CLI::IsMember({"quasi-static", "dynamic"}));
    sim_cmd->add_option("--nodes", sc.segments, "number of tether segments N, 2 .. 200 (default 20)");
    sim_cmd->add_option("--added-mass", simulate.added_mass,
                        "report (stability-axis apparent masses of eqs. 4-5, default) or body (the\n"
                        "body-axis added-mass tensor with its Kirchhoff coupling)")
        ->check(CLI::IsMember({"report", "body"}));
    sim_cmd->add_option("--out", simulate.out,
                        "result folder (default kytoon-results/<input name>-simulation); replaced\n"
                        "only if it is new, empty or an earlier kytoon simulate result");
    sim_cmd->add_flag("--force", simulate.force, force_help);
    sim_cmd->add_flag("--plots", simulate.plots,
                      "also write the time histories of `kytoon plot` (time_history_attitude,\n"
                      "_position, _rates, _tension; PNG and SVG) in each case folder");
    sim_cmd->add_option("--pitch", sc.disturbance.pitch_deg, "initial pitch offset, deg");
    sim_cmd->add_option("--yaw", sc.disturbance.yaw_deg, "initial yaw offset, deg");
    sim_cmd->add_option("--roll", sc.disturbance.roll_deg, "initial roll offset, deg");
    sim_cmd->add_option("--offset", offset, "DX DY DZ: initial c.m. displacement, earth axes, m")
        ->expected(3)->allow_extra_args(false);
    sim_cmd->add_option("--gust", sc.disturbance.gust, "step of the wind speed at t = 0, m/s");
    auto& wind = simulate.wind;
    sim_cmd->add_option("--turbulence", wind.turbulence,
                        "light|moderate|severe: turbulence of that severity (MIL-HDBK-1797 for\n"
                        "dryden and von-karman, IEC 61400-1 classes C, B, A for kaimal),\n"
                        "synthesised once for the run at every wind station")
        ->check(CLI::IsMember({"light", "moderate", "severe"}));
    sim_cmd->add_option("--intensity", wind.intensity,
                        "SIGMA_U: turbulence of this longitudinal intensity, m/s (instead of\n"
                        "--turbulence; sigma_v, sigma_w in the spectrum's ratios)");
    sim_cmd->add_option("--spectrum", wind.spectrum,
                        "dryden|von-karman|kaimal: the turbulence's spectra (default von-karman)")
        ->check(CLI::IsMember({"dryden", "von-karman", "kaimal"}));
    sim_cmd->add_option("--seed", wind.seed,
                        "seed of the turbulence, 0 or more (default 1): the same seed, the same\n"
                        "run")
        ->check(unsigned_seed);
    sim_cmd->add_option("--profile", wind.profile,
                        "uniform|power-law|log-law: the mean wind's height profile, the speed V\n"
                        "at --reference-height (default uniform, the report's)")
        ->check(CLI::IsMember({"uniform", "power-law", "log-law"}));
    sim_cmd->add_option("--profile-exponent", wind.profile_exponent,
                        "alpha of the power law, 0 .. 1 (default 1/7)");
    sim_cmd->add_option("--roughness", wind.roughness,
                        "roughness length z0 of the log law, m (default 0.03)");
    sim_cmd->add_option("--reference-height", wind.reference_height,
                        "height of the speed V in a profile, m (default 10)");
    sim_cmd->add_option("--gust-shape", wind.gust_shape,
                        "step|1-cosine|sine: a discrete gust of components --gust-u, --gust-v,\n"
                        "--gust-w, advected with the mean wind (frozen) unless --gust-uniform")
        ->check(CLI::IsMember({"step", "1-cosine", "sine"}));
    sim_cmd->add_option("--gust-u", wind.gust_u, "the gust's component along the wind, m/s");
    sim_cmd->add_option("--gust-v", wind.gust_v,
                        "the gust's lateral component (to starboard of the balloon), m/s");
    sim_cmd->add_option("--gust-w", wind.gust_w, "the gust's vertical component (down), m/s");
    sim_cmd->add_option("--gust-start", wind.gust_start,
                        "when the gust reaches the balloon, s (default 0)");
    sim_cmd->add_option("--gust-duration", wind.gust_duration,
                        "length of the 1-cosine gust, s (default 2)");
    sim_cmd->add_option("--gust-frequency", wind.gust_frequency,
                        "frequency of the sine gust, Hz (default 0.1)");
    sim_cmd->add_flag("--gust-uniform", wind.gust_uniform,
                      "the gust acts everywhere at once instead of travelling with the wind");
    sim_cmd->add_option("--output-interval", sc.output_interval,
                        "seconds between trajectory samples (default 0.05)");
    sim_cmd->add_option("--tether-interval", simulate.tether_output_interval,
                        "seconds between tether.csv samples (default 1)");
    sim_cmd->add_option("--rtol", sc.relative_tolerance, "CVODE relative tolerance (default 1e-6)");
    sim_cmd->add_option("--atol", sc.absolute_tolerance, "CVODE absolute tolerance (default 1e-8)");
    sim_cmd->add_option("--ea", sc.axial_stiffness, "tether EA, N (dynamic; default 1.5e5)");
    sim_cmd->add_option("--axial-damping", sc.axial_damping,
                        "tether axial damping, N s (dynamic; default 150)");
    sim_cmd->add_flag("--no-hull-contact", no_hull_contact, "the hull does not touch the ground");
    sim_cmd->add_flag("--munk-moment", sc.dynamics.munk_moment,
                      "add the Munk moment u x (M_a u) (body added mass; off: the measured\n"
                      "C_m,alpha contains it)");
    sim_cmd->add_flag("--rates-at-reference-point", sc.dynamics.rates_at_reference_point,
                      "take alphadot and betadot at the reference point, not at the c.m. as the\n"
                      "report's equations do");
    sim_cmd->add_option("--aero-axes", sim_aero_axes, aero_axes_help)
        ->check(CLI::IsMember({"stability", "wind"}));
    sim_cmd->add_option("--jacobian", simulate.jacobian,
                        "automatic (automatic differentiation, default) or difference-quotient\n"
                        "(grouped by the tether's sparsity): the integrator's Newton matrix")
        ->check(CLI::IsMember({"automatic", "difference-quotient"}));
    sim_cmd->add_option("--set", simulate.sets,
                        "NAME=VALUE: override a NAMELIST variable that the nonlinear model reads\n"
                        "(not DELCDA, DELCLA, DELCMA, CLU, RATIOKY, VMIN, DELV, NVEL)")
        ->allow_extra_args(false);
    sim_cmd->add_option("--case", simulate.case_choice, case_help);
  }

  // Options shared by crosscheck and linearize.
  kytoon::app::CrosscheckRequest check;
  const auto model_options = [&](CLI::App* c) {
    c->add_option("INPUT", check.input, "scenario (.toml) or card deck: the balloon")->required();
    c->add_option("--tether", check.tether,
                  "quasi-static (the report-consistent tether, default) or dynamic")
        ->check(CLI::IsMember({"quasi-static", "dynamic"}));
    c->add_option("--nodes", check.settings.segments,
                  "number of tether segments N, 2 .. 200 (default 40)");
    c->add_flag("--force", check.force, force_help);
    c->add_option("--added-mass", check.added_mass,
                  "report (eqs. 4-5, default) or body (body-axis tensor with Kirchhoff coupling)")
        ->check(CLI::IsMember({"report", "body"}));
    c->add_option("--aero-axes", check.aero_axes, aero_axes_help)
        ->check(CLI::IsMember({"stability", "wind"}));
    c->add_option("--set", check.sets,
                  "NAME=VALUE: override a NAMELIST variable; one that the run does not use (a\n"
                  "$LATDATA variable on a longitudinal run, docs/parameters.md) is refused")
        ->allow_extra_args(false);
    c->add_option("--case", check.case_choice, case_help);
  };
  bool no_fit = false;
  auto* check_cmd = app.add_subcommand(
      "crosscheck",
      "The linear analysis against the nonlinear model, per mode: the linear module's root\n"
      "(report), the nonlinear model's eigenvalue at its equilibrium (linearized), and the growth\n"
      "rate and frequency fitted to its response to a perturbation along the eigenvector\n"
      "(fitted). Writes crosscheck.json, crosscheck.csv, the chart crosscheck.png/.svg (roots\n"
      "against V; at one speed, the complex plane) and per mode and speed the response and its\n"
      "fit, response-<mode>-V<speed>.csv and .png/.svg (docs/validation.md, docs/outputs.md).\n"
      "The table shows report, consistent (what Level 1 compares with), linearized and the MAC;\n"
      "a MAC below 0.9 is flagged as a weak match.");
  if (named(check_cmd)) {
    model_options(check_cmd);
    check_cmd->add_option("--axis", check.axis,
                          "longitudinal, lateral or both, of the axes the input has data for\n"
                          "(default: the input's: a $LONGDTA deck longitudinal, a $LATDATA deck\n"
                          "lateral, a scenario its axes; both are checked into one table)")
        ->check(CLI::IsMember({"longitudinal", "lateral", "both"}));
    check_cmd->add_option("--speed", check.speeds, "wind speed(s) V, m/s")->expected(1, 1000);
    check_cmd->add_option("--speed-range", check.speed_range, "VMIN VMAX DV: a sweep of speeds, m/s")
        ->expected(3);
    check_cmd->add_option("--mode", check.mode,
                          "a physical name (swing, heave, pitch, sway, roll, yaw, pitch-aperiodic,\n"
                          "...: the mode so named at each speed, docs/modes.md), a tracked name\n"
                          "(long-1, lat-3, ... as in a sweep's modes.csv), a root RE+IMi (the mode\n"
                          "nearest it, e.g. 0.1+1.4i), least-stable (the largest Re at each speed)\n"
                          "or all (default)");
    check_cmd->add_option("--amplitude", check.settings.amplitude_deg,
                          "perturbation of the mode's normalising coordinate (theta or psi), deg\n"
                          "(default 0.5)");
    check_cmd->add_option("--max-amplitude", check.settings.max_amplitude_deg,
                          "the fit window ends where a growing response passes this, deg (default 2)");
    check_cmd->add_option("--out", check.out,
                          "result folder (default kytoon-results/<input name>-crosscheck)");
    check_cmd->add_flag("--no-fit", no_fit, "linearization only: no simulation, no fit");
    check_cmd->add_flag("--render", check.render,
                        "a movie per mode (movie-<mode>-V<speed>/): the nonlinear response solid,\n"
                        "the linear prediction as a translucent ghost; see kytoon render");
    check_cmd->add_option("--camera", check.movie.camera, "camera of the movie (default side)");
    check_cmd->add_option("--width", check.movie.width, "movie frame width, px (default 1280)");
    check_cmd->add_option("--height", check.movie.height, "movie frame height, px (default 720)");
    check_cmd->add_flag("--mp4", check.movie.mp4, "also encode each movie as movie.mp4");
    check_cmd->add_option("--threads", check.threads,
                          "parallel linearizations and mode simulations (default 0: the machine's\n"
                          "cores); the results are the same for any number");
  }
  auto* lin_cmd = app.add_subcommand(
      "linearize",
      "The nonlinear model's state matrix at its static equilibrium (automatic differentiation of\n"
      "the integrator's right-hand side), its eigenvalues and eigenvectors in the report's\n"
      "coordinates (x, z, theta; y, phi, psi), matched to the linear module's modes of the\n"
      "input's axes (a MAC below 0.9 flagged as a weak match). Writes linearization.json,\n"
      "eigenvalues.csv, state_matrix.csv.");
  if (named(lin_cmd)) {
    model_options(lin_cmd);
    lin_cmd->add_option("--speed", check.speeds, "wind speed V, m/s")->required()->expected(1);
    lin_cmd->add_option("--axis", check.axis,
                        "the linear module's axes the eigenvalues are matched to: longitudinal,\n"
                        "lateral or both, of the input's (default: the input's axes; the\n"
                        "eigenvalues of both axes are written)")
        ->check(CLI::IsMember({"longitudinal", "lateral", "both"}));
    lin_cmd->add_option("--out", check.out,
                        "result folder (default kytoon-results/<input name>-linearization)");
  }

  kytoon::app::RenderRequest render;
  std::optional<std::string> render_case;
  bool no_inset = false;
  bool no_trace = false;
  auto* render_cmd = app.add_subcommand(
      "render",
      "Movies of the motion, off screen (OSMesa): a linear mode of a sweep result (--sweep DIR\n"
      "[--case N|TITLE|all] --mode NAME --speed V, or --case DIR of one case folder) or a\n"
      "nonlinear trajectory of `kytoon simulate` (--trajectory DIR [--case N|TITLE|all]).\n"
      "Writes frame_00000.png ..., manifest.json and, with --mp4, movie.mp4 (docs/render.md).");
  if (named(render_cmd)) {
    render_cmd->add_option("--sweep", render.sweep_dir,
                           "a `kytoon sweep` result folder: one case, or several in\n"
                           "case-N-<slug>/ folders (choose with --case)");
    render_cmd->add_option("--case", render_case,
                           "with --sweep or --trajectory: the case of a result with several,\n"
                           "N|TITLE|all (number, title or slug; default 1; all: a movie per\n"
                           "case in DIR/case-N-<slug>/); alone: a case folder of a sweep\n"
                           "result (DIR)");
    render_cmd->add_option("--mode", render.mode,
                           "mode of its modes.csv: a physical name (swing, sway, ...), a tracked\n"
                           "name (long-1, lat-2, ...) or least-stable");
    render_cmd->add_option("--speed", render.speed,
                           "wind speed of the mode, m/s: a row of the sweep, or between two rows "
                           "of the mode (solved at that speed)");
    render_cmd->add_option("--trajectory", render.trajectory, "a `kytoon simulate` result folder");
    render_cmd->add_option("--width", render.movie.width, "frame width, px (default 1280)");
    render_cmd->add_option("--height", render.movie.height, "frame height, px (default 720)");
    render_cmd->add_option("--fps", render.movie.fps, "frames per second (default 30)");
    render_cmd->add_option("--frames", render.frames, "number of frames, 1 .. 100000");
    render_cmd->add_option("--duration", render.duration, "seconds of motion (instead of --frames)");
    render_cmd->add_option("--periods", render.periods,
                           "periods of an oscillatory mode (default 2; instead of --frames)");
    render_cmd->add_option("--camera", render.movie.camera,
                           "side (default), front, plan, chase or orbit; side and plan show the\n"
                           "nose to the right as the report's mode plots (docs/render.md)");
    render_cmd->add_option("--framing", render.movie.framing,
                           "balloon (default: the camera frames the balloon's own motion, an\n"
                           "inset shows the whole system) or system (tether and winch in view)");
    render_cmd->add_flag("--no-inset", no_inset, "no inset of the whole system in a close-up");
    render_cmd->add_option("--orbit-speed", render.movie.orbit_deg_per_s,
                           "turn rate of the orbit camera, deg/s (default 10: 36 s a turn,\n"
                           "whatever the movie's length; negative turns the other way)");
    render_cmd->add_option("--amplitude", render.amplitude_deg,
                           "theta or psi of the mode at t = 0, deg (default 5, less if it grows)");
    render_cmd->add_flag("--steady", render.steady,
                         "remove the mode's growth or decay so that its shape stays visible");
    render_cmd->add_option("--antialias", render.movie.antialias, "supersampling 1..4 (default 2)");
    render_cmd->add_flag("--axes", render.movie.axes, "draw the body axes at the c.m.");
    render_cmd->add_flag("--no-trace", no_trace, "no track of the c.m.");
    render_cmd->add_flag("--mp4", render.movie.mp4, "also encode movie.mp4 with ffmpeg (libx264)");
    render_cmd->add_option("--out", render.out,
                           "result folder (default kytoon-results/render-<mode>-V<speed> or\n"
                           "render-<trajectory folder>); replaced only if it is new, empty or an\n"
                           "earlier kytoon render result");
    render_cmd->add_flag("--force", render.force, force_help);
  }

  kytoon::app::DynalistRequest dynalist;
  auto* dyn_cmd = app.add_subcommand(
      "dynalist",
      "Run a DYNALIST II deck: component modes (Segment 1), truncation (2), complex-mode\n"
      "synthesis (3), frequency, random and sinusoidal response (4), case after case.");
  if (named(dyn_cmd)) {
    dyn_cmd->add_option("DECK", dynalist.deck,
                        "DYNALIST II deck: title card, then $START / $COMPO $EDITT $SYN $SHAKE\n"
                        "NAMELIST pairs up to $START NTYPE=5 (docs/dynalist.md)")
        ->required();
    dyn_cmd->add_option("--out", dynalist.out,
                        "result folder (default kytoon-results/<deck name>); replaced only if it\n"
                        "is new, empty or an earlier kytoon dynalist result");
    dyn_cmd->add_flag("--force", dynalist.force, force_help);
    dyn_cmd->add_option("--component-data", dynalist.component_data,
                        "start from the component data file of an earlier run\n"
                        "(<result folder>/component-data.json), as the 1973 program's TAPE 10");
    dyn_cmd->add_option("--modal-data", dynalist.modal_data,
                        "the modal data file that Segment 4 reads with IRESP = 2\n"
                        "(<result folder>/modal-data.json of an earlier run), as TAPE 12");
    dyn_cmd->footer(
        "Writes component-<COMNAM>/roots.csv, modes.csv; system/roots.csv, modes.csv;\n"
        "response/frf.csv, mean_square.csv and plots (one folder per Segment-4 call);\n"
        "component-data.json, modal-data.json, summary.json; several cases go to case-N/\n"
        "(columns and units: docs/outputs.md). Units are the deck's.");
  }

  kytoon::app::GustRequest gust;
  std::string gust_turbulence;
  double gust_intensity = 0;
  auto* gust_cmd = app.add_subcommand(
      "gust",
      "Response to gusts and turbulence at each wind speed: frequency response from the wind\n"
      "(u along it, v lateral, w down) to the balloon's motion, the confluence point and the\n"
      "tether's tensions; response spectra, RMS and expected peaks in Dryden, von Karman or\n"
      "Kaimal turbulence; optionally nonlinear turbulence runs beside the linear prediction.");
  if (named(gust_cmd)) {
    gust_cmd->add_option("INPUT", gust.input, "scenario (.toml) or card deck: the balloon")->required();
    gust_cmd->add_option("--speed", gust.speeds, "V [V ...]: mean wind speeds, m/s")
        ->expected(1, 1000);
    gust_cmd->add_option("--speed-range", gust.speed_range, "VMIN VMAX DV: speeds, m/s (instead of --speed)")
        ->expected(3);
    gust_cmd->add_option("--model", gust.model,
                         "report (the 1973 equations with Neumark's cable, default) or linearized\n"
                         "(the nonlinear model linearized about its equilibrium, every tether node\n"
                         "seeing the wind at its own position)");
    gust_cmd->add_option("--input-model", gust.input_model,
                         "frozen (default: the gust is a pattern carried by the mean wind, each\n"
                         "point seeing it delayed by its downwind distance / V, the 1973 model's\n"
                         "cable the balloon's gust) or uniform (a gust acting everywhere at once,\n"
                         "which also accelerates the air: apparent-mass and displaced-air forces)");
    gust_cmd->add_option("--spectrum", gust.spectrum,
                         "dryden, von-karman (default) or kaimal (docs/gusts.md)");
    gust_cmd->add_option("--turbulence", gust_turbulence,
                         "light (default), moderate or severe: MIL-HDBK-1797 low-altitude\n"
                         "intensities and scales (Dryden, von Karman), IEC 61400-1 classes C, B, A\n"
                         "(Kaimal)");
    gust_cmd->add_option("--intensity", gust_intensity,
                         "SIGMA_U: the longitudinal intensity, m/s, at every height (instead of\n"
                         "--turbulence; v and w in the spectrum's ratios)");
    gust_cmd->add_option("--hz", gust.hz, "LO HI N: N frequencies, log-spaced, Hz (default 0.001 10 400)")
        ->expected(3);
    gust_cmd->add_option("--duration", gust.duration,
                         "T: the exposure of the expected peak and each nonlinear record, s\n"
                         "(default 600)");
    gust_cmd->add_option("--monte-carlo", gust.monte_carlo,
                         "N: with --model linearized, also N nonlinear turbulence runs of that model\n"
                         "per speed (seeds SEED .. SEED+N-1, in parallel), their Welch spectra, RMS\n"
                         "and peaks with 95 % intervals beside its linear prediction");
    gust_cmd->add_option("--seed", gust.seed, "SEED of the first run, 0 or more (default 1)")
        ->check(unsigned_seed);
    gust_cmd->add_option("--warmup", gust.warmup, "s simulated before each record (default 60)");
    gust_cmd->add_option("--output-interval", gust.output_interval,
                         "s between the records' samples (default 0.05)");
    gust_cmd->add_option("--threads", gust.threads, "parallel runs (default: the machine's cores)");
    gust_cmd->add_option("--plots", gust.plots,
                         "none, summary (the statistics against speed) or all (also each speed's\n"
                         "frequency-response and spectrum plots); default all for up to 5 speeds,\n"
                         "else summary");
    gust_cmd->add_option("--tether", gust.tether,
                         "nonlinear model: quasi-static (default) or dynamic");
    gust_cmd->add_option("--nodes", gust.nodes, "nonlinear model: tether segments, 2 .. 200 (default 40)");
    gust_cmd->add_option("--added-mass", gust.added_mass, "nonlinear model: report (default) or body");
    gust_cmd->add_option("--aero-axes", gust.aero_axes,
                         "nonlinear model: stability or wind (default: the scenario's)");
    gust_cmd->add_option("--profile", gust.profile,
                         "mean wind with height (--model linearized): uniform (default),\n"
                         "power-law or log-law; V is the speed at --reference-height");
    gust_cmd->add_option("--profile-exponent", gust.profile_exponent, "power law's exponent (default 1/7)");
    gust_cmd->add_option("--roughness", gust.roughness, "log law's roughness length z0, m (default 0.03)");
    gust_cmd->add_option("--reference-height", gust.reference_height,
                         "height of V in a profile, m (default 10)");
    gust_cmd->add_option("--out", gust.out,
                         "result folder (default kytoon-results/<input name>-gust); replaced only if\n"
                         "it is new, empty or an earlier kytoon gust result");
    gust_cmd->add_flag("--force", gust.force, force_help);
    gust_cmd->add_option("--set", gust.sets, "NAME=VALUE: override a NAMELIST variable (repeatable)")
        ->allow_extra_args(false);
    gust_cmd->add_option("--case", gust.case_choice, case_help);
    gust_cmd->footer(
        "Writes frf.csv (V,input,output,hz,amplitude,phase_deg), psd.csv, statistics.csv (V,\n"
        "output, mean, rms, expected peak, peak factor; nonlinear columns with --monte-carlo),\n"
        "summary.json, plots frf-V<speed>, psd-V<speed> and statistics (PNG, SVG; --plots), and with\n"
        "--monte-carlo record-V<speed>.csv, the first run's time history (docs/gusts.md,\n"
        "docs/outputs.md).");
  }

  kytoon::app::StudyRequest study;
  bool study_no_plot = false;
  auto* study_cmd = app.add_subcommand(
      "study",
      "A parameter study: a base scenario or card deck and the parameters to vary (lists,\n"
      "ranges, grids, seeded random draws), each case's critical speeds and least-stable roots,\n"
      "cross-check at given speeds, or simulation statistics; serially, on threads, or on MPI\n"
      "ranks (mpirun -n N kytoon study STUDY.toml), with the same rows whatever runs it.");
  if (named(study_cmd)) {
    study_cmd->add_option("STUDY", study.file, "study file (.toml; docs/studies.md)")->required();
    study_cmd->add_option("--out", study.out,
                          "result folder (default kytoon-results/<study name>); new, empty or an\n"
                          "earlier kytoon study result");
    study_cmd->add_flag("--resume", study.resume,
                        "continue the study in the result folder: its finished cases are kept\n"
                        "and not run again");
    study_cmd->add_flag("--force", study.force,
                        "start again over an unfinished study, or replace a kytoon result of\n"
                        "another kind (never files kytoon did not write)");
    study_cmd->add_option("--threads", study.threads,
                          "cases at a time in each process (default: the machine's cores; one\n"
                          "per rank under MPI)");
    study_cmd->add_flag("--no-plot", study_no_plot, "no study.png / study.svg");
    study_cmd->footer(
        "Writes journal.csv as cases finish (each row at once: a stopped or killed study keeps\n"
        "them; --resume continues), then study.csv (case, parameters, status, error, results; in\n"
        "case order), study.json (the study, versions, timings) and study.png/.svg.");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (!axis.empty()) sweep.axis = axis;
  const auto as_range = [](const std::vector<double>& v) {
    return v.size() == 2 ? std::optional(std::pair{v[0], v[1]}) : std::nullopt;
  };
  plot.v_range = as_range(v_range);
  plot.re_range = as_range(re_range);
  plot.im_range = as_range(im_range);
  // What was being done, for messages that do not come from kytoon's own checks.
  std::string doing = "running kytoon";
  for (const auto* sub : app.get_subcommands()) doing = "running kytoon " + sub->get_name();
  try {
    // Kept to the end of the process (app/process_end.h).
    std::vector<kytoon::app::CaseRun> sweep_runs;
    if (*modeplot_cmd) {
      if (modeplot.cards.has_value() == modeplot.case_dir.has_value())
        throw kytoon::InputError("command line", 0, "modeplot",
                                 "give either CARDS or --case DIR --mode NAME --speed V");
      if (modeplot.case_dir && (!modeplot.mode || !modeplot.speed))
        throw kytoon::InputError("command line", 0, "--case",
                                 "needs --mode NAME and --speed V as well");
      kytoon::app::run_modeplot_command(modeplot, std::cout);
    }
    if (*cmd) sweep_runs = kytoon::app::run_sweep_command(sweep, std::cout);
    if (*sim_cmd) {
      if (offset.size() == 3) sc.disturbance.offset = {offset[0], offset[1], offset[2]};
      sc.hull_contact = !no_hull_contact;
      if (sim_aero_axes == "wind") sc.dynamics.aero_axes = kytoon::linear::AeroAxes::wind;
      for (const auto* o : sim_cmd->get_options())
        if (o->count() > 0 && !o->get_lnames().empty()) simulate.given.insert("--" + o->get_lnames()[0]);
      kytoon::app::run_simulate_command(simulate, std::cout, ::isatty(STDERR_FILENO) != 0);
    }
    if (*plot_cmd) {
      if (plot_case) kytoon::app::run_simulation_plot_command(plot, plot_case, std::cout);
      else kytoon::app::run_plot_command(plot, std::cout);
    }
    if (*check_cmd) {
      check.settings.fit = !no_fit;
      kytoon::app::run_crosscheck_command(check, std::cout, ::isatty(STDERR_FILENO) != 0);
    }
    if (*lin_cmd) kytoon::app::run_linearize_command(check, std::cout);
    if (*gust_cmd) {
      for (const auto* o : gust_cmd->get_options())
        if (o->count() > 0 && !o->get_lnames().empty()) gust.given.insert("--" + o->get_lnames()[0]);
      if (gust.given.count("--turbulence")) gust.turbulence = gust_turbulence;
      if (gust.given.count("--intensity")) gust.intensity = gust_intensity;
      kytoon::app::run_gust_command(gust, std::cout, ::isatty(STDERR_FILENO) != 0);
    }
    if (*dyn_cmd) kytoon::app::run_dynalist_command(dynalist, std::cout);
    if (*study_cmd) {
      study.plot = !study_no_plot;
      kytoon::app::run_study_command(study, std::cout, ::isatty(STDERR_FILENO) != 0);
    }
    if (*render_cmd) {
      render.movie.trace = !no_trace;
      render.movie.inset = !no_inset;
      // --case chooses a case of --sweep or --trajectory; alone it names a case folder.
      if (render_case && (render.sweep_dir || render.trajectory)) render.case_choice = render_case;
      else if (render_case) render.case_dir = render_case;
      kytoon::app::run_render_command(render, std::cout, ::isatty(STDERR_FILENO) != 0);
    }
    // Everything is written and closed: the process ends without freeing the results or
    // joining the worker threads.
    if constexpr (kytoon::app::kQuickEnd) kytoon::app::end_process(0);
    return 0;
  } catch (const kytoon::app::QuietExit& e) {
    return e.code;  // a rank of an MPI study: rank 0 reports
  } catch (const kytoon::InputError& e) {
    if (e.file().empty())  // a check without a file: name the command instead
      std::cerr << "kytoon: error: " << doing.substr(8) << ": "
                << (e.key().empty() ? "" : e.key() + ": ") << e.detail() << "\n";
    else
      std::cerr << "kytoon: error: " << e.what() << "\n";
    return 2;
  } catch (const kytoon::NumericalError& e) {
    std::cerr << "kytoon: numerical failure: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder or file of the user's that cannot be read or written (permissions, a full
    // disk, a name that is taken): bad input, named by its path.
    std::cerr << "kytoon: error: " << e.path1().string()
              << (e.path2().empty() ? "" : " (and " + e.path2().string() + ")") << ": "
              << e.code().message() << " (while " << doing << ")\n";
    return 2;
  } catch (const kytoon::render::LibraryUnavailable& e) {
    // A drawing library (cairo, OSMesa, libpng: loaded when the command first draws) that
    // is not installed or too old; the message says which package to install.
    std::cerr << "kytoon: error: " << e.what() << " (while " << doing << ")\n";
    return 1;
  } catch (const std::bad_alloc&) {
    // Sizes taken from the input are checked against stated limits before anything is
    // allocated; what remains is a machine with less memory than the run needs.
    std::cerr << "kytoon: out of memory while " << doing
              << ": this machine cannot hold the run's data; reduce the number of speeds, "
                 "nodes, samples or frames\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "kytoon: internal error while " << doing << ": " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "kytoon: internal error while " << doing << "\n";
    return 1;
  }
}
