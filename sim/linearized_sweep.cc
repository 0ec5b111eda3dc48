#include "sim/linearized_sweep.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "models/errors.h"

namespace kytoon::sim {

namespace {

using linear::Axis;

// Stability axes of the equilibrium from earth axes (x forward into the wind, y to
// starboard, z down; sim/linearization.h): P = diag(-1, -1, 1).
constexpr double kStabilityFromEarth[3] = {-1.0, -1.0, 1.0};

// The earth components of a tether node's displacement in each axis: x and z in the plane of
// the wind, y across it.
const std::vector<int>& node_components(Axis axis) {
  static const std::vector<int> longitudinal{0, 2}, lateral{1};
  return axis == Axis::longitudinal ? longitudinal : lateral;
}

// The states of `axis` in xi (sim/linearization.h): the balloon's three coordinates, their
// rates, then for the dynamic tether the axis's components of each interior node's
// displacement (node by node) and of its velocity.
std::vector<int> axis_states(const TetheredSystem& system, Axis axis) {
  const auto c = axis_coordinates(axis);
  std::vector<int> idx(c.begin(), c.end());
  for (const int i : c) idx.push_back(6 + i);
  if (!system.dynamic()) return idx;
  for (const bool velocity : {false, true})
    for (int j = 1; j <= system.tether().interior_nodes(); ++j)
      for (const int e : node_components(axis))
        idx.push_back(12 + e + (velocity ? velocity_index(system.tether(), j)
                                         : position_index(system.tether(), j)));
  return idx;
}

bool report_order(Complex a, Complex b) {
  return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() > b.real();
}

}  // namespace

SystemConfig system_config(const LinearizedModel& model, double V) {
  SystemConfig c;
  c.wind_speed = V;
  c.tether = model.tether;
  c.segments = model.segments;
  c.dynamics.added_mass = model.added_mass;
  c.dynamics.aero_axes = model.aero_axes;
  c.dynamics.cm_alphadot = model.cm_alphadot;
  return c;
}

linear::ModeSet axis_modes(const Linearization& lin, const TetheredSystem& system, Axis axis,
                           int tether_modes, double* untracked_max_re) {
  const Axis other = axis == Axis::longitudinal ? Axis::lateral : Axis::longitudinal;
  const std::vector<int> idx = axis_states(system, axis), rest = axis_states(system, other);
  const Eigen::MatrixXd& S = lin.state_matrix;
  // The symmetry of the plane of the wind: the axis's block is uncoupled from the other's,
  // to rounding (each entry a sum of products of the matrix's own size).
  const double coupling = std::max(S(idx, rest).cwiseAbs().maxCoeff(), S(rest, idx).cwiseAbs().maxCoeff());
  if (!(coupling <= 1e-9 * S.cwiseAbs().maxCoeff()))
    throw NumericalError(fmt::format(
        "the linearized model at V = {} m/s couples its longitudinal and lateral states "
        "(largest entry {:.3g} of {:.3g}): its equilibrium is not symmetric about the plane of "
        "the wind", lin.wind_speed, coupling, S.cwiseAbs().maxCoeff()));
  Eigen::EigenSolver<Eigen::MatrixXd> es(S(idx, idx));
  if (es.info() != Eigen::Success)
    throw NumericalError(fmt::format(
        "the eigenvalue iteration of the linearized model's {} states at V = {} m/s did not "
        "converge", linear::axis_name(axis), lin.wind_speed));
  const Eigen::VectorXcd& lambda = es.eigenvalues();
  const Eigen::MatrixXcd& vectors = es.eigenvectors();
  const int n = static_cast<int>(idx.size());

  // Weighted vectors (header comment): the balloon's coordinates, then the nodes'.
  const auto& p = system.parameters();
  const Eigen::Vector3d w = linear::balloon_mode_weights(axis, p);
  const int nodes = system.dynamic() ? system.tether().interior_nodes() : 0;
  const auto& comps = node_components(axis);
  const int node_rows = nodes * static_cast<int>(comps.size());
  const double node_weight =
      system.dynamic() ? std::sqrt(system.tether().node_mass() / system.body().mass) : 0.0;
  auto weighted = [&](int k) {
    Eigen::VectorXcd v(3 + node_rows);
    for (int i = 0; i < 3; ++i) v(i) = vectors(i, k) * w(i);
    for (int r = 0; r < node_rows; ++r)
      v(3 + r) = vectors(6 + r, k) *
                 (kStabilityFromEarth[comps[static_cast<std::size_t>(r) % comps.size()]] * node_weight);
    return v;
  };

  std::vector<int> mine(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) mine[static_cast<std::size_t>(k)] = k;
  const int expected = n;
  // The kept roots: the `tether_modes` lowest tether modes with the balloon's, i.e. the
  // 6 + 2 tether_modes roots of smallest |lambda| (a conjugate pair has one |lambda|, its
  // root with Im < 0 first).
  int kept = expected;
  if (tether_modes >= 0) kept = std::min(expected, 6 + 2 * tether_modes);
  std::stable_sort(mine.begin(), mine.end(), [&](int a, int b) {
    const Complex la = lambda(a), lb = lambda(b);
    return std::abs(la) != std::abs(lb) ? std::abs(la) < std::abs(lb) : la.imag() < lb.imag();
  });
  if (kept < expected && lambda(mine[static_cast<std::size_t>(kept - 1)]).imag() < 0.0)
    throw NumericalError(fmt::format(
        "the linearized model at V = {} m/s: the {} {} roots of smallest |lambda| kept for "
        "tracking end within the conjugate pair {:.6g}{:+.6g}i",
        lin.wind_speed, kept, linear::axis_name(axis),
        lambda(mine[static_cast<std::size_t>(kept - 1)]).real(),
        lambda(mine[static_cast<std::size_t>(kept - 1)]).imag()));
  if (untracked_max_re)
    for (std::size_t i = static_cast<std::size_t>(kept); i < mine.size(); ++i)
      *untracked_max_re = std::max(*untracked_max_re, lambda(mine[i]).real());
  mine.resize(static_cast<std::size_t>(kept));
  std::stable_sort(mine.begin(), mine.end(), [&](int a, int b) {
    return report_order(lambda(a), lambda(b));
  });
  linear::ModeSet m;
  m.V = lin.wind_speed;
  m.roots.resize(kept);
  for (int i = 0; i < kept; ++i) {
    const int k = mine[static_cast<std::size_t>(i)];
    m.roots(i) = lambda(k);
    const Eigen::VectorXcd v = weighted(k);
    if (i == 0) m.vectors.resize(v.size(), kept);
    m.vectors.col(i) = v.normalized();
  }
  const Vec3& F = lin.equilibrium.tether_force_E;
  m.tether_elevation = std::atan2(F.z(), -F.x());
  return m;
}

std::optional<Eigen::Vector2cd> tape8_ratios(const linear::ModeSet& m, int k, Axis axis,
                                             const Eigen::Vector3d& weights) {
  const Complex q3 = m.vectors(2, k) / weights(2);
  if (std::abs(q3) == 0.0) return std::nullopt;
  constexpr double kPerDegree = std::numbers::pi / 180.0;  // rad per deg of q3
  const double second = axis == Axis::longitudinal ? kPerDegree : 1.0;  // z m/deg; phi deg/deg
  return Eigen::Vector2cd(m.vectors(0, k) / weights(0) / q3 * kPerDegree,
                          m.vectors(1, k) / weights(1) / q3 * second);
}

models::Equilibrium equilibrium_record(const TetheredSystem& system) {
  const auto& p = system.parameters();
  const StaticEquilibrium& s = system.equilibrium();
  const double V = system.config().wind_speed;
  models::Equilibrium e;
  e.V = V;
  e.q = 0.5 * p.RHO * V * V;
  e.trim.alpha = s.pitch;
  e.trim.converged = true;
  e.cable = {p.CLC, p.WC, p.CDC * p.CDIAM * e.q};  // the report's eq. (12a)
  const Vec3& F = s.tether_force_E;
  e.tether.T1 = F.norm();
  e.tether.gamma1 = std::atan2(F.z(), -F.x());
  e.tether.x1 = s.confluence_E.x();
  e.tether.z1 = -s.confluence_E.z();
  // The lumped tether of the equilibrium state: its first segment at the winch.
  const TetherSnapshot& t = system.last();
  if (t.nodes.size() >= 2) {
    const Vec3 d = t.nodes[1] - t.nodes[0];
    e.tether.gamma0 = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
    for (std::size_t j = 1; j + 1 < t.nodes.size(); ++j)
      if (t.nodes[j].z() >= 0.0) e.tether.on_ground = true;
  }
  e.tether.T0 = t.tension_winch;
  return e;
}

LinearizedSolver::LinearizedSolver(const models::BalloonParameters& p,
                                   const models::AeroModel& aero, const LinearizedModel& model,
                                   std::vector<Axis> axes)
    : p_(p), aero_(aero), model_(model), axes_(std::move(axes)) {}

int LinearizedSolver::axis_index(Axis axis) const {
  for (std::size_t i = 0; i < axes_.size(); ++i)
    if (axes_[i] == axis) return static_cast<int>(i);
  return -1;
}

const LinearizedPoint& LinearizedSolver::solve(double V) {
  if (const auto it = solved_.find(V); it != solved_.end()) return it->second;
  SystemConfig config = system_config(model_, V);
  // The nearest speed solved before: its equilibrium is the start.
  const auto above = solved_.lower_bound(V);
  const LinearizedPoint* near = nullptr;
  if (above != solved_.end()) near = &above->second;
  if (above != solved_.begin()) {
    const LinearizedPoint& below = std::prev(above)->second;
    if (!near || V - below.V < near->V - V) near = &below;
  }
  // Its static equilibrium, moved by the change of the report's equilibrium between the two
  // speeds: the discretized tether's offset from Neumark's cable changes slowly with V.
  if (near) {
    Diagnostics scratch;
    const models::Equilibrium a = models::solve_equilibrium(p_, aero_, V, scratch),
                              b = models::solve_equilibrium(p_, aero_, near->V, scratch);
    const auto& e = near->equilibrium;
    config.start = StaticStart{
        Vec3(e.tether.x1 + a.tether.x1 - b.tether.x1, 0.0, -(e.tether.z1 + a.tether.z1 - b.tether.z1)),
        e.trim.alpha + a.trim.alpha - b.trim.alpha};
  }
  TetheredSystem system(p_, aero_, config);
  const Linearization lin = linearize(system, kEquilibriumResidualBound, false);
  ++linearizations_;
  LinearizedPoint pt;
  pt.V = V;
  pt.equilibrium = equilibrium_record(system);
  pt.residual = lin.residual;
  pt.static_iterations = system.equilibrium().iterations;
  for (const Axis axis : axes_) {
    double untracked = -std::numeric_limits<double>::infinity();
    pt.modes.push_back(axis_modes(lin, system, axis, model_.tether_modes, &untracked));
    pt.untracked_max_re.push_back(untracked);
  }
  return solved_.emplace(V, std::move(pt)).first->second;
}

LinearizedSweep run_linearized_sweep(const models::BalloonParameters& p,
                                     const models::AeroModel& aero,
                                     const std::vector<double>& speeds,
                                     const std::vector<Axis>& axes, const LinearizedModel& model) {
  if (speeds.size() > static_cast<std::size_t>(models::kMaxSpeeds))
    throw InputError("", 0, "speeds",
                     fmt::format("{} wind speeds; a sweep may have at most {}", speeds.size(),
                                 models::kMaxSpeeds));
  LinearizedSweep out;
  out.axes = axes;
  out.solver = std::make_shared<LinearizedSolver>(p, aero, model, axes);
  out.modes.resize(axes.size());
  for (const double V : speeds) {
    try {
      // The 1973 model's equilibrium: its input limitations (drag, net lift) are this
      // model's too; its diagnostics (the Neumark cable on the ground, the springs' digits
      // at low speed) describe the 1973 model, not this one, whose lumped tether rests on
      // the ground by contact and whose static solve converged or threw.
      Diagnostics report_model;
      models::solve_equilibrium(p, aero, V, report_model);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("equilibrium at V = {} m/s: {}", V, e.what()));
    }
    out.points.push_back(out.solver->solve(V));
    for (std::size_t a = 0; a < axes.size(); ++a)
      if (out.points.back().untracked_max_re[a] >= 0.0)
        out.diagnostics.push_back(
            {"untracked-unstable", std::string(linear::axis_name(axes[a])), V,
             fmt::format("at V = {} m/s a {} root beyond the {} tracked tether modes has Re = {:.6g} "
                         ">= 0: the tether itself is unstable there, and the tracked modes do "
                         "not show it",
                         V, linear::axis_name(axes[a]), model.tether_modes,
                         out.points.back().untracked_max_re[a])});
    for (std::size_t a = 0; a < axes.size(); ++a) out.modes[a].push_back(out.points.back().modes[a]);
  }
  return out;
}

linear::TrackingProblem tracking_problem(const LinearizedSweep& sweep, Axis axis) {
  linear::TrackingProblem problem;
  problem.prefix = axis == Axis::longitudinal ? "long" : "lat";
  problem.axis = axis;
  const int a = sweep.solver->axis_index(axis);
  if (a < 0)
    throw NumericalError(fmt::format("the {} axis is not one of the sweep's", linear::axis_name(axis)));
  problem.solve = [solver = sweep.solver, a](double V) {
    return solver->solve(V).modes[static_cast<std::size_t>(a)];
  };
  return problem;
}

}  // namespace kytoon::sim
