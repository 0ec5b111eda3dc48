#include "sim/crosscheck.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <utility>

#include "linear/sweep.h"
#include "models/equilibrium.h"
#include "models/errors.h"
#include "models/parallel.h"

namespace kytoon::sim {

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

const char* coordinate_name(int c) {
  static const char* names[] = {"x", "y", "z", "phi", "theta", "psi"};
  return names[c];
}
bool is_rotation(int c) { return c >= kPhi; }

double relative(Complex a, Complex b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// The coordinate to scale mode k by: the axis's third (theta or psi, as the report's tape 8),
// unless the mode hardly moves it (under 5 % of the mode vector, rotations weighted by
// `length`); then the largest weighted one.
int normalising_coordinate(const Linearization& lin, int k, linear::Axis axis, double length) {
  const auto c = axis_coordinates(axis);
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i)
    w(i) = std::abs(lin.eigenvectors(c[i], k)) * (is_rotation(c[i]) ? length : 1.0);
  if (w(2) >= 0.05 * w.norm()) return c[2];
  int best = 0;
  w.maxCoeff(&best);
  return c[best];
}

std::vector<Complex> roots_of(const linear::SpeedPoint& pt) {
  std::vector<Complex> r;
  for (const auto& m : pt.modes) r.push_back(m.root);
  return r;
}

}  // namespace

void fit_mode_response(TetheredSystem& system, const Linearization& lin, linear::Axis axis,
                       int k, int normalising, const CrosscheckSettings& settings,
                       CrosscheckMode& out) {
  const double length = system.parameters().CBAR / 2.0;
  const Complex lambda = lin.eigenvalues(k);
  const double sigma = lambda.real(), omega = std::abs(lambda.imag());
  const double unit = is_rotation(normalising) ? 1.0 : length;  // m per rad of amplitude
  const double eps = settings.amplitude_deg * kRad * unit;
  const double bound = settings.max_amplitude_deg * kRad * unit;
  out.amplitude_deg = settings.amplitude_deg;
  out.fitted_ok = false;

  // Duration: a number of periods, cut where a decaying mode has faded to the floor or a
  // growing one passes the amplitude bound (with 20 % margin; the window ends there).
  const bool oscillatory = omega > 1e-9 * std::abs(lambda);
  double T = oscillatory ? settings.periods * 2.0 * std::numbers::pi / omega
                         : std::numeric_limits<double>::infinity();
  if (sigma < 0.0) T = std::min(T, std::log(1.0 / settings.decay_floor) / -sigma);
  if (sigma > 0.0) T = std::min(T, 1.2 * std::log(bound / eps) / sigma);
  if (!std::isfinite(T) || !(T > 0.0)) {
    out.fit_failure = "the mode neither oscillates nor grows nor decays: nothing to fit";
    return;
  }
  double dt = std::numeric_limits<double>::infinity();
  if (oscillatory) dt = 2.0 * std::numbers::pi / omega / settings.samples_per_period;
  if (sigma != 0.0) dt = std::min(dt, 2.0 / (std::abs(sigma) * settings.samples_per_period));
  dt = std::max(dt, T / 4000.0);

  SimulationConfig run;
  run.duration = T;
  run.output_interval = dt;
  run.relative_tolerance = settings.relative_tolerance;
  run.absolute_tolerance = settings.absolute_tolerance;
  const std::vector<double> y0 =
      state_from_coordinates(system, mode_perturbation(lin, k, normalising, eps));
  out.perturbation = lin.eigenvectors.col(k).head<6>() / lin.eigenvectors(normalising, k) * eps;
  system.set_wind_speed(lin.wind_speed);
  SimulationResult r;
  try {
    r = simulate(system, y0, run);
  } catch (const NumericalError& e) {
    out.fit_failure = fmt::format("the perturbed simulation failed: {}", e.what());
    return;
  }

  // Channels: the axis's coordinates, rotations weighted by `length` (comparable to metres),
  // up to the first sample beyond the amplitude bound. The record keeps every sample.
  const auto c = axis_coordinates(axis);
  std::vector<std::vector<double>> channels(3);
  double peak = 0.0;
  bool inside = true;
  out.arc_length = length;
  out.record_t.clear();
  for (auto& q : out.record) q.clear();
  for (std::size_t j = 0; j < r.samples.size(); ++j) {
    const Sample& s = r.samples[j];
    const auto q = report_coordinates(lin.equilibrium, s.cm_E, s.attitude);
    // The output times as the fit takes them (sample j at j dt).
    out.record_t.push_back(static_cast<double>(j) * dt);
    for (std::size_t i = 0; i < 3; ++i) out.record[i].push_back(q(c[i]));
    inside = inside && std::abs(q(normalising)) <= bound;
    if (!inside) continue;
    peak = std::max(peak, std::abs(q(normalising)));
    for (int i = 0; i < 3; ++i)
      channels[static_cast<std::size_t>(i)].push_back(q(c[i]) * (is_rotation(c[i]) ? length : 1.0));
  }
  const std::size_t n = channels[0].size();
  if (n < 20) {
    out.fit_failure = fmt::format(
        "the response passes the amplitude bound of {} deg after {} samples ({:.3g} s): too "
        "few to fit; lower the amplitude or raise the bound", settings.max_amplitude_deg, n,
        static_cast<double>(n) * dt);
    return;
  }
  try {
    out.fit = fit_response(channels, 0.0, dt, Complex(sigma, omega));
  } catch (const std::exception& e) {
    out.fit_failure = fmt::format("the fit failed: {}", e.what());
    return;
  }
  out.window_begin = 0.0;
  out.window_end = static_cast<double>(n - 1) * dt;
  out.peak_amplitude_deg = peak / unit / kRad;
  out.fitted_ok = true;
  if (settings.keep_response) {
    r.samples.resize(std::min(r.samples.size(), n));  // the fitted window
    out.response = std::move(r.samples);
  }
}

ResponseHistory response_history(const CrosscheckMode& mode, linear::Axis axis) {
  ResponseHistory h;
  h.axis = axis;
  const auto c = axis_coordinates(axis);
  for (std::size_t i = 0; i < 3; ++i) {
    h.coordinates[i] = coordinate_name(c[i]);
    h.rotation[i] = is_rotation(c[i]);
    h.response[i] = mode.record[i];
  }
  h.t = mode.record_t;
  if (!mode.fitted_ok) return h;
  const ResponseFit& f = mode.fit;
  h.window = std::min(h.t.size(), static_cast<std::size_t>(f.samples));
  const FittedPole& pole = f.poles.at(f.selected);
  for (std::size_t i = 0; i < 3; ++i) {
    // The fit's channels hold the rotations as arcs of arc_length.
    const double unit = h.rotation[i] ? mode.arc_length : 1.0;
    for (std::size_t k = 0; k < h.window; ++k) {
      h.fitted[i].push_back(f.fitted.at(i).at(k) / unit);
      h.envelope[i].push_back(pole_envelope(pole, i, h.t[k]) / unit);
    }
  }
  return h;
}

SystemConfig crosscheck_system(const CrosscheckSettings& settings,
                               linear::CmAlphadotFactor cm_alphadot, double V) {
  SystemConfig sc;
  sc.wind_speed = V;
  sc.tether = settings.tether;
  sc.segments = settings.segments;
  sc.dynamics.added_mass = settings.added_mass;
  sc.dynamics.cm_alphadot = cm_alphadot;
  sc.dynamics.aero_axes = settings.aero_axes;
  return sc;
}

namespace {

// A point of the cross-check up to its fits: the linear roots, the linearization and the
// matched modes, with the system as the linearization left it.
struct PreparedPoint {
  CrosscheckPoint point;                // its modes without their fits
  std::vector<int> index, normalising;  // per mode: the linearized eigenvalue, the coordinate
  std::optional<TetheredSystem> system;
};

PreparedPoint prepare_point(const models::BalloonParameters& p, const models::AeroModel& aero,
                            const linear::LinearOptions& report_options, const CrosscheckTask& task,
                            const CrosscheckSettings& settings) {
  const linear::Axis axis = task.axis;
  const double V = task.V;
  const std::vector<std::string>& names = task.names;
  const std::vector<std::string>& wanted = task.wanted;
  // The linear module with the case's options and with the consistent ones (in the
  // nonlinear model's aerodynamic axes), about one equilibrium (it does not depend on the
  // options).
  Diagnostics diagnostics;
  const models::Equilibrium eq = models::solve_equilibrium(p, aero, V, diagnostics);
  const linear::SpeedPoint report =
      linear::solve_speed_point(axis, p, aero, eq, report_options, diagnostics);
  const linear::SpeedPoint consistent = linear::solve_speed_point(
      axis, p, aero, eq, linear::LinearOptions::consistent(report_options.cm_alphadot, settings.aero_axes),
      diagnostics);
  if (names.size() != report.modes.size())
    throw NumericalError(fmt::format("{} mode names for the {} modes at V = {} m/s", names.size(),
                                     report.modes.size(), V));
  for (const std::string& w : wanted)
    if (std::find(names.begin(), names.end(), w) == names.end())
      throw InputError("", 0, "mode",
                       fmt::format("no {} mode \"{}\" at V = {} m/s; the modes there are {}",
                                   linear::axis_name(axis), w, V, fmt::join(names, ", ")));

  PreparedPoint out;
  out.system.emplace(p, aero, crosscheck_system(settings, report_options.cm_alphadot, V));
  out.point.V = V;
  out.point.linearization = linearize(*out.system);
  const Linearization& lin = out.point.linearization;
  const double length = p.CBAR / 2.0;
  const auto matched = match_modes(lin, axis, report.model.system, roots_of(report), length);
  const auto matched_c = match_modes(lin, axis, consistent.model.system, roots_of(consistent), length);
  const bool level1 = settings.tether == TetherKind::quasi_static &&
                      settings.added_mass == AddedMass::report;
  for (std::size_t i = 0; i < matched.size(); ++i) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), names[i]) == wanted.end())
      continue;
    const MatchedMode& m = matched[i];
    CrosscheckMode cm;
    cm.mode = names[i];
    cm.V = V;
    cm.report = m.report;
    cm.linearized = m.linearized;
    cm.mac = m.mac;
    // The consistent root of the same linearized mode (else the nearest).
    const auto same = std::find_if(matched_c.begin(), matched_c.end(),
                                   [&](const MatchedMode& c) { return c.index == m.index; });
    const auto nearest = std::min_element(
        matched_c.begin(), matched_c.end(), [&](const MatchedMode& a, const MatchedMode& b) {
          return std::abs(a.report - m.linearized) < std::abs(b.report - m.linearized);
        });
    cm.consistent = (same != matched_c.end() ? same : nearest)->report;
    cm.rel_linearized_consistent = relative(cm.linearized, cm.consistent);
    cm.rel_linearized_report = relative(cm.linearized, cm.report);
    cm.level1_applicable = level1;
    cm.level1_pass = level1 && cm.rel_linearized_consistent <= kLevel1Tolerance;
    const int normalising = normalising_coordinate(lin, m.index, axis, length);
    cm.normalising = coordinate_name(normalising);
    out.point.modes.push_back(std::move(cm));
    out.index.push_back(m.index);
    out.normalising.push_back(normalising);
  }
  return out;
}

// The modes a task checks (those of its names that are wanted).
int checked_modes(const CrosscheckTask& task) {
  if (task.wanted.empty()) return static_cast<int>(task.names.size());
  return static_cast<int>(std::count_if(task.names.begin(), task.names.end(), [&](const auto& n) {
    return std::find(task.wanted.begin(), task.wanted.end(), n) != task.wanted.end();
  }));
}

}  // namespace

std::vector<CrosscheckPoint> crosscheck_points(const models::BalloonParameters& p,
                                               const models::AeroModel& aero,
                                               const linear::LinearOptions& report_options,
                                               const std::vector<CrosscheckTask>& tasks,
                                               const CrosscheckSettings& settings, int threads,
                                               const CrosscheckProgress& progress) {
  const int n = static_cast<int>(tasks.size());
  int total = n;
  if (settings.fit)
    for (const CrosscheckTask& t : tasks) total += checked_modes(t);
  std::mutex progress_lock;
  int done = 0;  // guarded by progress_lock
  const auto finished = [&] {
    const std::lock_guard<std::mutex> lock(progress_lock);
    ++done;
    if (progress) progress(done, total);
  };
  const auto workers = static_cast<unsigned>(std::max(0, threads));
  std::vector<PreparedPoint> prepared(tasks.size());
  models::parallel_for(tasks.size(), workers, [&](std::size_t i) {
    prepared[i] = prepare_point(p, aero, report_options, tasks[i], settings);
    finished();
  });

  // The fits: every checked mode of every point, each from its own copy of the point's system.
  std::vector<std::pair<std::size_t, std::size_t>> jobs;  // (point, mode)
  if (settings.fit)
    for (std::size_t t = 0; t < prepared.size(); ++t)
      for (std::size_t k = 0; k < prepared[t].point.modes.size(); ++k) jobs.emplace_back(t, k);
  models::parallel_for(jobs.size(), workers, [&](std::size_t j) {
    const auto [t, k] = jobs[j];
    PreparedPoint& pp = prepared[t];
    TetheredSystem system = *pp.system;
    CrosscheckMode& cm = pp.point.modes[k];
    fit_mode_response(system, pp.point.linearization, tasks[t].axis, pp.index[k],
                      pp.normalising[k], settings, cm);
    if (cm.fitted_ok) {
      cm.rel_fitted_linearized = relative(cm.fit.root, cm.linearized);
      cm.level2_pass = cm.rel_fitted_linearized <= kLevel2Tolerance;
    }
    finished();
  });

  std::vector<CrosscheckPoint> out;
  out.reserve(prepared.size());
  for (PreparedPoint& pp : prepared) out.push_back(std::move(pp.point));
  return out;
}

CrosscheckPoint crosscheck_point(const models::BalloonParameters& p, const models::AeroModel& aero,
                                 linear::Axis axis, double V,
                                 const linear::LinearOptions& report_options,
                                 const std::vector<std::string>& names,
                                 const std::vector<std::string>& wanted,
                                 const CrosscheckSettings& settings) {
  return std::move(crosscheck_points(p, aero, report_options, {{axis, V, names, wanted}},
                                     settings)
                       .front());
}

}  // namespace kytoon::sim
