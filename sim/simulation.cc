#include "sim/simulation.h"

#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "models/equilibrium.h"
#include "models/errors.h"
#include "sim/ground_contact.h"
#include "sim/lumped_tether.h"
#include "sim/autodiff.h"
#include "sim/static_equilibrium.h"

namespace kytoon::sim {

Vec3 euler_relative_to_wind(const Quat& attitude) {
  const Quat rel = balloon_attitude_for(0.0).conjugate() * attitude;
  const Eigen::Matrix3d R = rel.toRotationMatrix();
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

namespace {

void validate(const SimulationConfig& c) {
  const auto bad = [](const char* key, const std::string& what) {
    throw InputError("", 0, key, what);
  };
  if (!(c.wind_speed > 0.0)) bad("speed", fmt::format("must be positive, got {}", c.wind_speed));
  if (!(c.wind_speed + c.disturbance.gust > 0.0))
    bad("gust", fmt::format("the wind after the gust, {} m/s, must be positive",
                            c.wind_speed + c.disturbance.gust));
  if (!(c.duration > 0.0)) bad("duration", fmt::format("must be positive, got {}", c.duration));
  if (!(c.output_interval > 0.0))
    bad("output_interval", fmt::format("must be positive, got {}", c.output_interval));
  if (c.segments < 1) bad("nodes", fmt::format("must be at least 1 segment, got {}", c.segments));
  if (!(c.relative_tolerance > 0.0) || !(c.absolute_tolerance > 0.0))
    bad("tolerances", "relative and absolute tolerances must be positive");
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

SimulationResult simulate(const models::BalloonParameters& p, const models::AeroModel& aero,
                          const SimulationConfig& config, const Progress& progress) {
  validate(config);
  const BalloonBody body = BalloonBody::from(p);
  auto ground = std::make_shared<const GroundContact>();
  TetherParameters tp = TetherParameters::from(p, config.segments);
  tp.axial_stiffness = config.axial_stiffness;
  tp.axial_damping = config.axial_damping;
  const LumpedTether tether(tp, ground);
  const bool dynamic = config.tether == TetherKind::dynamic;
  QuasiStaticOptions qs_options;
  if (dynamic) qs_options.axial_stiffness = config.axial_stiffness;  // consistent rest state
  const double V0 = config.wind_speed;

  // Static equilibrium on this tether, started from the report's (Neumark) equilibrium.
  Diagnostics scratch;
  const auto report = models::solve_equilibrium(p, aero, V0, scratch);
  QuasiStaticSolution warm;
  bool have_warm = false;
  auto qs_force = [&](const Vec3& r, double V) {
    QuasiStaticSolution sol =
        solve_quasi_static(tether, r, V, have_warm ? &warm : nullptr, qs_options);
    warm = sol;
    have_warm = true;
    return sol;
  };
  StaticEquilibrium eq;
  try {
    eq = solve_static_equilibrium(
        p, aero, V0, [&](const Vec3& r) { return qs_force(r, V0).force_on_balloon; },
        Vec3(report.tether.x1, 0.0, -report.tether.z1), report.trim.alpha, config.dynamics);
  } catch (const NumericalError& e) {
    throw NumericalError(fmt::format("the initial static equilibrium at V = {} m/s: {}", V0, e.what()));
  }

  // Initial state with the disturbance.
  const Disturbance& d = config.disturbance;
  constexpr double kDeg = M_PI / 180.0;
  BalloonState s0;
  s0.attitude = balloon_attitude_for(eq.pitch + d.pitch_deg * kDeg, d.roll_deg * kDeg,
                                     d.yaw_deg * kDeg);
  // Disturb about the c.m.: keep the c.m. where it is, then offset it.
  s0.position_E = eq.cm_E + d.offset;
  const double V = V0 + d.gust;
  const int nb = kBodyStateSize;
  const int nt = dynamic ? dynamic_state_size(tether) : 0;
  std::vector<double> y0(static_cast<std::size_t>(nb + nt));
  const BodyState b0 = s0.pack();
  std::copy(b0.data(), b0.data() + nb, y0.begin());
  if (dynamic) {
    const Eigen::VectorXd t0 = equilibrium_dynamic_state(tether, confluence_position(body, s0), V0);
    std::copy(t0.data(), t0.data() + nt, y0.begin() + nb);
  }

  // The hull's contact law: 1 cm of static sinking under the balloon's own mass.
  const ContactParameters hull_law = ContactParameters::for_mass(body.mass, 9.80665, 0.01);

  // Right-hand side; `last` keeps the tether data of the latest evaluation for the output.
  struct Last {
    double T_top = 0, T_winch = 0, contact = 0;
    std::vector<Vec3> nodes;
  } last;
  const double reach = p.CLC * 1.05 + 1.0;  // farther than this the cable would have to stretch 5 %
  auto rhs = [&](double t, const double* y, double* dy) {
    const BalloonState s = BalloonState::unpack(y);
    const Vec3 rc = confluence_position(body, s), vc = confluence_velocity(body, s);
    if (!s.position_E.allFinite() || rc.norm() > reach)
      throw NumericalError(fmt::format(
          "the balloon is {:.4g} m from the winch at t = {:.6g} s, beyond the cable's reach "
          "({} m)", rc.norm(), t, p.CLC));
    Vec3 F_tether;
    double contact = 0.0;
    if (dynamic) {
      const Eigen::Map<const Eigen::VectorXd> yt(y + nb, nt);
      Eigen::VectorXd ydot_t(nt);
      Eigen::VectorXd yt_copy = yt;
      Vector3<double> force;
      dynamic_derivatives<double>(tether, yt_copy, rc, vc, V, ydot_t, force);
      F_tether = force;
      std::copy(ydot_t.data(), ydot_t.data() + nt, dy + nb);
      last.nodes.assign(1, Vec3::Zero());
      for (int k = 1; k < tether.segments(); ++k)
        last.nodes.push_back(Vec3(yt.segment<3>(position_index(tether, k))));
      last.nodes.push_back(rc);
      last.T_top = F_tether.norm();
      const Vec3 first = last.nodes.size() > 1 ? last.nodes[1] : rc;
      last.T_winch = tp.axial_stiffness *
                     std::max(0.0, first.norm() / tether.segment_length() - 1.0);
    } else {
      const QuasiStaticSolution sol = qs_force(rc, V);
      F_tether = sol.force_on_balloon;
      last.nodes = sol.nodes;
      last.T_top = sol.T1;
      last.T_winch = sol.T0;
      for (const Vec3& f : sol.contact_forces) contact += f.norm();
    }
    ExternalLoads hull_loads;  // through the c.m. and about it
    if (config.hull_contact) {
      const Capsule hull = hull_capsule(p, body, s);
      if (hull.centre.z() + 0.5 * hull.length > 0.0) {  // near the ground: ask ODE
        for (const ContactPoint& c : ground->capsule_contacts(hull)) {
          const Vec3 arm_B = s.attitude.conjugate() * (c.position - s.position_E);
          const Vec3 v_point = s.velocity_E + s.attitude * s.rates_B.cross(arm_B);
          const Vec3 f = penalty_force(c, v_point, hull_law);
          hull_loads.force_E += f;
          hull_loads.moment_B += arm_B.cross(s.attitude.conjugate() * f);
          contact += f.norm();
        }
      }
    }
    last.contact = contact;
    const BodyDerivatives bd =
        balloon_derivatives(p, aero, body, config.dynamics, V, s, F_tether, hull_loads);
    std::copy(bd.dy.data(), bd.dy.data() + nb, dy);
  };

  OdeIntegrator ode(y0.size(), rhs, config.relative_tolerance, config.absolute_tolerance);
  // Column groups of the tether's state: a node's state moves its own and its neighbours'
  // derivatives (and the balloon's, for the node next to it), so nodes three apart share a
  // group: 3 residues x 6 components.
  const int interior = tether.interior_nodes();
  auto group_of = [&](int node, int component) { return ((node - 1) % 3) * 6 + component; };
  auto column_of = [&](int node, int component) {
    return component < 3 ? position_index(tether, node) + component
                         : velocity_index(tether, node) + component - 3;
  };
  if (config.jacobian == JacobianKind::difference_quotient && dynamic) {
    const int n = nb + nt;
    std::vector<std::vector<int>> rows(static_cast<std::size_t>(n)), groups(18);
    std::vector<int> all(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
    std::vector<std::vector<int>> body_groups;
    for (int j = 0; j < nb; ++j) {
      rows[static_cast<std::size_t>(j)] = all;
      body_groups.push_back({j});
    }
    for (int k = 1; k <= interior; ++k) {
      std::vector<int> r;
      for (int m = std::max(1, k - 1); m <= std::min(interior, k + 1); ++m)
        for (int c = 0; c < 6; ++c) r.push_back(nb + column_of(m, c));
      if (k == interior)
        for (int i = 0; i < nb; ++i) r.push_back(i);
      for (int c = 0; c < 6; ++c) {
        rows[static_cast<std::size_t>(nb + column_of(k, c))] = r;
        groups[static_cast<std::size_t>(group_of(k, c))].push_back(nb + column_of(k, c));
      }
    }
    std::erase_if(groups, [](const std::vector<int>& g) { return g.empty(); });
    body_groups.insert(body_groups.end(), groups.begin(), groups.end());
    ode.set_jacobian_sparsity(std::move(body_groups), std::move(rows));
  } else if (config.jacobian == JacobianKind::automatic) {
    ode.set_jacobian([&](double, const double* y, Eigen::Map<Eigen::MatrixXd> J) {
      J.setZero();
      // Columns of the body's 13 states: AD13 through the balloon and the tether's top.
      std::array<AD13, kBodyStateSize> yb;
      for (int i = 0; i < nb; ++i) yb[static_cast<std::size_t>(i)] = AD13(y[i], nb, i);
      const auto sa = BalloonStateT<AD13>::unpack(yb.data());
      const Vector3<AD13> rc = confluence_position(body, sa), vc = confluence_velocity(body, sa);
      const Vec3 rc0(rc.x().value(), rc.y().value(), rc.z().value());
      Vector3<AD13> F;
      if (dynamic) {
        VectorX<AD13> yt(nt), ydt;
        for (int i = 0; i < nt; ++i) yt(i) = AD13(y[nb + i], Eigen::Matrix<double, 13, 1>::Zero());
        dynamic_derivatives<AD13>(tether, yt, rc, vc, V, ydt, F);
        for (int r = 0; r < nt; ++r) J.row(nb + r).head(nb) = ydt(r).derivatives().transpose();
      } else {
        // The quasi-static tether's force moves with the attachment by its exact spring
        // matrix K = -dF/dr (sim/lumped_tether.h).
        const QuasiStaticSolution sol = qs_force(rc0, V);
        for (int i = 0; i < 3; ++i) {
          F(i) = AD13(sol.force_on_balloon(i), Eigen::Matrix<double, 13, 1>::Zero());
          for (int k = 0; k < 3; ++k)
            F(i) -= sol.stiffness(i, k) * (rc(k) - rc0(k));
        }
      }
      const auto bd = balloon_derivatives<AD13>(p, aero, body, config.dynamics, V, sa, F);
      for (int r = 0; r < nb; ++r) J.row(r).head(nb) = bd.dy(r).derivatives().transpose();
      if (!dynamic) return;
      // Columns of the tether's state: AD18 along the column groups, decompressed by rows.
      const BalloonState s = BalloonState::unpack(y);
      const Vec3 rcv = confluence_position(body, s), vcv = confluence_velocity(body, s);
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
      dynamic_derivatives<AD18>(tether, yt, r18, v18, V, ydt, F18);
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
      const auto b18 = balloon_derivatives<AD18>(p, aero, body, config.dynamics, V, s18, F18);
      for (int c = 0; c < 6; ++c) {  // only the node next to the balloon moves its force
        const int col = column_of(interior, c), g = group_of(interior, c);
        for (int r = 0; r < nb; ++r) J(r, nb + col) = b18.dy(r).derivatives()(g);
      }
    });
  }
  ode.reset(0.0, y0);
  SimulationResult result;
  result.trim_pitch = eq.pitch;
  result.equilibrium_cm_E = eq.cm_E;
  auto sample_at = [&](double t, const std::vector<double>& y) {
    std::vector<double> dy(y.size());
    try {
      rhs(t, y.data(), dy.data());  // refreshes `last` at the output state
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("at t = {:.6g} s: {}", t, e.what()));
    }
    const BalloonState s = BalloonState::unpack(y.data());
    const AirData air = air_data(body, BalloonMotion{s.attitude, s.velocity_E, s.rates_B, 0.0, 0.0}, V);
    Sample smp;
    smp.t = t;
    smp.cm_E = s.position_E;
    smp.euler_deg = euler_relative_to_wind(s.attitude) / kDeg;
    smp.rates_B = s.rates_B;
    smp.airspeed = air.speed;
    smp.alpha_deg = air.alpha / kDeg;
    smp.beta_deg = air.beta / kDeg;
    smp.tension_top = last.T_top;
    smp.tension_winch = last.T_winch;
    smp.contact_force = last.contact;
    smp.nodes = last.nodes;
    if (altitude(s.position_E) < -5.0)
      throw NumericalError(fmt::format("the balloon's c.m. is {:.3g} m below the ground at t = {:.6g} s",
                                       -altitude(s.position_E), t));
    return smp;
  };
  result.samples.push_back(sample_at(0.0, y0));
  std::vector<double> y;
  const int n_out = static_cast<int>(std::ceil(config.duration / config.output_interval - 1e-9));
  for (int k = 1; k <= n_out; ++k) {
    const double t = std::min(k * config.output_interval, config.duration);
    ode.advance(t, y);
    result.samples.push_back(sample_at(t, y));
    if (progress) progress(t, config.duration);
  }
  result.stats = ode.stats();
  return result;
}

}  // namespace kytoon::sim
