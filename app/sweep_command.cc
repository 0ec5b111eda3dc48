#include "app/sweep_command.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <fmt/format.h>

#include "app/namelist_deck.h"
#include "app/output_files.h"
#include "app/plot_command.h"
#include "app/scenario_file.h"
#include "app/sweep_report.h"
#include "linear/mode_tracking.h"
#include "models/errors.h"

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

std::vector<linear::Axis> parse_axis(const std::string& s) {
  if (s == "longitudinal") return {linear::Axis::longitudinal};
  if (s == "lateral") return {linear::Axis::lateral};
  if (s == "both") return {linear::Axis::longitudinal, linear::Axis::lateral};
  throw InputError("--axis", 0, "--axis",
                   fmt::format("expected longitudinal, lateral or both, got '{}'", s));
}

CaseRun run_case(CaseConfig config) {
  CaseRun run;
  run.speeds = case_speeds(config);
  try {
    run.sweep = linear::run_sweep(config.params, config.aero, run.speeds, config.axes,
                                  config.options);
    for (const auto& ax : run.sweep.axes) {
      const auto problem = linear::balloon_tracking_problem(ax.axis, config.params, config.aero,
                                                            config.options);
      run.modes.push_back(linear::sweep_modes(ax, run.sweep.equilibria, linear::balloon_mode_weights(ax.axis, config.params)));
      run.tracking.push_back(linear::track_modes(run.modes.back(), problem));
      run.names.push_back(linear::physical_names(ax.axis, run.modes.back()));
      // The tracker's own diagnostics (an ambiguous pairing kept) go with the sweep's.
      const Diagnostics& td = run.tracking.back().diagnostics;
      run.sweep.diagnostics.insert(run.sweep.diagnostics.end(), td.begin(), td.end());
      run.stability.push_back(linear::classify_stability(run.modes.back(), run.tracking.back(),
                                                         problem, run.sweep.diagnostics));
      run.margins.push_back(linear::stability_margins(run.modes.back(), run.tracking.back(),
                                                      run.names.back(),
                                                      run.stability.back().invalid_regions));
    }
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

void run_sweep_command(const SweepRequest& request, std::ostream& out) {
  std::vector<CaseConfig> cases = load_input(request.input);
  for (auto& c : cases) {
    for (const auto& s : request.sets) apply_parameter_override(s, c);
    if (request.axis) c.axes = parse_axis(*request.axis);
    validate_case(c);
  }
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") / fs::path(request.input).stem();
  // Before any work: a bad --out is bad input.
  StagedDirectory staged(dir, ResultKind::sweep, request.force);

  std::vector<CaseRun> runs;
  for (auto& c : cases) runs.push_back(run_case(std::move(c)));
  nlohmann::json index = nlohmann::json::array();
  std::vector<fs::path> case_dirs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path rel = runs.size() == 1 ? fs::path() : fs::path(fmt::format("case-{}", i + 1));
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
}

}  // namespace kytoon::app
