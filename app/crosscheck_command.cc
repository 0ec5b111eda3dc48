#include "app/crosscheck_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/case_selection.h"
#include "app/output_files.h"
#include "app/parameter_use.h"
#include "app/render_motion.h"
#include "app/scenario_file.h"
#include "app/simulate_command.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "app/version.h"
#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/sweep.h"
#include "models/errors.h"
#include "models/parallel.h"
#include "render/crosscheck_plot.h"
#include "render/crosscheck_response_plot.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using linear::Axis;
using sim::Complex;

namespace {

// The checked speeds: --speed V ... or --speed-range VMIN VMAX DV.
std::vector<double> requested_speeds(const CrosscheckRequest& r) {
  if (!r.speeds.empty() && !r.speed_range.empty())
    throw InputError("command line", 0, "--speed", "give --speed or --speed-range, not both");
  std::vector<double> v = r.speeds;
  if (!r.speed_range.empty()) {
    const double a = r.speed_range[0], b = r.speed_range[1], d = r.speed_range[2];
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(d) || !(d > 0.0) ||
        !(b >= a) || !(a > 0.0) || b > 1000.0)
      throw InputError("command line", 0, "--speed-range",
                       fmt::format("expected finite 0 < VMIN <= VMAX <= 1000 m/s and DV > 0, "
                                   "got {} {} {}",
                                   a, b, d));
    if ((b - a) / d + 1 > static_cast<double>(kMaxCrosscheckSpeeds))
      throw InputError("command line", 0, "--speed-range",
                       fmt::format("{} {} {} gives {:.3g} speeds, more than {}", a, b, d,
                                   std::floor((b - a) / d) + 1, kMaxCrosscheckSpeeds));
    int count = 0;
    while (a + count * d <= b + 1e-9 * d) ++count;
    for (double V : decimal_steps(a, d, count)) v.push_back(V);
  }
  if (v.empty())
    throw InputError("command line", 0, "--speed", "the wind speed is missing: give --speed V");
  for (double V : v)
    if (!(V > 0.0) || !std::isfinite(V) || V > 1000.0)
      throw InputError("command line", 0, r.speed_range.empty() ? "--speed" : "--speed-range",
                       fmt::format("expected a finite speed 0 < V <= 1000 m/s, got {}", V));
  return v;
}

// Tracked mode names at each checked speed: a linear sweep of the axis over the case's speeds
// and the checked ones (names are those of the case's own sweep from its first speed on).
struct SpeedModes {
  std::vector<std::string> names;  // of the roots with Im >= 0, linear::SpeedPoint::modes order
  std::vector<std::string> physical;  // their physical names (linear/mode_names.h)
  std::vector<Complex> roots;      // parallel to names
  linear::SpeedPoint point;        // the linear module's solution there
};

// A root given as --mode "RE+IMi" / "RE-IMi" / "RE" (1/s), or nothing if `s` is a name.
std::optional<Complex> parse_root(const std::string& s) {
  std::istringstream in(s);
  double re = 0.0, im = 0.0;
  if (!(in >> re)) return std::nullopt;
  if (in.peek() == EOF) return Complex(re, 0.0);
  if (!(in >> im) || in.get() != 'i' || in.peek() != EOF) return std::nullopt;
  return Complex(re, im);
}
std::vector<SpeedModes> mode_names(const CaseConfig& c, Axis axis,
                                                 const std::vector<double>& checked) {
  std::vector<double> speeds = case_speeds(c);
  speeds.insert(speeds.end(), checked.begin(), checked.end());
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(), speeds.end(),
                           [](double a, double b) { return std::abs(a - b) <= 1e-9 * b; }),
               speeds.end());
  const auto sweep = linear::run_sweep(c.params, c.aero, speeds, {axis}, c.options);
  const auto& ax = sweep.axes.front();
  const auto sets =
      linear::sweep_modes(ax, sweep.equilibria, linear::balloon_mode_weights(axis, c.params));
  const auto tracking =
      linear::track_modes(sets, linear::balloon_tracking_problem(axis, c.params, c.aero, c.options));
  std::vector<SpeedModes> out;
  for (double V : checked) {
    const auto it = std::find_if(speeds.begin(), speeds.end(),
                                 [&](double s) { return std::abs(s - V) <= 1e-9 * V; });
    const auto s = static_cast<std::size_t>(it - speeds.begin());
    SpeedModes m;
    m.point = ax.points[s];
    const std::vector<std::string> physical = linear::physical_names(axis, sets[s]);
    for (int k = 0; k < 6; ++k) {
      const Complex r = ax.points[s].eigen.roots[static_cast<std::size_t>(k)];
      if (r.imag() < 0.0) continue;
      m.names.push_back(tracking.names[static_cast<std::size_t>(tracking.branch_of[s][k])]);
      m.physical.push_back(physical[static_cast<std::size_t>(k)]);
      m.roots.push_back(r);
    }
    out.push_back(std::move(m));
  }
  return out;
}

sim::CrosscheckSettings settings_of(const CrosscheckRequest& r) {
  sim::CrosscheckSettings s = r.settings;
  s.tether = r.tether == "dynamic" ? sim::TetherKind::dynamic : sim::TetherKind::quasi_static;
  s.added_mass = r.added_mass == "body" ? sim::AddedMass::body : sim::AddedMass::report;
  if (s.segments < 2 || s.segments > kMaxTetherSegments)
    throw InputError("command line", 0, "--nodes",
                     fmt::format("expected 2 to {} tether segments, got {}",
                                 kMaxTetherSegments, s.segments));
  if (!(s.amplitude_deg > 0.0) || !(s.amplitude_deg < 45.0))
    throw InputError("command line", 0, "--amplitude",
                     fmt::format("expected 0 < amplitude < 45 deg, got {}", s.amplitude_deg));
  if (r.threads < 0 || r.threads > kMaxCrosscheckThreads)
    throw InputError("command line", 0, "--threads",
                     fmt::format("expected 0 (all cores) .. {} threads, got {}",
                                 kMaxCrosscheckThreads, r.threads));
  if (!(s.max_amplitude_deg > s.amplitude_deg) || !(s.max_amplitude_deg <= 90.0))
    throw InputError("command line", 0, "--max-amplitude",
                     fmt::format("must exceed the amplitude ({} deg) and be at most 90 deg, "
                                 "got {}", s.amplitude_deg,
                                 s.max_amplitude_deg));
  return s;
}

// An InputError of the nonlinear model (no file): the command-line option that set the value,
// else the scenario's file, line and key.
InputError model_input_error(const InputError& e, const CaseConfig& c) {
  if (!e.file().empty()) return e;
  static const std::map<std::string, std::string> options = {
      {"segments", "--nodes"},           {"amplitude", "--amplitude"},
      {"amplitude_deg", "--amplitude"},  {"max_amplitude", "--max-amplitude"},
      {"max_amplitude_deg", "--max-amplitude"}, {"wind_speed", "--speed"},
      {"speed", "--speed"},              {"mode", "--mode"}};
  if (const auto it = options.find(e.key()); it != options.end())
    return InputError("command line", 0, it->second, e.detail());
  const auto it = c.set_at.find(e.key());
  return InputError(c.source, it == c.set_at.end() ? c.line : it->second, e.key(), e.detail());
}

// The chosen cases of the input, each after --set, with the axes the run takes.
struct CheckCase {
  CaseConfig c;
  std::vector<Axis> axes;  // crosscheck: the checked axes; linearize: the matched ones
};

struct CheckCases {
  CaseChoice choice;
  std::vector<CheckCase> cases;
};

// The axes are the input's, or --axis where the input has data for it. A --set of a
// variable that the run does not use is refused: crosscheck's results of an axis come from
// the linear module and the nonlinear model of that axis alone (the two axes are uncoupled
// at the symmetric equilibrium); linearize writes the nonlinear model's eigenvalues of both
// axes (`nonlinear_both`). The case's speeds name the modes (the tracked sweep).
CheckCase with_overrides(const CrosscheckRequest& r, CaseConfig c) {
  CheckCase k{std::move(c), {}};
  for (const auto& s : r.sets) apply_parameter_override(s, k.c);
  k.axes = run_axes(k.c, r.axis);
  return k;
}

// The variables a case's run reads (for the check of the --set overrides).
ParameterUse parameter_use(const CrosscheckRequest& r, const CheckCase& k, bool nonlinear_both) {
  const sim::AddedMass added_mass =
      r.added_mass == "body" ? sim::AddedMass::body : sim::AddedMass::report;
  const std::vector<Axis> nonlinear =
      nonlinear_both ? std::vector<Axis>{Axis::longitudinal, Axis::lateral} : k.axes;
  return ParameterUse{k.axes, nonlinear, added_mass, true};
}

CheckCases load_cases(const CrosscheckRequest& r, bool nonlinear_both) {
  const std::vector<CaseConfig> all = load_input(r.input);
  CheckCases out;
  out.choice = choose_cases(case_labels(all), r.case_choice, r.input);
  ParameterUse use;
  for (const std::size_t i : out.choice.indices) {
    out.cases.push_back(with_overrides(r, all[i]));
    add_use(use, parameter_use(r, out.cases.back(), nonlinear_both));
  }
  check_overrides_used(r.sets, use, r.input);
  for (const CheckCase& k : out.cases) validate_case(k.c);
  return out;
}

// The axes of the nonlinear model's force coefficients: --aero-axes, else the scenario's
// [simulation] aero_axes, else the axes of its data ([options] aero_axes).
linear::AeroAxes nonlinear_aero_axes(const CrosscheckRequest& r, const CaseConfig& c) {
  if (!r.aero_axes.empty())
    return r.aero_axes == "wind" ? linear::AeroAxes::wind : linear::AeroAxes::stability;
  return c.simulation.aero_axes.value_or(c.options.aero_axes);
}

std::string verdict(bool applicable, bool pass) {
  return !applicable ? "n/a" : pass ? "pass" : "fail";
}

bool weak(double mac) { return !(mac >= sim::kWeakMac); }

std::string root_text(Complex z) { return fmt::format("{:.5f}{:+.5f}i", z.real(), z.imag()); }

// The modes to check at speed i, per checked axis: the names (empty: every mode of the axis)
// or nothing (that axis has none of the wanted modes). --mode least-stable and RE+IMi pick
// one mode over all checked axes; a tracked name belongs to the axis that has it.
std::vector<std::optional<std::vector<std::string>>> wanted_modes(
    const std::string& mode, const std::vector<Axis>& axes,
    const std::vector<std::vector<SpeedModes>>& modes, std::size_t i) {
  std::vector<std::optional<std::vector<std::string>>> out(axes.size());
  if (mode == "all") {
    for (auto& w : out) w.emplace();
    return out;
  }
  const std::optional<Complex> root = parse_root(mode);
  if (mode == "least-stable" || root) {
    // The largest Re, or the linear root nearest the given one (conjugates count as the
    // same mode).
    const Complex z = root ? Complex(root->real(), std::abs(root->imag())) : Complex();
    std::size_t best_axis = 0, best_mode = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (std::size_t k = 0; k < modes[a][i].roots.size(); ++k) {
        const Complex r = modes[a][i].roots[k];
        const double score = root ? std::abs(r - z) : -r.real();
        if (score < best) best = score, best_axis = a, best_mode = k;
      }
    out[best_axis] = std::vector<std::string>{modes[best_axis][i].names[best_mode]};
    return out;
  }
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const auto& names = modes[a][i].names;
    if (std::find(names.begin(), names.end(), mode) != names.end()) {
      out[a] = std::vector<std::string>{mode};
      return out;
    }
    // A physical name (swing, pitch-aperiodic, ...) is the mode so named at this speed.
    const auto& physical = modes[a][i].physical;
    const auto it = std::find(physical.begin(), physical.end(), mode);
    if (it != physical.end()) {
      out[a] = std::vector<std::string>{names[static_cast<std::size_t>(it - physical.begin())]};
      return out;
    }
  }
  // Not a mode at this speed: the axis its name says (sim::crosscheck_point then lists the
  // modes there), or the first.
  std::optional<Axis> named;
  const std::string base = mode.substr(0, mode.find('-'));
  for (const Axis a : {Axis::longitudinal, Axis::lateral}) {
    const auto& parts = linear::shape_components(a);
    if (std::find(parts.begin(), parts.end(), base) != parts.end()) named = a;
  }
  if (mode.rfind("long-", 0) == 0) named = Axis::longitudinal;
  if (mode.rfind("lat-", 0) == 0) named = Axis::lateral;
  const auto it = named ? std::find(axes.begin(), axes.end(), *named) : axes.begin();
  if (it == axes.end())
    throw InputError("command line", 0, "--mode",
                     fmt::format("{} is a {} mode; this run checks the {} axis only (--axis, "
                                 "by default the input's axes)",
                                 mode, linear::axis_name(*named), axes_text(axes)));
  out[static_cast<std::size_t>(it - axes.begin())] = std::vector<std::string>{mode};
  return out;
}

struct CheckedPoint {
  Axis axis;
  sim::CrosscheckPoint point;
  std::map<std::string, std::string> physical;  // tracked name -> physical name at this speed
};

std::vector<CheckedPoint> check_case(const CrosscheckRequest& request, const CheckCase& k,
                                     const std::vector<double>& speeds,
                                     const sim::CrosscheckSettings& settings, bool show_progress) {
  const CaseConfig& c = k.c;
  std::vector<CheckedPoint> points;
  try {
    std::vector<std::vector<SpeedModes>> modes;
    for (const Axis a : k.axes) modes.push_back(mode_names(c, a, speeds));
    // Every (speed, axis) with wanted modes, in the table's order; checked in parallel.
    std::vector<sim::CrosscheckTask> tasks;
    std::vector<std::map<std::string, std::string>> physical_names;  // per task
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      const auto wanted = wanted_modes(request.mode, k.axes, modes, i);
      for (std::size_t a = 0; a < k.axes.size(); ++a)
        if (wanted[a]) {
          std::map<std::string, std::string> physical;
          for (std::size_t m = 0; m < modes[a][i].names.size(); ++m)
            physical[modes[a][i].names[m]] = modes[a][i].physical[m];
          tasks.push_back({k.axes[a], speeds[i], modes[a][i].names, *wanted[a]});
          physical_names.push_back(std::move(physical));
        }
    }
    const sim::CrosscheckProgress progress = [&](int done, int total) {
      std::cerr << fmt::format("\r  cross-checking {} speed{}: {} of {} linearizations and "
                               "mode responses done",
                               speeds.size(), speeds.size() == 1 ? "" : "s", done, total)
                << std::flush;
    };
    std::vector<sim::CrosscheckPoint> checked =
        sim::crosscheck_points(c.params, c.aero, c.options, tasks, settings, request.threads,
                               show_progress ? progress : sim::CrosscheckProgress());
    for (std::size_t t = 0; t < checked.size(); ++t)
      points.push_back({tasks[t].axis, std::move(checked[t]), std::move(physical_names[t])});
  } catch (const InputError& e) {
    throw model_input_error(e, c);
  }
  if (show_progress) std::cerr << "\n";
  return points;
}

// The stem of a mode's response table and plot at its speed: response-<mode>-V<speed>.
std::string response_stem(const sim::CrosscheckMode& m) {
  return fmt::format("response-{}-V{}", m.mode, m.V);
}

// A coordinate's column in response.csv (lengths in m, angles in deg) and its plot label.
std::string response_column(const sim::ResponseHistory& h, std::size_t i, const char* part) {
  return fmt::format("{}{}{}", h.coordinates[i], part, h.rotation[i] ? "_deg" : "");
}
std::string response_label(const sim::ResponseHistory& h, std::size_t i) {
  static const std::map<std::string, std::string> greek = {
      {"theta", "\u03b8"}, {"phi", "\u03c6"}, {"psi", "\u03c8"}};
  const auto it = greek.find(h.coordinates[i]);
  return fmt::format("{} ({})", it == greek.end() ? h.coordinates[i] : it->second,
                     h.rotation[i] ? "deg" : "m");
}

// The poles of a mode's fit, by descending energy: root, energy share, whether it is the
// selected one, and its terms in each coordinate in response.csv's units (m, deg):
// exp(re (t - t_ref)) (cos cos(im t) + sin sin(im t)), t in s from the perturbation.
json poles_json(const sim::CrosscheckMode& m, const sim::ResponseHistory& h) {
  json poles = json::array();
  for (std::size_t p = 0; p < m.fit.poles.size(); ++p) {
    const sim::FittedPole& f = m.fit.poles[p];
    json terms = json::object();
    for (std::size_t i = 0; i < 3; ++i) {
      const double unit = h.rotation[i] ? m.arc_length * M_PI / 180.0 : 1.0;  // channel per CSV
      terms[response_column(h, i, "")] = {{"cos", f.cos_amplitude.at(i) / unit},
                                          {"sin", f.sin_amplitude.at(i) / unit}};
    }
    poles.push_back({{"re", f.root.real()},
                     {"im", f.root.imag()},
                     {"energy_fraction", f.energy_fraction},
                     {"selected", p == m.fit.selected},
                     {"t_ref", f.t_ref},
                     {"terms", terms}});
  }
  return poles;
}

// The json entry of a mode's response files (crosscheck.json's "response"): their names, the
// samples and the fit window. `h` is the mode's response_history.
json response_entry(const sim::CrosscheckMode& m, const sim::ResponseHistory& h) {
  const std::string stem = response_stem(m);
  json j = {{"csv", stem + ".csv"},
            {"plot", stem + ".png"},
            {"samples", h.t.size()},
            {"dt", h.t.size() > 1 ? h.t[1] - h.t[0] : 0.0},
            {"window_samples", h.window}};
  if (h.window > 0) j["window"] = {h.t.front(), h.t[h.window - 1]};
  return j;
}

// Writes the mode's response-<mode>-V<speed>.csv and .png/.svg into `folder`: the record of
// its perturbed simulation, the fitted sum and the selected term's envelope in the window.
// `h` is the mode's response_history.
void write_response(const sim::CrosscheckMode& m, const sim::ResponseHistory& h,
                    const std::string& name, const std::string& note, const fs::path& folder) {
  const std::string stem = response_stem(m);
  std::vector<std::string> cols = {"t", "in_window"};
  for (std::size_t i = 0; i < 3; ++i)
    for (const char* part : {"", "_fitted", "_envelope"}) cols.push_back(response_column(h, i, part));
  CsvTable csv(folder / (stem + ".csv"), cols);
  const auto shown = [&](std::size_t i, double v) { return h.rotation[i] ? v * 180.0 / M_PI : v; };
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    const bool in = k < h.window;
    csv.number(h.t[k]).number(in ? 1 : 0);
    for (std::size_t i = 0; i < 3; ++i) {
      csv.number(shown(i, h.response[i][k]));
      if (in) csv.number(shown(i, h.fitted[i][k])).number(shown(i, h.envelope[i][k]));
      else csv.text("").text("");
    }
    csv.end_row();
  }
  csv.write();

  render::ResponsePlotData d;
  d.mode = m.mode;
  d.name = name;
  d.V = m.V;
  d.t = h.t;
  d.window = h.window;
  for (std::size_t i = 0; i < 3; ++i) {
    render::ResponseChannel c;
    c.label = response_label(h, i);
    for (double v : h.response[i]) c.response.push_back(shown(i, v));
    for (double v : h.fitted[i]) c.fitted.push_back(shown(i, v));
    for (double v : h.envelope[i]) c.envelope.push_back(shown(i, v));
    d.channels.push_back(std::move(c));
  }
  d.report = m.report;
  d.linearized = m.linearized;
  if (m.fitted_ok) {
    d.fitted = m.fit.root;
    d.spread_re = m.fit.uncertainty_re;
    d.spread_im = m.fit.uncertainty_im;
  }
  d.note = note;
  render::write_response_plot(d, {}, folder / stem);
}

// The response history of each mode whose simulation ran, in the order of `points` and
// their modes (computed once: for the poles' terms and the response files).
std::vector<std::optional<sim::ResponseHistory>> response_histories(
    const std::vector<CheckedPoint>& points) {
  std::vector<std::optional<sim::ResponseHistory>> out;
  for (const auto& [axis, pt, physical] : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      out.emplace_back();
      if (!m.record_t.empty()) out.back() = sim::response_history(m, axis);
    }
  return out;
}

// One case's crosscheck.json document; `histories` from response_histories(points).
json check_json(const CrosscheckRequest& request, const CheckCase& k,
                const std::vector<CheckedPoint>& points, const sim::CrosscheckSettings& settings,
                const std::vector<std::optional<sim::ResponseHistory>>& histories) {
  const CaseConfig& c = k.c;
  json rows = json::array();
  std::size_t next = 0;
  for (const auto& [axis, pt, physical] : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      const std::optional<sim::ResponseHistory>& history = histories[next++];
      const bool weak_mac = weak(m.mac);
      const auto found = physical.find(m.mode);
      const std::string name = found == physical.end() ? std::string() : found->second;
      json fitted = nullptr;
      if (m.fitted_ok)
        fitted = {{"re", m.fit.root.real()},
                  {"im", m.fit.root.imag()},
                  {"spread", {{"re", m.fit.uncertainty_re}, {"im", m.fit.uncertainty_im}}},
                  {"window", {m.window_begin, m.window_end}},
                  {"amplitude_deg", m.amplitude_deg},
                  {"peak_amplitude_deg", m.peak_amplitude_deg},
                  {"normalising_coordinate", m.normalising},
                  {"residual_rms", m.fit.residual_rms},
                  {"samples", m.fit.samples},
                  {"model_order", m.fit.model_order},
                  {"poles", history ? poles_json(m, *history) : json::array()}};
      json row = {{"V", m.V},
                  {"mode", m.mode},
                  {"name", name},
                  {"axis", linear::axis_name(axis)},
                  {"report", complex_json(m.report)},
                  {"consistent", complex_json(m.consistent)},
                  {"linearized", complex_json(m.linearized)},
                  {"fitted", fitted},
                  {"mac", m.mac},
                  {"weak_mac", weak_mac},
                  {"relative_difference",
                   {{"linearized_vs_consistent", m.rel_linearized_consistent},
                    {"linearized_vs_report", m.rel_linearized_report},
                    {"fitted_vs_linearized", m.fitted_ok ? json(m.rel_fitted_linearized) : json()}}},
                  {"level1", verdict(m.level1_applicable, m.level1_pass)},
                  {"level2", verdict(m.fitted_ok, m.level2_pass)}};
      if (!m.fitted_ok && settings.fit) row["fit_failure"] = m.fit_failure;
      if (history) row["response"] = response_entry(m, *history);
      rows.push_back(row);
    }
  json axes = json::array();
  for (const Axis a : k.axes) axes.push_back(linear::axis_name(a));
  json j = {
      {"kytoon", {{"version", kVersion}}},
      {"case", {{"title", c.title}, {"source", c.source}, {"line", c.line}}},
      {"axes", axes},
      {"options", options_json(c.options)},
      {"model",
       {{"tether", request.tether},
        {"segments", settings.segments},
        {"added_mass", request.added_mass},
        {"aero_axes", linear::option_name(settings.aero_axes)},
        {"amplitude_deg", settings.amplitude_deg},
        {"max_amplitude_deg", settings.max_amplitude_deg},
        {"decay_floor", settings.decay_floor},
        {"periods", settings.periods},
        {"relative_tolerance", settings.relative_tolerance},
        {"absolute_tolerance", settings.absolute_tolerance}}},
      {"tolerances",
       {{"level1", sim::kLevel1Tolerance},
        {"level2", sim::kLevel2Tolerance},
        {"weak_mac", sim::kWeakMac},
        {"meaning", "relative to |lambda|: level 1 linearized vs consistent (quasi-static "
                    "tether, report added mass only), level 2 fitted vs linearized; a match "
                    "with a MAC below weak_mac is flagged weak_mac"}}},
      {"modes", rows}};
  return j;
}

// Writes one case's cross-check into `folder` (existing), shown to the user as `shown`;
// returns the text to print once the result is in place.
std::string write_check(const CrosscheckRequest& request, const CheckCase& k,
                        const std::vector<CheckedPoint>& points,
                        const sim::CrosscheckSettings& settings, const fs::path& folder,
                        const fs::path& shown, bool show_progress) {
  const CaseConfig& c = k.c;
  CsvTable csv(folder / "crosscheck.csv",
               {"V", "mode", "name", "axis", "report_re", "report_im", "consistent_re", "consistent_im",
                "linearized_re", "linearized_im", "fitted_re", "fitted_im", "fitted_re_spread",
                "fitted_im_spread", "window_begin", "window_end", "amplitude_deg",
                "peak_amplitude_deg", "mac", "weak_mac", "rel_linearized_consistent",
                "rel_linearized_report", "rel_fitted_linearized", "level1", "level2"});
  std::string table, weak_lines;
  int responses = 0;
  // Each mode's response table and plot, written after the loop, in parallel: mode, its
  // response history, physical name, the plot's note.
  struct ResponseJob {
    const sim::CrosscheckMode* mode;
    const sim::ResponseHistory* history;
    std::string name, note;
  };
  const std::vector<std::optional<sim::ResponseHistory>> histories = response_histories(points);
  std::size_t next = 0;
  std::vector<ResponseJob> response_jobs;
  const auto z = [](Complex r) { return fmt::format("{:9.5f}{:+9.5f}i", r.real(), r.imag()); };
  for (const auto& [axis, pt, physical] : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      const bool weak_mac = weak(m.mac);
      const auto found = physical.find(m.mode);
      const std::string name = found == physical.end() ? std::string() : found->second;
      // The record of the perturbed simulation, when it ran: for the response files.
      const std::optional<sim::ResponseHistory>& history = histories[next++];
      csv.number(m.V).text(m.mode).text(name).text(linear::axis_name(axis));
      for (Complex r : {m.report, m.consistent, m.linearized}) csv.number(r.real()).number(r.imag());
      if (m.fitted_ok) {
        csv.number(m.fit.root.real()).number(m.fit.root.imag());
        csv.number(m.fit.uncertainty_re).number(m.fit.uncertainty_im);
        csv.number(m.window_begin).number(m.window_end);
        csv.number(m.amplitude_deg).number(m.peak_amplitude_deg);
      } else {
        for (int i = 0; i < 8; ++i) csv.text("");
      }
      csv.number(m.mac).text(weak_mac ? "true" : "false");
      csv.number(m.rel_linearized_consistent).number(m.rel_linearized_report);
      if (m.fitted_ok) csv.number(m.rel_fitted_linearized);
      else csv.text("");
      const std::string l1 = verdict(m.level1_applicable, m.level1_pass);
      const std::string l2 = verdict(m.fitted_ok, m.level2_pass);
      csv.text(l1).text(l2);
      csv.end_row();
      if (history)
        response_jobs.push_back({&m, &*history, name,
                                 fmt::format("{:g} deg perturbation of {}, {} tether; {}",
                                             m.amplitude_deg, m.normalising, request.tether,
                                             c.title)});
      table += fmt::format("  {:5g}  {:24s} {}  {}  {}  {:6.4f}{}  {}   {:>4s} {:>4s}\n", m.V,
                           linear::describe_mode(name, m.mode), z(m.report), z(m.consistent), z(m.linearized), m.mac,
                           weak_mac ? "!" : " ",
                           m.fitted_ok ? z(m.fit.root) : std::string(19, '-'), l1, l2);
      if (weak_mac)
        weak_lines += fmt::format(
            "  ! weak match: {} at {:g} m/s, MAC {:.4f} < {:g}: the linearized mode {} has "
            "another shape than the linear module's {} (read its row with care)\n",
            linear::describe_mode(name, m.mode), m.V, m.mac, sim::kWeakMac,
            root_text(m.linearized), root_text(m.report));
    }
  csv.write();
  std::vector<render::CrosscheckPlotRow> plot_rows;
  for (const auto& [axis, pt, physical] : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      render::CrosscheckPlotRow row;
      row.V = m.V;
      row.mode = m.mode;
      const auto found = physical.find(m.mode);
      row.name = found == physical.end() ? std::string() : found->second;
      row.axis = k.axes.size() > 1 ? std::string(linear::axis_name(axis)) : std::string();
      row.report = m.report;
      row.linearized = m.linearized;
      if (m.fitted_ok) {
        row.fitted = m.fit.root;
        row.fitted_spread_re = m.fit.uncertainty_re;
        row.fitted_spread_im = m.fit.uncertainty_im;
      }
      plot_rows.push_back(row);
    }
  render::CrosscheckPlotOptions po;
  po.title = fmt::format("{}, {}", c.title, axes_text(k.axes));
  po.subtitle = fmt::format("linear module against the nonlinear model: {} tether ({} segments), "
                            "{} added mass, {}-axis aerodynamics, {} deg perturbation",
                            request.tether, settings.segments, request.added_mass,
                            linear::option_name(settings.aero_axes), settings.amplitude_deg);
  render::write_crosscheck_plot(plot_rows, po, folder / "crosscheck");
  {
    // Independent files: one task each over the machine's cores, after the chart above has
    // set up cairo and its fonts on this thread; the first failure in row order is the one
    // reported.
    models::parallel_for(response_jobs.size(), static_cast<unsigned>(request.threads),
                         [&](std::size_t i) {
                           const ResponseJob& job = response_jobs[i];
                           write_response(*job.mode, *job.history, job.name, job.note, folder);
                         });
    responses = static_cast<int>(response_jobs.size());
  }
  const json j = check_json(request, k, points, settings, histories);
  write_text_file(folder / "crosscheck.json", j.dump(2) + "\n");
  std::string movies;
  if (request.render)
    for (const auto& [axis, pt, physical] : points)
      for (const sim::CrosscheckMode& m : pt.modes) {
        if (m.response.size() < 2) {
          movies += fmt::format("  no movie of {} at {:g} m/s: {}\n", m.mode, m.V, m.fit_failure);
          continue;
        }
        const double T = m.response.back().t;
        std::vector<double> times;
        for (int i = 0; i / request.movie.fps <= T + 1e-9; ++i) times.push_back(i / request.movie.fps);
        const auto [solid, ghost] = crosscheck_motions(m, pt.linearization.equilibrium, times);
        const fs::path movie = folder / fmt::format("movie-{}-V{}", m.mode, m.V);
        fs::create_directories(movie);
        movies += fmt::format("  movie of {} at {:g} m/s: {}\n", m.mode, m.V,
                              write_movie(movie, c.params, solid, &ghost, request.movie, {},
                                          show_progress));
      }
  const std::string header =
      fmt::format("  {:>5}  {:24s} {:^19}  {:^19}  {:^19}  {:^7}  {:^19}   {:>4} {:>4}\n", "V", "mode",
                  "report (1/s)", "consistent (1/s)", "linearized (1/s)", "MAC", "fitted (1/s)",
                  "L1", "L2");
  return fmt::format(
      "{}\n  cross-check, {} {}, {} tether ({} segments), {} added mass, {}-axis "
      "aerodynamics, {} deg perturbation; results in {}/\n{}{}{}"
      "  report: the linear module with the case's options ({}-axis aerodynamics, {} "
      "pitch-rate drag);\n  consistent: the same in the nonlinear model's aerodynamic axes, "
      "with the pitch rate's drag;\n  MAC: of the linearized and the linear mode vectors (! "
      "below {:g}: a weak match);\n  L1: linearized vs consistent within {:g} %, L2: fitted vs "
      "linearized within {:g} % (docs/validation.md)\n{}{}",
      c.title, axes_text(k.axes), k.axes.size() > 1 ? "axes" : "axis", request.tether,
      settings.segments, request.added_mass, linear::option_name(settings.aero_axes),
      settings.amplitude_deg, shown.string(), header, table, weak_lines,
      linear::option_name(c.options.aero_axes), linear::option_name(c.options.pitch_rate_drag),
      sim::kWeakMac, 100 * sim::kLevel1Tolerance, 100 * sim::kLevel2Tolerance,
      responses == 0 ? std::string()
                     : fmt::format("  the nonlinear response and its fit: response-<mode>-V<speed>"
                                   ".csv and .png ({} mode{})\n",
                                   responses, responses == 1 ? "" : "s"),
      movies);
}

// Where a command writes each chosen case: the result folder itself for one case, its case
// folder with --case all.
std::string case_folder(const CheckCases& cases, std::size_t k) {
  return cases.choice.all ? case_folder_name(cases.choice.indices[k] + 1, cases.cases[k].c.title)
                          : std::string();
}

json case_entry(const CheckCases& cases, std::size_t k) {
  const CaseConfig& c = cases.cases[k].c;
  const std::string rel = case_folder(cases, k);
  return case_index_entry(rel, {c.title, c.source, c.line, rel});
}

}  // namespace

json crosscheck_case(const CrosscheckRequest& request, CaseConfig c) {
  const CheckCase k = with_overrides(request, std::move(c));
  check_overrides_used(request.sets, parameter_use(request, k, false), request.input);
  validate_case(k.c);
  const std::vector<double> speeds = requested_speeds(request);
  sim::CrosscheckSettings settings = settings_of(request);
  settings.aero_axes = nonlinear_aero_axes(request, k.c);
  const std::vector<CheckedPoint> points = check_case(request, k, speeds, settings, false);
  return check_json(request, k, points, settings, response_histories(points));
}

void run_crosscheck_command(const CrosscheckRequest& request, std::ostream& out,
                            bool show_progress) {
  const CheckCases cases = load_cases(request, false);
  if (!cases.choice.note.empty()) out << cases.choice.note << "\n";
  const std::vector<double> speeds = requested_speeds(request);
  const sim::CrosscheckSettings common = settings_of(request);
  if (request.render) {
    if (!common.fit)
      throw InputError("command line", 0, "--render", "a movie needs the simulation: drop --no-fit");
    validate(request.movie);
  }
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") /
                                         (fs::path(request.input).stem().string() + "-crosscheck");
  check_output_folder(dir, ResultKind::crosscheck, request.force);

  std::vector<sim::CrosscheckSettings> settings;
  std::vector<std::vector<CheckedPoint>> points;
  for (const CheckCase& k : cases.cases) {
    sim::CrosscheckSettings s = common;
    s.aero_axes = nonlinear_aero_axes(request, k.c);
    s.keep_response = request.render;
    points.push_back(check_case(request, k, speeds, s, show_progress));
    settings.push_back(s);
  }

  StagedDirectory staged(dir, ResultKind::crosscheck, request.force);
  std::string printed;
  json index = json::array();
  for (std::size_t k = 0; k < cases.cases.size(); ++k) {
    const std::string rel = case_folder(cases, k);
    fs::create_directories(staged.path() / rel);
    printed += write_check(request, cases.cases[k], points[k], settings[k], staged.path() / rel,
                           rel.empty() ? dir : dir / rel, show_progress);
    index.push_back(case_entry(cases, k));
  }
  if (cases.choice.all) write_case_index(staged.path(), index);
  staged.commit();
  out << printed;
}

namespace {

// A linearized mode matched to one of the linear module's.
struct Match {
  std::string mode;
  std::string name;  // physical
  Complex report;
  double mac;
  Eigen::Vector3cd ratio;
};

// One case linearized at V: the linearization, each eigenvalue's match (if any), the states'
// names, the tables' rows and the linearization.json document.
struct Linearized {
  sim::Linearization lin;
  sim::CrosscheckSettings settings;
  std::vector<std::optional<Match>> match;  // per eigenvalue
  std::vector<std::string> state_names;
  std::vector<Eigen::Matrix<Complex, 6, 1>> vectors;  // balloon coordinates, scaled
  std::vector<std::string> axes;                      // per eigenvalue
  json document;
};

Linearized linearize_at(const CrosscheckRequest& request, const CheckCase& k, double V) {
  const CaseConfig& c = k.c;
  sim::CrosscheckSettings settings = settings_of(request);
  settings.aero_axes = nonlinear_aero_axes(request, c);
  const sim::SystemConfig sc = sim::crosscheck_system(settings, c.options.cm_alphadot, V);
  std::optional<sim::TetheredSystem> system_holder;
  std::optional<sim::Linearization> lin_holder;
  try {
    system_holder.emplace(c.params, c.aero, sc);
    lin_holder.emplace(sim::linearize(*system_holder));
  } catch (const InputError& e) {
    throw model_input_error(e, c);
  }
  const sim::Linearization& lin = *lin_holder;
  const double length = c.params.CBAR / 2.0;

  // The linear module's modes of the run's axes, matched.
  std::vector<std::optional<Match>> match(static_cast<std::size_t>(lin.size()));
  for (const Axis axis : k.axes) {
    const SpeedModes modes = mode_names(c, axis, {V}).front();
    const auto& names = modes.names;
    const auto mm = sim::match_modes(lin, axis, modes.point.model.system, modes.roots, length);
    for (std::size_t i = 0; i < mm.size(); ++i)
      match[static_cast<std::size_t>(mm[i].index)] =
          Match{names[i], modes.physical[i], mm[i].report, mm[i].mac, mm[i].linearized_ratio};
  }

  const std::vector<std::string> q = {"x", "y", "z", "phi", "theta", "psi"};
  std::vector<std::string> state_names = q;
  for (const auto& n : q) state_names.push_back(n + "_dot");
  for (int i = 12; i < lin.size(); ++i) state_names.push_back(fmt::format("tether_{}", i - 12));
  std::vector<Eigen::Matrix<Complex, 6, 1>> vectors;
  std::vector<std::string> axes;
  json modes = json::array();
  for (int i = 0; i < lin.size(); ++i) {
    const Complex l = lin.eigenvalues(i);
    const double lon = lin.axis_fraction(i, Axis::longitudinal, length);
    const std::string ax = lon > 0.5 ? "longitudinal" : "lateral";
    // The balloon's six coordinates, scaled so the largest weighted one is 1.
    Eigen::Matrix<Complex, 6, 1> v = lin.eigenvectors.col(i).head<6>();
    int big = 0;
    Eigen::Matrix<double, 6, 1> w;
    for (int j = 0; j < 6; ++j) w(j) = std::abs(v(j)) * (j >= 3 ? length : 1.0);
    w.maxCoeff(&big);
    if (std::abs(v(big)) > 0.0) v /= v(big);
    vectors.push_back(v);
    axes.push_back(ax);
    const auto& m = match[static_cast<std::size_t>(i)];
    json vec = json::object();
    for (int j = 0; j < 6; ++j) vec[q[static_cast<std::size_t>(j)]] = complex_json(v(j));
    json row = {{"index", i}, {"lambda", complex_json(l)}, {"axis", ax}, {"vector", vec}};
    if (m) {
      row["mode"] = m->mode;
      row["name"] = m->name;
      row["report"] = complex_json(m->report);
      row["mac"] = m->mac;
      row["weak_mac"] = weak(m->mac);
      row["tape8_ratios"] = {complex_json(m->ratio(0)), complex_json(m->ratio(1)),
                             complex_json(m->ratio(2))};
    }
    modes.push_back(row);
  }
  const auto& eq = lin.equilibrium;
  json matched_axes = json::array();
  for (const Axis a : k.axes) matched_axes.push_back(linear::axis_name(a));
  json j = {{"kytoon", {{"version", kVersion}}},
            {"case", {{"title", c.title}, {"source", c.source}, {"line", c.line}}},
            {"V", V},
            {"options", options_json(c.options)},
            {"model",
             {{"tether", request.tether},
              {"segments", settings.segments},
              {"added_mass", request.added_mass},
              {"aero_axes", linear::option_name(settings.aero_axes)}}},
            {"matching", {{"axes", matched_axes}, {"weak_mac", sim::kWeakMac}}},
            {"equilibrium",
             {{"trim_pitch_deg", eq.pitch * 180.0 / M_PI},
              {"cm", {eq.cm_E.x(), eq.cm_E.y(), eq.cm_E.z()}},
              {"residual", lin.residual},
              {"residual_bound", sim::kEquilibriumResidualBound}}},
            {"state", state_names},
            {"eigenvalues", modes}};
  return Linearized{std::move(lin_holder).value(), settings, std::move(match), state_names,
                    std::move(vectors), std::move(axes), std::move(j)};
}

// Linearizes one case at V into `folder` (existing), shown as `shown`; returns the text to
// print once the result is in place.
std::string linearize_case(const CrosscheckRequest& request, const CheckCase& k, double V,
                           const fs::path& folder, const fs::path& shown) {
  const CaseConfig& c = k.c;
  const Linearized run = linearize_at(request, k, V);
  const sim::Linearization& lin = run.lin;
  const sim::CrosscheckSettings& settings = run.settings;
  const std::vector<std::optional<Match>>& match = run.match;
  const std::vector<std::string>& state_names = run.state_names;
  const std::vector<std::string> q = {"x", "y", "z", "phi", "theta", "psi"};
  {
    std::vector<std::string> cols = {"row"};
    cols.insert(cols.end(), state_names.begin(), state_names.end());
    CsvTable m(folder / "state_matrix.csv", cols);
    for (int i = 0; i < lin.size(); ++i) {
      m.text(state_names[static_cast<std::size_t>(i)]);
      for (int j = 0; j < lin.size(); ++j) m.number(lin.state_matrix(i, j));
      m.end_row();
    }
    m.write();
  }
  std::vector<std::string> cols = {"index",     "re",        "im",  "axis",    "mode", "name",
                                   "report_re", "report_im", "mac", "weak_mac"};
  for (const auto& n : q) {
    cols.push_back(n + "_re");
    cols.push_back(n + "_im");
  }
  CsvTable ev(folder / "eigenvalues.csv", cols);
  for (int i = 0; i < lin.size(); ++i) {
    const Complex l = lin.eigenvalues(i);
    const auto& m = match[static_cast<std::size_t>(i)];
    ev.number(i).number(l.real()).number(l.imag()).text(run.axes[static_cast<std::size_t>(i)]);
    if (m)
      ev.text(m->mode).text(m->name).number(m->report.real()).number(m->report.imag()).number(m->mac)
          .text(weak(m->mac) ? "true" : "false");
    else
      ev.text("").text("").text("").text("").text("").text("");
    const auto& v = run.vectors[static_cast<std::size_t>(i)];
    for (int j = 0; j < 6; ++j) ev.number(v(j).real()).number(v(j).imag());
    ev.end_row();
  }
  ev.write();
  write_text_file(folder / "linearization.json", run.document.dump(2) + "\n");
  // The matched modes by name (longitudinal first), then the others.
  std::vector<int> order;
  for (int i = 0; i < lin.size(); ++i)
    if (match[static_cast<std::size_t>(i)]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const std::string &x = match[static_cast<std::size_t>(a)]->mode,
                      &y = match[static_cast<std::size_t>(b)]->mode;
    return std::pair(x.rfind("long", 0) != 0, x) < std::pair(y.rfind("long", 0) != 0, y);
  });
  std::string table, weak_lines;
  int shown_count = 0;  // the matched eigenvalues and their conjugates
  for (const int i : order) {
    shown_count += lin.eigenvalues(i).imag() == 0.0 ? 1 : 2;
    const auto& m = match[static_cast<std::size_t>(i)];
    const Complex l = lin.eigenvalues(i);
    const bool w = weak(m->mac);
    table += fmt::format("  {:24s} {:10.5f}{:+10.5f}i   report {:10.5f}{:+10.5f}i   MAC {:.4f}{}\n",
                         linear::describe_mode(m->name, m->mode), l.real(), l.imag(), m->report.real(), m->report.imag(), m->mac,
                         w ? " !" : "");
    if (w)
      weak_lines += fmt::format(
          "  ! weak match: {}, MAC {:.4f} < {:g}: the linearized mode {} has another shape than "
          "the linear module's {} (read it with care)\n",
          linear::describe_mode(m->name, m->mode), m->mac, sim::kWeakMac, root_text(l),
          root_text(m->report));
  }
  // The others: the tether's (its node states beyond the balloon's 12) and, when one axis is
  // matched, the other axis's.
  std::string rest;
  if (shown_count < lin.size()) {
    const int tether = lin.size() - 12;
    std::vector<std::string> whose;
    if (k.axes.size() == 1)
      whose.push_back(fmt::format("the {} axis's (not matched: give --axis both)",
                                  axes_text({k.axes.front() == Axis::longitudinal ? Axis::lateral
                                                                                  : Axis::longitudinal})));
    if (tether > 0) whose.push_back("the tether's");
    rest = fmt::format("  ({} further eigenvalues{}{})\n", lin.size() - shown_count,
                       whose.empty() ? "" : ": ", fmt::join(whose, " and "));
  }
  return fmt::format(
      "{}\n  linearized at V = {:g} m/s ({} tether, {} segments, {} added mass, {}-axis "
      "aerodynamics): {} states, equilibrium residual {:.2g}; matched to the linear module's "
      "{} modes; results in {}/\n{}{}{}",
      c.title, V, request.tether, settings.segments, request.added_mass,
      linear::option_name(settings.aero_axes), lin.size(), lin.residual, axes_text(k.axes),
      shown.string(), table, weak_lines, rest);
}

}  // namespace

LinearizationRun linearization_case(const CrosscheckRequest& request, CaseConfig c) {
  const CheckCase k = with_overrides(request, std::move(c));
  check_overrides_used(request.sets, parameter_use(request, k, true), request.input);
  validate_case(k.c);
  const std::vector<double> speeds = requested_speeds(request);
  if (speeds.size() != 1)
    throw InputError("command line", 0, "--speed", "linearize takes one speed");
  Linearized run = linearize_at(request, k, speeds.front());
  return LinearizationRun{std::move(run.lin), std::move(run.state_names), std::move(run.document)};
}

void run_linearize_command(const CrosscheckRequest& request, std::ostream& out) {
  const CheckCases cases = load_cases(request, true);
  if (!cases.choice.note.empty()) out << cases.choice.note << "\n";
  const std::vector<double> speeds = requested_speeds(request);
  if (speeds.size() != 1)
    throw InputError("command line", 0, "--speed", "linearize takes one speed");
  settings_of(request);  // checks the options before any work
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") /
                                         (fs::path(request.input).stem().string() + "-linearization");
  StagedDirectory staged(dir, ResultKind::linearize, request.force);
  std::string printed;
  json index = json::array();
  for (std::size_t k = 0; k < cases.cases.size(); ++k) {
    const std::string rel = case_folder(cases, k);
    fs::create_directories(staged.path() / rel);
    printed += linearize_case(request, cases.cases[k], speeds.front(), staged.path() / rel,
                              rel.empty() ? dir : dir / rel);
    index.push_back(case_entry(cases, k));
  }
  if (cases.choice.all) write_case_index(staged.path(), index);
  staged.commit();
  out << printed;
}

}  // namespace kytoon::app
