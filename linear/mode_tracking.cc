#include "linear/mode_tracking.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "models/errors.h"

namespace kytoon::linear {
namespace {

// A solved speed: roots and mode vectors.
struct Solved {
  double V = 0.0;
  std::array<Complex, 6> roots;
  std::array<Eigen::Vector3cd, 6> vectors;
};

Solved solved_from(double V, const SecondOrderSystem& system,
                   const std::array<Complex, 6>& roots, const Eigen::Vector3d& w) {
  Solved s;
  s.V = V;
  s.roots = roots;
  for (int k = 0; k < 6; ++k)
    s.vectors[k] = mode_vector(system, roots[k], 1.0).cwiseProduct(w.cast<Complex>()).normalized();
  return s;
}

Solved solved_from(const SpeedPoint& pt, const Eigen::Vector3d& w) {
  return solved_from(pt.V, pt.model.system, pt.eigen.roots, w);
}

// Cost of continuing root i of `a` as root j of `b`: the eigenvalue distance relative to
// |lambda_i| plus the median root magnitude of `a` (relative for large roots, absolute near
// zero, where a purely relative measure would prefer any far root), plus half the MAC
// deficit.
Eigen::MatrixXd pairing_cost(const Solved& a, const Solved& b) {
  std::array<double, 6> mag;
  for (int k = 0; k < 6; ++k) mag[k] = std::abs(a.roots[k]);
  std::nth_element(mag.begin(), mag.begin() + 3, mag.end());
  const double median = std::max(mag[3], 1e-12);
  Eigen::MatrixXd c(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      c(i, j) = std::abs(a.roots[i] - b.roots[j]) / (std::abs(a.roots[i]) + median) +
                0.5 * (1.0 - mac(a.vectors[i], b.vectors[j]));
  return c;
}

bool is_real(Complex r) { return r.imag() == 0.0; }

int conjugate_of(const std::array<Complex, 6>& roots, int k) {
  int best = -1;
  for (int j = 0; j < 6; ++j)
    if (j != k && (best < 0 || std::abs(roots[j] - std::conj(roots[k])) <
                                   std::abs(roots[best] - std::conj(roots[k]))))
      best = j;
  return best;
}

// The pairing of a's roots with b's, and whether it is ambiguous.
std::vector<int> pair_roots(const Solved& a, const Solved& b, bool& ambiguous) {
  const Eigen::MatrixXd c = pairing_cost(a, b);
  std::vector<int> to = min_cost_assignment(c);

  // Mirror symmetry: a conjugate pair of `a` meeting two real roots of `b` (a split), or two
  // real roots meeting a conjugate pair (a merge), costs the same either way: fix the choice.
  for (int i = 0; i < 6; ++i) {
    const int ic = conjugate_of(a.roots, i);
    if (a.roots[i].imag() > 0.0 && is_real(b.roots[to[i]]) && is_real(b.roots[to[ic]]) &&
        b.roots[to[i]].real() < b.roots[to[ic]].real())
      std::swap(to[i], to[ic]);
  }
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k)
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
  for (int i = 0; i < 6 && !ambiguous; ++i) {
    if (a.roots[i].imag() < 0.0) continue;
    int j1 = -1, j2 = -1;
    for (int j = 0; j < 6; ++j) {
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

struct Tracker {
  const TrackingProblem& problem;
  int refinements = 0;

  Solved solve(double V) const {
    const SecondOrderSystem s = problem.system_at(V);
    return solved_from(V, s, solve_quadratic_eigen(s).roots, problem.weights);
  }

  // Pairing from a to b, halving the step where ambiguous (down to min_step), with at most
  // `budget` re-solved speeds; `unresolved` is set when an ambiguity is left.
  std::vector<int> link(const Solved& a, const Solved& b, double min_step, int& budget,
                        bool& unresolved) {
    bool ambiguous = false;
    std::vector<int> to = pair_roots(a, b, ambiguous);
    if (!ambiguous) return to;
    if (std::abs(b.V - a.V) <= min_step || budget <= 0) {
      unresolved = true;
      return to;
    }
    --budget;
    ++refinements;
    const Solved mid = solve(0.5 * (a.V + b.V));
    const std::vector<int> first = link(a, mid, min_step, budget, unresolved),
                           second = link(mid, b, min_step, budget, unresolved);
    for (int i = 0; i < 6; ++i) to[i] = second[first[i]];
    return to;
  }
};

}  // namespace

Eigen::Vector3cd mode_vector(const SecondOrderSystem& s, Complex lambda, double length) {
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
    if (c.norm() / scale > best) best = c.norm() / scale, v = c;
  }
  if (best < 1e-8) {
    Eigen::JacobiSVD<Eigen::Matrix3cd> svd(M, Eigen::ComputeFullV);
    v = svd.matrixV().col(2);
  }
  v(2) *= length;
  return v.normalized();
}

double mac(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b) {
  const double n = a.squaredNorm() * b.squaredNorm();
  return n > 0.0 ? std::norm(a.dot(b)) / n : 0.0;
}

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  // Kuhn-Munkres with potentials (rows u, columns v), 1-based internally.
  const int n = static_cast<int>(cost.rows());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> match(n + 1, 0), way(n + 1, 0);  // match[column] = row
  for (int i = 1; i <= n; ++i) {
    match[0] = i;
    int j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<char> used(n + 1, false);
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
  std::vector<int> col_of_row(n);
  for (int j = 1; j <= n; ++j) col_of_row[match[j] - 1] = j - 1;
  return col_of_row;
}

TrackingProblem balloon_tracking_problem(Axis axis, const models::BalloonParameters& p,
                                         const models::AeroModel& aero,
                                         const LinearOptions& options) {
  // Rotations times half the reference length, so that a rotation and a translation of the
  // hull's ends compare (theta for longitudinal; phi and psi for lateral).
  const double L = 0.5 * p.CBAR;
  TrackingProblem problem;
  problem.prefix = axis == Axis::longitudinal ? "long" : "lat";
  problem.weights = axis == Axis::longitudinal ? Eigen::Vector3d(1.0, 1.0, L)
                                               : Eigen::Vector3d(1.0, L, L);
  problem.system_at = [axis, p, aero, options](double V) {
    Diagnostics scratch;  // diagnostics at intermediate speeds are not the sweep's
    return axis_model(axis, p, aero, models::solve_equilibrium(p, aero, V, scratch), options)
        .system;
  };
  return problem;
}

ModeTracking track_modes(const AxisSweep& sweep, const TrackingProblem& problem) {
  ModeTracking t;
  if (sweep.points.empty()) return t;
  Tracker tracker{problem};
  const std::string& prefix = problem.prefix;

  // Names at the first speed: the roots with Im >= 0 in the report's order, then partners.
  const auto& first = sweep.points.front().eigen.roots;
  std::array<int, 6> b0;
  b0.fill(-1);
  int k = 0;
  for (int i = 0; i < 6; ++i)
    if (first[i].imag() >= 0.0) {
      b0[i] = static_cast<int>(t.names.size());
      t.names.push_back(fmt::format("{}-{}", prefix, ++k));
    }
  for (int i = 0; i < 6; ++i)
    if (first[i].imag() > 0.0) {
      int partner = -1;
      for (int j = 0; j < 6; ++j)
        if (b0[j] < 0 && (partner < 0 || std::abs(first[j] - std::conj(first[i])) <
                                             std::abs(first[partner] - std::conj(first[i]))))
          partner = j;
      b0[partner] = static_cast<int>(t.names.size());
      t.names.push_back(t.names[b0[i]] + "c");
    }
  t.branch_of.push_back(b0);

  Solved prev = solved_from(sweep.points.front(), problem.weights);
  for (std::size_t s = 1; s < sweep.points.size(); ++s) {
    const Solved next = solved_from(sweep.points[s], problem.weights);
    const double step = std::abs(next.V - prev.V);
    int budget = kMaxRefinementsPerStep;
    bool unresolved = false;
    const std::vector<int> to = tracker.link(prev, next, step / 1024.0, budget, unresolved);
    if (unresolved)
      t.diagnostics.push_back(
          {"tracking-ambiguous", std::string(axis_name(sweep.axis)), next.V,
           fmt::format("{} modes between V = {} and {} m/s: the pairing of the roots stayed "
                       "ambiguous after {} re-solved speeds; the branches may swap names there",
                       axis_name(sweep.axis), prev.V, next.V,
                       kMaxRefinementsPerStep - budget)});
    std::array<int, 6> b;
    for (int i = 0; i < 6; ++i) b[to[i]] = t.branch_of.back()[i];
    t.branch_of.push_back(b);
    prev = next;
  }
  t.refinements = tracker.refinements;
  return t;
}

std::vector<ModeCrossing> find_mode_crossings(const AxisSweep& sweep, const ModeTracking& t,
                                              const TrackingProblem& problem) {
  std::vector<ModeCrossing> out;
  Tracker tracker{problem};
  const auto& pts = sweep.points;
  for (std::size_t s = 0; s + 1 < pts.size(); ++s) {
    std::optional<Solved> left_cache;
    for (int i = 0; i < 6; ++i) {
      const int branch = t.branch_of[s][i];
      int j = 0;
      while (t.branch_of[s + 1][j] != branch) ++j;
      const Complex r0 = pts[s].eigen.roots[i], r1 = pts[s + 1].eigen.roots[j];
      if ((r0.real() < 0.0) == (r1.real() < 0.0)) continue;
      if (r0.imag() < 0.0 && r1.imag() < 0.0) continue;  // its partner with Im > 0 reports it
      if (!left_cache) left_cache = solved_from(pts[s], problem.weights);
      const Solved& left = *left_cache;
      // The branch's root at V: the root of V that continues root i of the left speed best.
      auto root_at = [&](double V) {
        const Solved here = tracker.solve(V);
        const Eigen::MatrixXd c = pairing_cost(left, here);
        int best = 0;
        for (int m = 1; m < 6; ++m)
          if (c(i, m) < c(i, best)) best = m;
        return here.roots[best];
      };
      double V = pts[s + 1].V;
      if (r1.real() != 0.0) {
        std::uintmax_t iterations = kMaxCrossingIterations;
        const double lo = std::min(pts[s].V, pts[s + 1].V), hi = std::max(pts[s].V, pts[s + 1].V);
        const bool ascending = pts[s].V < pts[s + 1].V;
        const auto bracket = boost::math::tools::toms748_solve(
            [&](double v) { return root_at(v).real(); }, lo, hi,
            ascending ? r0.real() : r1.real(), ascending ? r1.real() : r0.real(),
            [](double a, double b) { return std::abs(b - a) <= kCrossingTolerance; }, iterations);
        if (!(std::abs(bracket.second - bracket.first) <= kCrossingTolerance))
          throw NumericalError(fmt::format(
              "critical speed of mode {} ({}) gave up after {} solves: Re(lambda) changes sign "
              "between V = {} and {} m/s but the bracket [{}, {}] m/s did not shrink to {} m/s "
              "(the branch's root is not continuous there)",
              t.names[branch], axis_name(sweep.axis), iterations, pts[s].V, pts[s + 1].V,
              bracket.first, bracket.second, kCrossingTolerance));
        V = 0.5 * (bracket.first + bracket.second);
      }
      ModeCrossing c;
      c.mode = t.names[branch];
      c.V = V;
      c.root = root_at(V);
      c.root = {c.root.real(), std::abs(c.root.imag())};
      c.oscillatory = !is_real(c.root);
      c.onset = (pts[s].V < pts[s + 1].V) ? (r1.real() >= 0.0) : (r0.real() >= 0.0);
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace kytoon::linear
