// The lumped tether of the nonlinear simulator: a cable of N straight segments from the winch
// (node 0, fixed at the earth-frame origin, sim/frames.h) to the attachment point on the
// balloon (node N, position and velocity given by the balloon model), in two models:
// quasi-static (massless nodes in equilibrium at every instant) and dynamic (lumped masses).
//
// Loads, per segment s from node s to node s+1 (d_s = r_{s+1} - r_s, lambda_s = |d_s|,
// e_s = d_s / lambda_s, unstretched length L0 = l / N), lumped half on each end node:
//   weight   w L0 along +z (down);
//   drag     lambda_s c_d |u_n| u_n, c_d = rho C_Dc d_c / 2, with u_n = u - (u.e_s) e_s the
//            component normal to the segment of the air velocity u relative to the node
//            (u = w_node - v_node, w_node the wind at the node's own position: TetherWind;
//            the report's is V along +x everywhere). Each end node takes the half segment's
//            drag in its own wind. For a cable at rest in a uniform wind this is Neumark's
//            n sin^2(angle between segment and wind) per unit length, n = c_d V^2 (report
//            eq. 12a), along the wind's normal component; no tangential drag, as in Neumark.
//            The fluid's acceleration exerts no force on the cable: its displaced air
//            (rho pi d_c^2 / 4 = 1.9e-4 kg/m against the cable's 0.035 kg/m) is neglected;
//   ground   interior nodes are spheres of the cable's radius; contact with the plane z = 0
//            through sim/ground_contact.h (dCollide geometry, penalty spring-damper and
//            regularised friction), sized so that a node sinks `sinking` under its weight.
// Node N carries half the top segment's weight and drag: the force on the balloon includes
// them (they vanish as 1/N), and the balloon model may add top_mass() to its own.
//
// Quasi-static (report-consistent, the DESIGN.md contract): unknowns r_1..r_{N-1} and the
// force densities q_s = T_s / lambda_s; equations, for each interior node j and segment s,
//   q_j d_j - q_{j-1} d_{j-1} + (lumped loads on j) + (contact on j) = 0,
//   lambda_s - L0 - L0 q_s lambda_s / EA = 0       (EA = infinity: inextensible, Neumark's),
// solved by Newton with a backtracking line search; the Jacobian is assembled from per-segment
// and per-node blocks differentiated with Eigen's AutoDiffScalar. Ordered node by node
// (q_0, r_1, q_1, ..., r_{N-1}, q_{N-1}) it is a band matrix of 6 sub- and super-diagonals, so
// each iteration costs O(N) (sim/banded_lu.h: the dense LU's pivots). The spring matrix
// K = -dF/dr_N of the force F on the balloon follows by implicit differentiation of the same
// residual (exact for the discrete model, no finite differences).
//
// Dynamic: node masses m = w L0 / g, axial force of segment s (Kelvin-Voigt, no compression)
//   T_s = max(0, EA (lambda_s - L0) / L0 + C (e_s . (v_{s+1} - v_s)) / L0),
//   m r_j'' = T_j e_j - T_{j-1} e_{j-1} + (lumped loads on j) + (contact on j),  j = 1..N-1.
// Step-size limit for explicit integration: the highest axial mode, omega <= 2 sqrt(EA / (L0 m))
// (1360 rad/s for the defaults with N = 20), and the contact, sqrt(k_c / m) (100 rad/s); an
// implicit (BDF) integrator is not limited by them.
//
// The dynamic right-hand side is a template on the scalar so that the integrator's Jacobian
// can be Eigen's AutoDiffScalar of this same code.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "models/balloon_parameters.h"
#include "sim/frames.h"
#include "sim/ground_contact.h"

namespace kytoon::sim {

// Ground contact of the tether's interior nodes.
struct TetherGroundOptions {
  bool enabled = true;         // false: no ground (a cable hanging below the winch, tests)
  double node_radius = 0.0;    // radius of the node spheres, m; 0 = half the cable diameter
  double sinking = 1e-3;       // static sinking of a node under its own weight, m: small
                               // against the cable diameter (14 mm), large enough to keep the
                               // contact frequency sqrt(g / sinking) = 100 rad/s modest
  double damping_ratio = 1.0;  // contact damping / critical damping of a node, -: no bounce
  double friction = 0.5;       // Coulomb coefficient rope on soil or grass (0.3-0.6), -
  double slip_speed = 0.01;    // friction regularisation speed v_s, m/s (ground_contact.h)
};

// Most segments a tether may have: the quasi-static Newton matrix (4N - 3 unknowns) is banded,
// its work grows as N; the integrator's analytic Jacobian (dynamic, 6 (N - 1) + 13 states) is
// filled as a dense matrix, its storage grows as N^2; 500 segments is three times the finest
// of docs/tether-convergence.md.
inline constexpr int kMaxSegments = 500;

// The tether's properties (defaults: the LRC reference tether of the report, table I).
struct TetherParameters {
  int segments = 20;                // N, number of segments, - (1 .. kMaxSegments)
  double length = 61.0;             // l_c, unstretched cable length, m
  double weight_per_length = 0.343; // w_c, N/m
  double diameter = 0.0141;         // d_c, m
  double drag_coefficient = 1.17;   // C_Dc on the diameter, - (0: no aerodynamics)
  double air_density = 1.225;       // rho, kg/m^3
  double gravity = 9.80665;         // g, m/s^2 (node masses w L0 / g)
  // EA, N: dynamic model and the extensible quasi-static solve. A 14 mm tether weighing
  // 0.343 N/m is a polymer rope (a 14 mm steel rope weighs ~9 N/m): for polyester (Dacron,
  // the balloon tethers of the time) the fibre area is the linear density 0.035 kg/m over
  // 1380 kg/m^3 = 25 mm^2, times a rope modulus of ~6 GPa, EA ~ 1.5e5 N (0.3 % strain at the
  // 400 N of V = 30 m/s).
  double axial_stiffness = 1.5e5;
  // C, N s: axial Kelvin-Voigt damping, T_damp = C strain rate. C = EA tau with tau = 1 ms:
  // a loss factor omega tau = 0.1 at the first axial mode of the 61 m tether
  // (pi / l sqrt(EA / mu) = 107 rad/s; polyester ropes show 0.05-0.15), and a damping ratio
  // ~0.6 on the highest mode of a 20-segment chain, which keeps those modes from ringing.
  double axial_damping = 150.0;
  TetherGroundOptions ground;

  // Throws InputError naming the field for a value out of range.
  void validate() const;
  // The report's tether (CLC, WC, CDIAM, CDC, RHO) with N segments.
  static TetherParameters from(const models::BalloonParameters& p, int segments);
};

class LumpedTether {
 public:
  // Validates the parameters (InputError). `ground` may be shared with other models; one is
  // created when it is null and the ground is enabled.
  explicit LumpedTether(const TetherParameters& parameters,
                        std::shared_ptr<const GroundContact> ground = nullptr);

  const TetherParameters& parameters() const { return p_; }
  int segments() const { return p_.segments; }
  int interior_nodes() const { return p_.segments - 1; }
  double segment_length() const { return p_.length / p_.segments; }       // L0, m
  double node_mass() const { return node_weight() / p_.gravity; }         // interior, kg
  double node_weight() const { return p_.weight_per_length * segment_length(); }  // N
  double top_mass() const { return 0.5 * node_mass(); }                   // lumped at node N, kg
  double drag_factor() const;                                             // c_d, N s^2 / m^4
  double node_radius() const;                                             // m
  bool ground_enabled() const { return p_.ground.enabled; }
  const ContactParameters& node_contact() const { return contact_; }
  const GroundContact* ground() const { return ground_.get(); }

 private:
  TetherParameters p_;
  std::shared_ptr<const GroundContact> ground_;
  ContactParameters contact_;
};

// --- Wind along the tether -------------------------------------------------------------------

// The wind at a node: velocity and its gradient with position (earth axes). The gradient
// carries the wind's first-order dependence on the node's position into the Jacobians (the
// mean wind's shear); the velocity is always the wind at the position asked for.
struct NodeWind {
  Vec3 velocity = Vec3::Zero();                        // m/s
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();  // d velocity / d r, 1/s
};

// The wind the nodes see: `at(node, r)` for node 0 .. N at position r (earth axes, m), or, with
// `at` empty, a uniform wind `speed` along +x (the report's).
struct TetherWind {
  std::function<NodeWind(int node, const Vec3& r)> at;
  // The mean speed V, m/s: the uniform wind's speed, and otherwise the scale of the node drag
  // in the solver's convergence test (QuasiStaticOptions::tolerance) and in its messages.
  double speed = 0.0;

  static TetherWind uniform(double V) { return TetherWind{{}, V}; }
  NodeWind operator()(int node, const Vec3& r) const {
    if (at) return at(node, r);
    return NodeWind{Vec3(speed, 0.0, 0.0), Eigen::Matrix3d::Zero()};
  }
};

// --- Quasi-static model ----------------------------------------------------------------------

struct QuasiStaticOptions {
  // EA used in the segment constraint, N; infinity = inextensible (Neumark). The dynamic
  // initialisation passes the tether's axial_stiffness.
  double axial_stiffness = std::numeric_limits<double>::infinity();
  int max_iterations = 100;  // Newton iterations before NumericalError, -
  // Convergence: every node force residual below tolerance * (node weight + node drag at V)
  // and every segment constraint below tolerance * L0. 1e-11 is ~1e3 rounding units of the
  // tensions (T / node load <= 100), so it is reachable and leaves the force on the balloon
  // accurate to ~1e-11 of a node load.
  double tolerance = 1e-11;
  // Also the solution's first-order sensitivity to the node winds (wind_force, wind_pull)
  // and the winch pull's to the attachment (pull_stiffness): implicit differentiation of the
  // residual with the factorisation that gives the spring matrix.
  bool wind_sensitivity = false;
};

struct QuasiStaticSolution {
  std::vector<Vec3> nodes;           // r_0 .. r_N, earth axes, m (r_0 = 0, r_N the attachment)
  Eigen::VectorXd tensions;          // T_s, segment s = 0 .. N-1, N
  std::vector<Vec3> contact_forces;  // ground force on each node 0 .. N (0 at the ends), N
  Vec3 force_on_balloon = Vec3::Zero();  // F, force of the tether on the balloon, earth axes, N
  Vec3 winch_pull = Vec3::Zero();    // force of the cable on the winch (the cable's tension
                                     // vector at node 0, pointing up the cable), N
  double T0 = 0.0;       // tension at the winch, |winch_pull|, N
  double gamma0 = 0.0;   // elevation of the cable above the horizontal at the winch, rad
  double T1 = 0.0;       // tension at the balloon, |force_on_balloon|, N
  double gamma1 = 0.0;   // elevation of the cable at the balloon, of -force_on_balloon, rad
  // K = -dF/dr_N, N/m, earth axes (x downwind, y, z DOWN); row = force component, column =
  // displacement. In Neumark's axes (x downwind, z up) k_xz and k_zx change sign.
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();
  // With QuasiStaticOptions::wind_sensitivity: dF/dw_j and d winch_pull/dw_j (3 x 3 (N + 1),
  // node j's wind velocity in columns 3 j .. 3 j + 2, earth axes, N s/m) at a fixed
  // attachment, and d winch_pull/dr_N (N/m). Empty otherwise.
  Eigen::MatrixXd wind_force, wind_pull;
  Eigen::Matrix3d pull_stiffness = Eigen::Matrix3d::Zero();
  Eigen::VectorXd unknowns;  // Newton unknowns (r_1..r_{N-1}, q_0..q_{N-1}): the warm start
  // d unknowns / dr_N (size of unknowns x 3; m/m and N/m^2 per m), from the factorisation of
  // the spring matrix: a warm start elsewhere begins at unknowns + unknowns_rate (r - r_N).
  Eigen::MatrixXd unknowns_rate;
  int iterations = 0;        // Newton iterations used, -
  double residual = 0.0;     // final scaled residual (max norm, see QuasiStaticOptions), -
};

// Scratch storage of solve_quasi_static kept from one call to the next: the Newton matrix and
// its factors, the residuals and the steps, so that a simulation's right-hand sides (one solve
// each) reuse it instead of allocating it anew. It holds no result: a solve gives the same
// solution with or without one, and a copy starts empty. One thread at a time may use it.
class QuasiStaticWorkspace {
 public:
  QuasiStaticWorkspace();
  QuasiStaticWorkspace(const QuasiStaticWorkspace&);             // an empty one
  QuasiStaticWorkspace& operator=(const QuasiStaticWorkspace&);  // keeps its own storage
  QuasiStaticWorkspace(QuasiStaticWorkspace&&) noexcept;
  QuasiStaticWorkspace& operator=(QuasiStaticWorkspace&&) noexcept;
  ~QuasiStaticWorkspace();

  struct Impl;  // sim/lumped_tether.cc
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Equilibrium of the massless-node tether with its top at `attachment` (earth axes, m) in the
// wind `wind` (each node's drag in the wind at its position; the Newton matrix and the spring
// matrix take the wind's gradient). `warm_start` (same tether size) seeds Newton with its
// unknowns moved to first order to this attachment (its unknowns_rate); otherwise a parabolic
// sag of the right length in the vertical plane of the chord. Newton stops at the convergence
// test (QuasiStaticOptions::tolerance), then takes one more correction with its last matrix,
// factorised anyway for the spring matrix: the solution is then at the rounding floor of the
// equations, whatever the warm start; the derivatives (stiffness, sensitivities, unknowns_rate)
// are those at the last Newton point, itself within the tolerance.
// Throws InputError for a non-finite attachment or wind, NumericalError naming the attachment
// point and the residual if Newton fails (e.g. an attachment farther than the cable reaches).
// `workspace`, when given, lends its storage (results are the same without it).
QuasiStaticSolution solve_quasi_static(const LumpedTether& tether, const Vec3& attachment,
                                       const TetherWind& wind,
                                       const QuasiStaticSolution* warm_start = nullptr,
                                       const QuasiStaticOptions& options = {},
                                       QuasiStaticWorkspace* workspace = nullptr);
// The same in a uniform wind `wind_speed` (m/s, along +x).
inline QuasiStaticSolution solve_quasi_static(const LumpedTether& tether, const Vec3& attachment,
                                              double wind_speed,
                                              const QuasiStaticSolution* warm_start = nullptr,
                                              const QuasiStaticOptions& options = {},
                                              QuasiStaticWorkspace* workspace = nullptr) {
  return solve_quasi_static(tether, attachment, TetherWind::uniform(wind_speed), warm_start,
                            options, workspace);
}

// --- Dynamic model ---------------------------------------------------------------------------

// State layout: y = [r_1, ..., r_{N-1}, v_1, ..., v_{N-1}], 3 components each (earth axes, m and
// m/s); size 6 (N - 1). Node j's position starts at 3 (j - 1), its velocity at 3 (N - 1 + j - 1).
int dynamic_state_size(const LumpedTether& tether);
int position_index(const LumpedTether& tether, int node);  // first component of r_node
int velocity_index(const LumpedTether& tether, int node);  // first component of v_node

// The dynamic state at rest in equilibrium at `attachment` in `wind`: the quasi-static solve
// with the tether's EA (segments stretched by T / EA), zero velocities. `solution` receives
// that solve when not null. Errors as solve_quasi_static.
Eigen::VectorXd equilibrium_dynamic_state(const LumpedTether& tether, const Vec3& attachment,
                                          const TetherWind& wind,
                                          QuasiStaticSolution* solution = nullptr);
inline Eigen::VectorXd equilibrium_dynamic_state(const LumpedTether& tether,
                                                 const Vec3& attachment, double wind_speed,
                                                 QuasiStaticSolution* solution = nullptr) {
  return equilibrium_dynamic_state(tether, attachment, TetherWind::uniform(wind_speed), solution);
}

// Mechanical energy of the dynamic state relative to all nodes at z = 0 at rest, J: kinetic
// of the interior nodes, gravity (-m g z), axial strain EA (lambda - L0)^2 / (2 L0) of the taut
// segments and the contact springs k_c delta^2 / 2. Attachment and winch are fixed points.
double dynamic_energy(const LumpedTether& tether, const Eigen::VectorXd& y, const Vec3& attachment);

template <class S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// Derivatives of the dynamic state and the force of the tether on the balloon (N, earth
// axes) for the attachment at `r_top` moving with `v_top`, with `wind[j]` the wind at node
// j = 0 .. N (earth axes, m/s; for automatic differentiation its dependence on the node's
// position or on the wind may be carried in the scalar). `ydot` is resized to the state size.
// `ground_force`, when given, receives the sum of the magnitudes of the ground's forces on
// the nodes (N). Usable with S = double or Eigen::AutoDiffScalar.
template <class S>
void dynamic_derivatives(const LumpedTether& tether, const VectorX<S>& y, const Vector3<S>& r_top,
                         const Vector3<S>& v_top, const std::vector<Vector3<S>>& wind,
                         VectorX<S>& ydot, Vector3<S>& force_on_balloon,
                         double* ground_force = nullptr);
// The same in a uniform wind `wind_speed` (m/s, +x).
template <class S>
void dynamic_derivatives(const LumpedTether& tether, const VectorX<S>& y, const Vector3<S>& r_top,
                         const Vector3<S>& v_top, double wind_speed, VectorX<S>& ydot,
                         Vector3<S>& force_on_balloon) {
  const std::vector<Vector3<S>> wind(static_cast<std::size_t>(tether.segments() + 1),
                                     Vector3<S>(S(wind_speed), S(0.0), S(0.0)));
  dynamic_derivatives<S>(tether, y, r_top, v_top, wind, ydot, force_on_balloon);
}

// --- Building blocks shared by both models (templates for automatic differentiation) -------
namespace tether_detail {

// Drag per unit length, c_d |u_n| u_n, on a segment of unit direction e in air moving at u
// relative to the cable. Exactly zero (with zero derivative, as |u_n| u_n has) when u_n = 0.
template <class S>
Vector3<S> normal_drag(const Vector3<S>& e, const Vector3<S>& u, double c_d) {
  using std::sqrt;
  const Vector3<S> u_n = u - e.dot(u) * e;
  const S s2 = u_n.squaredNorm();
  if (!(scalar_value(s2) > 0.0) || c_d == 0.0) return Vector3<S>::Zero();
  return (c_d * sqrt(s2)) * u_n;
}

// Ground force on a node sphere at r moving with v: the contact geometry from dCollide at the
// value of r, its depth continued linearly in r (exact for a plane: d delta / dr = -n), so that
// derivatives flow through.
template <class S>
Vector3<S> node_ground_force(const LumpedTether& t, const Vector3<S>& r, const Vector3<S>& v) {
  Vector3<S> f = Vector3<S>::Zero();
  if (!t.ground_enabled()) return f;
  const Vec3 r0(scalar_value(r.x()), scalar_value(r.y()), scalar_value(r.z()));
  if (r0.z() + t.node_radius() <= 0.0) return f;  // clear of the ground: skip the query
  for (const ContactPoint& c : t.ground()->sphere_contacts(r0, t.node_radius())) {
    const S depth = c.depth - c.normal.template cast<S>().dot(r - r0.template cast<S>());
    f += penalty_force<S>(depth, c.normal, v, t.node_contact());
  }
  return f;
}

}  // namespace tether_detail

template <class S>
void dynamic_derivatives(const LumpedTether& t, const VectorX<S>& y, const Vector3<S>& r_top,
                         const Vector3<S>& v_top, const std::vector<Vector3<S>>& wind,
                         VectorX<S>& ydot, Vector3<S>& force_on_balloon, double* ground_force) {
  using std::sqrt;
  const int N = t.segments();
  const int m = N - 1;
  ydot.resize(6 * m);
  const double L0 = t.segment_length();
  const double EA = t.parameters().axial_stiffness;
  const double C = t.parameters().axial_damping;
  const double c_d = t.drag_factor();
  const double half_weight = 0.5 * t.node_weight();
  if (static_cast<int>(wind.size()) != N + 1)
    throw std::invalid_argument("dynamic_derivatives: one wind per node 0 .. N expected");
  auto position = [&](int j) -> Vector3<S> {
    if (j == 0) return Vector3<S>::Zero();
    if (j == N) return r_top;
    return y.template segment<3>(3 * (j - 1));
  };
  auto velocity = [&](int j) -> Vector3<S> {
    if (j == 0) return Vector3<S>::Zero();
    if (j == N) return v_top;
    return y.template segment<3>(3 * (m + j - 1));
  };
  std::vector<Vector3<S>> force(static_cast<std::size_t>(N + 1), Vector3<S>::Zero());
  for (int s = 0; s < N; ++s) {
    const Vector3<S> ra = position(s), rb = position(s + 1);
    const Vector3<S> va = velocity(s), vb = velocity(s + 1);
    const Vector3<S> d = rb - ra;
    const S lambda = sqrt(d.squaredNorm());
    const Vector3<S> e = d / lambda;
    const S axial = EA * (lambda - L0) / L0 + C * e.dot(vb - va) / L0;
    const S T = scalar_value(axial) > 0.0 ? axial : S(0.0);  // a slack cable does not push
    auto& fa = force[static_cast<std::size_t>(s)];
    auto& fb = force[static_cast<std::size_t>(s + 1)];
    fa += T * e;
    fb -= T * e;
    fa.z() += half_weight;
    fb.z() += half_weight;
    const Vector3<S>& wa = wind[static_cast<std::size_t>(s)];
    const Vector3<S>& wb = wind[static_cast<std::size_t>(s + 1)];
    fa += (0.5 * lambda) * tether_detail::normal_drag<S>(e, wa - va, c_d);
    fb += (0.5 * lambda) * tether_detail::normal_drag<S>(e, wb - vb, c_d);
  }
  const double mass = t.node_mass();
  if (ground_force) *ground_force = 0.0;
  for (int j = 1; j < N; ++j) {
    const Vector3<S> v = velocity(j);
    const Vector3<S> ground = tether_detail::node_ground_force<S>(t, position(j), v);
    if (ground_force)
      *ground_force += Vec3(scalar_value(ground.x()), scalar_value(ground.y()),
                            scalar_value(ground.z())).norm();
    const Vector3<S> f = force[static_cast<std::size_t>(j)] + ground;
    ydot.template segment<3>(3 * (j - 1)) = v;
    ydot.template segment<3>(3 * (m + j - 1)) = f / mass;
  }
  force_on_balloon = force[static_cast<std::size_t>(N)];
}

}  // namespace kytoon::sim
