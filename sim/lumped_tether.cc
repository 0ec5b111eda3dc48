#include "sim/lumped_tether.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <string>

#include "models/errors.h"
#include "sim/banded_lu.h"

namespace kytoon::sim {
namespace {

using Ad7 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 7, 1>>;
using Ad3 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 3, 1>>;
using Ad6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;

// Outputs of one segment of the quasi-static model: the forces on its two end nodes (tension
// q d plus half of its weight and wind drag each) and its length constraint.
template <class S>
struct SegmentEquations {
  Vector3<S> on_a, on_b;
  S constraint;  // lambda - L0 - L0 q lambda / EA, m
};

// The half segment's drag on each end node is taken in that node's wind.
template <class S>
SegmentEquations<S> segment_equations(const Vector3<S>& ra, const Vector3<S>& rb, const S& q,
                                      double L0, double EA, double half_weight, double c_d,
                                      const Vector3<S>& wind_a, const Vector3<S>& wind_b) {
  using std::sqrt;
  const Vector3<S> d = rb - ra;
  const S lambda = sqrt(d.squaredNorm());
  const Vector3<S> e = d / lambda;
  Vector3<S> half_a = (0.5 * lambda) * tether_detail::normal_drag<S>(e, wind_a, c_d);
  Vector3<S> half_b = (0.5 * lambda) * tether_detail::normal_drag<S>(e, wind_b, c_d);
  half_a.z() += half_weight;
  half_b.z() += half_weight;
  SegmentEquations<S> out;
  out.on_a = q * d + half_a;
  out.on_b = -q * d + half_b;
  out.constraint = std::isinf(EA) ? S(lambda - L0) : S(lambda - L0 - L0 * q * lambda / EA);
  return out;
}

// A node's wind as a vector of scalars S whose derivatives are those of the node position r
// (value r0) through the wind's gradient: w(r0) + G (r - r0), exact to first order.
template <class S>
Vector3<S> wind_at(const NodeWind& w, const Vector3<S>& r, const Vec3& r0) {
  Vector3<S> out;
  for (int i = 0; i < 3; ++i) out[i] = S(w.velocity[i]);
  if (w.gradient.isZero()) return out;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) out[i] += w.gradient(i, k) * (r[k] - r0[k]);
  return out;
}

Ad7 ad7(double v, int i) { return Ad7(v, Eigen::Matrix<double, 7, 1>::Unit(i)); }
Ad3 ad3(double v, int i) { return Ad3(v, Eigen::Matrix<double, 3, 1>::Unit(i)); }

double elevation(const Vec3& pull) { return std::atan2(-pull.z(), std::hypot(pull.x(), pull.y())); }

// The quasi-static residual and its Jacobian at one point of the unknowns.
struct QuasiStaticSystem {
  const LumpedTether& t;
  Vec3 top;
  const TetherWind& wind;
  double EA;
  int N, m, n;        // segments, interior nodes, unknowns 3 m + N
  double force_scale; // node weight + node drag at V, N
  double L0;

  QuasiStaticSystem(const LumpedTether& tether, const Vec3& attachment, const TetherWind& w,
                    double ea)
      : t(tether), top(attachment), wind(w), EA(ea), N(tether.segments()),
        m(tether.segments() - 1), n(3 * (tether.segments() - 1) + tether.segments()),
        force_scale(tether.node_weight() +
                    tether.drag_factor() * w.speed * w.speed * tether.segment_length()),
        L0(tether.segment_length()) {}

  // The Newton matrix ordered node by node, q_0, (r_1, q_1), ..., (r_m, q_m), for equations
  // and unknowns alike: node j's equations couple r_{j-1}, q_{j-1}, r_j, q_j and r_{j+1}, and
  // segment s's constraint r_s, q_s and r_{s+1}, so the matrix has 6 sub- and 6
  // super-diagonals (BandedLu). band(k) is the place of unknown (or equation) k of X's order.
  static constexpr int kBand = 6;
  int band(int k) const { return k < 3 * m ? 4 * (k / 3) + 1 + k % 3 : 4 * (k - 3 * m); }
  // rhs := J^{-1} rhs for J factorised in band order, rhs in X's order; `scratch` holds it in
  // band order (its storage is reused from call to call of the same shape).
  void solve(BandedLu& J, Eigen::Ref<Eigen::MatrixXd> rhs, Eigen::MatrixXd& scratch) const {
    scratch.resize(rhs.rows(), rhs.cols());
    for (int k = 0; k < n; ++k) scratch.row(band(k)) = rhs.row(k);
    J.solve_in_place(scratch);
    for (int k = 0; k < n; ++k) rhs.row(k) = scratch.row(band(k));
  }

  Vec3 node(const Eigen::VectorXd& X, int j) const {
    if (j == 0) return Vec3::Zero();
    if (j == N) return top;
    return X.segment<3>(3 * (j - 1));
  }
  double q(const Eigen::VectorXd& X, int s) const { return X[3 * m + s]; }
  // The wind at every node 0 .. N at the positions of X, into w.
  void winds(const Eigen::VectorXd& X, std::vector<NodeWind>& w) const {
    w.resize(static_cast<std::size_t>(N + 1));
    for (int j = 0; j <= N; ++j) w[static_cast<std::size_t>(j)] = wind(j, node(X, j));
  }

  // Residual only (line search), into R, with the node winds w.
  void residual(const Eigen::VectorXd& X, Eigen::VectorXd& R, std::vector<NodeWind>& w) const {
    R.setZero(n);
    const double hw = 0.5 * t.node_weight(), cd = t.drag_factor();
    winds(X, w);
    for (int s = 0; s < N; ++s) {
      const auto eqs = segment_equations<double>(
          node(X, s), node(X, s + 1), q(X, s), L0, EA, hw, cd,
          w[static_cast<std::size_t>(s)].velocity, w[static_cast<std::size_t>(s + 1)].velocity);
      if (s >= 1) R.segment<3>(3 * (s - 1)) += eqs.on_a;
      if (s + 1 <= m) R.segment<3>(3 * s) += eqs.on_b;
      R[3 * m + s] = eqs.constraint;
    }
    for (int j = 1; j <= m; ++j)
      R.segment<3>(3 * (j - 1)) +=
          tether_detail::node_ground_force<double>(t, node(X, j), Vec3::Zero());
  }
  Eigen::VectorXd residual(const Eigen::VectorXd& X) const {
    Eigen::VectorXd R;
    std::vector<NodeWind> w;
    residual(X, R, w);
    return R;
  }

  // Residual, Jacobian dR/dX (in band order), dR/dr_N (n x 3), and the derivatives of the
  // force on the balloon, dF/dX (3 x n) and dF/dr_N.
  struct Linearisation {
    Eigen::VectorXd R;
    BandedLu J;
    Eigen::MatrixXd B, F_X;
    Eigen::Matrix3d F_top;
  };
  // Into L (its storage reused when it has this system's size), with the node winds w.
  void linearise(const Eigen::VectorXd& X, Linearisation& L, std::vector<NodeWind>& w) const {
    L.R.setZero(n);
    if (L.J.size() == n) L.J.reset();
    else L.J = BandedLu(n, kBand, kBand);
    L.B.setZero(n, 3);
    L.F_X.setZero(3, n);
    L.F_top.setZero();
    const double hw = 0.5 * t.node_weight(), cd = t.drag_factor();
    winds(X, w);
    for (int s = 0; s < N; ++s) {
      const Vec3 a = node(X, s), b = node(X, s + 1);
      Vector3<Ad7> A, Bv;
      for (int i = 0; i < 3; ++i) {
        A[i] = ad7(a[i], i);
        Bv[i] = ad7(b[i], 3 + i);
      }
      const auto eqs = segment_equations<Ad7>(
          A, Bv, ad7(q(X, s), 6), L0, EA, hw, cd,
          wind_at<Ad7>(w[static_cast<std::size_t>(s)], A, a),
          wind_at<Ad7>(w[static_cast<std::size_t>(s + 1)], Bv, b));
      // Column map of the 7 local variables: a (node s), b (node s+1), q_s; -1 = fixed node,
      // -2 = the attachment (columns of B).
      auto col = [&](int k) -> int {
        const int j = k < 3 ? s : s + 1;
        if (k == 6) return 3 * m + s;
        if (j == 0) return -1;
        if (j == N) return -2;
        return 3 * (j - 1) + (k % 3);
      };
      std::array<int, 7> cols{}, band_cols{};
      for (int k = 0; k < 7; ++k) {
        cols[static_cast<std::size_t>(k)] = col(k);
        band_cols[static_cast<std::size_t>(k)] = col(k) >= 0 ? band(col(k)) : col(k);
      }
      auto add_row = [&](int row, const Ad7& f, BandedLu& J, Eigen::MatrixXd& Bm, int row_b) {
        const int band_row = band(row);
        for (int k = 0; k < 7; ++k) {
          const int c = band_cols[static_cast<std::size_t>(k)];
          if (c >= 0) J.add(band_row, c, f.derivatives()[k]);
          else if (c == -2) Bm(row_b, k % 3) += f.derivatives()[k];
        }
      };
      for (int i = 0; i < 3; ++i) {
        if (s >= 1) {
          const int row = 3 * (s - 1) + i;
          L.R[row] += eqs.on_a[i].value();
          add_row(row, eqs.on_a[i], L.J, L.B, row);
        }
        if (s + 1 <= m) {
          const int row = 3 * s + i;
          L.R[row] += eqs.on_b[i].value();
          add_row(row, eqs.on_b[i], L.J, L.B, row);
        }
      }
      const int row = 3 * m + s;
      L.R[row] = eqs.constraint.value();
      add_row(row, eqs.constraint, L.J, L.B, row);
      if (s == N - 1) {  // the top segment: the force on the balloon
        for (int i = 0; i < 3; ++i) {
          for (int k = 0; k < 7; ++k) {
            const int c = cols[static_cast<std::size_t>(k)];
            if (c >= 0) L.F_X(i, c) += eqs.on_b[i].derivatives()[k];
            else if (c == -2) L.F_top(i, k % 3) += eqs.on_b[i].derivatives()[k];
          }
        }
      }
    }
    for (int j = 1; j <= m; ++j) {
      const Vec3 r = node(X, j);
      Vector3<Ad3> rA, vA;
      for (int i = 0; i < 3; ++i) {
        rA[i] = ad3(r[i], i);
        vA[i] = Ad3(0.0, Eigen::Vector3d::Zero());
      }
      const Vector3<Ad3> f = tether_detail::node_ground_force<Ad3>(t, rA, vA);
      for (int i = 0; i < 3; ++i) {
        L.R[3 * (j - 1) + i] += f[i].value();
        if (f[i].derivatives().size() == 3)
          for (int k = 0; k < 3; ++k)
            L.J.add(band(3 * (j - 1) + i), band(3 * (j - 1) + k), f[i].derivatives()[k]);
      }
    }
  }

  // Max norm of the residual, forces over force_scale and constraints over L0.
  double scaled_norm(const Eigen::VectorXd& R) const {
    return std::max(R.head(3 * m).lpNorm<Eigen::Infinity>() / force_scale,
                    R.tail(N).lpNorm<Eigen::Infinity>() / L0);
  }
  // Merit function of the line search: the same scaling, 2-norm squared.
  double merit(const Eigen::VectorXd& R) const {
    return R.head(3 * m).squaredNorm() / (force_scale * force_scale) +
           R.tail(N).squaredNorm() / (L0 * L0);
  }
};

// First guess: nodes on a parabola sagging along +z below the chord, its sag chosen so that
// the polygon through the nodes has the cable's length (or the chord when it is too short),
// lifted onto the ground where it would be below it; force densities from the least-squares
// node equilibrium at those positions.
// Force densities from the least-squares node equilibrium at the positions in X (the node
// equilibrium A q = -loads is linear in q at fixed positions), floored at q_min: a slack or
// compressed guess would start Newton on the wrong branch. Solved through the normal equations
// A^T A q = -A^T loads (N x N, by a rank-revealing QR: a straight guess leaves a uniform q
// undetermined): a load component that no segment direction has (a side wind on a cable in its
// vertical plane) then meets only exact zeros of A, so mirror-image loads give mirror-image
// guesses bit for bit, and a symmetric problem stays symmetric to the last digit. A QR of A
// itself would mix such a component into the others at the rounding level.
void fit_force_densities(const QuasiStaticSystem& sys, Eigen::VectorXd& X, double q_min) {
  const int N = sys.N, m = sys.m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * m, N);
  X.tail(N).setZero();  // q = 0: the residual holds the loads only
  const Eigen::VectorXd loads = sys.residual(X).head(3 * m);
  for (int s = 0; s < N; ++s) {
    const Vec3 d = sys.node(X, s + 1) - sys.node(X, s);
    if (s >= 1) A.block<3, 1>(3 * (s - 1), s) += d;
    if (s + 1 <= m) A.block<3, 1>(3 * s, s) -= d;
  }
  const Eigen::MatrixXd normal = A.transpose() * A;
  const Eigen::VectorXd q = normal.colPivHouseholderQr().solve(-(A.transpose() * loads));
  for (int s = 0; s < N; ++s) X[3 * m + s] = std::isfinite(q[s]) ? std::max(q[s], q_min) : q_min;
}

// The height of the resting nodes' centres: a node sphere sunk by its static sinking.
double resting_level(const LumpedTether& t) {
  return t.parameters().ground.sinking - t.node_radius();
}

// The touch-down solution of a heavy cable without wind (the analytic model of the slack on
// the ground): a catenary of parameter a = H / w with its vertex at the touch-down point, the
// rest of the cable straight on the ground (at the resting level, tension H) from the winch
// to the touch-down along the horizontal line winch -> attachment. With h the attachment's
// height above the resting level and X its horizontal distance, the flying part spans
// D = a acosh(1 + h / a) with arc s = sqrt(h^2 + 2 a h), and a solves
//   miss(a) = D(a) + l - s(a) - X = 0,
// increasing in a from l - h - X (a -> 0: the cable vertical under the attachment) to l - X
// (a -> infinity). A root needs l < X + h; the touch-down needs a grounded length X - D > 0.
// Returns false where there is none (the cable flies, or it is too long for a taut solution).
struct TouchDown {
  double a = 0.0, grounded = 0.0, level = 0.0;
  Vec3 direction = Vec3::UnitX();  // horizontal unit vector winch -> attachment
};
bool touch_down(const LumpedTether& t, const Vec3& top, TouchDown& out) {
  if (!t.ground_enabled()) return false;
  const double l = t.parameters().length;
  const double level = resting_level(t);
  const double X = std::hypot(top.x(), top.y()), h = level - top.z();
  if (!(h > 0.0) || !(X > 0.0) || !(l < X + h) || !(l > std::hypot(X, h))) return false;
  auto miss = [&](double a) {
    return a * std::acosh(1.0 + h / a) + l - std::sqrt(h * h + 2.0 * a * h) - X;
  };
  double lo = 1e-9 * l, hi = 1e9 * l;
  if (!(miss(lo) < 0.0) || !(miss(hi) > 0.0)) return false;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (miss(mid) < 0.0 ? lo : hi) = mid;
  }
  out.a = 0.5 * (lo + hi);
  out.grounded = X - out.a * std::acosh(1.0 + h / out.a);
  out.level = level;
  out.direction = Vec3(top.x() / X, top.y() / X, 0.0);
  return out.grounded > 0.0;
}

// First guess on the touch-down solution: nodes at arc lengths j L0 on it.
Eigen::VectorXd touch_down_guess(const QuasiStaticSystem& sys, const TouchDown& td) {
  Eigen::VectorXd X = Eigen::VectorXd::Zero(sys.n);
  for (int j = 1; j <= sys.m; ++j) {
    const double s = j * sys.L0;
    Vec3 r;
    if (s <= td.grounded) {
      r = s * td.direction;
    } else {
      const double sigma = s - td.grounded;
      r = (td.grounded + td.a * std::asinh(sigma / td.a)) * td.direction;
      r.z() = -(std::hypot(td.a, sigma) - td.a);
    }
    r.z() += td.level;
    X.segment<3>(3 * (j - 1)) = r;
  }
  fit_force_densities(sys, X, 0.5 * sys.t.parameters().weight_per_length * td.a / sys.L0);
  return X;
}

// A warm start from the solution `w` at another attachment: its unknowns moved along their
// rate by the attachment's displacement (the tangent of the solution branch, exact to first
// order: a Newton iteration from there lands at second order of the one from `w` itself).
void warm_guess(const QuasiStaticSystem& sys, const QuasiStaticSolution& w, Eigen::VectorXd& X) {
  X = w.unknowns;
  if (w.unknowns_rate.rows() != sys.n || w.unknowns_rate.cols() != 3 || w.nodes.empty()) return;
  X.noalias() += w.unknowns_rate * (sys.top - w.nodes.back());
  if (!X.allFinite()) X = w.unknowns;
}

Eigen::VectorXd initial_guess(const QuasiStaticSystem& sys) {
  const int N = sys.N, m = sys.m;
  const double l = sys.t.parameters().length;
  TouchDown td;
  if (touch_down(sys.t, sys.top, td)) return touch_down_guess(sys, td);
  auto shape = [&](double sag, int j) {
    const double u = static_cast<double>(j) / N;
    Vec3 r = u * sys.top;
    r.z() += 4.0 * sag * u * (1.0 - u);
    return r;
  };
  auto polygon_length = [&](double sag) {
    double len = 0.0;
    for (int j = 0; j < N; ++j) len += (shape(sag, j + 1) - shape(sag, j)).norm();
    return len;
  };
  double lo = 0.0, hi = l;
  if (polygon_length(0.0) < l) {
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (polygon_length(mid) < l ? lo : hi) = mid;
    }
  }
  Eigen::VectorXd X = Eigen::VectorXd::Zero(sys.n);
  const double lift = -sys.t.node_radius() + 0.5 * sys.t.parameters().ground.sinking;
  for (int j = 1; j <= m; ++j) {
    Vec3 r = shape(lo, j);
    if (sys.t.ground_enabled()) r.z() = std::min(r.z(), lift);
    X.segment<3>(3 * (j - 1)) = r;
  }
  // A slack or compressed guess would start Newton on the wrong branch: floor the force
  // densities at the one that carries a node weight over a segment.
  fit_force_densities(sys, X, sys.t.node_weight() / sys.L0);
  return X;
}

}  // namespace

// The scratch storage of a solve (sim/lumped_tether.h, QuasiStaticWorkspace).
struct QuasiStaticWorkspace::Impl {
  Eigen::VectorXd X, Xl, R, step, trial;   // unknowns, residuals and steps
  QuasiStaticSystem::Linearisation lin;    // the Newton matrix and its factors
  Eigen::MatrixXd column, columns, dX;     // the solves' band order (n x 1, n x 3), dX/dr_N
  std::vector<NodeWind> winds;
};

QuasiStaticWorkspace::QuasiStaticWorkspace() : impl_(std::make_unique<Impl>()) {}
QuasiStaticWorkspace::QuasiStaticWorkspace(const QuasiStaticWorkspace&)
    : impl_(std::make_unique<Impl>()) {}
QuasiStaticWorkspace& QuasiStaticWorkspace::operator=(const QuasiStaticWorkspace&) {
  return *this;
}
QuasiStaticWorkspace::QuasiStaticWorkspace(QuasiStaticWorkspace&&) noexcept = default;
QuasiStaticWorkspace& QuasiStaticWorkspace::operator=(QuasiStaticWorkspace&&) noexcept = default;
QuasiStaticWorkspace::~QuasiStaticWorkspace() = default;

void TetherParameters::validate() const {
  auto check = [](bool ok, const char* key, double v, const char* expected) {
    if (!ok) throw InputError("", 0, key, fmt::format("got {}, expected {}", v, expected));
  };
  check(segments >= 1 && segments <= kMaxSegments, "tether.segments", segments,
        "1 .. 500 segments (kMaxSegments)");
  check(length > 0.0 && std::isfinite(length), "tether.length", length, "a positive length in m");
  check(weight_per_length > 0.0 && std::isfinite(weight_per_length), "tether.weight_per_length",
        weight_per_length, "a positive weight per length in N/m");
  check(diameter > 0.0 && std::isfinite(diameter), "tether.diameter", diameter,
        "a positive diameter in m");
  check(drag_coefficient >= 0.0 && std::isfinite(drag_coefficient), "tether.drag_coefficient",
        drag_coefficient, "a non-negative drag coefficient");
  check(air_density >= 0.0 && std::isfinite(air_density), "tether.air_density", air_density,
        "a non-negative density in kg/m^3");
  check(gravity > 0.0 && std::isfinite(gravity), "tether.gravity", gravity, "a positive m/s^2");
  check(axial_stiffness > 0.0 && std::isfinite(axial_stiffness), "tether.axial_stiffness",
        axial_stiffness, "a positive finite EA in N");
  check(axial_damping >= 0.0 && std::isfinite(axial_damping), "tether.axial_damping",
        axial_damping, "a non-negative damping in N s");
  check(ground.node_radius >= 0.0 && std::isfinite(ground.node_radius), "tether.ground.node_radius",
        ground.node_radius, "a non-negative radius in m (0: half the diameter)");
  check(ground.sinking > 0.0 && std::isfinite(ground.sinking), "tether.ground.sinking",
        ground.sinking, "a positive static sinking in m");
}

TetherParameters TetherParameters::from(const models::BalloonParameters& p, int segments) {
  TetherParameters t;
  t.segments = segments;
  t.length = p.CLC;
  t.weight_per_length = p.WC;
  t.diameter = p.CDIAM;
  t.drag_coefficient = p.CDC;
  t.air_density = p.RHO;
  return t;
}

LumpedTether::LumpedTether(const TetherParameters& parameters,
                           std::shared_ptr<const GroundContact> ground)
    : p_(parameters), ground_(std::move(ground)) {
  p_.validate();
  if (p_.ground.enabled) {
    if (!ground_) ground_ = std::make_shared<const GroundContact>();
    contact_ = ContactParameters::for_mass(node_mass(), p_.gravity, p_.ground.sinking,
                                           p_.ground.damping_ratio, p_.ground.friction,
                                           p_.ground.slip_speed);
  }
}

double LumpedTether::drag_factor() const {
  return 0.5 * p_.air_density * p_.drag_coefficient * p_.diameter;
}

double LumpedTether::node_radius() const {
  return p_.ground.node_radius > 0.0 ? p_.ground.node_radius : 0.5 * p_.diameter;
}

QuasiStaticSolution solve_quasi_static(const LumpedTether& tether, const Vec3& attachment,
                                       const TetherWind& wind,
                                       const QuasiStaticSolution* warm_start,
                                       const QuasiStaticOptions& options,
                                       QuasiStaticWorkspace* workspace) {
  const double wind_speed = wind.speed;
  if (!attachment.allFinite())
    throw InputError("", 0, "attachment", "expected a finite position");
  if (!std::isfinite(wind_speed))
    throw InputError("", 0, "wind speed", fmt::format("got {}, expected a finite m/s", wind_speed));
  if (!(options.axial_stiffness > 0.0))
    throw InputError("", 0, "axial_stiffness", "expected a positive EA (infinity: inextensible)");
  const QuasiStaticSystem sys(tether, attachment, wind, options.axial_stiffness);
  auto where = [&] {
    return fmt::format("attachment ({:.6g}, {:.6g}, {:.6g}) m, wind {:.6g} m/s, {} segments",
                       attachment.x(), attachment.y(), attachment.z(), wind_speed, sys.N);
  };
  if (std::isinf(options.axial_stiffness) && attachment.norm() >= tether.parameters().length)
    throw NumericalError(fmt::format(
        "quasi-static tether: {} is {:.6g} m from the winch, out of reach of the inextensible "
        "cable of {:.6g} m",
        where(), attachment.norm(), tether.parameters().length));

  // Too much slack for a taut cable on the frictionless ground of the statics (friction needs
  // a velocity): with h the attachment's height above the resting nodes and X its horizontal
  // distance, a taut cable with a straight grounded part is monotone in both, so l < X + h.
  // Without wind the horizontal tension is the same in every segment, hence a longer cable
  // has none (H = 0: the flying part hangs vertically and the rest lies slack, in no
  // definite shape: no isolated equilibrium). With wind the drag could hold a taut cable
  // running upwind from the winch and back in the air; where Newton fails the message says so.
  const double level = resting_level(tether);
  const double reach = std::hypot(attachment.x(), attachment.y()) + (level - attachment.z());
  const bool too_slack = tether.ground_enabled() && level - attachment.z() > 0.0 &&
                         tether.parameters().length >= reach;
  auto slack_note = [&]() -> std::string {
    if (!too_slack) return "";
    return fmt::format(
        "; the cable of {:.6g} m is longer than the horizontal distance plus the height of the "
        "attachment ({:.6g} m): on the frictionless ground of the statics the extra {:.6g} m "
        "has no taut equilibrium (without wind it lies slack, in no definite shape)",
        tether.parameters().length, reach, tether.parameters().length - reach);
  };
  if (too_slack && wind_speed == 0.0 && !wind.at)
    throw NumericalError(fmt::format("quasi-static tether: no static equilibrium at {}{}", where(),
                                     slack_note()));

  std::optional<QuasiStaticWorkspace> own;
  QuasiStaticWorkspace::Impl& ws = (workspace ? *workspace : own.emplace()).impl();
  Eigen::VectorXd& X = ws.X;
  QuasiStaticSystem::Linearisation& lin = ws.lin;
  double norm = 0.0;
  int iteration = 0;
  // Damped Newton from X on `s`; throws NumericalError naming where it stopped.
  auto newton = [&](const QuasiStaticSystem& s, auto&& at) {
    s.linearise(X, lin, ws.winds);
    norm = s.scaled_norm(lin.R);
    for (iteration = 0; norm > options.tolerance; ++iteration) {
      if (iteration >= options.max_iterations)
        throw NumericalError(fmt::format(
            "quasi-static tether: Newton did not converge in {} iterations at {}: scaled "
            "residual {:.3e} (tolerance {:.1e}){}",
            options.max_iterations, at(), norm, options.tolerance, slack_note()));
      Eigen::VectorXd& step = ws.step;
      step = -lin.R;
      s.solve(lin.J, step, ws.column);
      if (!step.allFinite())
        throw NumericalError(fmt::format(
            "quasi-static tether: singular Newton matrix at {}: scaled residual {:.3e}{}", at(),
            norm, slack_note()));
      const double merit = s.merit(lin.R);
      double alpha = 1.0;
      Eigen::VectorXd& trial = ws.trial;
      bool accepted = false;
      for (int k = 0; k < 30; ++k, alpha *= 0.5) {
        trial = X + alpha * step;
        s.residual(trial, ws.R, ws.winds);
        if (ws.R.allFinite() && s.merit(ws.R) <= (1.0 - 1e-4 * alpha) * merit) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        // No decrease along the Newton direction: at the rounding floor, accept; else fail.
        if (norm < 1e3 * options.tolerance) break;
        throw NumericalError(fmt::format(
            "quasi-static tether: line search failed at {}: scaled residual {:.3e}{}", at(), norm,
            slack_note()));
      }
      X = trial;
      s.linearise(X, lin, ws.winds);
      const double before = norm;
      norm = s.scaled_norm(lin.R);
      // Newton converges quadratically down to the rounding floor of the node equations,
      // which rises with the tension over the node loads (a cable pulled nearly straight):
      // a step that no longer halves a residual already below that floor's bound is there.
      if (norm > options.tolerance && norm < 1e3 * options.tolerance && norm > 0.5 * before)
        break;
    }
  };
  const bool warm = warm_start != nullptr && warm_start->unknowns.size() == sys.n;
  try {
    if (warm) warm_guess(sys, *warm_start, X);
    else X = initial_guess(sys);
    newton(sys, where);
  } catch (const NumericalError&) {
    // An elastic cable held nearly straight (a balloon at low wind): from the straight or
    // inextensible guess, Newton can stall in a local minimum of its merit. Start again
    // cold, then by continuation from the attachment pulled in along its chord to where the
    // unstretched cable sags (by 1e-3 of its length, else 1e-2 or 1e-4: a start that stalls
    // too is left for the next) out to the attachment, each step warm-started from the last:
    // steps from 1/16 of the way, halved where Newton fails and grown by half where it
    // succeeds, down to 1e-6 of the way.
    auto solved = [&](auto&& attempt) {
      try {
        attempt();
        return true;
      } catch (const NumericalError&) {
        return false;
      }
    };
    const bool cold = warm && solved([&] {
      X = initial_guess(sys);
      newton(sys, where);
    });
    if (!cold) {
      const double l = tether.parameters().length, chord = attachment.norm();
      if (!std::isfinite(options.axial_stiffness) || !(chord > (1.0 - 1e-2) * l)) throw;
      auto continuation = [&](double pull) {
        const double pulled = (1.0 - pull) * l;
        const QuasiStaticSystem first(tether, attachment * (pulled / chord), wind,
                                      options.axial_stiffness);
        X = initial_guess(first);
        newton(first, where);
        double done = 0.0, step = 1.0 / 16.0;
        Eigen::VectorXd last = X;
        while (done < 1.0) {
          const double next = std::min(1.0, done + step);
          const QuasiStaticSystem mid(tether,
                                      attachment * ((pulled + (chord - pulled) * next) / chord),
                                      wind, options.axial_stiffness);
          try {
            newton(next == 1.0 ? sys : mid, where);
            done = next;
            last = X;
            step *= 1.5;
          } catch (const NumericalError&) {
            if (step < 1e-6) throw;
            X = last;
            step *= 0.5;
          }
        }
      };
      if (!solved([&] { continuation(1e-3); }) && !solved([&] { continuation(1e-2); }))
        continuation(1e-4);
    }
  }

  // Newton has met the convergence test at X, and its matrix there is factorised for the
  // spring matrix: one more correction with that factorisation costs a solve and leaves the
  // solution at the rounding floor (its error quadratic in a residual already below the
  // tolerance) rather than anywhere below the tolerance, so that the solution depends on the
  // warm start only through rounding. The derivatives below (spring matrix, sensitivities)
  // are those at the last Newton point Xl.
  const Eigen::VectorXd& Xl = ws.Xl = X;
  {
    Eigen::VectorXd& corrected = ws.step;
    corrected = -lin.R;
    sys.solve(lin.J, corrected, ws.column);
    corrected += Xl;
    if (corrected.allFinite()) {
      sys.residual(corrected, ws.R, ws.winds);
      const double after = sys.scaled_norm(ws.R);
      if (after <= std::max(options.tolerance, norm)) {
        X = corrected;
        norm = after;
      }
    }
  }

  QuasiStaticSolution sol;
  sol.unknowns = X;
  sol.iterations = iteration;
  sol.residual = norm;
  const int N = sys.N;
  sol.nodes.resize(static_cast<std::size_t>(N + 1));
  for (int j = 0; j <= N; ++j) sol.nodes[static_cast<std::size_t>(j)] = sys.node(X, j);
  sol.tensions.resize(N);
  for (int s = 0; s < N; ++s)
    sol.tensions[s] = sys.q(X, s) * (sys.node(X, s + 1) - sys.node(X, s)).norm();
  sol.contact_forces.assign(static_cast<std::size_t>(N + 1), Vec3::Zero());
  for (int j = 1; j < N; ++j)
    sol.contact_forces[static_cast<std::size_t>(j)] =
        tether_detail::node_ground_force<double>(tether, sys.node(X, j), Vec3::Zero());
  // The cable's pull on the winch: the bottom segment's force on node 0 (tension + half
  // loads); the force on the balloon: the top segment's on node N.
  std::vector<NodeWind>& w = ws.winds;
  sys.winds(X, w);
  const auto segment = [&](int s) {
    return segment_equations<double>(sys.node(X, s), sys.node(X, s + 1), sys.q(X, s), sys.L0,
                                     sys.EA, 0.5 * tether.node_weight(), tether.drag_factor(),
                                     w[static_cast<std::size_t>(s)].velocity,
                                     w[static_cast<std::size_t>(s + 1)].velocity);
  };
  sol.winch_pull = segment(0).on_a;
  sol.force_on_balloon = segment(N - 1).on_b;
  sol.T0 = sol.winch_pull.norm();
  sol.gamma0 = elevation(sol.winch_pull);
  sol.T1 = sol.force_on_balloon.norm();
  sol.gamma1 = elevation(-sol.force_on_balloon);
  // Implicit differentiation: R(X(r_N), r_N) = 0 => dX/dr_N = -J^{-1} B.
  Eigen::MatrixXd& dX = ws.dX;
  dX = -lin.B;
  sys.solve(lin.J, dX, ws.columns);
  Eigen::Matrix3d F_X_dX;
  F_X_dX.noalias() = lin.F_X * dX;
  sol.stiffness = -(lin.F_top + F_X_dX);
  sol.unknowns_rate = dX;
  if (!sol.stiffness.allFinite())
    throw NumericalError(fmt::format("quasi-static tether: spring matrix not finite at {}", where()));
  if (!options.wind_sensitivity) return sol;
  std::vector<NodeWind> wl;
  sys.winds(Xl, wl);

  // The same for the node winds w_j as inputs at fixed positions (their change with the node
  // positions is in J through the wind's gradient): dX/dw = -J^{-1} dR/dw, and the force on
  // the balloon and the winch pull through their direct and X-borne dependences.
  const int nw = 3 * (N + 1), n = sys.n, m = sys.m;
  const double hw = 0.5 * tether.node_weight(), cd = tether.drag_factor();
  Eigen::MatrixXd R_w = Eigen::MatrixXd::Zero(n, nw);
  Eigen::MatrixXd F_w = Eigen::MatrixXd::Zero(3, nw), P_w = Eigen::MatrixXd::Zero(3, nw);
  for (int s = 0; s < N; ++s) {
    Vector3<Ad6> A, Bv, WA, WB;
    const Vec3 a = sys.node(Xl, s), b = sys.node(Xl, s + 1);
    for (int i = 0; i < 3; ++i) {
      A[i] = Ad6(a[i], Eigen::Matrix<double, 6, 1>::Zero());
      Bv[i] = Ad6(b[i], Eigen::Matrix<double, 6, 1>::Zero());
      WA[i] = Ad6(wl[static_cast<std::size_t>(s)].velocity[i], Eigen::Matrix<double, 6, 1>::Unit(i));
      WB[i] = Ad6(wl[static_cast<std::size_t>(s + 1)].velocity[i],
                  Eigen::Matrix<double, 6, 1>::Unit(3 + i));
    }
    const Ad6 q(sys.q(Xl, s), Eigen::Matrix<double, 6, 1>::Zero());
    const auto eqs = segment_equations<Ad6>(A, Bv, q, sys.L0, sys.EA, hw, cd, WA, WB);
    // Local direction k: node s's wind (k < 3) or node s + 1's, column 3 node + k % 3.
    auto add = [&](Eigen::MatrixXd& M, int row, const Ad6& f) {
      for (int k = 0; k < 6; ++k) M(row, 3 * (k < 3 ? s : s + 1) + k % 3) += f.derivatives()[k];
    };
    for (int i = 0; i < 3; ++i) {
      if (s >= 1) add(R_w, 3 * (s - 1) + i, eqs.on_a[i]);
      if (s + 1 <= m) add(R_w, 3 * s + i, eqs.on_b[i]);
      if (s == N - 1) add(F_w, i, eqs.on_b[i]);
      if (s == 0) add(P_w, i, eqs.on_a[i]);
    }
  }
  Eigen::MatrixXd dX_w = -R_w, scratch;
  sys.solve(lin.J, dX_w, scratch);
  sol.wind_force = F_w + lin.F_X * dX_w;
  // The winch pull's dependence on X (node 1, q_0) and on the attachment (node 1 when N = 1).
  Eigen::MatrixXd P_X = Eigen::MatrixXd::Zero(3, n);
  Eigen::Matrix3d P_top = Eigen::Matrix3d::Zero();
  {
    const Vec3 a = sys.node(Xl, 0), b = sys.node(Xl, 1);
    Vector3<Ad7> A, Bv;
    for (int i = 0; i < 3; ++i) {
      A[i] = ad7(a[i], i);
      Bv[i] = ad7(b[i], 3 + i);
    }
    const auto eqs = segment_equations<Ad7>(A, Bv, ad7(sys.q(Xl, 0), 6), sys.L0, sys.EA, hw, cd,
                                            wind_at<Ad7>(wl[0], A, a), wind_at<Ad7>(wl[1], Bv, b));
    for (int i = 0; i < 3; ++i) {
      const auto& d = eqs.on_a[i].derivatives();
      P_X(i, 3 * m) += d[6];
      for (int k = 0; k < 3; ++k) {
        if (N == 1) P_top(i, k) += d[3 + k];
        else P_X(i, k) += d[3 + k];
      }
    }
  }
  sol.wind_pull = P_w + P_X * dX_w;
  sol.pull_stiffness = P_top + P_X * dX;
  if (!sol.wind_force.allFinite() || !sol.wind_pull.allFinite())
    throw NumericalError(
        fmt::format("quasi-static tether: sensitivity to the wind not finite at {}", where()));
  return sol;
}

int dynamic_state_size(const LumpedTether& t) { return 6 * t.interior_nodes(); }
int position_index(const LumpedTether& t, int node) {
  if (node < 1 || node >= t.segments())
    throw InputError("", 0, "node", fmt::format("got {}, expected 1 .. {}", node, t.segments() - 1));
  return 3 * (node - 1);
}
int velocity_index(const LumpedTether& t, int node) {
  return 3 * t.interior_nodes() + position_index(t, node);
}

Eigen::VectorXd equilibrium_dynamic_state(const LumpedTether& t, const Vec3& attachment,
                                          const TetherWind& wind, QuasiStaticSolution* solution) {
  QuasiStaticOptions options;
  options.axial_stiffness = t.parameters().axial_stiffness;
  const QuasiStaticSolution sol = solve_quasi_static(t, attachment, wind, nullptr, options);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(dynamic_state_size(t));
  for (int j = 1; j < t.segments(); ++j)
    y.segment<3>(position_index(t, j)) = sol.nodes[static_cast<std::size_t>(j)];
  if (solution != nullptr) *solution = sol;
  return y;
}

double dynamic_energy(const LumpedTether& t, const Eigen::VectorXd& y, const Vec3& attachment) {
  const int N = t.segments();
  if (y.size() != dynamic_state_size(t))
    throw InputError("", 0, "tether state",
                     fmt::format("got {} values, expected {}", y.size(), dynamic_state_size(t)));
  auto node = [&](int j) -> Vec3 {
    if (j == 0) return Vec3::Zero();
    if (j == N) return attachment;
    return y.segment<3>(position_index(t, j));
  };
  const double m = t.node_mass(), g = t.parameters().gravity, L0 = t.segment_length();
  const double EA = t.parameters().axial_stiffness;
  double E = 0.0;
  for (int j = 1; j < N; ++j) {
    const Vec3 r = node(j);
    E += 0.5 * m * y.segment<3>(velocity_index(t, j)).squaredNorm() - m * g * r.z();
    if (t.ground_enabled())
      for (const ContactPoint& c : t.ground()->sphere_contacts(r, t.node_radius()))
        E += 0.5 * t.node_contact().stiffness * c.depth * c.depth;
  }
  for (int s = 0; s < N; ++s) {
    const double stretch = (node(s + 1) - node(s)).norm() - L0;
    if (stretch > 0.0) E += 0.5 * EA / L0 * stretch * stretch;
  }
  return E;
}

}  // namespace kytoon::sim
