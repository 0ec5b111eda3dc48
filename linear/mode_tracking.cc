#include "linear/mode_tracking.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "models/errors.h"
#include "models/neumark_cable.h"
#include "models/parallel.h"

namespace kytoon::linear {
namespace {

using Solved = ModeSet;

// Work space of the Hungarian method, kept between calls on one thread.
struct AssignmentScratch {
  std::vector<double> u, v, minv;
  std::vector<int> match, way;
  std::vector<char> used;
};

// min_cost_assignment into `col_of_row`, with its work space in `w`.
void assign(const Eigen::MatrixXd& cost, AssignmentScratch& w, std::vector<int>& col_of_row) {
  // Kuhn-Munkres with potentials (rows u, columns v), 1-based internally.
  const int n = static_cast<int>(cost.rows());
  const auto size = static_cast<std::size_t>(n + 1);
  const double inf = std::numeric_limits<double>::infinity();
  w.u.assign(size, 0.0);
  w.v.assign(size, 0.0);
  w.match.assign(size, 0);  // match[column] = row
  w.way.assign(size, 0);
  auto &u = w.u, &v = w.v, &minv = w.minv;
  auto &match = w.match, &way = w.way;
  auto& used = w.used;
  for (int i = 1; i <= n; ++i) {
    match[0] = i;
    int j0 = 0;
    minv.assign(size, inf);
    used.assign(size, false);
    do {
      used[j0] = true;
      const int i0 = match[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j)
        if (!used[j]) {
          const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
          if (cur < minv[j]) minv[j] = cur, way[j] = j0;
          if (minv[j] < delta) delta = minv[j], j1 = j;
        }
      for (int j = 0; j <= n; ++j)
        if (used[j]) u[match[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const int j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  col_of_row.resize(static_cast<std::size_t>(n));
  for (int j = 1; j <= n; ++j) col_of_row[static_cast<std::size_t>(match[j] - 1)] = j - 1;
}

// Work space of one pairing, kept between the steps a thread links: a step allocates only
// its result.
struct PairingScratch {
  std::vector<double> mag;
  Eigen::MatrixXcd products;
  Eigen::MatrixXd macs, cost;
  AssignmentScratch assignment;
};

PairingScratch& pairing_scratch() {
  thread_local PairingScratch scratch;
  return scratch;
}

// Cost of continuing root i of `a` as root j of `b` (into w.cost): the eigenvalue distance
// relative to |lambda_i| plus the median root magnitude of `a` (relative for large roots,
// absolute near zero, where a purely relative measure would prefer any far root), plus half
// the MAC deficit.
const Eigen::MatrixXd& pairing_cost(const Solved& a, const Solved& b, PairingScratch& w) {
  const int n = a.size();
  std::vector<double>& mag = w.mag;
  mag.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) mag[static_cast<std::size_t>(k)] = std::abs(a.roots(k));
  std::nth_element(mag.begin(), mag.begin() + n / 2, mag.end());
  const double median = std::max(mag[static_cast<std::size_t>(n / 2)], 1e-12);
  // |a_i^H b_j|^2 for all pairs at once (the vectors are of unit norm).
  w.products.noalias() = a.vectors.adjoint() * b.vectors;
  w.macs = w.products.cwiseAbs2();
  const Eigen::MatrixXd& macs = w.macs;
  Eigen::MatrixXd& c = w.cost;
  c.resize(n, n);
  for (int i = 0; i < n; ++i) {
    const double scale = std::abs(a.roots(i)) + median;
    for (int j = 0; j < n; ++j)
      c(i, j) = std::abs(a.roots(i) - b.roots(j)) / scale + 0.5 * (1.0 - macs(i, j));
  }
  return c;
}

bool is_real(Complex r) { return r.imag() == 0.0; }

int conjugate_of(const Eigen::VectorXcd& roots, int k) {
  int best = -1;
  for (int j = 0; j < roots.size(); ++j)
    if (j != k && (best < 0 || std::abs(roots[j] - std::conj(roots[k])) <
                                   std::abs(roots[best] - std::conj(roots[k]))))
      best = j;
  return best;
}

// The pairing of a's roots with b's, and whether it is ambiguous.
std::vector<int> pair_roots(const Solved& a, const Solved& b, bool& ambiguous) {
  PairingScratch& w = pairing_scratch();
  const Eigen::MatrixXd& c = pairing_cost(a, b, w);
  std::vector<int> to;
  assign(c, w.assignment, to);
  const int n = a.size();

  // Mirror symmetry: a conjugate pair of `a` meeting two real roots of `b` (a split), or two
  // real roots meeting a conjugate pair (a merge), costs the same either way: fix the choice.
  for (int i = 0; i < n; ++i) {
    if (!(a.roots[i].imag() > 0.0 && is_real(b.roots[to[i]]))) continue;
    const int ic = conjugate_of(a.roots, i);
    if (is_real(b.roots[to[ic]]) && b.roots[to[i]].real() < b.roots[to[ic]].real())
      std::swap(to[i], to[ic]);
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      if (k != i && is_real(a.roots[i]) && is_real(a.roots[k]) &&
          a.roots[i].real() > a.roots[k].real() && !is_real(b.roots[to[i]]) &&
          b.roots[to[i]].imag() < 0.0 && std::abs(b.roots[to[k]] - std::conj(b.roots[to[i]])) <=
                                             1e-12 * std::abs(b.roots[to[i]]))
        std::swap(to[i], to[k]);

  // Ambiguous: a root with Im >= 0 whose second-best continuation costs less than twice the
  // best (plus a floor), unless the two are mirror images (the symmetric cases fixed above).
  // A smaller step shrinks the best cost and not the second, so halving resolves it.
  constexpr double kFloor = 0.01;
  ambiguous = false;
  for (int i = 0; i < n && n > 1 && !ambiguous; ++i) {
    if (a.roots[i].imag() < 0.0) continue;
    int j1 = -1, j2 = -1;
    for (int j = 0; j < n; ++j) {
      if (j1 < 0 || c(i, j) < c(i, j1)) {
        j2 = j1;
        j1 = j;
      } else if (j2 < 0 || c(i, j) < c(i, j2)) {
        j2 = j;
      }
    }
    const bool mirror = std::abs(b.roots[j2] - std::conj(b.roots[j1])) <= 1e-9 * std::abs(b.roots[j1]) ||
                        (!is_real(a.roots[i]) && is_real(b.roots[j1]) && is_real(b.roots[j2]));
    if (!mirror && (c(i, j2) - c(i, j1) < std::max(c(i, j1), kFloor) || to[i] != j1))
      ambiguous = true;
  }
  return to;
}

Solved solve_at(const TrackingProblem& problem, double V) {
  Solved s = problem.solve(V);
  s.V = V;
  return s;
}

// Pairing from a to b, halving the step where ambiguous (down to min_step), with at most
// `budget` re-solved speeds (counted in `refinements`); `unresolved` is set when an
// ambiguity is left.
std::vector<int> link(const TrackingProblem& problem, const Solved& a, const Solved& b,
                      double min_step, int& budget, bool& unresolved, int& refinements) {
  bool ambiguous = false;
  std::vector<int> to = pair_roots(a, b, ambiguous);
  if (!ambiguous) return to;
  if (std::abs(b.V - a.V) <= min_step || budget <= 0) {
    unresolved = true;
    return to;
  }
  --budget;
  ++refinements;
  const Solved mid = solve_at(problem, 0.5 * (a.V + b.V));
  const std::vector<int> first = link(problem, a, mid, min_step, budget, unresolved, refinements),
                         second = link(problem, mid, b, min_step, budget, unresolved, refinements);
  for (std::size_t i = 0; i < to.size(); ++i) to[i] = second[static_cast<std::size_t>(first[i])];
  return to;
}

}  // namespace

namespace {

// mode_vector(), and whether it took the SVD (a rank-1 M) rather than a cross product.
Eigen::Vector3cd mode_vector_of(const SecondOrderSystem& s, Complex lambda, double length,
                                bool& by_svd) {
  const Eigen::Matrix3cd M = s.A.cast<Complex>() * (lambda * lambda) +
                             s.B.cast<Complex>() * lambda + s.C.cast<Complex>();
  // M has rank 2 at a simple root: its null vector is the cross product of two independent
  // rows (r . v = 0 for both, bilinear). Take the pair with the largest product relative to
  // the size of M (a row that is zero up to rounding must not count as independent); a
  // rank-1 M (a double root with two vectors) falls back to the SVD.
  const double scale = std::max(M.squaredNorm(), 1e-300);
  Eigen::Vector3cd v = Eigen::Vector3cd::Zero();
  double best = 0.0;
  for (int a = 0; a < 3; ++a) {
    // Eigen's cross() of complex vectors is conjugated (OrthoMethods.h): undo that so that
    // r . v = 0 holds bilinearly, i.e. M v = 0.
    const Eigen::Vector3cd c =
        M.row(a).transpose().cross(M.row((a + 1) % 3).transpose()).conjugate();
    if (const double r = c.norm() / scale; r > best) best = r, v = c;
  }
  by_svd = best < 1e-8;
  if (by_svd) {
    Eigen::JacobiSVD<Eigen::Matrix3cd> svd(M, Eigen::ComputeFullV);
    v = svd.matrixV().col(2);
  }
  v(2) *= length;
  return v.normalized();
}

}  // namespace

Eigen::Vector3cd mode_vector(const SecondOrderSystem& s, Complex lambda, double length) {
  bool by_svd = false;
  return mode_vector_of(s, lambda, length, by_svd);
}

double mac(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b) {
  const double n = a.squaredNorm() * b.squaredNorm();
  return n > 0.0 ? std::norm(a.dot(b)) / n : 0.0;
}

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  AssignmentScratch w;
  std::vector<int> col_of_row;
  assign(cost, w, col_of_row);
  return col_of_row;
}

ModeSet second_order_modes(double V, const SecondOrderSystem& s,
                           const std::array<Complex, 6>& roots, const Eigen::Vector3d& weights) {
  ModeSet m;
  m.V = V;
  m.roots.resize(6);
  m.vectors.resize(3, 6);
  for (int k = 0; k < 6; ++k) m.roots(k) = roots[static_cast<std::size_t>(k)];
  // The roots ascend in Im, so the conjugate of root k (Im < 0) is root 5 - k. Its vector is
  // the conjugate of that root's (A, B, C are real): the same arithmetic with the signs of
  // the imaginary parts changed, which gives the conjugate bits except where a result is an
  // exact zero (whose sign may differ). So the conjugate is taken where the partner's vector
  // came from a cross product and has no zero part; else the vector is computed.
  std::array<bool, 6> reusable{};
  const auto compute = [&](int k) {
    bool by_svd = false;
    m.vectors.col(k) =
        mode_vector_of(s, m.roots(k), 1.0, by_svd).cwiseProduct(weights.cast<Complex>()).normalized();
    reusable[static_cast<std::size_t>(k)] =
        !by_svd && (m.vectors.col(k).real().array() != 0.0).all() &&
        (m.vectors.col(k).imag().array() != 0.0).all();
  };
  for (int k = 5; k >= 0; --k) {
    const int p = 5 - k;
    if (m.roots(k).imag() < 0.0 && p > k && reusable[static_cast<std::size_t>(p)] &&
        m.roots(p) == std::conj(m.roots(k)))
      m.vectors.col(k) = m.vectors.col(p).conjugate();
    else
      compute(k);
  }
  return m;
}

Eigen::Vector3d balloon_mode_weights(Axis axis, const models::BalloonParameters& p) {
  const double L = 0.5 * p.CBAR;
  return axis == Axis::longitudinal ? Eigen::Vector3d(1.0, 1.0, L) : Eigen::Vector3d(1.0, L, L);
}

namespace {

// The values of balloon_tracking_problem's singularities, in its order: the leading
// matrix's determinant, then (longitudinal) Delta of eq. (17).
std::vector<double> balloon_singular_values(Axis axis, const AxisModel& model,
                                            const models::Equilibrium& eq) {
  std::vector<double> v{model.leading_determinant};
  if (axis == Axis::longitudinal) v.push_back(models::spring_denominator(eq.cable, eq.tether));
  return v;
}

}  // namespace

ModeSet point_modes(Axis axis, const SpeedPoint& point, const models::Equilibrium* eq,
                    const Eigen::Vector3d& weights) {
  ModeSet m = second_order_modes(point.V, point.model.system, point.eigen.roots, weights);
  if (eq) {
    m.tether_elevation = eq->tether.gamma1;
    m.singular_values = balloon_singular_values(axis, point.model, *eq);
  }
  return m;
}

std::vector<ModeSet> sweep_modes(const AxisSweep& sweep,
                                 const std::vector<models::Equilibrium>& equilibria,
                                 const Eigen::Vector3d& weights) {
  std::vector<ModeSet> out;
  out.reserve(sweep.points.size());
  for (std::size_t i = 0; i < sweep.points.size(); ++i)
    out.push_back(point_modes(sweep.axis, sweep.points[i],
                              i < equilibria.size() ? &equilibria[i] : nullptr, weights));
  return out;
}

TrackingProblem balloon_tracking_problem(Axis axis, const models::BalloonParameters& p,
                                         const models::AeroModel& aero,
                                         const LinearOptions& options) {
  TrackingProblem problem;
  problem.prefix = axis == Axis::longitudinal ? "long" : "lat";
  problem.axis = axis;
  // Each call solves its speed afresh from the captured copies.
  problem.concurrent = true;
  const Eigen::Vector3d w = balloon_mode_weights(axis, p);
  problem.solve = [axis, p, aero, options, w](double V) {
    Diagnostics scratch;  // diagnostics at intermediate speeds are not the sweep's
    const models::Equilibrium eq = models::solve_equilibrium(p, aero, V, scratch);
    const AxisModel model = axis_model(axis, p, aero, eq, options);
    ModeSet m = second_order_modes(V, model.system, solve_quadratic_eigen(model.system).roots, w);
    m.tether_elevation = eq.tether.gamma1;
    m.singular_values = balloon_singular_values(axis, model, eq);
    return m;
  };
  // In the order of balloon_singular_values.
  problem.singularities.push_back(
      {"the mass matrix is singular (the determinant of the leading matrix is 0)",
       [axis, p, aero, options](double V) {
         Diagnostics scratch;
         const models::Equilibrium eq = models::solve_equilibrium(p, aero, V, scratch);
         return axis_model(axis, p, aero, eq, options).leading_determinant;
       }});
  if (axis == Axis::longitudinal)
    problem.singularities.push_back(
        {"the tether springs of eq. (16) are unbounded (their denominator Delta of eq. (17) is "
         "0)",
         [p, aero](double V) {
           Diagnostics scratch;
           const models::Equilibrium eq = models::solve_equilibrium(p, aero, V, scratch);
           return models::spring_denominator(eq.cable, eq.tether);
         }});
  problem.diagnostics = [p, aero](double V) {
    Diagnostics d;
    models::solve_equilibrium(p, aero, V, d);
    return d;
  };
  return problem;
}

ModeTracking track_modes(const std::vector<ModeSet>& points, const TrackingProblem& problem,
                         unsigned threads) {
  ModeTracking t;
  if (points.empty()) return t;
  const std::string& prefix = problem.prefix;
  const int n = points.front().size();
  for (const auto& p : points)
    if (p.size() != n)
      throw NumericalError(fmt::format("{} modes: {} roots at V = {} m/s but {} at V = {} m/s; "
                                       "a tracked model keeps its number of roots",
                                       axis_name(problem.axis), p.size(), p.V, n, points.front().V));

  // Names at the first speed: the roots with Im >= 0 in the model's order, then partners.
  const Eigen::VectorXcd& first = points.front().roots;
  std::vector<int> b0(static_cast<std::size_t>(n), -1);
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (first[i].imag() >= 0.0) {
      b0[static_cast<std::size_t>(i)] = static_cast<int>(t.names.size());
      t.names.push_back(fmt::format("{}-{}", prefix, ++k));
    }
  for (int i = 0; i < n; ++i)
    if (first[i].imag() > 0.0) {
      int partner = -1;
      for (int j = 0; j < n; ++j)
        if (b0[static_cast<std::size_t>(j)] < 0 &&
            (partner < 0 || std::abs(first[j] - std::conj(first[i])) <
                                std::abs(first[partner] - std::conj(first[i]))))
          partner = j;
      if (partner < 0)
        throw NumericalError(fmt::format(
            "{} modes at V = {} m/s: the root {}{:+}i has no conjugate partner (a model's roots "
            "come in conjugate pairs)", axis_name(problem.axis), points.front().V,
            first[i].real(), first[i].imag()));
      b0[static_cast<std::size_t>(partner)] = static_cast<int>(t.names.size());
      t.names.push_back(t.names[static_cast<std::size_t>(b0[static_cast<std::size_t>(i)])] + "c");
    }
  t.branch_of.push_back(b0);

  // Every step's pairing depends only on its two mode sets and the problem: linked in
  // parallel, each into its own slot, then chained in sweep order.
  struct StepLink {
    std::vector<int> to;
    int solves = 0;  // re-solved speeds
    bool unresolved = false;
  };
  std::vector<StepLink> links(points.size() - 1);
  models::parallel_for(links.size(), problem.concurrent ? threads : 1, [&](std::size_t i) {
    const Solved& prev = points[i];
    const Solved& next = points[i + 1];
    const double step = std::abs(next.V - prev.V);
    int budget = kMaxRefinementsPerStep;
    StepLink& l = links[i];
    l.to = link(problem, prev, next, step / 1024.0, budget, l.unresolved, l.solves);
  });
  t.branch_of.reserve(points.size());
  for (std::size_t s = 1; s < points.size(); ++s) {
    const Solved& prev = points[s - 1];
    const Solved& next = points[s];
    const StepLink& l = links[s - 1];
    if (l.unresolved)
      t.diagnostics.push_back(
          {"tracking-ambiguous", std::string(axis_name(problem.axis)), next.V,
           fmt::format("{} modes between V = {} and {} m/s: the pairing of the roots stayed "
                       "ambiguous after {} re-solved speeds; the branches may swap names there",
                       axis_name(problem.axis), prev.V, next.V, l.solves)});
    std::vector<int> b(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      b[static_cast<std::size_t>(l.to[static_cast<std::size_t>(i)])] = t.branch_of.back()[static_cast<std::size_t>(i)];
    t.branch_of.push_back(std::move(b));
    t.refinements += l.solves;
  }
  return t;
}

std::vector<int> link_modes(const ModeSet& a, const ModeSet& b, const TrackingProblem& problem,
                            int& solves, bool& unresolved, int budget) {
  int refinements = 0;
  std::vector<int> to =
      link(problem, a, b, std::abs(b.V - a.V) / 1024.0, budget, unresolved, refinements);
  solves += refinements;
  return to;
}

}  // namespace kytoon::linear
