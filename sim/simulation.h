// A time-domain run of the nonlinear model (sim/tethered_system.h: the balloon on a lumped
// tether, quasi-static or dynamic, hull and cable in contact with the ground) integrated by
// CVODE (sim/ode_integrator.h), starting from the static equilibrium at the wind speed
// (sim/static_equilibrium.h) with an optional disturbance, or from any state.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/turbulence.h"
#include "models/wind.h"
#include "sim/balloon_dynamics.h"
#include "sim/ode_integrator.h"
#include "sim/tethered_system.h"

namespace kytoon::sim {

// The integrator's Jacobian: automatic differentiation of the right-hand side (the body's
// equations by AutoDiffScalar, the dynamic tether's along its 18 column groups, the
// quasi-static tether through its exact spring matrix), or grouped difference quotients.
enum class JacobianKind { automatic, difference_quotient };

// The integrator's linear solver: banded, in the node-by-node order of the dynamic tether
// (TetheredSystem::banded_order(); the quasi-static tether's 13 states are solved dense), or
// dense in every case.
enum class LinearSolverKind { banded, dense };

struct Disturbance {
  double pitch_deg = 0.0;      // added to the trim pitch at t = 0, deg
  double yaw_deg = 0.0;        // deg
  double roll_deg = 0.0;       // deg
  Vec3 offset = Vec3::Zero();  // c.m. displacement at t = 0, earth axes, m (the tether
                               // follows: quasi-static at once, dynamic from its shape)
  double gust = 0.0;           // step of the mean wind speed at t = 0, m/s
};

// Limits of a run: its duration, s, and its number of output samples (duration /
// output_interval), which are kept in memory and written as tables.
inline constexpr double kMaxDuration = 1e7;
inline constexpr long kMaxSamples = 1000000;

struct SimulationConfig {
  double wind_speed = 20.0;        // V before the gust, m/s (> 0), at the profile's
                                   // reference height
  double duration = 60.0;          // s
  double output_interval = 0.05;   // s between samples
  TetherKind tether = TetherKind::quasi_static;
  int segments = 20;               // N
  double axial_stiffness = 1.5e5;  // EA of the dynamic tether, N (lumped_tether.h)
  double axial_damping = 150.0;    // axial damping of the dynamic tether, N s
  DynamicsOptions dynamics;
  double relative_tolerance = 1e-6;  // CVODE
  double absolute_tolerance = 1e-8;  // CVODE (m, m/s, rad, rad/s)
  bool hull_contact = true;          // the hull (a capsule) collides with the ground
  JacobianKind jacobian = JacobianKind::automatic;  // the hull contact's derivative is left
                                                    // out of it (it only steers Newton)
  LinearSolverKind linear_solver = LinearSolverKind::banded;
  Disturbance disturbance;
  // The wind of the run (models/wind.h): the mean's height profile (the equilibrium's too),
  // discrete gusts and turbulence on top of the mean speed V + disturbance.gust. A gust's
  // front_x is measured from the balloon's reference point at the equilibrium: with 0 the
  // gust's time origin is when it reaches the balloon.
  models::WindProfile profile;
  std::vector<models::DiscreteGust> gusts;
  // Turbulence synthesised once for the run (models::TurbulenceSeries over the wind stations
  // of the equilibrium, TetheredSystem::wind_stations(), for the run's duration).
  std::optional<models::TurbulenceSpec> turbulence;
  std::uint64_t seed = 1;  // of the turbulence

  SystemConfig system() const;  // the model's part of it
};

struct Sample {
  double t = 0.0;               // s
  Vec3 cm_E;                    // c.m. position, m
  Vec3 euler_deg;               // roll, pitch, yaw relative to facing the wind, deg
  Quat attitude;                // q_EB
  Vec3 velocity_E;              // c.m. velocity, m/s
  Vec3 rates_B;                 // p, q, r, rad/s
  double airspeed = 0.0;        // m/s
  double alpha_deg = 0.0, beta_deg = 0.0;
  double tension_top = 0.0;     // N
  double tension_winch = 0.0;   // N
  double contact_force = 0.0;   // total ground force on tether and hull, N
  Vec3 wind_uvw = Vec3::Zero(); // the wind at the balloon's reference point, (u, v, w)
                                // (models/wind.h: earth x, -y, z), m/s
  std::vector<Vec3> nodes;      // tether node positions 0 .. N, m
};

struct SimulationResult {
  std::vector<Sample> samples;
  IntegratorStats stats;
  double trim_pitch = 0.0;      // rad, of the static equilibrium
  Vec3 equilibrium_cm_E;        // m
};

// Progress: called after each output sample with (t, duration).
using Progress = std::function<void(double t, double duration)>;

// Throws InputError for a configuration out of range, NumericalError (naming the time and
// the quantity) if the integration fails, a value is not finite, or the balloon leaves
// physical bounds (below the ground by more than its radius, or farther from the winch
// than the cable length allows).
SimulationResult simulate(const models::BalloonParameters& p, const models::AeroModel& aero,
                          const SimulationConfig& config, const Progress& progress = {});

// The wind field of a run of `config` on `system` (its equilibrium's stations): mean speed
// V + disturbance.gust with the profile, the gusts (front_x from the balloon) and the
// turbulence. Throws InputError for a bad gust, profile or turbulence setting.
std::shared_ptr<const models::WindField> run_wind_field(const TetheredSystem& system,
                                                        const SimulationConfig& config);

// Integrates `system` (in its current wind field) from the state y0 at t = 0 for
// config.duration, with config's output interval, tolerances and Jacobian; config's model
// fields and disturbance are not used. Errors as above.
SimulationResult simulate(TetheredSystem& system, const std::vector<double>& y0,
                          const SimulationConfig& config, const Progress& progress = {});

// Euler angles (roll, pitch, yaw; rad) of an attitude relative to facing the wind.
Vec3 euler_relative_to_wind(const Quat& attitude);

}  // namespace kytoon::sim
