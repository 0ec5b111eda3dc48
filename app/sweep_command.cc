#include "app/sweep_command.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <fmt/format.h>

#include "app/case_selection.h"
#include "app/namelist_deck.h"
#include "app/heap_tuning.h"
#include "app/output_files.h"
#include "app/parameter_use.h"
#include "app/plot_command.h"
#include "app/scenario_file.h"
#include "app/simulate_command.h"
#include "app/sweep_report.h"
#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/stability_events.h"
#include "linear/stability_margins.h"
#include "models/errors.h"
#include "models/parallel.h"
#include "sim/linearized_sweep.h"

namespace kytoon::app {

namespace fs = std::filesystem;

void apply_parameter_override(const std::string& assignment, CaseConfig& c) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", 0, assignment, "expected NAME=VALUE, e.g. --set CLC=100.");
  const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const auto* info = models::find_parameter(name);
  if (!info)
    throw InputError("--set", 0, name,
                     fmt::format("unknown NAMELIST variable; did you mean '{}'?",
                                 models::nearest_parameter_name(name)));
  double value = 0.0;
  if (!parse_fortran_real(text, value))
    throw InputError("--set", 0, name,
                     fmt::format("expected a number such as 1., .5, 0.1E+01 or 1.D0, got '{}'", text));
  if (const std::string bad = models::check_parameter_value(*info, value); !bad.empty())
    throw InputError("--set", 0, std::string(info->name), bad);
  models::set_parameter(c.params, *info, value);
  const std::string canonical(info->name);
  if (canonical == "VMIN" || canonical == "DELV" || canonical == "NVEL") c.speed_list.reset();
  c.set_at[canonical] = 0;
}

namespace {

// The model of the sweep and its settings, checked before any work.
struct ModelChoice {
  bool linearized = false;
  std::string tether = "quasi-static", added_mass = "report";
  sim::LinearizedModel settings;             // aero_axes and cm_alphadot: per case
  std::optional<linear::AeroAxes> aero_axes;  // --aero-axes
};

ModelChoice model_choice(const SweepRequest& r) {
  const auto bad = [](const char* option, const std::string& what) {
    throw InputError("command line", 0, option, what);
  };
  ModelChoice m;
  if (r.model != "report" && r.model != "linearized")
    bad("--model", fmt::format("expected report or linearized, got '{}'", r.model));
  m.linearized = r.model == "linearized";
  if (!m.linearized) {
    for (const auto& [given, option] : {std::pair{r.tether.has_value(), "--tether"},
                                        std::pair{r.added_mass.has_value(), "--added-mass"},
                                        std::pair{r.nodes.has_value(), "--nodes"},
                                        std::pair{r.aero_axes.has_value(), "--aero-axes"}})
      if (given)
        bad(option, "a setting of the nonlinear model: give it with --model linearized (the "
                    "1973 model has Neumark's cable and the report's added masses)");
    return m;
  }
  if (r.classic)
    bad("--classic", "the tape-style listings are the 1973 program's (--model report); the "
                     "linearized model writes the tables only");
  if (r.tether) {
    if (*r.tether != "quasi-static" && *r.tether != "dynamic")
      bad("--tether", fmt::format("expected quasi-static or dynamic, got '{}'", *r.tether));
    m.tether = *r.tether;
  }
  if (r.added_mass) {
    if (*r.added_mass != "report" && *r.added_mass != "body")
      bad("--added-mass", fmt::format("expected report or body, got '{}'", *r.added_mass));
    m.added_mass = *r.added_mass;
  }
  if (r.aero_axes) {
    if (*r.aero_axes != "stability" && *r.aero_axes != "wind")
      bad("--aero-axes", fmt::format("expected stability or wind, got '{}'", *r.aero_axes));
    m.aero_axes = *r.aero_axes == "wind" ? linear::AeroAxes::wind : linear::AeroAxes::stability;
  }
  if (r.nodes) {
    if (*r.nodes < 2 || *r.nodes > kMaxTetherSegments)
      bad("--nodes", fmt::format("expected 2 to {} tether segments, got {}", kMaxTetherSegments,
                                 *r.nodes));
    m.settings.segments = *r.nodes;
  }
  m.settings.tether = m.tether == "dynamic" ? sim::TetherKind::dynamic : sim::TetherKind::quasi_static;
  m.settings.added_mass = m.added_mass == "body" ? sim::AddedMass::body : sim::AddedMass::report;
  return m;
}

// Tracking, physical names, classified stability events and margins of every axis of `run`
// from its mode sets. The physical names, per speed, are taken as given where `run.names`
// has them already (the 1973 model names its speeds inside the sweep's loop).
void track(CaseRun& run, const std::vector<linear::TrackingProblem>& problems) {
  if (run.names.size() != problems.size()) {
    run.names.assign(problems.size(), {});
    for (std::size_t a = 0; a < problems.size(); ++a) {
      auto& names = run.names[a];
      names.resize(run.modes[a].size());
      models::parallel_for(names.size(), 0, [&](std::size_t i) {
        names[i] = linear::physical_names(problems[a].axis, run.modes[a][i]);
      });
    }
  }
  for (std::size_t a = 0; a < problems.size(); ++a) {
    run.tracking.push_back(linear::track_modes(run.modes[a], problems[a]));
    // The tracker's own diagnostics (an ambiguous pairing kept) go with the sweep's.
    const Diagnostics& td = run.tracking.back().diagnostics;
    run.sweep.diagnostics.insert(run.sweep.diagnostics.end(), td.begin(), td.end());
    run.stability.push_back(linear::classify_stability(run.modes[a], run.tracking.back(),
                                                       problems[a], run.sweep.diagnostics,
                                                       run.names[a]));
    run.margins.push_back(linear::stability_margins(run.modes[a], run.tracking.back(),
                                                    run.names[a],
                                                    run.stability.back().invalid_regions));
  }
}

// The 1973 model: the linear module's sweep, each speed's mode sets and physical names
// taken inside its parallel loop.
void sweep_report_model(const CaseConfig& config, CaseRun& run) {
  const std::size_t axes = config.axes.size(), speeds = run.speeds.size();
  std::vector<Eigen::Vector3d> weights;
  for (const linear::Axis axis : config.axes)
    weights.push_back(linear::balloon_mode_weights(axis, config.params));
  run.modes.assign(axes, std::vector<linear::ModeSet>(speeds));
  run.names.assign(axes, std::vector<std::vector<std::string>>(speeds));
  run.sweep = linear::run_sweep(
      config.params, config.aero, run.speeds, config.axes, config.options, 0,
      [&](const linear::SweepResult& sweep, std::size_t i) {
        for (std::size_t a = 0; a < axes; ++a) {
          const linear::Axis axis = sweep.axes[a].axis;
          run.modes[a][i] =
              linear::point_modes(axis, sweep.axes[a].points[i], &sweep.equilibria[i], weights[a]);
          run.names[a][i] = linear::physical_names(axis, run.modes[a][i]);
        }
      });
  std::vector<linear::TrackingProblem> problems;
  for (const auto& ax : run.sweep.axes)
    problems.push_back(
        linear::balloon_tracking_problem(ax.axis, config.params, config.aero, config.options));
  track(run, problems);
}

// The linearized nonlinear model: its equilibria and mode sets (no 1973 tables).
void sweep_linearized_model(const CaseConfig& config, const ModelChoice& choice, CaseRun& run) {
  sim::LinearizedModel model = choice.settings;
  model.cm_alphadot = config.options.cm_alphadot;
  // The axes of the nonlinear model's force coefficients, as `kytoon linearize` takes them.
  model.aero_axes =
      choice.aero_axes.value_or(config.simulation.aero_axes.value_or(config.options.aero_axes));
  const bool dynamic = model.tether == sim::TetherKind::dynamic;
  const int tracked = dynamic ? model.tether_modes : 0;
  const std::string axes(linear::option_name(model.aero_axes));
  run.model = {
      {"name", "linearized"},
      {"tether", choice.tether},
      {"nodes", model.segments},
      {"added_mass", choice.added_mass},
      {"aero_axes", axes},
      {"tracked_tether_modes", tracked},
      {"description",
       fmt::format("the nonlinear model linearized about its static equilibrium: {} tether "
                   "({} segments{}), {} added mass, {}-axis aerodynamics",
                   choice.tether, model.segments,
                   dynamic ? fmt::format("; its {} lowest modes per axis tracked", tracked) : "",
                   choice.added_mass, axes)}};
  const sim::LinearizedSweep sweep =
      sim::run_linearized_sweep(config.params, config.aero, run.speeds, config.axes, model);
  for (const auto& pt : sweep.points) run.sweep.equilibria.push_back(pt.equilibrium);
  run.sweep.diagnostics = sweep.diagnostics;
  std::vector<linear::TrackingProblem> problems;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    run.sweep.axes.push_back({sweep.axes[a], {}});
    run.modes.push_back(sweep.modes[a]);
    problems.push_back(sim::tracking_problem(sweep, sweep.axes[a]));
  }
  track(run, problems);
}

CaseRun run_case(CaseConfig config, const ModelChoice& model) {
  CaseRun run;
  run.speeds = case_speeds(config);
  try {
    if (model.linearized)
      sweep_linearized_model(config, model, run);
    else
      sweep_report_model(config, run);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    // A limitation met at some speed (drag or net lift): name the case's file and the key.
    const auto it = config.set_at.find(e.key());
    throw InputError(config.source, it == config.set_at.end() ? config.line : it->second,
                     e.key(), e.detail());
  } catch (const NumericalError& e) {
    throw NumericalError(fmt::format("{} (case '{}' of {})", e.what(), config.title, config.source));
  }
  run.config = std::move(config);
  return run;
}

}  // namespace

CaseRun sweep_report_case(CaseConfig config) { return run_case(std::move(config), ModelChoice{}); }

CaseRun sweep_case(CaseConfig config, const SweepRequest& request) {
  return run_case(std::move(config), model_choice(request));
}

std::vector<CaseRun> run_sweep_command(const SweepRequest& request, std::ostream& out) {
  const ModelChoice model = model_choice(request);
  std::vector<CaseConfig> cases = load_input(request.input);
  // An explicit --axis only among the axes the input has data for; a --set only of a
  // variable that the sweep of some case's axes reads.
  ParameterUse use;
  for (auto& c : cases) {
    for (const auto& s : request.sets) apply_parameter_override(s, c);
    c.axes = run_axes(c, request.axis);
    // The 1973 model reads the axes' NAMELIST groups; the linearized one the nonlinear model's.
    add_use(use, model.linearized
                     ? ParameterUse{{}, c.axes, model.settings.added_mass, true}
                     : ParameterUse{c.axes, {}, sim::AddedMass::report, true});
  }
  check_overrides_used(request.sets, use, request.input);
  for (const auto& c : cases) validate_case(c);
  // The results take about 4 kB a speed and axis (roots, modes, names, margins, tracking):
  // the pages for them are faulted in meanwhile.
  std::size_t points = 0;
  for (const auto& c : cases) points += case_speeds(c).size() * c.axes.size();
  prepare_heap(points * 4096);
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") / fs::path(request.input).stem();
  // Before any work: a bad --out is bad input.
  StagedDirectory staged(dir, ResultKind::sweep, request.force);

  std::vector<CaseRun> runs;
  for (auto& c : cases) runs.push_back(run_case(std::move(c), model));
  nlohmann::json index = nlohmann::json::array();
  std::vector<fs::path> case_dirs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path rel =
        runs.size() == 1 ? fs::path() : fs::path(case_folder_name(i + 1, runs[i].config.title));
    fs::create_directories(staged.path() / rel);
    write_case(runs[i], staged.path() / rel, request.classic);
    if (request.plots)
      for (const auto& ax : runs[i].sweep.axes) {
        std::ostringstream quiet;  // the file list would name the staging folder
        write_axis_plots(staged.path() / rel / std::string(linear::axis_name(ax.axis)),
                         PlotRequest{}, quiet);
      }
    case_dirs.push_back(rel.empty() ? dir : dir / rel);
    index.push_back({{"folder", rel.string()}, {"title", runs[i].config.title},
                     {"source", runs[i].config.source}, {"line", runs[i].config.line}});
  }
  if (runs.size() > 1)
    write_text_file(staged.path() / "summary.json",
                    nlohmann::json{{"cases", index}}.dump(2) + "\n");
  staged.commit();
  for (std::size_t i = 0; i < runs.size(); ++i)
    out << terminal_summary(runs[i], case_dirs[i].lexically_normal());
  if (request.plots)
    out << "  plots: speed_plot.png/.svg and root_locus.png/.svg in each axis folder\n";
  return runs;
}

}  // namespace kytoon::app
