#include "app/mode_at_speed.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "app/output_files.h"
#include "app/scenario_file.h"
#include "app/sweep_report.h"
#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/sweep.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using Complex = std::complex<double>;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr const char* kCaseFolder = "the folder of one case of a `kytoon sweep` result";

std::string complex_text(Complex z) {
  if (z.imag() == 0.0) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g} {} {:.6g}i", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

// One of the options as options_json (app/sweep_report.h) spells it.
template <class E>
E option_from(const nlohmann::json& options, const char* key, std::initializer_list<E> values,
              const std::string& file) {
  if (!options.is_object() || !options.contains(key) || !options[key].is_string())
    throw InputError(file, 0, fmt::format("inputs.options.{}", key),
                     "missing; expected the linear model's options of a `kytoon sweep` result");
  const std::string text = options[key].get<std::string>();
  for (E v : values)
    if (linear::option_name(v) == text) return v;
  throw InputError(file, 0, fmt::format("inputs.options.{}", key),
                   fmt::format("unknown value \"{}\"", text));
}

struct CaseInputs {
  models::BalloonParameters params;
  models::AeroModel aero = models::AeroModel::lrc_reference();
  linear::LinearOptions options;
};

// The case's inputs from its summary.json; coefficients given by the scenario come from the
// scenario file itself (summary.json describes them in words only).
CaseInputs read_inputs(const fs::path& case_dir, linear::Axis axis) {
  const fs::path folder = case_dir / std::string(linear::axis_name(axis));
  std::error_code ec;
  const fs::path summary = fs::exists(folder / "summary.json", ec) ? folder / "summary.json"
                                                                   : case_dir / "summary.json";
  const std::string file = summary.string();
  const nlohmann::json j = read_result_json(
      summary, "--case", fmt::format("the summary.json of {}", kCaseFolder));
  const std::string model =
      j.contains("model") && j["model"].is_object() ? j["model"].value("name", "report") : "report";
  if (model != "report")
    throw InputError(file, 0, "model",
                     fmt::format("this result is of the {} model; a mode between the sweep's rows "
                                 "is solved with the 1973 model only: ask for a speed of a row",
                                 model));
  if (!j.contains("inputs") || !j["inputs"].is_object())
    throw InputError(file, 0, "inputs", "missing; expected the inputs of a `kytoon sweep` run");
  const nlohmann::json& in = j["inputs"];
  CaseInputs c;
  if (!read_parameters_json(in.value("parameters", nlohmann::json()), c.params))
    throw InputError(file, 0, "inputs.parameters",
                     "expected every NAMELIST variable (a summary.json of `kytoon sweep`)");
  const nlohmann::json options = in.value("options", nlohmann::json());
  c.options.cm_alphadot = option_from(
      options, "cm_alphadot",
      {linear::CmAlphadotFactor::listing, linear::CmAlphadotFactor::equation}, file);
  c.options.aero_axes = option_from(
      options, "aero_axes", {linear::AeroAxes::stability, linear::AeroAxes::wind}, file);
  c.options.pitch_rate_drag = option_from(
      options, "pitch_rate_drag",
      {linear::PitchRateDrag::listing, linear::PitchRateDrag::reference_point}, file);

  // Coefficients other than the report's curve fits: read again from the scenario.
  std::vector<std::string> given;
  if (const auto a = in.find("aero_about_reference_point"); a != in.end() && a->is_object())
    for (const auto& [name, entry] : a->items())
      if (entry.is_object() && entry.value("given", false)) given.push_back(name);
  if (!given.empty()) {
    const std::string source =
        j.contains("case") && j["case"].is_object() ? j["case"].value("source", "") : "";
    const int line = j.contains("case") && j["case"].is_object() ? j["case"].value("line", 0) : 0;
    const std::string what = fmt::format(
        "the case's coefficients {} were given by its scenario {}", fmt::join(given, ", "),
        source.empty() ? "(not named)" : source);
    std::optional<CaseConfig> found;
    try {
      if (!source.empty())
        for (auto& cc : load_input(source))
          if (cc.line == line) found = std::move(cc);
    } catch (const InputError& e) {
      throw InputError(file, 0, "case.source",
                       fmt::format("{}, which cannot be read now ({}): ask for a speed of a row",
                                   what, e.what()));
    }
    if (!found)
      throw InputError(file, 0, "case.source",
                       fmt::format("{}, which no longer holds the case of line {}: ask for a "
                                   "speed of a row",
                                   what, line));
    c.aero = found->aero;
  }
  return c;
}

// The index of the root of `set` nearest `root`.
Eigen::Index nearest_root(const linear::ModeSet& set, Complex root) {
  Eigen::Index best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < set.roots.size(); ++k)
    if (std::abs(set.roots(k) - root) < d) d = std::abs(set.roots(k) - root), best = k;
  return best;
}

}  // namespace

ModeAtSpeed solve_mode_between_rows(const fs::path& case_dir, linear::Axis axis,
                                    const ModeRow& below, const ModeRow& above, double V) {
  const CaseInputs in = read_inputs(case_dir, axis);
  const fs::path modes_file = case_dir / std::string(linear::axis_name(axis)) / "modes.csv";
  const std::vector<double> speeds{below.V, V, above.V};
  const linear::SweepResult sweep =
      linear::run_sweep(in.params, in.aero, speeds, {axis}, in.options, 1);
  const linear::AxisSweep& ax = sweep.axes.front();
  const Eigen::Vector3d weights = linear::balloon_mode_weights(axis, in.params);
  std::vector<linear::ModeSet> sets;
  for (std::size_t i = 0; i < speeds.size(); ++i)
    sets.push_back(linear::point_modes(axis, ax.points[i], &sweep.equilibria[i], weights));

  // The rows must come out again from these inputs.
  const auto check = [&](const linear::ModeSet& set, const ModeRow& row) {
    const Eigen::Index k = nearest_root(set, row.root);
    const double miss = std::abs(set.roots(k) - row.root);
    if (!(miss <= kRowReproduction * std::max(1.0, std::abs(row.root))))
      throw InputError(modes_file.string(), 0, "--speed",
                       fmt::format("the case's inputs (summary.json) solved at V = {} m/s give "
                                   "{} 1/s nearest the root {} 1/s of {} there: the result "
                                   "cannot be solved between its rows; ask for a speed of a row",
                                   row.V, complex_text(set.roots(k)), complex_text(row.root),
                                   row.branch));
    return k;
  };
  const Eigen::Index k_below = check(sets[0], below);
  const Eigen::Index k_above = check(sets[2], above);

  const linear::TrackingProblem problem =
      linear::balloon_tracking_problem(axis, in.params, in.aero, in.options);
  int solves = 0;
  bool unresolved_up = false, unresolved_down = false;
  const std::vector<int> up = linear::link_modes(sets[0], sets[1], problem, solves, unresolved_up);
  const std::vector<int> down =
      linear::link_modes(sets[2], sets[1], problem, solves, unresolved_down);
  const auto k = static_cast<Eigen::Index>(up.at(static_cast<std::size_t>(k_below)));
  const auto k_from_above = static_cast<Eigen::Index>(down.at(static_cast<std::size_t>(k_above)));

  ModeAtSpeed m;
  m.V = V;
  m.below = below;
  m.above = above;
  m.branch = below.branch;
  Complex root = sets[1].roots(k);
  if (root.imag() < 0.0) root = std::conj(root);
  m.root = root;
  m.name = linear::physical_names(axis, sets[1]).at(static_cast<std::size_t>(k));

  // The tape-8 ratios of that root (the point's roots with Im >= 0, in root order).
  const linear::SpeedPoint& pt = ax.points[1];
  const linear::ModalRatio* best = nullptr;
  for (const auto& r : pt.modes)
    if (!best || std::abs(r.root - root) < std::abs(best->root - root)) best = &r;
  if (!best || !best->ratio.allFinite())
    throw InputError(modes_file.string(), 0, "--speed",
                     fmt::format("the mode {} at V = {} m/s does not move {} (no modal ratios)",
                                 below.branch, V,
                                 axis == linear::Axis::longitudinal ? "theta" : "psi"));
  const double second = axis == linear::Axis::lateral ? kDegPerRad : 1.0;  // phi/psi deg/deg
  m.ratios = {best->ratio(0), best->ratio(1) * second, Complex{1.0, 0.0}};

  const models::Equilibrium& eq = sweep.equilibria[1];
  m.alpha_deg = eq.trim.alpha * kDegPerRad;
  m.x1 = eq.tether.x1;
  m.z1 = eq.tether.z1;
  m.T1 = eq.tether.T1;
  m.gamma1_deg = eq.tether.gamma1 * kDegPerRad;
  for (double x : {m.root.real(), m.root.imag(), m.alpha_deg, m.x1, m.z1, m.T1, m.gamma1_deg})
    if (!std::isfinite(x))
      throw NumericalError(fmt::format("the mode {} solved at V = {} m/s is not finite",
                                       below.branch, V));

  m.note = fmt::format(
      "{} solved at V = {} m/s, not read from a row: the linear model at that speed, the mode "
      "tracked from its row at {} m/s{}; lambda = {} 1/s",
      below.branch, V, below.V,
      k_from_above == k ? fmt::format(" (and back from {} m/s to the same root)", above.V)
                        : fmt::format("; from its row at {} m/s ({}) tracking reaches another "
                                      "root",
                                      above.V, above.branch),
      complex_text(m.root));
  if (unresolved_up || unresolved_down)
    m.note += "; the pairing of the roots stayed ambiguous between the rows";
  return m;
}

}  // namespace kytoon::app
