#include "sim/tethered_system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <type_traits>

#include "models/diagnostics.h"
#include "models/equilibrium.h"
#include "models/errors.h"
#include "sim/autodiff.h"

namespace kytoon::sim {

namespace {

void validate(const SystemConfig& c) {
  const auto bad = [](const char* key, const std::string& what) {
    throw InputError("", 0, key, what);
  };
  if (!(c.wind_speed > 0.0) || !(c.wind_speed <= models::kMaxWindSpeed))
    bad("speed", fmt::format("expected a wind speed in (0, {:g}] m/s, got {}",
                             models::kMaxWindSpeed, c.wind_speed));
  if (c.segments < 1 || c.segments > kMaxSegments)
    bad("nodes", fmt::format("expected 1 .. {} segments, got {}", kMaxSegments, c.segments));
  if (!(c.axial_stiffness > 0.0) || !std::isfinite(c.axial_stiffness))
    bad("ea", fmt::format("expected a positive finite axial stiffness in N, got {}",
                          c.axial_stiffness));
  if (!(c.axial_damping >= 0.0) || !std::isfinite(c.axial_damping))
    bad("axial_damping", fmt::format("expected a non-negative finite damping in N s, got {}",
                                     c.axial_damping));
}

TetherParameters tether_parameters(const models::BalloonParameters& p, const SystemConfig& c) {
  validate(c);
  TetherParameters tp = TetherParameters::from(p, c.segments);
  tp.axial_stiffness = c.axial_stiffness;
  tp.axial_damping = c.axial_damping;
  return tp;
}

// The hull as a capsule about the buoyancy centre (the displaced volume's centroid): length
// CBAR and the diameter of the prolate spheroid of that length whose volume is S^(3/2).
Capsule hull_capsule(const models::BalloonParameters& p, const BalloonBody& body,
                     const BalloonState& s) {
  const double volume = std::pow(p.S, 1.5);
  const double diameter = std::sqrt(6.0 * volume / (M_PI * p.CBAR));
  Capsule c;
  c.centre = s.position_E + s.attitude * body.buoyancy_centre;
  c.axis = s.attitude * Vec3::UnitX();
  c.radius = 0.5 * diameter;
  c.length = std::max(p.CBAR, diameter);
  return c;
}

}  // namespace

TetheredSystem::TetheredSystem(const models::BalloonParameters& p, const models::AeroModel& aero,
                               const SystemConfig& config)
    : p_(p),
      aero_(aero),
      config_(config),
      body_(BalloonBody::from(p)),
      ground_(std::make_shared<const GroundContact>()),
      tether_(tether_parameters(p, config), ground_),
      // The hull's contact law: 1 cm of static sinking under the balloon's own mass.
      hull_law_(ContactParameters::for_mass(body_.mass, 9.80665, 0.01)),
      tether_state_size_(config.tether == TetherKind::dynamic ? dynamic_state_size(tether_) : 0),
      mean_field_(std::make_shared<const models::WindField>(config.wind_speed, config.profile)),
      field_(mean_field_),
      uniform_steady_(config.profile.kind == models::ProfileKind::uniform),
      reference_speed_(config.wind_speed) {
  // A dynamic tether rests stretched by T / EA: its quasi-static equilibrium uses that EA.
  if (dynamic()) qs_options_.axial_stiffness = config.axial_stiffness;
  const double V = config.wind_speed;
  Diagnostics scratch;
  const auto report = models::solve_equilibrium(p, aero, V, scratch);
  const TetherWind mean_wind = tether_wind(0.0, true);
  const MeanWind balloon_mean =
      uniform_steady_ ? MeanWind{} : MeanWind([this](const Vec3& r) {
        return Vec3(mean_field_->mean(r).velocity);
      });
  try {
    equilibrium_ = solve_static_equilibrium(
        p, aero, V, balloon_mean,
        [&](const Vec3& r) { return quasi_static(r, mean_wind).force_on_balloon; },
        config.start ? config.start->confluence_E : Vec3(report.tether.x1, 0.0, -report.tether.z1),
        config.start ? config.start->pitch : report.trim.alpha, config.dynamics);
    // The nodes at the equilibrium (the solve's last evaluation was there: no iteration).
    equilibrium_nodes_ = quasi_static(equilibrium_.confluence_E, mean_wind).nodes;
  } catch (const NumericalError& e) {
    throw NumericalError(fmt::format("the static equilibrium at V = {} m/s: {}", V, e.what()));
  }
  BalloonState s;
  s.attitude = equilibrium_.attitude;
  s.position_E = equilibrium_.cm_E;
  reference_point_eq_ = reference_point_position(body_, s);
  if (!uniform_steady_) reference_speed_ = mean_field_->mean(reference_point_eq_).velocity.norm();
}

void TetheredSystem::set_wind_field(std::shared_ptr<const models::WindField> field) {
  if (!field) throw InputError("", 0, "wind", "expected a wind field, got none");
  field_ = std::move(field);
  uniform_steady_ = field_->steady() && field_->profile().kind == models::ProfileKind::uniform;
  reference_speed_ = uniform_steady_ ? field_->mean_speed()
                                     : field_->mean(reference_point_eq_).velocity.norm();
}

void TetheredSystem::set_wind_speed(double V) {
  set_wind_field(std::make_shared<const models::WindField>(V, config_.profile));
}

std::vector<Vec3> TetheredSystem::wind_stations() const {
  std::vector<Vec3> stations{reference_point_eq_};
  stations.insert(stations.end(), equilibrium_nodes_.begin(), equilibrium_nodes_.end());
  return stations;
}

BalloonWind TetheredSystem::balloon_wind(double t, const Vec3& r_ref,
                                         Eigen::Matrix3d* gradient) const {
  BalloonWind w = BalloonWind::steady(field_->mean_speed());
  w.reference_speed = reference_speed_;
  if (gradient) gradient->setZero();
  if (uniform_steady_) return w;
  const models::WindSample sample = field_->at(0, r_ref, t);
  w.velocity = sample.velocity;
  w.acceleration = sample.acceleration;
  w.material_acceleration = sample.material_acceleration;
  if (gradient) *gradient = sample.gradient;
  return w;
}

TetherWind TetheredSystem::tether_wind(double t, bool mean) const {
  const std::shared_ptr<const models::WindField>& field = mean ? mean_field_ : field_;
  const bool uniform = mean ? config_.profile.kind == models::ProfileKind::uniform
                            : uniform_steady_;
  if (uniform) return TetherWind::uniform(field->mean_speed());
  TetherWind w;
  w.speed = field->mean_speed();
  w.at = [field, t, mean](int node, const Vec3& r) {
    const models::WindSample sample = mean ? field->mean(r) : field->at(1 + node, r, t);
    return NodeWind{sample.velocity, sample.gradient};
  };
  return w;
}

std::vector<Vec3> TetheredSystem::node_winds(double t, const Eigen::VectorXd& yt, const Vec3& rc,
                                             std::vector<Eigen::Matrix3d>* gradients) const {
  const int N = tether_.segments();
  const TetherWind wind = tether_wind(t);
  std::vector<Vec3> out(static_cast<std::size_t>(N + 1));
  if (gradients) gradients->assign(static_cast<std::size_t>(N + 1), Eigen::Matrix3d::Zero());
  for (int j = 0; j <= N; ++j) {
    const Vec3 r = j == 0   ? Vec3::Zero()
                   : j == N ? rc
                            : Vec3(yt.segment<3>(position_index(tether_, j)));
    const NodeWind w = wind(j, r);
    out[static_cast<std::size_t>(j)] = w.velocity;
    if (gradients) (*gradients)[static_cast<std::size_t>(j)] = w.gradient;
  }
  return out;
}

QuasiStaticSolution TetheredSystem::quasi_static(const Vec3& attachment, const TetherWind& wind,
                                                 bool wind_sensitivity) {
  QuasiStaticOptions options = qs_options_;
  options.wind_sensitivity = wind_sensitivity;
  QuasiStaticSolution sol =
      solve_quasi_static(tether_, attachment, wind, have_warm_ ? &warm_ : nullptr, options,
                         &qs_workspace_);
  warm_ = sol;
  have_warm_ = true;
  return sol;
}

QuasiStaticSolution TetheredSystem::tether_solution(double t, const Vec3& attachment,
                                                    bool wind_sensitivity) {
  return quasi_static(attachment, tether_wind(t), wind_sensitivity);
}

int TetheredSystem::column_of(int node, int component) const {
  return component < 3 ? position_index(tether_, node) + component
                       : velocity_index(tether_, node) + component - 3;
}

std::vector<double> TetheredSystem::state_at(const BalloonState& s) const {
  std::vector<double> y(static_cast<std::size_t>(size()));
  const BodyState b = s.pack();
  std::copy(b.data(), b.data() + kBodyStateSize, y.begin());
  if (dynamic()) {
    const Eigen::VectorXd t = equilibrium_dynamic_state(tether_, confluence_position(body_, s),
                                                       tether_wind(0.0, true));
    std::copy(t.data(), t.data() + tether_state_size_, y.begin() + kBodyStateSize);
  }
  return y;
}

std::vector<double> TetheredSystem::equilibrium_state() const {
  BalloonState s;
  s.attitude = equilibrium_.attitude;
  s.position_E = equilibrium_.cm_E;
  return state_at(s);
}

void TetheredSystem::derivatives(double t, const double* y, double* dy) {
  const int nb = kBodyStateSize, nt = tether_state_size_;
  const BalloonState s = BalloonState::unpack(y);
  const Vec3 rc = confluence_position(body_, s), vc = confluence_velocity(body_, s);
  const double reach = p_.CLC * 1.05 + 1.0;  // farther, the cable would have to stretch 5 %
  if (!s.position_E.allFinite() || !s.velocity_E.allFinite() || !s.rates_B.allFinite() ||
      rc.norm() > reach)
    throw NumericalError(fmt::format(
        "the balloon is {:.4g} m from the winch at t = {:.6g} s, beyond the cable's reach "
        "({} m)", rc.norm(), t, p_.CLC));
  Vec3 F_tether;
  double contact = 0.0;
  if (dynamic()) {
    Eigen::VectorXd yt = Eigen::Map<const Eigen::VectorXd>(y + nb, nt);
    Eigen::VectorXd ydot_t(nt);
    Vector3<double> force;
    dynamic_derivatives<double>(tether_, yt, rc, vc, node_winds(t, yt, rc), ydot_t, force,
                                &contact);
    F_tether = force;
    std::copy(ydot_t.data(), ydot_t.data() + nt, dy + nb);
    last_.nodes.assign(1, Vec3::Zero());
    for (int k = 1; k < tether_.segments(); ++k)
      last_.nodes.push_back(Vec3(yt.segment<3>(position_index(tether_, k))));
    last_.nodes.push_back(rc);
    last_.tension_top = F_tether.norm();
    const Vec3 first = last_.nodes.size() > 1 ? last_.nodes[1] : rc;
    last_.tension_winch =
        config_.axial_stiffness * std::max(0.0, first.norm() / tether_.segment_length() - 1.0);
  } else {
    const QuasiStaticSolution sol = quasi_static(rc, tether_wind(t));
    F_tether = sol.force_on_balloon;
    last_.nodes = sol.nodes;
    last_.tension_top = sol.T1;
    last_.tension_winch = sol.T0;
    for (const Vec3& f : sol.contact_forces) contact += f.norm();
  }
  ExternalLoads hull_loads;  // through the c.m. and about it
  if (config_.hull_contact) {
    const Capsule hull = hull_capsule(p_, body_, s);
    if (hull.centre.z() + 0.5 * hull.length > 0.0) {  // near the ground: ask ODE
      for (const ContactPoint& c : ground_->capsule_contacts(hull)) {
        const Vec3 arm_B = s.attitude.conjugate() * (c.position - s.position_E);
        const Vec3 v_point = s.velocity_E + s.attitude * s.rates_B.cross(arm_B);
        const Vec3 f = penalty_force(c, v_point, hull_law_);
        hull_loads.force_E += f;
        hull_loads.moment_B += arm_B.cross(s.attitude.conjugate() * f);
        contact += f.norm();
      }
    }
  }
  last_.contact_force = contact;
  const BalloonWind air = balloon_wind(t, reference_point_position(body_, s));
  last_.balloon_wind = air.velocity;
  const BodyDerivatives bd =
      balloon_derivatives(p_, aero_, body_, config_.dynamics, air, s, F_tether, hull_loads);
  std::copy(bd.dy.data(), bd.dy.data() + nb, dy);
}

void TetheredSystem::jacobian(double t, const double* y, Eigen::Ref<Eigen::MatrixXd> J) {
  const int nb = kBodyStateSize, nt = tether_state_size_;
  J.setZero();
  using D13 = Eigen::Matrix<double, 13, 1>;
  // A wind w0 with gradient G sampled at r0, seen at r: w0 + G (r - r0) (first order).
  const auto moved = [](const Vec3& w0, const Eigen::Matrix3d& G, const auto& r, const Vec3& r0) {
    using S = std::decay_t<decltype(r(0))>;
    Vector3<S> w;
    for (int i = 0; i < 3; ++i) {
      w(i) = S(w0(i));  // a constant: zero derivatives
      for (int k = 0; k < 3; ++k)
        if (G(i, k) != 0.0) w(i) += G(i, k) * (r(k) - r0(k));
    }
    return w;
  };
  // Columns of the body's 13 states: AD13 through the balloon and the tether's top.
  std::array<AD13, kBodyStateSize> yb;
  for (int i = 0; i < nb; ++i) yb[static_cast<std::size_t>(i)] = AD13(y[i], nb, i);
  const auto sa = BalloonStateT<AD13>::unpack(yb.data());
  const Vector3<AD13> rc = confluence_position(body_, sa), vc = confluence_velocity(body_, sa);
  const Vec3 rc0(rc.x().value(), rc.y().value(), rc.z().value());
  Vector3<AD13> F;
  if (dynamic()) {
    VectorX<AD13> yt(nt), ydt;
    for (int i = 0; i < nt; ++i) yt(i) = AD13(y[nb + i], D13::Zero());
    std::vector<Eigen::Matrix3d> G;
    const std::vector<Vec3> w =
        node_winds(t, Eigen::Map<const Eigen::VectorXd>(y + nb, nt), rc0, &G);
    std::vector<Vector3<AD13>> wind(w.size());
    for (std::size_t j = 0; j < w.size(); ++j)
      wind[j] = moved(w[j], Eigen::Matrix3d::Zero(), rc, rc0);
    wind.back() = moved(w.back(), G.back(), rc, rc0);  // node N moves with the balloon
    dynamic_derivatives<AD13>(tether_, yt, rc, vc, wind, ydt, F);
    for (int r = 0; r < nt; ++r) J.row(nb + r).head(nb) = ydt(r).derivatives().transpose();
  } else {
    // The quasi-static tether's force moves with the attachment by its exact spring matrix
    // K = -dF/dr (sim/lumped_tether.h).
    const QuasiStaticSolution sol = quasi_static(rc0, tether_wind(t));
    for (int i = 0; i < 3; ++i) {
      F(i) = AD13(sol.force_on_balloon(i), Eigen::Matrix<double, 13, 1>::Zero());
      for (int k = 0; k < 3; ++k) F(i) -= sol.stiffness(i, k) * (rc(k) - rc0(k));
    }
  }
  // The balloon's wind moves with its reference point through the mean gradient.
  const Vector3<AD13> rr = reference_point_position(body_, sa);
  const Vec3 rr0(rr.x().value(), rr.y().value(), rr.z().value());
  Eigen::Matrix3d G_ref;
  const BalloonWind air0 = balloon_wind(t, rr0, &G_ref);
  BalloonWindT<AD13> air;
  air.velocity = moved(air0.velocity, G_ref, rr, rr0);
  air.acceleration = moved(air0.acceleration, Eigen::Matrix3d::Zero(), rr, rr0);
  air.material_acceleration = moved(air0.material_acceleration, Eigen::Matrix3d::Zero(), rr, rr0);
  air.reference_speed = air0.reference_speed;
  const auto bd = balloon_derivatives<AD13>(p_, aero_, body_, config_.dynamics, air, sa, F);
  for (int r = 0; r < nb; ++r) J.row(r).head(nb) = bd.dy(r).derivatives().transpose();
  if (!dynamic()) return;

  // Columns of the tether's state: AD18 along the column groups, decompressed by rows.
  const int interior = tether_.interior_nodes();
  const BalloonState s = BalloonState::unpack(y);
  const Vec3 rcv = confluence_position(body_, s), vcv = confluence_velocity(body_, s);
  using D18 = Eigen::Matrix<double, 18, 1>;
  VectorX<AD18> yt(nt), ydt;
  for (int k = 1; k <= interior; ++k)
    for (int c = 0; c < 6; ++c)
      yt(column_of(k, c)) = AD18(y[nb + column_of(k, c)], 18, group_of(k, c));
  Vector3<AD18> r18, v18, F18;
  for (int i = 0; i < 3; ++i) {
    r18(i) = AD18(rcv(i), D18::Zero());
    v18(i) = AD18(vcv(i), D18::Zero());
  }
  std::vector<Eigen::Matrix3d> G;
  const std::vector<Vec3> w = node_winds(t, Eigen::Map<const Eigen::VectorXd>(y + nb, nt), rcv, &G);
  std::vector<Vector3<AD18>> wind(w.size());
  const int N = tether_.segments();
  for (int j = 0; j <= N; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    if (j == 0 || j == N) {
      wind[uj] = moved(w[uj], Eigen::Matrix3d::Zero(), r18, rcv);
    } else {
      const int c = position_index(tether_, j);
      const Vector3<AD18> rj(yt(c), yt(c + 1), yt(c + 2));
      wind[uj] = moved(w[uj], G[uj], rj, Vec3(y[nb + c], y[nb + c + 1], y[nb + c + 2]));
    }
  }
  dynamic_derivatives<AD18>(tether_, yt, r18, v18, wind, ydt, F18);
  for (int k = 1; k <= interior; ++k)
    for (int c = 0; c < 6; ++c) {
      const int col = column_of(k, c), g = group_of(k, c);
      for (int m = std::max(1, k - 1); m <= std::min(interior, k + 1); ++m)
        for (int cc = 0; cc < 6; ++cc) {
          const int row = column_of(m, cc);
          J(nb + row, nb + col) = ydt(row).derivatives()(g);
        }
    }
  BalloonStateT<AD18> s18;
  s18.position_E = s.position_E.cast<AD18>();
  s18.attitude = Eigen::Quaternion<AD18>(AD18(s.attitude.w(), D18::Zero()),
                                         AD18(s.attitude.x(), D18::Zero()),
                                         AD18(s.attitude.y(), D18::Zero()),
                                         AD18(s.attitude.z(), D18::Zero()));
  s18.velocity_E = s.velocity_E.cast<AD18>();
  s18.rates_B = s.rates_B.cast<AD18>();
  BalloonWindT<AD18> air18;
  const BalloonWind air_s = balloon_wind(t, reference_point_position(body_, s));
  air18.velocity = air_s.velocity.cast<AD18>();
  air18.acceleration = air_s.acceleration.cast<AD18>();
  air18.material_acceleration = air_s.material_acceleration.cast<AD18>();
  air18.reference_speed = air_s.reference_speed;
  const auto b18 = balloon_derivatives<AD18>(p_, aero_, body_, config_.dynamics, air18, s18, F18);
  for (int c = 0; c < 6; ++c) {  // only the node next to the balloon moves its force
    const int col = column_of(interior, c), g = group_of(interior, c);
    for (int r = 0; r < nb; ++r) J(r, nb + col) = b18.dy(r).derivatives()(g);
  }
}

// A node's state moves its own and its neighbours' derivatives (and the balloon's, for the
// node next to it), so nodes three apart share a group: 3 residues x 6 components; each
// body state is a group of its own (it moves the balloon's derivatives and those of the node
// next to it, through the attachment's position and velocity and the wind there).
std::vector<std::vector<int>> TetheredSystem::column_groups() const {
  const int nb = kBodyStateSize;
  std::vector<std::vector<int>> groups;
  for (int j = 0; j < nb; ++j) groups.push_back({j});
  std::vector<std::vector<int>> tether_groups(18);
  for (int k = 1; k <= (dynamic() ? tether_.interior_nodes() : 0); ++k)
    for (int c = 0; c < 6; ++c)
      tether_groups[static_cast<std::size_t>(group_of(k, c))].push_back(nb + column_of(k, c));
  std::erase_if(tether_groups, [](const std::vector<int>& g) { return g.empty(); });
  groups.insert(groups.end(), tether_groups.begin(), tether_groups.end());
  return groups;
}

std::vector<std::vector<int>> TetheredSystem::rows_of_columns() const {
  const int nb = kBodyStateSize, n = size();
  const int interior = dynamic() ? tether_.interior_nodes() : 0;
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(n));
  std::vector<int> body(static_cast<std::size_t>(nb));
  for (int i = 0; i < nb; ++i) body[static_cast<std::size_t>(i)] = i;
  if (interior >= 1)
    for (int c = 0; c < 6; ++c) body.push_back(nb + column_of(interior, c));
  for (int j = 0; j < nb; ++j) rows[static_cast<std::size_t>(j)] = body;
  for (int k = 1; k <= interior; ++k) {
    std::vector<int> r;
    for (int m = std::max(1, k - 1); m <= std::min(interior, k + 1); ++m)
      for (int c = 0; c < 6; ++c) r.push_back(nb + column_of(m, c));
    if (k == interior)
      for (int i = 0; i < nb; ++i) r.push_back(i);
    for (int c = 0; c < 6; ++c) rows[static_cast<std::size_t>(nb + column_of(k, c))] = r;
  }
  return rows;
}

std::vector<int> TetheredSystem::banded_order() const {
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(size()));
  const int interior = dynamic() ? tether_.interior_nodes() : 0;
  for (int k = 1; k <= interior; ++k)
    for (int c = 0; c < 6; ++c) order.push_back(kBodyStateSize + column_of(k, c));
  for (int j = 0; j < kBodyStateSize; ++j) order.push_back(j);
  return order;
}

}  // namespace kytoon::sim
