#include "app/simulate_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <initializer_list>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/case_selection.h"
#include "app/hull_input.h"
#include "app/output_files.h"
#include "app/parameter_use.h"
#include "app/scenario_file.h"
#include "app/simulation_plot.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "app/version.h"
#include "models/errors.h"
#include "models/turbulence.h"
#include "models/wind.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

// One case ready to run: its parameters after --set, and the settings of the run, each
// checked.
struct SimulateCase {
  CaseConfig c;
  sim::SimulationConfig config;
  std::string tether, added_mass;
  double tether_interval = 1.0;  // s
};

// A bad value of a setting: named by the option if the command line gave it, else by the
// scenario's line and key of its [simulation] table.
[[noreturn]] void bad_setting(const SimulateRequest& request, const CaseConfig& c,
                              const std::string& option, const char* key,
                              const std::string& what) {
  if (request.given.count(option) > 0) throw InputError("command line", 0, option, what);
  const auto it = c.simulation.set_at.find(key);
  throw InputError(c.source, it == c.simulation.set_at.end() ? 0 : it->second,
                   std::string("simulation.") + key, what);
}

[[noreturn]] void bad_option(const std::string& option, const std::string& what) {
  throw InputError("command line", 0, option, what);
}

// A number of a wind option: finite and in [lo, hi] (or (lo, hi] when lo_open).
void check_number(const std::string& option, double x, double lo, double hi, bool lo_open,
                  const char* unit) {
  if (!std::isfinite(x) || (lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi))
    bad_option(option, fmt::format("expected a finite value {} {:g} and <= {:g}{}, got {}",
                                   lo_open ? ">" : ">=", lo, hi, unit, x));
}

// The wind options into the run's configuration: turbulence, profile and a discrete gust,
// each value checked and named by its option; an option its choice does not use is refused.
void apply_wind(const SimulateRequest& request, sim::SimulationConfig& config) {
  const WindRequest& w = request.wind;
  const auto given = [&](const std::string& option) { return request.given.count(option) > 0; };
  const auto refuse_unused = [&](std::initializer_list<const char*> options, const char* what) {
    for (const char* o : options)
      if (given(o)) bad_option(o, what);
  };

  // Turbulence.
  const bool turbulent = given("--turbulence") || given("--intensity");
  if (given("--turbulence") && given("--intensity"))
    bad_option("--intensity", "give a severity (--turbulence) or an intensity, not both");
  if (!turbulent)
    refuse_unused({"--spectrum", "--seed"},
                  "applies to turbulence: give --turbulence or --intensity as well");
  config.seed = w.seed;
  if (turbulent) {
    models::TurbulenceSpec spec;
    spec.spectrum = w.spectrum == "dryden"   ? models::Spectrum::dryden
                    : w.spectrum == "kaimal" ? models::Spectrum::kaimal
                                             : models::Spectrum::von_karman;
    if (given("--intensity")) {
      check_number("--intensity", w.intensity, 0.0, models::kMaxWindSpeed, true, " m/s");
      spec.severity.reset();
      spec.sigma_u = w.intensity;
    } else {
      spec.severity = w.turbulence == "severe"     ? models::Severity::severe
                      : w.turbulence == "moderate" ? models::Severity::moderate
                                                   : models::Severity::light;
    }
    config.turbulence = spec;
  }

  // The mean wind's height profile.
  models::WindProfile profile;
  profile.kind = w.profile == "power-law" ? models::ProfileKind::power_law
                 : w.profile == "log-law" ? models::ProfileKind::log_law
                                          : models::ProfileKind::uniform;
  if (profile.kind != models::ProfileKind::power_law)
    refuse_unused({"--profile-exponent"}, "applies to --profile power-law");
  if (profile.kind != models::ProfileKind::log_law)
    refuse_unused({"--roughness"}, "applies to --profile log-law");
  if (profile.kind == models::ProfileKind::uniform)
    refuse_unused({"--reference-height"}, "applies to --profile power-law or log-law");
  profile.exponent = w.profile_exponent;
  profile.roughness = w.roughness;
  profile.reference_height = w.reference_height;
  try {
    profile.validate();
  } catch (const InputError& e) {
    const std::string option = e.key() == "profile.exponent"    ? "--profile-exponent"
                               : e.key() == "profile.roughness" ? "--roughness"
                               : e.key() == "profile.reference_height" ||
                                       e.key() == "profile.floor"
                                   ? "--reference-height"
                                   : "--profile";
    bad_option(option, e.detail());
  }
  config.profile = profile;

  // A discrete gust.
  if (!given("--gust-shape")) {
    refuse_unused({"--gust-u", "--gust-v", "--gust-w", "--gust-start", "--gust-duration",
                   "--gust-frequency", "--gust-uniform"},
                  "applies to a discrete gust: give --gust-shape as well");
    return;
  }
  models::DiscreteGust g;
  g.shape = w.gust_shape == "step"   ? models::GustShape::step
            : w.gust_shape == "sine" ? models::GustShape::sine
                                     : models::GustShape::one_minus_cosine;
  if (g.shape != models::GustShape::one_minus_cosine)
    refuse_unused({"--gust-duration"}, "applies to --gust-shape 1-cosine");
  if (g.shape != models::GustShape::sine)
    refuse_unused({"--gust-frequency"}, "applies to --gust-shape sine");
  check_number("--gust-u", w.gust_u, -1000.0, 1000.0, false, " m/s");
  check_number("--gust-v", w.gust_v, -1000.0, 1000.0, false, " m/s");
  check_number("--gust-w", w.gust_w, -1000.0, 1000.0, false, " m/s");
  check_number("--gust-start", w.gust_start, -sim::kMaxDuration, sim::kMaxDuration, false, " s");
  check_number("--gust-duration", w.gust_duration, 0.0, sim::kMaxDuration, true, " s");
  check_number("--gust-frequency", w.gust_frequency, 0.0, 1000.0, true, " Hz");
  g.amplitude = Eigen::Vector3d(w.gust_u, w.gust_v, w.gust_w);
  if (g.amplitude.isZero())
    bad_option("--gust-shape", "the gust has no component: give --gust-u, --gust-v or --gust-w");
  // The along-wind speed at the gust's weakest (a sine swings both ways).
  const double V = config.wind_speed + config.disturbance.gust;
  const double lowest =
      V + (g.shape == models::GustShape::sine ? -std::abs(w.gust_u) : std::min(0.0, w.gust_u));
  if (!(lowest > 0.0))
    bad_option("--gust-u", fmt::format("the wind along the mean falls to {:g} m/s in the gust "
                                       "({:g} m/s before it): it must stay positive",
                                       lowest, V));
  g.start = w.gust_start;
  g.duration = w.gust_duration;
  g.frequency = w.gust_frequency;
  g.frozen = !w.gust_uniform;
  g.front_x = 0.0;  // at the balloon's reference point (sim::SimulationConfig::gusts)
  config.gusts = {g};
}

SimulateCase prepare_case(const SimulateRequest& request, CaseConfig c) {
  for (const auto& s : request.sets) apply_parameter_override(s, c);
  // The 6-DOF model runs both axes whatever the input's are; the speed is the run's own.
  check_overrides_used(request.sets,
                       ParameterUse{{}, {linear::Axis::longitudinal, linear::Axis::lateral},
                                    sim::AddedMass::report, false},
                       request.input);
  validate_case(c);
  // Defaults, then the scenario's [simulation] table, then the command line. Each value is
  // checked where it is read and named by its source.
  sim::SimulationConfig config;
  const SimulationSettings& ss = c.simulation;
  const sim::SimulationConfig& cli = request.config;
  const auto given = [&](const std::string& option) { return request.given.count(option) > 0; };
  const auto bad = [&](const std::string& option, const char* key, const std::string& what) {
    bad_setting(request, c, option, key, what);
  };
  struct Range {
    double lo, hi;
    bool lo_open;  // lo < x (else lo <= x)
    const char* unit;
  };
  const auto pick = [&](const char* option, const char* key, const std::optional<double>& scenario,
                        double cli_value, double& target, Range r) {
    if (given(option)) target = cli_value;
    else if (scenario) target = *scenario;
    else return;
    const double x = target;
    if (!std::isfinite(x) || (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) || !(x <= r.hi))
      bad(option, key, fmt::format("expected a finite value {} {} and <= {}{}, got {}",
                                   r.lo_open ? ">" : ">=", r.lo, r.hi, r.unit, x));
  };
  pick("--speed", "speed", ss.speed, cli.wind_speed, config.wind_speed, {0, 1000, true, " m/s"});
  pick("--duration", "duration", ss.duration, cli.duration, config.duration,
       {0, sim::kMaxDuration, true, " s"});
  pick("--output-interval", "output_interval", ss.output_interval, cli.output_interval,
       config.output_interval, {0, sim::kMaxDuration, true, " s"});
  pick("--rtol", "rtol", ss.rtol, cli.relative_tolerance, config.relative_tolerance,
       {0, 0.1, true, ""});
  pick("--atol", "atol", ss.atol, cli.absolute_tolerance, config.absolute_tolerance,
       {0, 1, true, ""});
  pick("--ea", "ea", ss.ea, cli.axial_stiffness, config.axial_stiffness, {0, 1e12, true, " N"});
  pick("--axial-damping", "axial_damping", ss.axial_damping, cli.axial_damping,
       config.axial_damping, {0, 1e12, false, " N s"});
  pick("--pitch", "disturbance.pitch_deg", ss.pitch_deg, cli.disturbance.pitch_deg,
       config.disturbance.pitch_deg, {-90, 90, false, " deg"});
  pick("--yaw", "disturbance.yaw_deg", ss.yaw_deg, cli.disturbance.yaw_deg, config.disturbance.yaw_deg,
       {-180, 180, false, " deg"});
  pick("--roll", "disturbance.roll_deg", ss.roll_deg, cli.disturbance.roll_deg,
       config.disturbance.roll_deg, {-90, 90, false, " deg"});
  pick("--gust", "disturbance.gust", ss.gust, cli.disturbance.gust, config.disturbance.gust,
       {-1000, 1000, false, " m/s"});
  double tether_interval = 1.0;
  pick("--tether-interval", "tether_interval", ss.tether_interval,
       request.tether_output_interval, tether_interval, {0, sim::kMaxDuration, true, " s"});
  if (given("--nodes")) config.segments = cli.segments;
  else if (ss.nodes) config.segments = *ss.nodes;
  if ((given("--nodes") || ss.nodes) &&
      (config.segments < 2 || config.segments > kMaxTetherSegments))
    bad("--nodes", "nodes",
        fmt::format("expected 2 to {} tether segments, got {}", kMaxTetherSegments,
                    config.segments));
  if (given("--offset")) config.disturbance.offset = cli.disturbance.offset;
  else if (ss.offset) config.disturbance.offset = {(*ss.offset)[0], (*ss.offset)[1], (*ss.offset)[2]};
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(config.disturbance.offset[k]) ||
        std::abs(config.disturbance.offset[k]) > 1e4)
      bad("--offset", "disturbance.offset",
          fmt::format("expected finite displacements of at most 1e4 m, got {} {} {}",
                      config.disturbance.offset.x(), config.disturbance.offset.y(),
                      config.disturbance.offset.z()));
  if (given("--no-hull-contact")) config.hull_contact = cli.hull_contact;
  else if (ss.hull_contact) config.hull_contact = *ss.hull_contact;
  if (given("--munk-moment")) config.dynamics.munk_moment = cli.dynamics.munk_moment;
  else if (ss.munk_moment) config.dynamics.munk_moment = *ss.munk_moment;
  if (given("--rates-at-reference-point"))
    config.dynamics.rates_at_reference_point = cli.dynamics.rates_at_reference_point;
  else if (ss.rates_at_reference_point)
    config.dynamics.rates_at_reference_point = *ss.rates_at_reference_point;
  if (given("--aero-axes")) config.dynamics.aero_axes = cli.dynamics.aero_axes;
  else config.dynamics.aero_axes = ss.aero_axes.value_or(c.options.aero_axes);
  const std::string tether = given("--tether") ? request.tether : ss.tether.value_or("quasi-static");
  const std::string added_mass =
      given("--added-mass") ? request.added_mass : ss.added_mass.value_or("report");
  if (!given("--speed") && !ss.speed)
    throw InputError(c.source, 0, "speed",
                     "the wind speed is missing: give --speed V or speed in [simulation]");
  if (!given("--duration") && !ss.duration)
    throw InputError(c.source, 0, "duration",
                     "the duration is missing: give --duration T or duration in [simulation]");
  if (config.duration / config.output_interval > static_cast<double>(sim::kMaxSamples))
    bad(given("--output-interval") || !ss.output_interval ? "--output-interval" : "--duration",
        ss.output_interval ? "output_interval" : "duration",
        fmt::format("{} s every {} s is {:.3g} samples, more than {:g}: choose a longer "
                    "output interval",
                    config.duration, config.output_interval,
                    config.duration / config.output_interval, static_cast<double>(sim::kMaxSamples)));
  if (config.duration / tether_interval * (config.segments + 1) > kMaxTetherRows)
    bad("--tether-interval", "tether_interval",
        fmt::format("{} s every {} s with {} nodes is {:.3g} rows of tether.csv, more than "
                    "{:g}: choose a longer tether interval",
                    config.duration, tether_interval, config.segments + 1,
                    config.duration / tether_interval * (config.segments + 1), kMaxTetherRows));
  if (!(config.wind_speed + config.disturbance.gust > 0.0))
    bad("--gust", "disturbance",
        fmt::format("the wind after the gust, {} + {} m/s, must be positive", config.wind_speed,
                    config.disturbance.gust));
  config.tether = tether == "dynamic" ? sim::TetherKind::dynamic : sim::TetherKind::quasi_static;
  config.dynamics.added_mass = added_mass == "body" ? sim::AddedMass::body : sim::AddedMass::report;
  config.dynamics.cm_alphadot = c.options.cm_alphadot;
  config.jacobian = request.jacobian == "difference-quotient" ? sim::JacobianKind::difference_quotient
                                                             : sim::JacobianKind::automatic;
  apply_wind(request, config);
  return SimulateCase{std::move(c), config, tether, added_mass, tether_interval};
}

// Mean, extremes, peak (largest |value - mean|) and RMS about the mean of one quantity over
// all samples.
struct Statistics {
  double mean = 0, min = 0, max = 0, peak = 0, rms = 0;
};

Statistics statistics(const std::vector<sim::Sample>& samples, double (*of)(const sim::Sample&)) {
  Statistics s;
  if (samples.empty()) return s;
  s.min = s.max = of(samples.front());
  double sum = 0;
  for (const auto& x : samples) {
    const double v = of(x);
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(samples.size());
  s.mean = sum / n;
  double squares = 0;
  for (const auto& x : samples) {
    const double d = of(x) - s.mean;
    squares += d * d;
    s.peak = std::max(s.peak, std::abs(d));
  }
  s.rms = std::sqrt(squares / n);
  return s;
}

nlohmann::json statistics_json(const Statistics& s) {
  return {{"mean", s.mean}, {"min", s.min}, {"max", s.max}, {"peak", s.peak}, {"rms", s.rms}};
}

// `x` with `decimals` decimals, never "-0.000".
std::string fixed(double x, int decimals) {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  return fmt::format("{:.{}f}", std::abs(x) < half_unit ? 0.0 : x, decimals);
}

// The response of a run (summary.json's `response`) and its lines on the terminal.
std::pair<nlohmann::json, std::string> response_summary(const std::vector<sim::Sample>& samples) {
  struct Row {
    const char* key;
    const char* name;
    const char* unit;
    int decimals;
    double (*of)(const sim::Sample&);
  };
  const Row rows[] = {
      {"pitch_deg", "pitch", "deg", 3, [](const sim::Sample& s) { return s.euler_deg.y(); }},
      {"yaw_deg", "yaw", "deg", 3, [](const sim::Sample& s) { return s.euler_deg.z(); }},
      {"roll_deg", "roll", "deg", 3, [](const sim::Sample& s) { return s.euler_deg.x(); }},
      {"tension_winch", "tension at the winch", "N", 2,
       [](const sim::Sample& s) { return s.tension_winch; }},
      {"tension_top", "tension at the balloon", "N", 2,
       [](const sim::Sample& s) { return s.tension_top; }}};
  if (samples.empty()) throw NumericalError("the simulation returned no samples");
  const sim::Sample& first = samples.front();
  const sim::Sample& last = samples.back();
  nlohmann::json j = {{"about", "mean"},
                      {"from", first.t},
                      {"to", last.t},
                      {"samples", samples.size()}};
  std::string text = fmt::format(
      "  response over t = {:g} .. {:g} s ({} samples), about the mean: peak = largest "
      "|value - mean|, RMS of value - mean\n",
      first.t, last.t, samples.size());
  for (const Row& r : rows) {
    const Statistics s = statistics(samples, r.of);
    j[r.key] = statistics_json(s);
    text += fmt::format("    {:<24}mean {:>10} {:<3}  peak {:>9} {:<3}  RMS {:>9} {}\n", r.name,
                        fixed(s.mean, r.decimals), r.unit, fixed(s.peak, r.decimals), r.unit,
                        fixed(s.rms, r.decimals), r.unit);
  }
  j["final"] = {{"t", last.t},
                {"x", last.cm_E.x()},
                {"y", last.cm_E.y()},
                {"z", last.cm_E.z()},
                {"altitude", -last.cm_E.z()},
                {"roll_deg", last.euler_deg.x()},
                {"pitch_deg", last.euler_deg.y()},
                {"yaw_deg", last.euler_deg.z()},
                {"tension_winch", last.tension_winch},
                {"tension_top", last.tension_top}};
  text += fmt::format(
      "  final state at t = {:g} s: x {} m, y {} m, altitude {} m; pitch {}, yaw {}, roll {} "
      "deg; tension {} N at the winch, {} N at the balloon\n",
      last.t, fixed(last.cm_E.x(), 3), fixed(last.cm_E.y(), 3), fixed(-last.cm_E.z(), 3),
      fixed(last.euler_deg.y(), 3), fixed(last.euler_deg.z(), 3), fixed(last.euler_deg.x(), 3),
      fixed(last.tension_winch, 2), fixed(last.tension_top, 2));
  return {std::move(j), std::move(text)};
}

// The samples as the time histories' plain data (as read_time_history reads them back).
render::TimeHistory time_history(const std::vector<sim::Sample>& samples) {
  constexpr double kDeg = 180.0 / M_PI;
  render::TimeHistory h;
  for (const auto& s : samples) {
    h.t.push_back(s.t);
    h.x.push_back(s.cm_E.x());
    h.y.push_back(s.cm_E.y());
    h.altitude.push_back(-s.cm_E.z());
    h.roll_deg.push_back(s.euler_deg.x());
    h.pitch_deg.push_back(s.euler_deg.y());
    h.yaw_deg.push_back(s.euler_deg.z());
    h.p.push_back(s.rates_B.x() * kDeg);
    h.q.push_back(s.rates_B.y() * kDeg);
    h.r.push_back(s.rates_B.z() * kDeg);
    h.tension_winch.push_back(s.tension_winch);
    h.tension_top.push_back(s.tension_top);
  }
  return h;
}

// The run of one prepared case: the simulator's result and the summary.json document,
// its response included. Progress goes to the terminal with `show_progress`.
SimulationRun run_simulation(const SimulateRequest& request, const SimulateCase& run,
                             bool show_progress) {
  const CaseConfig& c = run.c;
  const sim::SimulationConfig& config = run.config;
  const SimulationSettings& ss = c.simulation;
  const std::string& tether = run.tether;
  const std::string& added_mass = run.added_mass;
  const auto given = [&](const std::string& option) { return request.given.count(option) > 0; };
  const auto bad = [&](const std::string& option, const char* key, const std::string& what) {
    bad_setting(request, c, option, key, what);
  };
  sim::SimulationResult r;
  try {
    r = sim::simulate(c.params, c.aero, config, [&](double t, double T) {
      if (show_progress) std::cerr << fmt::format("\r  simulated {:.1f} / {:.1f} s", t, T) << std::flush;
    });
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    // A setting the model refuses: the option if the command line gave it, else the
    // scenario's line and key.
    std::string option = "--" + e.key();
    std::replace(option.begin(), option.end(), '_', '-');
    if (e.key() == "segments") option = "--nodes";
    const std::string key = e.key() == "segments" ? "nodes" : e.key();
    if (given(option) || ss.set_at.count(key)) bad(option, key.c_str(), e.detail());
    const auto it = c.set_at.find(e.key());
    throw InputError(c.source, it == c.set_at.end() ? c.line : it->second, e.key(), e.detail());
  }
  if (show_progress) std::cerr << "\n";
  const auto& st = r.stats;
  nlohmann::json wind = {
      {"profile",
       {{"kind", models::profile_name(config.profile.kind)},
        {"reference_height", config.profile.reference_height},
        {"exponent", config.profile.exponent},
        {"roughness", config.profile.roughness},
        {"floor", config.profile.floor}}},
      {"seed", config.seed},
      {"turbulence", nullptr},
      {"gust", nullptr}};
  if (config.turbulence) {
    const models::TurbulenceSpec& t = *config.turbulence;
    wind["turbulence"] = {
        {"spectrum", models::spectrum_name(t.spectrum)},
        {"severity", t.severity ? nlohmann::json(models::severity_name(*t.severity)) : nullptr},
        {"sigma_u", t.sigma_u ? nlohmann::json(*t.sigma_u) : nullptr}};
  }
  if (!config.gusts.empty()) {
    const models::DiscreteGust& g = config.gusts.front();
    wind["gust"] = {{"shape", models::gust_shape_name(g.shape)},
                    {"u", g.amplitude.x()},
                    {"v", g.amplitude.y()},
                    {"w", g.amplitude.z()},
                    {"start", g.start},
                    {"duration", g.duration},
                    {"frequency", g.frequency},
                    {"frozen", g.frozen}};
  }
  nlohmann::json j = {
      {"kytoon", {{"version", kVersion}}},
      {"case", {{"title", c.title}, {"source", c.source}, {"line", c.line}}},
      {"parameters", parameters_json(c)},
      {"inputs", {{"hull", hull_json(c.hull)}}},
      {"simulation",
       {{"wind_speed", config.wind_speed},
        {"duration", config.duration},
        {"output_interval", config.output_interval},
        {"tether", tether},
        {"segments", config.segments},
        {"axial_stiffness", config.axial_stiffness},
        {"axial_damping", config.axial_damping},
        {"added_mass", added_mass},
        {"cm_alphadot", linear::option_name(c.options.cm_alphadot)},
        {"hull_contact", config.hull_contact},
        {"munk_moment", config.dynamics.munk_moment},
        {"rates_at_reference_point", config.dynamics.rates_at_reference_point},
        {"aero_axes", linear::option_name(config.dynamics.aero_axes)},
        {"relative_tolerance", config.relative_tolerance},
        {"absolute_tolerance", config.absolute_tolerance},
        {"disturbance",
         {{"pitch_deg", config.disturbance.pitch_deg},
          {"yaw_deg", config.disturbance.yaw_deg},
          {"roll_deg", config.disturbance.roll_deg},
          {"offset", {config.disturbance.offset.x(), config.disturbance.offset.y(), config.disturbance.offset.z()}},
          {"gust", config.disturbance.gust}}},
        {"wind", wind}}},
      {"equilibrium",
       {{"trim_pitch_deg", r.trim_pitch * 180.0 / M_PI},
        {"cm", {r.equilibrium_cm_E.x(), r.equilibrium_cm_E.y(), r.equilibrium_cm_E.z()}}}},
      {"integrator",
       {{"method", fmt::format("CVODE BDF, Newton iteration, {}", st.linear_solver)},
        {"jacobian", request.jacobian},
        {"steps", st.steps},
        {"rhs_evaluations", st.rhs_evaluations},
        {"jacobian_evaluations", st.jacobian_evaluations},
        {"nonlinear_iterations", st.nonlinear_iterations},
        {"error_test_failures", st.error_test_failures},
        {"last_step", st.last_step}}}};
  j["response"] = response_summary(r.samples).first;
  return SimulationRun{c, std::move(r), std::move(j)};
}

// Runs one case into `folder` (existing), shown to the user as `shown`; returns what to
// print once the result is in place.
std::string run_case(const SimulateRequest& request, const SimulateCase& run, const fs::path& folder,
                     const fs::path& shown, bool show_progress) {
  const SimulationRun sr = run_simulation(request, run, show_progress);
  const CaseConfig& c = sr.config;
  const sim::SimulationConfig& config = run.config;
  const std::string& tether = run.tether;
  const std::string& added_mass = run.added_mass;
  const double tether_interval = run.tether_interval;
  const sim::SimulationResult& r = sr.result;
  const nlohmann::json& j = sr.summary;
  const auto& st = r.stats;
  CsvTable traj(folder / "trajectory.csv",
                {"t", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg", "p", "q", "r",
                 "airspeed", "alpha_deg", "beta_deg", "tension_top", "tension_winch",
                 "contact_force", "u", "v", "w"});
  CsvTable nodes(folder / "tether.csv", {"t", "node", "x", "y", "z"});
  for (const auto& s : r.samples) {
    traj.number(s.t).number(s.cm_E.x()).number(s.cm_E.y()).number(s.cm_E.z());
    traj.number(s.euler_deg.x()).number(s.euler_deg.y()).number(s.euler_deg.z());
    traj.number(s.rates_B.x()).number(s.rates_B.y()).number(s.rates_B.z());
    traj.number(s.airspeed).number(s.alpha_deg).number(s.beta_deg);
    traj.number(s.tension_top).number(s.tension_winch).number(s.contact_force);
    traj.number(s.wind_uvw.x()).number(s.wind_uvw.y()).number(s.wind_uvw.z());
    traj.end_row();
  }
  for (const std::size_t i : tether_sample_indices(r.samples, tether_interval)) {
    const sim::Sample& s = r.samples[i];
    for (std::size_t k = 0; k < s.nodes.size(); ++k) {
      nodes.number(s.t).number(static_cast<double>(k));
      nodes.number(s.nodes[k].x()).number(s.nodes[k].y()).number(s.nodes[k].z());
      nodes.end_row();
    }
  }
  traj.write();
  nodes.write();
  write_text_file(folder / "summary.json", j.dump(2) + "\n");
  const std::string response_text = response_summary(r.samples).second;
  std::string plot_line;
  if (request.plots) {
    try {
      plot_line = write_time_history_files(time_history(r.samples),
                                           time_history_options(j, folder / "summary.json"),
                                           folder, shown);
    } catch (const std::invalid_argument& e) {
      throw NumericalError(fmt::format("{}: the time histories cannot be drawn: {}",
                                       (shown / "trajectory.csv").string(), e.what()));
    }
  }
  std::vector<std::string> weather;
  if (config.turbulence)
    weather.push_back(fmt::format(
        "{} {} turbulence (seed {})",
        config.turbulence->sigma_u
            ? fmt::format("sigma_u = {:g} m/s", *config.turbulence->sigma_u)
            : std::string(models::severity_name(*config.turbulence->severity)),
        models::spectrum_name(config.turbulence->spectrum), config.seed));
  if (config.profile.kind != models::ProfileKind::uniform)
    weather.push_back(fmt::format("{} profile", models::profile_name(config.profile.kind)));
  for (const models::DiscreteGust& g : config.gusts)
    weather.push_back(fmt::format("{} gust", models::gust_shape_name(g.shape)));
  std::string wind_line;
  for (std::size_t k = 0; k < weather.size(); ++k)
    wind_line += (k == 0 ? "  wind: " : ", ") + weather[k] + (k + 1 == weather.size() ? "\n" : "");
  return fmt::format(
             "{}\n  simulated {:g} s at V = {:g} m/s ({} tether, {} segments, {} added mass); "
             "results in {}/\n  trim pitch {:.4f} deg; {} steps, {} right-hand-side evaluations\n",
             c.title, config.duration, config.wind_speed, tether, config.segments, added_mass,
             shown.string(), r.trim_pitch * 180.0 / M_PI, st.steps, st.rhs_evaluations) +
         wind_line + plot_line + response_text;
}

}  // namespace

std::vector<std::size_t> tether_sample_indices(const std::vector<sim::Sample>& samples,
                                               double interval) {
  std::vector<std::size_t> rows;
  double next = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].t + 1e-9 >= next) {
      rows.push_back(i);
      next += interval;
    }
  return rows;
}

double tether_interval_of(const SimulateRequest& request, const CaseConfig& c) {
  if (request.given.count("--tether-interval") > 0) return request.tether_output_interval;
  return c.simulation.tether_interval.value_or(1.0);
}

SimulationRun simulate_case(const SimulateRequest& request, CaseConfig c) {
  return run_simulation(request, prepare_case(request, std::move(c)), false);
}

void run_simulate_command(const SimulateRequest& request, std::ostream& out, bool show_progress) {
  const std::vector<CaseConfig> cases = load_input(request.input);
  const CaseChoice choice = choose_cases(case_labels(cases), request.case_choice, request.input);
  if (!choice.note.empty()) out << choice.note << "\n";
  // Every chosen case checked before any work.
  std::vector<SimulateCase> runs;
  for (const std::size_t i : choice.indices) runs.push_back(prepare_case(request, cases[i]));
  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") /
                                         (fs::path(request.input).stem().string() + "-simulation");
  StagedDirectory staged(dir, ResultKind::simulate, request.force);
  std::string printed;
  nlohmann::json index = nlohmann::json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::size_t number = choice.indices[k] + 1;
    const std::string rel = choice.all ? case_folder_name(number, runs[k].c.title) : "";
    fs::create_directories(staged.path() / rel);
    printed += run_case(request, runs[k], staged.path() / rel, rel.empty() ? dir : dir / rel,
                        show_progress);
    index.push_back(case_index_entry(rel, {runs[k].c.title, runs[k].c.source, runs[k].c.line, rel}));
  }
  if (choice.all) write_case_index(staged.path(), index);
  staged.commit();
  out << printed;
}

}  // namespace kytoon::app
