#include "app/render_motion.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "app/csv_file.h"
#include "app/hull_input.h"
#include "app/modeplot_command.h"
#include "app/output_files.h"
#include "app/sweep_report.h"
#include "models/errors.h"
#include "models/neumark_cable.h"
#include "sim/balloon_body.h"
#include "sim/frames.h"
#include "sim/linearization.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using Complex = std::complex<double>;
using Eigen::Vector3d;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr double kSpeedTolerance = 1e-6;  // m/s, as modeplot matches a speed row
constexpr const char* kCaseFolder = "the folder of one case of a `kytoon sweep` result";
constexpr const char* kTrajectoryFolder = "the result folder of `kytoon simulate`";

nlohmann::json read_json(const fs::path& f, const std::string& key, const std::string& expected) {
  return read_result_json(f, key, fmt::format("the {} of {}", f.filename().string(), expected));
}

// The row of `file` whose V matches `speed`.
std::size_t row_at_speed(const CsvFile& f, double speed) {
  const std::size_t v = require_column(f, "V");
  for (std::size_t i = 0; i < f.rows.size(); ++i)
    if (std::abs(csv_number(f, i, v) - speed) <= kSpeedTolerance) return i;
  throw InputError(f.path.string(), 0, "--speed", fmt::format("no row at V = {} m/s", speed));
}

}  // namespace

std::string least_stable_mode(const fs::path& case_dir, double speed) {
  std::string best;
  double re = -std::numeric_limits<double>::infinity();
  for (const char* axis : {"longitudinal", "lateral"}) {
    if (!fs::exists(case_dir / axis / "modes.csv")) continue;
    const CsvFile modes = read_csv(case_dir / axis / "modes.csv", "--case", kCaseFolder);
    const std::size_t cv = require_column(modes, "V"), cm = require_column(modes, "mode"),
                      cr = require_column(modes, "re");
    for (std::size_t i = 0; i < modes.rows.size(); ++i)
      if (std::abs(csv_number(modes, i, cv) - speed) <= kSpeedTolerance &&
          csv_number(modes, i, cr) > re)
        re = csv_number(modes, i, cr), best = modes.rows[i][cm];
  }
  if (best.empty())
    throw InputError(case_dir.string(), 0, "--speed",
                     fmt::format("no mode at V = {} m/s in {}; least-stable is chosen among the "
                                 "modes of a row: name the mode (e.g. long-1) to have it solved "
                                 "between the rows",
                                 speed, kCaseFolder));
  return best;
}

LinearModeInput read_case_mode(const fs::path& case_dir, const std::string& name, double speed,
                               models::BalloonParameters& parameters) {
  // The mode's root, ratios and trim as `kytoon modeplot --case` reads them.
  const ModeplotCase mc = read_sweep_mode(case_dir, name, speed, std::nullopt);
  LinearModeInput m;
  m.longitudinal = mc.mode.axis == render::ModeAxis::longitudinal;
  m.root = mc.mode.root;
  m.ratios = mc.mode.ratios;
  m.V = speed;
  m.alpha = mc.options.trim_deg * kRad;
  m.drawing = mc.drawing;
  const fs::path folder = case_dir / (m.longitudinal ? "longitudinal" : "lateral");
  if (mc.solved) {
    m.x1 = mc.solved->x1;
    m.z1 = mc.solved->z1;
    m.T1 = mc.solved->T1;
    m.gamma1 = mc.solved->gamma1_deg * kRad;
    m.solved_note = mc.solved->note;
  } else {
    const CsvFile tether = read_csv(folder / "tether.csv", "--case", kCaseFolder);
    const std::size_t tr = row_at_speed(tether, speed);
    m.x1 = csv_number(tether, tr, require_column(tether, "x1"));
    m.z1 = csv_number(tether, tr, require_column(tether, "z1"));
    m.T1 = csv_number(tether, tr, require_column(tether, "T1"));
    m.gamma1 = csv_number(tether, tr, require_column(tether, "gamma1_deg")) * kRad;
  }

  // The parameters: the axis folder's summary.json, or the case's.
  const fs::path summary = fs::exists(folder / "summary.json") ? folder / "summary.json"
                                                               : case_dir / "summary.json";
  const nlohmann::json j = read_json(summary, "--case", kCaseFolder);
  if (!j.contains("inputs") || !read_parameters_json(j["inputs"].value("parameters", nlohmann::json()), parameters))
    throw InputError(summary.string(), 0, "inputs.parameters",
                     "expected every NAMELIST variable (a summary.json of `kytoon sweep`)");
  return m;
}

Motion linear_mode_motion(const models::BalloonParameters& p, const LinearModeInput& m,
                          const std::string& name, double amplitude_deg, bool steady,
                          const std::vector<double>& times) {
  Motion out;
  out.source = "linear mode";
  out.mode = name;
  out.V = m.V;
  out.lambda = m.root;
  out.drawing = m.drawing;
  if (!m.solved_note.empty()) out.notes.push_back(m.solved_note);
  if (!m.drawing.description.empty()) out.notes.push_back(m.drawing.description);
  const sim::BalloonBody body = sim::BalloonBody::from(p);
  const Eigen::Quaterniond q0 = sim::balloon_attitude_for(m.alpha);
  const Vector3d rc0(m.x1, 0.0, -m.z1);
  const Vector3d cm0 = rc0 - q0 * body.confluence;

  // Neumark's equilibrium cable from the winch to the confluence point.
  const models::CableProperties cable{p.CLC, p.WC, 0.5 * p.RHO * m.V * m.V * p.CDC * p.CDIAM};
  const models::CableEquilibrium ceq = models::solve_flying_cable(cable, m.T1, m.gamma1);
  std::vector<Vector3d> shape;
  for (const auto& pt : models::flying_cable_shape(cable, ceq, 60))
    shape.emplace_back(pt.x, 0.0, -pt.height);
  shape.back() = rc0;  // the CSV's rounding: end exactly at the confluence point
  const double top = std::max(m.z1, 1e-9);
  if (std::abs(ceq.x1 - m.x1) > 1e-3 * std::max(1.0, m.x1) ||
      std::abs(ceq.z1 - m.z1) > 1e-3 * std::max(1.0, m.z1))
    out.notes.push_back(fmt::format(
        "the cable's shape from T1 and gamma1 ends at ({:.3f}, {:.3f}) m, tether.csv says "
        "({:.3f}, {:.3f}) m", ceq.x1, ceq.z1, m.x1, m.z1));

  const Complex lambda = steady ? Complex(0.0, m.root.imag()) : m.root;
  for (double t : times) {
    const Complex a = amplitude_deg * std::exp(lambda * t);  // the third coordinate, deg
    Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();
    if (m.longitudinal) {
      q(sim::kX) = (a * m.ratios[0]).real();
      q(sim::kZ) = (a * m.ratios[1]).real();
      q(sim::kTheta) = a.real() * kRad;
    } else {
      q(sim::kY) = (a * m.ratios[0]).real();
      q(sim::kPhi) = (a * m.ratios[1]).real() * kRad;  // phi/psi in deg/deg
      q(sim::kPsi) = a.real() * kRad;
    }
    PoseFrame f;
    f.t = t;
    std::tie(f.cm_E, f.attitude) = sim::pose_from_coordinates(cm0, q0, q);
    const Vector3d drc = f.cm_E + f.attitude * body.confluence - rc0;
    for (const Vector3d& s : shape) f.tether.push_back(s + std::max(0.0, -s.z()) / top * drc);
    out.frames.push_back(std::move(f));
  }
  out.notes.push_back(fmt::format(
      "{} at V = {} m/s, lambda = {:.6g}{:+.6g}i 1/s, amplitude {} deg of {}{}", name, m.V,
      m.root.real(), m.root.imag(), amplitude_deg, m.longitudinal ? "theta" : "psi",
      steady ? "; growth/decay removed" : ""));
  return out;
}

PoseFrame interpolate_pose(const std::vector<PoseFrame>& frames, double t) {
  if (frames.empty()) throw std::invalid_argument("interpolate_pose: no frames");
  if (frames.size() == 1) return frames.front();
  const auto hi = std::upper_bound(frames.begin(), frames.end(), t,
                                   [](double x, const PoseFrame& p) { return x < p.t; });
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(hi - frames.begin(), 1)), frames.size() - 1);
  const PoseFrame &a = frames[k - 1], &b = frames[k];
  const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  PoseFrame f;
  f.t = t;
  f.cm_E = (1.0 - u) * a.cm_E + u * b.cm_E;
  f.attitude = a.attitude.slerp(u, b.attitude);
  if (a.tether.size() == b.tether.size())
    for (std::size_t n = 0; n < a.tether.size(); ++n)
      f.tether.push_back((1.0 - u) * a.tether[n] + u * b.tether[n]);
  return f;
}

std::pair<Motion, Motion> crosscheck_motions(const sim::CrosscheckMode& m,
                                             const sim::StaticEquilibrium& eq,
                                             const std::vector<double>& times) {
  if (m.response.size() < 2)
    throw InputError("command line", 0, "--render",
                     fmt::format("mode {} at {} m/s has no simulated response to show{}", m.mode,
                                 m.V, m.fit_failure.empty() ? "" : ": " + m.fit_failure));
  std::vector<PoseFrame> samples;
  for (const sim::Sample& s : m.response) samples.push_back({s.t, s.cm_E, s.attitude, s.nodes});
  Motion solid, ghost;
  solid.source = "nonlinear response";
  ghost.source = "linear prediction";
  solid.mode = ghost.mode = m.mode;
  solid.V = ghost.V = m.V;
  if (m.fitted_ok) solid.lambda = m.fit.root;
  ghost.lambda = m.linearized;
  solid.lambda_label = "fitted lambda";
  ghost.lambda_label = "linearized lambda";
  for (double t : times) {
    solid.frames.push_back(interpolate_pose(samples, std::min(t, samples.back().t)));
    const Eigen::Matrix<double, 6, 1> q = (m.perturbation * std::exp(m.linearized * t)).real();
    PoseFrame g;
    g.t = t;
    std::tie(g.cm_E, g.attitude) = sim::pose_from_coordinates(eq.cm_E, eq.attitude, q);
    ghost.frames.push_back(std::move(g));
  }
  solid.notes.push_back(fmt::format(
      "{} at V = {} m/s: the nonlinear response (solid, fitted lambda {}) and the linear "
      "prediction from the linearized eigenvector (ghost, lambda {:.6g}{:+.6g}i)", m.mode, m.V,
      m.fitted_ok ? fmt::format("{:.6g}{:+.6g}i", m.fit.root.real(), m.fit.root.imag()) : "none",
      m.linearized.real(), m.linearized.imag()));
  return {std::move(solid), std::move(ghost)};
}

double trajectory_duration(const fs::path& dir) {
  const CsvFile traj = read_csv(dir / "trajectory.csv", "--trajectory", kTrajectoryFolder);
  const std::size_t ct = require_column(traj, "t");
  if (traj.rows.empty())
    throw InputError(traj.path.string(), 2, "t", "the trajectory has no samples");
  return csv_number(traj, traj.rows.size() - 1, ct) - csv_number(traj, 0, ct);
}

Motion trajectory_motion(const fs::path& dir, const std::vector<double>& times,
                         models::BalloonParameters& parameters) {
  Motion out;
  out.source = "nonlinear trajectory";
  const nlohmann::json j = read_json(dir / "summary.json", "--trajectory", kTrajectoryFolder);
  if (!j.contains("parameters") || !read_parameters_json(j["parameters"], parameters)) {
    parameters = models::BalloonParameters{};
    out.notes.push_back("summary.json carries no parameters: drawn as the LRC reference balloon");
  }
  out.drawing = result_drawing(j, parameters, (dir / "summary.json").string());
  if (!out.drawing->description.empty()) out.notes.push_back(out.drawing->description);
  if (j.contains("simulation") && j["simulation"].contains("wind_speed"))
    out.V = j["simulation"]["wind_speed"].get<double>() +
            j["simulation"].value("disturbance", nlohmann::json::object()).value("gust", 0.0);

  const sim::BalloonBody body = sim::BalloonBody::from(parameters);
  const CsvFile traj = read_csv(dir / "trajectory.csv", "--trajectory", kTrajectoryFolder);
  std::vector<std::size_t> c;
  for (const char* n : {"t", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg"})
    c.push_back(require_column(traj, n));
  std::vector<PoseFrame> poses;
  for (std::size_t i = 0; i < traj.rows.size(); ++i) {
    const auto num = [&](std::size_t k) { return csv_number(traj, i, c[k]); };
    poses.push_back({num(0), {num(1), num(2), num(3)},
                     sim::balloon_attitude_for(num(5) * kRad, num(4) * kRad, num(6) * kRad), {}});
    if (i > 0 && !(poses[i].t > poses[i - 1].t))
      throw InputError(traj.path.string(), static_cast<int>(i + 2), "t", "times must increase");
  }
  if (poses.size() < 2)
    throw InputError(traj.path.string(), 2, "t", "the trajectory needs at least two samples");

  // The tether: node positions at its sampling instants.
  const CsvFile teth = read_csv(dir / "tether.csv", "--trajectory", kTrajectoryFolder);
  std::vector<std::size_t> tc;
  for (const char* n : {"t", "node", "x", "y", "z"}) tc.push_back(require_column(teth, n));
  std::map<double, std::vector<Vector3d>> samples;
  for (std::size_t i = 0; i < teth.rows.size(); ++i) {
    const auto num = [&](std::size_t k) { return csv_number(teth, i, tc[k]); };
    samples[num(0)].emplace_back(num(2), num(3), num(4));
  }
  if (samples.empty())
    throw InputError(teth.path.string(), 2, "t", "the tether has no samples");
  if (samples.size() > 1 && std::next(samples.begin())->first - samples.begin()->first >
                                 2.0 * (poses[1].t - poses[0].t))
    out.notes.push_back(fmt::format(
        "the tether is sampled every {:g} s, the balloon every {:g} s: the tether is "
        "interpolated in time (simulate with --tether-interval {:g} to follow it exactly)",
        std::next(samples.begin())->first - samples.begin()->first, poses[1].t - poses[0].t,
        poses[1].t - poses[0].t));

  for (double t : times) {
    if (t < poses.front().t - 1e-9 || t > poses.back().t + 1e-9)
      throw InputError(traj.path.string(), 0, "--duration",
                       fmt::format("frame time {:g} s is outside the trajectory ({:g} .. {:g} s)",
                                   t, poses.front().t, poses.back().t));
    PoseFrame f = interpolate_pose(poses, t);
    // Tether: linear between the bracketing samples with the same node count.
    auto s1 = samples.upper_bound(t);
    auto s0 = s1 == samples.begin() ? s1 : std::prev(s1);
    if (s1 == samples.end() || s1->second.size() != s0->second.size()) s1 = s0;
    const double v = s1 == s0 ? 0.0 : (t - s0->first) / (s1->first - s0->first);
    for (std::size_t n = 0; n < s0->second.size(); ++n)
      f.tether.push_back((1.0 - v) * s0->second[n] + v * s1->second[n]);
    // Between tether samples the top node is moved onto the balloon's confluence point and
    // the others in proportion to their height, as for a linear mode.
    const Vector3d d = f.cm_E + f.attitude * body.confluence - f.tether.back();
    const double top = std::max(-f.tether.back().z(), 1e-9);
    for (Vector3d& node : f.tether) node += std::clamp(-node.z() / top, 0.0, 1.0) * d;
    out.frames.push_back(std::move(f));
  }
  return out;
}

}  // namespace kytoon::app
