// The nonlinear model as one dynamical system dy/dt = f(y): the balloon
// (sim/balloon_dynamics.h) on a lumped tether (sim/lumped_tether.h, quasi-static or dynamic),
// with hull and cable in contact with the ground (sim/ground_contact.h), about the static
// equilibrium at a wind speed (sim/static_equilibrium.h). The integrator (sim/simulation.h)
// and the linearization (sim/linearization.h) call the same right-hand side and the same
// automatic-differentiation Jacobian through this class.
//
// Wind: one field (models/wind.h) seen at the wind stations: station 0 the balloon's
// aerodynamic reference point (all the balloon's terms: its loads, apparent mass, displaced
// air and alpha- and beta-rates, sim/balloon_dynamics.h), station 1 + k the tether's node k
// (its drag), each at its own position at the time of the evaluation. The static equilibrium
// is that of the mean field (its height profile); the coefficients' speed terms refer to
// the mean wind at the reference point's equilibrium position.
//
// State: the balloon's 13 (sim/balloon_dynamics.h), then, for the dynamic tether, its
// 6 (N - 1) node positions and velocities (sim/lumped_tether.h). The quasi-static tether has
// no state: its nodes are solved at every evaluation (warm-started from the previous one).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/wind.h"
#include "sim/balloon_body.h"
#include "sim/balloon_dynamics.h"
#include "sim/ground_contact.h"
#include "sim/lumped_tether.h"
#include "sim/static_equilibrium.h"

namespace kytoon::sim {

enum class TetherKind { quasi_static, dynamic };

// Where the static solve starts: the tether's attachment point (earth axes, m) and the pitch
// (rad), e.g. the equilibrium of a neighbouring wind speed.
struct StaticStart {
  Vec3 confluence_E = Vec3::Zero();
  double pitch = 0.0;
};

struct SystemConfig {
  double wind_speed = 20.0;        // V of the equilibrium, m/s (> 0), at the profile's
                                   // reference height
  models::WindProfile profile;     // the mean wind's height profile (default uniform)
  TetherKind tether = TetherKind::quasi_static;
  int segments = 20;               // N
  double axial_stiffness = 1.5e5;  // EA of the dynamic tether, N (lumped_tether.h)
  double axial_damping = 150.0;    // axial damping of the dynamic tether, N s
  DynamicsOptions dynamics;
  bool hull_contact = true;        // the hull (a capsule) collides with the ground
  // Start of the static solve; default the report's (Neumark) equilibrium at wind_speed.
  std::optional<StaticStart> start;
};

// What one evaluation of the right-hand side saw of the wind, the tether and the ground.
struct TetherSnapshot {
  Vec3 balloon_wind = Vec3::Zero();  // wind at the balloon's reference point, earth axes, m/s
  double tension_top = 0.0;     // N
  double tension_winch = 0.0;   // N
  double contact_force = 0.0;   // total ground force on tether and hull, N
  std::vector<Vec3> nodes;      // node positions 0 .. N, m
};

class TetheredSystem {
 public:
  // Solves the static equilibrium at config.wind_speed on this tether, started from
  // config.start or else the report's (Neumark) equilibrium. Throws InputError for a
  // configuration out of range, NumericalError (naming the speed) if the equilibrium is not
  // found.
  TetheredSystem(const models::BalloonParameters& p, const models::AeroModel& aero,
                 const SystemConfig& config);

  int size() const { return kBodyStateSize + tether_state_size_; }
  int tether_state_size() const { return tether_state_size_; }
  bool dynamic() const { return config_.tether == TetherKind::dynamic; }
  const SystemConfig& config() const { return config_; }
  const models::BalloonParameters& parameters() const { return p_; }
  const models::AeroModel& aero() const { return aero_; }
  const BalloonBody& body() const { return body_; }
  const LumpedTether& tether() const { return tether_; }
  const StaticEquilibrium& equilibrium() const { return equilibrium_; }

  // The wind the right-hand side sees: by default the steady mean field of the equilibrium,
  // models::WindField(config.wind_speed, config.profile). Throws InputError for a null field.
  void set_wind_field(std::shared_ptr<const models::WindField> field);
  const models::WindField& wind_field() const { return *field_; }
  // A steady field of mean speed V with the configuration's profile (V > 0; a step of the
  // mean wind: the coefficients' speed terms then refer to V's mean at the balloon).
  void set_wind_speed(double V);
  double wind_speed() const { return field_->mean_speed(); }  // the field's mean speed, m/s
  // The wind stations at the static equilibrium (earth axes, m): 0 the balloon's aerodynamic
  // reference point, 1 + k the tether's node k = 0 .. N (0 the winch, N the confluence point).
  std::vector<Vec3> wind_stations() const;
  // V_ref: the current field's mean speed at the reference point's equilibrium position, m/s.
  double reference_speed() const { return reference_speed_; }
  // The wind of the current field at the balloon's reference point r_ref at time t, with its
  // mean gradient there (when `gradient` is not null).
  BalloonWind balloon_wind(double t, const Vec3& r_ref, Eigen::Matrix3d* gradient = nullptr) const;
  // The wind of the current field on the tether's nodes at time t (the mean field's with
  // `mean`).
  TetherWind tether_wind(double t, bool mean = false) const;
  // The dynamic tether's node winds 0 .. N at time t for the node positions of its state `yt`
  // (node N at the attachment rc), with their mean gradients when `gradients` is not null.
  std::vector<Vec3> node_winds(double t, const Eigen::VectorXd& yt, const Vec3& rc,
                               std::vector<Eigen::Matrix3d>* gradients = nullptr) const;
  // The quasi-static tether's solution with its top at `attachment` in the current field at
  // time t (warm-started from the latest), with its sensitivity to the node winds when asked
  // (QuasiStaticOptions::wind_sensitivity).
  QuasiStaticSolution tether_solution(double t, const Vec3& attachment,
                                      bool wind_sensitivity = false);

  // The balloon in state `s` with the dynamic tether's nodes at rest in their equilibrium
  // (stretched by T / EA) at the equilibrium's wind for the attachment point there.
  std::vector<double> state_at(const BalloonState& s) const;
  // The static equilibrium itself: state_at(balloon at rest in the equilibrium pose).
  std::vector<double> equilibrium_state() const;

  // dy = f(y). Throws NumericalError (naming the time) if the balloon leaves physical
  // bounds (farther from the winch than the cable allows, a non-finite state).
  void derivatives(double t, const double* y, double* dy);
  // J = df/dy (size() x size()) at time t by automatic differentiation: AD13 through the
  // balloon and the tether's top, the quasi-static tether through its exact spring matrix,
  // the dynamic tether's columns along their 18 groups; the wind's dependence on the
  // positions through the mean field's gradient (exact for a steady field; a gust's or the
  // turbulence's own gradient is left out). The hull contact is left out (it only steers
  // CVODE's Newton iteration; at an equilibrium in the air it is zero).
  void jacobian(double t, const double* y, Eigen::Ref<Eigen::MatrixXd> J);
  // At t = 0 (a steady field does not depend on it).
  void jacobian(const double* y, Eigen::Ref<Eigen::MatrixXd> J) { jacobian(0.0, y, J); }

  // Column groups and row sets of the dynamic tether's right-hand side for the integrator's
  // grouped difference quotient (OdeIntegrator::set_jacobian_sparsity).
  std::vector<std::vector<int>> column_groups() const;
  std::vector<std::vector<int>> rows_of_columns() const;
  // The dynamic tether's states node by node from the winch (r_1, v_1, r_2, v_2, ...), then
  // the balloon's 13 after the top node, as indices of the state: each node moves only its
  // neighbours and the balloon only the top node, so the Jacobian is banded in this order
  // (OdeIntegrator's banded solve, band_for(banded_order(), rows_of_columns())).
  std::vector<int> banded_order() const;

  // The tether and contact data of the latest derivatives() call.
  const TetherSnapshot& last() const { return last_; }

 private:
  QuasiStaticSolution quasi_static(const Vec3& attachment, const TetherWind& wind,
                                   bool wind_sensitivity = false);
  int group_of(int node, int component) const { return ((node - 1) % 3) * 6 + component; }
  int column_of(int node, int component) const;

  models::BalloonParameters p_;
  models::AeroModel aero_;
  SystemConfig config_;
  BalloonBody body_;
  std::shared_ptr<const GroundContact> ground_;
  LumpedTether tether_;
  QuasiStaticOptions qs_options_;
  ContactParameters hull_law_;
  int tether_state_size_ = 0;
  std::shared_ptr<const models::WindField> mean_field_;  // the equilibrium's
  std::shared_ptr<const models::WindField> field_;       // what the right-hand side sees
  bool uniform_steady_ = true;  // field_ is steady and uniform: the report's wind
  double reference_speed_ = 0.0;
  StaticEquilibrium equilibrium_;
  Vec3 reference_point_eq_ = Vec3::Zero();
  std::vector<Vec3> equilibrium_nodes_;
  QuasiStaticSolution warm_;
  bool have_warm_ = false;
  QuasiStaticWorkspace qs_workspace_;  // the solves' scratch storage (no state)
  TetherSnapshot last_;
};

}  // namespace kytoon::sim
