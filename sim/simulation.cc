#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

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

void bad(const char* key, const std::string& what) { throw InputError("", 0, key, what); }

// The integration settings (the model's are checked by TetheredSystem).
void validate_run(const SimulationConfig& c) {
  if (!(c.duration > 0.0) || !(c.duration <= kMaxDuration))
    bad("duration", fmt::format("expected a duration in (0, {:g}] s, got {}", kMaxDuration,
                                c.duration));
  if (!(c.output_interval > 0.0) || !std::isfinite(c.output_interval))
    bad("output_interval", fmt::format("must be positive, got {}", c.output_interval));
  if (!(c.duration / c.output_interval <= static_cast<double>(kMaxSamples)))
    bad("output_interval",
        fmt::format("a duration of {} s in steps of {} s is {:.3g} samples; at most {} are "
                    "allowed (a longer interval or a shorter duration)",
                    c.duration, c.output_interval, c.duration / c.output_interval, kMaxSamples));
  if (!(c.relative_tolerance > 0.0 && c.relative_tolerance < 1.0) ||
      !(c.absolute_tolerance > 0.0 && c.absolute_tolerance < 1.0))
    bad("tolerances", fmt::format("relative and absolute tolerances must be in (0, 1), got {} "
                                  "and {}",
                                  c.relative_tolerance, c.absolute_tolerance));
  const Disturbance& d = c.disturbance;
  for (const double x : {d.pitch_deg, d.yaw_deg, d.roll_deg, d.gust, d.offset.x(), d.offset.y(),
                         d.offset.z()})
    if (!std::isfinite(x)) bad("disturbance", "every value of the disturbance must be finite");
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

SystemConfig SimulationConfig::system() const {
  SystemConfig s;
  s.wind_speed = wind_speed;
  s.profile = profile;
  s.tether = tether;
  s.segments = segments;
  s.axial_stiffness = axial_stiffness;
  s.axial_damping = axial_damping;
  s.dynamics = dynamics;
  s.hull_contact = hull_contact;
  return s;
}

SimulationResult simulate(const models::BalloonParameters& p, const models::AeroModel& aero,
                          const SimulationConfig& config, const Progress& progress) {
  validate_run(config);
  if (!(config.wind_speed + config.disturbance.gust > 0.0))
    bad("gust", fmt::format("the wind after the gust, {} m/s, must be positive",
                            config.wind_speed + config.disturbance.gust));
  TetheredSystem system(p, aero, config.system());
  const StaticEquilibrium& eq = system.equilibrium();
  // Initial state with the disturbance, about the c.m.: keep the c.m. where it is, then
  // offset it (the dynamic tether's nodes start at rest in their equilibrium for that pose).
  const Disturbance& d = config.disturbance;
  BalloonState s0;
  s0.attitude = balloon_attitude_for(eq.pitch + d.pitch_deg * kDeg, d.roll_deg * kDeg,
                                     d.yaw_deg * kDeg);
  s0.position_E = eq.cm_E + d.offset;
  const std::vector<double> y0 = system.state_at(s0);
  system.set_wind_field(run_wind_field(system, config));
  return simulate(system, y0, config, progress);
}

std::shared_ptr<const models::WindField> run_wind_field(const TetheredSystem& system,
                                                        const SimulationConfig& config) {
  const double V = config.wind_speed + config.disturbance.gust;
  auto field = std::make_shared<models::WindField>(V, config.profile);
  const std::vector<Vec3> stations = system.wind_stations();
  for (models::DiscreteGust g : config.gusts) {
    g.front_x += stations.front().x();
    field->add_gust(g);
  }
  if (config.turbulence)
    field->set_turbulence(std::make_shared<const models::TurbulenceSeries>(
        *config.turbulence, V, stations, config.duration, config.seed));
  return field;
}

SimulationResult simulate(TetheredSystem& system, const std::vector<double>& y0,
                          const SimulationConfig& config, const Progress& progress) {
  validate_run(config);
  if (static_cast<int>(y0.size()) != system.size())
    throw InputError("", 0, "initial state",
                     fmt::format("{} values for a system of {}", y0.size(), system.size()));
  const StaticEquilibrium& eq = system.equilibrium();
  std::optional<BandLayout> band;
  if (config.linear_solver == LinearSolverKind::banded && system.tether_state_size() > 0)
    band = band_for(system.banded_order(), system.rows_of_columns());
  OdeIntegrator ode(y0.size(), [&](double t, const double* y, double* dy) {
    system.derivatives(t, y, dy);
  }, config.relative_tolerance, config.absolute_tolerance, std::move(band));
  if (config.jacobian == JacobianKind::difference_quotient && system.dynamic())
    ode.set_jacobian_sparsity(system.column_groups(), system.rows_of_columns());
  else if (config.jacobian == JacobianKind::automatic)
    ode.set_jacobian([&](double t, const double* y, Eigen::Map<Eigen::MatrixXd> J) {
      system.jacobian(t, y, J);
    });
  ode.reset(0.0, y0);
  SimulationResult result;
  result.trim_pitch = eq.pitch;
  result.equilibrium_cm_E = eq.cm_E;
  auto sample_at = [&](double t, const std::vector<double>& y) {
    std::vector<double> dy(y.size());
    try {
      system.derivatives(t, y.data(), dy.data());  // refreshes last() at the output state
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("at t = {:.6g} s: {}", t, e.what()));
    }
    const BalloonState s = BalloonState::unpack(y.data());
    const TetherSnapshot& last = system.last();
    BalloonWind wind;
    wind.velocity = last.balloon_wind;
    const AirData air = air_data(
        system.body(), BalloonMotion{s.attitude, s.velocity_E, s.rates_B, 0.0, 0.0}, wind);
    Sample smp;
    smp.t = t;
    smp.cm_E = s.position_E;
    smp.euler_deg = euler_relative_to_wind(s.attitude) / kDeg;
    smp.attitude = s.attitude;
    smp.velocity_E = s.velocity_E;
    smp.rates_B = s.rates_B;
    smp.airspeed = air.speed;
    smp.alpha_deg = air.alpha / kDeg;
    smp.beta_deg = air.beta / kDeg;
    smp.tension_top = last.tension_top;
    smp.tension_winch = last.tension_winch;
    smp.contact_force = last.contact_force;
    // (+ 0: no negative zero for the lateral component of a wind along x.)
    smp.wind_uvw = models::uvw_from_earth(last.balloon_wind) + Vec3::Zero();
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
