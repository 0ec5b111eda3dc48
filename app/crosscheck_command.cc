#include "app/crosscheck_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/output_files.h"
#include "app/render_motion.h"
#include "app/scenario_file.h"
#include "app/simulate_command.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "app/version.h"
#include "linear/mode_tracking.h"
#include "linear/sweep.h"
#include "models/errors.h"
#include "render/crosscheck_plot.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using linear::Axis;
using sim::Complex;

namespace {

Axis parse_axis(const std::string& s) {
  if (s == "longitudinal") return Axis::longitudinal;
  if (s == "lateral") return Axis::lateral;
  throw InputError("command line", 0, "--axis",
                   fmt::format("expected longitudinal or lateral, got '{}'", s));
}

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
    for (int k = 0; a + k * d <= b + 1e-9 * d; ++k) v.push_back(a + k * d);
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
// and the checked ones (names are those of the case's own sweep from its first speed on),
// and the name of the least-stable mode (largest Re) there.
struct SpeedModes {
  std::vector<std::string> names;  // of the roots with Im >= 0, linear::SpeedPoint::modes order
  std::vector<Complex> roots;      // parallel to names
  std::string least_stable;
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
  const auto tracking =
      linear::track_modes(linear::sweep_modes(ax, sweep.equilibria, linear::balloon_mode_weights(axis, c.params)),
                          linear::balloon_tracking_problem(axis, c.params, c.aero, c.options));
  std::vector<SpeedModes> out;
  for (double V : checked) {
    const auto it = std::find_if(speeds.begin(), speeds.end(),
                                 [&](double s) { return std::abs(s - V) <= 1e-9 * V; });
    const auto s = static_cast<std::size_t>(it - speeds.begin());
    SpeedModes m;
    m.point = ax.points[s];
    double largest = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 6; ++k) {
      const Complex r = ax.points[s].eigen.roots[static_cast<std::size_t>(k)];
      if (r.imag() < 0.0) continue;
      m.names.push_back(tracking.names[static_cast<std::size_t>(tracking.branch_of[s][k])]);
      m.roots.push_back(r);
      if (r.real() > largest) largest = r.real(), m.least_stable = m.names.back();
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
      {"speed", "--speed"}};
  if (const auto it = options.find(e.key()); it != options.end())
    return InputError("command line", 0, it->second, e.detail());
  const auto it = c.set_at.find(e.key());
  return InputError(c.source, it == c.set_at.end() ? c.line : it->second, e.key(), e.detail());
}

CaseConfig load_case(const CrosscheckRequest& r) {
  std::vector<CaseConfig> cases = load_input(r.input);
  CaseConfig c = cases.front();
  for (const auto& s : r.sets) apply_parameter_override(s, c);
  validate_case(c);
  return c;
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

}  // namespace

void run_crosscheck_command(const CrosscheckRequest& request, std::ostream& out,
                            bool show_progress) {
  const CaseConfig c = load_case(request);
  const Axis axis = parse_axis(request.axis);
  const std::vector<double> speeds = requested_speeds(request);
  sim::CrosscheckSettings settings = settings_of(request);
  settings.aero_axes = nonlinear_aero_axes(request, c);
  if (request.render) {
    if (!settings.fit)
      throw InputError("command line", 0, "--render", "a movie needs the simulation: drop --no-fit");
    validate(request.movie);
    settings.keep_response = true;
  }
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") /
                                         (fs::path(request.input).stem().string() + "-crosscheck");
  check_output_folder(dir, ResultKind::crosscheck, request.force);
  const auto modes = mode_names(c, axis, speeds);

  std::vector<sim::CrosscheckPoint> points;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (show_progress)
      std::cerr << fmt::format("\r  cross-checking V = {:g} m/s ({} of {})", speeds[i], i + 1,
                               speeds.size())
                << std::flush;
    try {
      std::vector<std::string> wanted;
      if (request.mode == "least-stable") {
        wanted.push_back(modes[i].least_stable);
      } else if (const auto root = parse_root(request.mode)) {
        // The mode whose linear root is nearest (conjugates count as the same mode).
        const Complex z(root->real(), std::abs(root->imag()));
        std::size_t best = 0;
        for (std::size_t k = 1; k < modes[i].roots.size(); ++k)
          if (std::abs(modes[i].roots[k] - z) < std::abs(modes[i].roots[best] - z)) best = k;
        wanted.push_back(modes[i].names[best]);
      } else if (request.mode != "all") {
        wanted.push_back(request.mode);
      }
      points.push_back(sim::crosscheck_point(c.params, c.aero, axis, speeds[i], c.options,
                                             modes[i].names, wanted, settings));
    } catch (const InputError& e) {
      throw model_input_error(e, c);
    }
  }
  if (show_progress) std::cerr << "\n";

  StagedDirectory staged(dir, ResultKind::crosscheck, request.force);
  CsvTable csv(staged.path() / "crosscheck.csv",
               {"V", "mode", "report_re", "report_im", "consistent_re", "consistent_im",
                "linearized_re", "linearized_im", "fitted_re", "fitted_im", "fitted_re_spread",
                "fitted_im_spread", "window_begin", "window_end", "amplitude_deg",
                "peak_amplitude_deg", "mac", "rel_linearized_consistent", "rel_linearized_report",
                "rel_fitted_linearized", "level1", "level2"});
  json rows = json::array();
  std::string table;
  for (const auto& pt : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      csv.number(m.V).text(m.mode);
      for (Complex z : {m.report, m.consistent, m.linearized}) csv.number(z.real()).number(z.imag());
      json fitted = nullptr;
      if (m.fitted_ok) {
        csv.number(m.fit.root.real()).number(m.fit.root.imag());
        csv.number(m.fit.uncertainty_re).number(m.fit.uncertainty_im);
        csv.number(m.window_begin).number(m.window_end);
        csv.number(m.amplitude_deg).number(m.peak_amplitude_deg);
        fitted = {{"re", m.fit.root.real()},
                  {"im", m.fit.root.imag()},
                  {"spread", {{"re", m.fit.uncertainty_re}, {"im", m.fit.uncertainty_im}}},
                  {"window", {m.window_begin, m.window_end}},
                  {"amplitude_deg", m.amplitude_deg},
                  {"peak_amplitude_deg", m.peak_amplitude_deg},
                  {"normalising_coordinate", m.normalising},
                  {"residual_rms", m.fit.residual_rms},
                  {"samples", m.fit.samples}};
      } else {
        for (int k = 0; k < 8; ++k) csv.text("");
      }
      csv.number(m.mac).number(m.rel_linearized_consistent).number(m.rel_linearized_report);
      if (m.fitted_ok) csv.number(m.rel_fitted_linearized);
      else csv.text("");
      const std::string l1 = verdict(m.level1_applicable, m.level1_pass);
      const std::string l2 = verdict(m.fitted_ok, m.level2_pass);
      csv.text(l1).text(l2);
      csv.end_row();
      json row = {{"V", m.V},
                  {"mode", m.mode},
                  {"report", complex_json(m.report)},
                  {"consistent", complex_json(m.consistent)},
                  {"linearized", complex_json(m.linearized)},
                  {"fitted", fitted},
                  {"mac", m.mac},
                  {"relative_difference",
                   {{"linearized_vs_consistent", m.rel_linearized_consistent},
                    {"linearized_vs_report", m.rel_linearized_report},
                    {"fitted_vs_linearized", m.fitted_ok ? json(m.rel_fitted_linearized) : json()}}},
                  {"level1", l1},
                  {"level2", l2}};
      if (!m.fitted_ok && settings.fit) row["fit_failure"] = m.fit_failure;
      rows.push_back(row);
      const auto z = [](Complex r) { return fmt::format("{:9.5f}{:+9.5f}i", r.real(), r.imag()); };
      table += fmt::format("  {:5g}  {:8s} {}  {}  {}   {:>4s} {:>4s}\n", m.V, m.mode, z(m.report),
                           z(m.linearized), m.fitted_ok ? z(m.fit.root) : std::string(20, '-') + " ",
                           l1, l2);
    }
  csv.write();
  std::vector<render::CrosscheckPlotRow> plot_rows;
  for (const auto& pt : points)
    for (const sim::CrosscheckMode& m : pt.modes) {
      render::CrosscheckPlotRow row{m.V, m.mode, m.report, m.linearized, std::nullopt,
                                    std::nullopt, std::nullopt};
      if (m.fitted_ok) {
        row.fitted = m.fit.root;
        row.fitted_spread_re = m.fit.uncertainty_re;
        row.fitted_spread_im = m.fit.uncertainty_im;
      }
      plot_rows.push_back(row);
    }
  render::CrosscheckPlotOptions po;
  po.title = fmt::format("{}, {}", c.title, linear::axis_name(axis));
  po.subtitle = fmt::format("linear module against the nonlinear model: {} tether ({} segments), "
                            "{} added mass, {}-axis aerodynamics, {} deg perturbation",
                            request.tether, settings.segments, request.added_mass,
                            linear::option_name(settings.aero_axes), settings.amplitude_deg);
  render::write_crosscheck_plot(plot_rows, po, staged.path() / "crosscheck");
  json j = {
      {"kytoon", {{"version", kVersion}}},
      {"case", {{"title", c.title}, {"source", c.source}}},
      {"axis", linear::axis_name(axis)},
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
        {"meaning", "relative to |lambda|: level 1 linearized vs consistent (quasi-static "
                    "tether, report added mass only), level 2 fitted vs linearized"}}},
      {"modes", rows}};
  write_text_file(staged.path() / "crosscheck.json", j.dump(2) + "\n");
  std::string movies;
  if (request.render)
    for (const auto& pt : points)
      for (const sim::CrosscheckMode& m : pt.modes) {
        if (m.response.size() < 2) {
          movies += fmt::format("  no movie of {} at {:g} m/s: {}\n", m.mode, m.V, m.fit_failure);
          continue;
        }
        const double T = m.response.back().t;
        std::vector<double> times;
        for (int k = 0; k / request.movie.fps <= T + 1e-9; ++k) times.push_back(k / request.movie.fps);
        const auto [solid, ghost] = crosscheck_motions(m, pt.linearization.equilibrium, times);
        const fs::path movie = staged.path() / fmt::format("movie-{}-V{:g}", m.mode, m.V);
        fs::create_directories(movie);
        movies += fmt::format("  movie of {} at {:g} m/s: {}\n", m.mode, m.V,
                              write_movie(movie, c.params, solid, &ghost, request.movie, {},
                                          show_progress));
      }
  staged.commit();
  out << fmt::format(
      "{}\n  cross-check, {} axis, {} tether ({} segments), {} added mass, {}-axis "
      "aerodynamics, {} deg perturbation; results in {}/\n"
      "      V  mode          report (1/s)          linearized (1/s)        fitted (1/s)"
      "         L1   L2\n{}"
      "  report: the linear module with the case's options ({}-axis aerodynamics, {} "
      "pitch-rate drag);\n  L1: linearized vs the linear module in the same axes with the "
      "pitch rate's drag (consistent) within {:g} %,\n  L2: fitted vs linearized within {:g} % "
      "(docs/validation.md)\n{}",
      c.title, linear::axis_name(axis), request.tether, settings.segments, request.added_mass,
      linear::option_name(settings.aero_axes), settings.amplitude_deg, dir.string(), table,
      linear::option_name(c.options.aero_axes), linear::option_name(c.options.pitch_rate_drag),
      100 * sim::kLevel1Tolerance,
      100 * sim::kLevel2Tolerance, movies);
}

void run_linearize_command(const CrosscheckRequest& request, std::ostream& out) {
  const CaseConfig c = load_case(request);
  const std::vector<double> speeds = requested_speeds(request);
  if (speeds.size() != 1)
    throw InputError("command line", 0, "--speed", "linearize takes one speed");
  const double V = speeds.front();
  sim::CrosscheckSettings settings = settings_of(request);
  settings.aero_axes = nonlinear_aero_axes(request, c);
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") /
                                         (fs::path(request.input).stem().string() + "-linearization");
  StagedDirectory staged(dir, ResultKind::linearize, request.force);
  sim::SystemConfig sc;
  sc.wind_speed = V;
  sc.tether = settings.tether;
  sc.segments = settings.segments;
  sc.dynamics.added_mass = settings.added_mass;
  sc.dynamics.cm_alphadot = c.options.cm_alphadot;
  sc.dynamics.aero_axes = settings.aero_axes;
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

  // The linear module's modes of both axes, matched.
  struct Match {
    std::string mode;
    Complex report;
    double mac;
    Eigen::Vector3cd ratio;
  };
  std::vector<std::optional<Match>> match(static_cast<std::size_t>(lin.size()));
  for (Axis axis : {Axis::longitudinal, Axis::lateral}) {
    const SpeedModes modes = mode_names(c, axis, {V}).front();
    const auto& names = modes.names;
    const auto mm = sim::match_modes(lin, axis, modes.point.model.system, modes.roots, length);
    for (std::size_t i = 0; i < mm.size(); ++i)
      match[static_cast<std::size_t>(mm[i].index)] =
          Match{names[i], mm[i].report, mm[i].mac, mm[i].linearized_ratio};
  }

  const std::vector<std::string> q = {"x", "y", "z", "phi", "theta", "psi"};
  std::vector<std::string> state_names = q;
  for (const auto& n : q) state_names.push_back(n + "_dot");
  for (int i = 12; i < lin.size(); ++i) state_names.push_back(fmt::format("tether_{}", i - 12));
  {
    std::vector<std::string> cols = {"row"};
    cols.insert(cols.end(), state_names.begin(), state_names.end());
    CsvTable m(staged.path() / "state_matrix.csv", cols);
    for (int i = 0; i < lin.size(); ++i) {
      m.text(state_names[static_cast<std::size_t>(i)]);
      for (int k = 0; k < lin.size(); ++k) m.number(lin.state_matrix(i, k));
      m.end_row();
    }
    m.write();
  }
  std::vector<std::string> cols = {"index", "re", "im", "axis", "mode", "report_re", "report_im", "mac"};
  for (const auto& n : q) {
    cols.push_back(n + "_re");
    cols.push_back(n + "_im");
  }
  CsvTable ev(staged.path() / "eigenvalues.csv", cols);
  json modes = json::array();
  for (int k = 0; k < lin.size(); ++k) {
    const Complex l = lin.eigenvalues(k);
    const double lon = lin.axis_fraction(k, Axis::longitudinal, length);
    const std::string ax = lon > 0.5 ? "longitudinal" : "lateral";
    // The balloon's six coordinates, scaled so the largest weighted one is 1.
    Eigen::Matrix<Complex, 6, 1> v = lin.eigenvectors.col(k).head<6>();
    int big = 0;
    Eigen::Matrix<double, 6, 1> w;
    for (int i = 0; i < 6; ++i) w(i) = std::abs(v(i)) * (i >= 3 ? length : 1.0);
    w.maxCoeff(&big);
    if (std::abs(v(big)) > 0.0) v /= v(big);
    ev.number(k).number(l.real()).number(l.imag()).text(ax);
    const auto& m = match[static_cast<std::size_t>(k)];
    if (m) ev.text(m->mode).number(m->report.real()).number(m->report.imag()).number(m->mac);
    else ev.text("").text("").text("").text("");
    json vec = json::object();
    for (int i = 0; i < 6; ++i) {
      ev.number(v(i).real()).number(v(i).imag());
      vec[q[static_cast<std::size_t>(i)]] = complex_json(v(i));
    }
    ev.end_row();
    json row = {{"index", k}, {"lambda", complex_json(l)}, {"axis", ax}, {"vector", vec}};
    if (m) {
      row["mode"] = m->mode;
      row["report"] = complex_json(m->report);
      row["mac"] = m->mac;
      row["tape8_ratios"] = {complex_json(m->ratio(0)), complex_json(m->ratio(1)),
                             complex_json(m->ratio(2))};
    }
    modes.push_back(row);
  }
  ev.write();
  const auto& eq = lin.equilibrium;
  json j = {{"kytoon", {{"version", kVersion}}},
            {"case", {{"title", c.title}, {"source", c.source}}},
            {"V", V},
            {"options", options_json(c.options)},
            {"model",
             {{"tether", request.tether},
              {"segments", settings.segments},
              {"added_mass", request.added_mass},
              {"aero_axes", linear::option_name(settings.aero_axes)}}},
            {"equilibrium",
             {{"trim_pitch_deg", eq.pitch * 180.0 / M_PI},
              {"cm", {eq.cm_E.x(), eq.cm_E.y(), eq.cm_E.z()}},
              {"residual", lin.residual},
              {"residual_bound", sim::kEquilibriumResidualBound}}},
            {"state", state_names},
            {"eigenvalues", modes}};
  write_text_file(staged.path() / "linearization.json", j.dump(2) + "\n");
  staged.commit();
  // The matched modes by name (longitudinal first), then the others.
  std::vector<int> order;
  for (int k = 0; k < lin.size(); ++k)
    if (match[static_cast<std::size_t>(k)]) order.push_back(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const std::string &x = match[static_cast<std::size_t>(a)]->mode,
                      &y = match[static_cast<std::size_t>(b)]->mode;
    return std::pair(x.rfind("long", 0) != 0, x) < std::pair(y.rfind("long", 0) != 0, y);
  });
  std::string table;
  int shown = 0;  // the matched eigenvalues and their conjugates
  for (int k : order) {
    shown += lin.eigenvalues(k).imag() == 0.0 ? 1 : 2;
    const auto& m = match[static_cast<std::size_t>(k)];
    const Complex l = lin.eigenvalues(k);
    table += fmt::format("  {:8s} {:10.5f}{:+10.5f}i   report {:10.5f}{:+10.5f}i   MAC {:.4f}\n",
                         m->mode, l.real(), l.imag(), m->report.real(), m->report.imag(), m->mac);
  }
  out << fmt::format(
      "{}\n  linearized at V = {:g} m/s ({} tether, {} segments, {} added mass, {}-axis "
      "aerodynamics): {} states, equilibrium residual {:.2g}; results in {}/\n{}{}",
      c.title, V, request.tether, settings.segments, request.added_mass,
      linear::option_name(settings.aero_axes), lin.size(),
      lin.residual, dir.string(), table,
      shown < lin.size()
          ? fmt::format("  ({} further eigenvalues: the tether's)\n", lin.size() - shown)
          : std::string());
}

}  // namespace kytoon::app
