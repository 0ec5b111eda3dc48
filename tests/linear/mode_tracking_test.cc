// Tests mode tracking across a sweep (continuity through frequency crossings and the
// V = 13 -> 14 split of the LRC longitudinal case) and the assignment and MAC building
// blocks, on the report's case and on synthetic systems whose crossing and coalescence
// speeds are known exactly. The stability events along the branches:
// stability_events_test.cc.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <map>
#include <numeric>

#include "linear/mode_names.h"
#include "linear/mode_tracking.h"
#include "linear/quadratic_eigen.h"
#include "linear/sweep.h"
#include "linear/stability_events.h"

namespace kytoon::linear {
namespace {

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

std::vector<double> range(double v0, double dv, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = v0 + i * dv;
  return v;
}

const SweepResult& sample() {
  static const SweepResult r =
      run_sweep(kParams, kAero, range(1.0, 1.0, 51), {Axis::longitudinal, Axis::lateral}, {});
  return r;
}

// Tracking of a solved sweep, its vectors weighted by `w`.
ModeTracking track(const AxisSweep& ax, const TrackingProblem& problem, const Eigen::Vector3d& w) {
  return track_modes(sweep_modes(ax, {}, w), problem);
}
Eigen::Vector3d weights(Axis axis) { return balloon_mode_weights(axis, kParams); }

// The root of branch `name` at speed index s.
Complex root_of(const AxisSweep& ax, const ModeTracking& t, const std::string& name, std::size_t s) {
  for (int k = 0; k < 6; ++k)
    if (t.names[static_cast<std::size_t>(t.branch_of[s][k])] == name) return ax.points[s].eigen.roots[k];
  throw std::logic_error("no branch " + name);
}

TEST(MinCostAssignment, FindsTheOptimum) {
  Eigen::MatrixXd c(4, 4);
  c << 4, 1, 3, 9,  //
      2, 0, 5, 9,   //
      3, 2, 2, 9,   //
      9, 9, 9, 1;
  const auto to = min_cost_assignment(c);
  // Brute force over the 24 permutations.
  std::vector<int> perm{0, 1, 2, 3}, best;
  double best_cost = INFINITY;
  do {
    double cost = 0;
    for (int i = 0; i < 4; ++i) cost += c(i, perm[i]);
    if (cost < best_cost) best_cost = cost, best = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  double cost = 0;
  for (int i = 0; i < 4; ++i) cost += c(i, to[i]);
  EXPECT_EQ(cost, best_cost);
}

TEST(Mac, IsOneForParallelAndZeroForOrthogonalVectors) {
  const Eigen::Vector3cd a(1.0, Complex(0.0, 2.0), 0.5);
  EXPECT_NEAR(mac(a, Complex(0.3, -1.1) * a), 1.0, 1e-15);
  EXPECT_NEAR(mac(Eigen::Vector3cd(1, 0, 0), Eigen::Vector3cd(0, 1, 0)), 0.0, 0.0);
}

TEST(ModeTracking, LrcLongitudinalBranchesAreContinuous) {
  const auto& ax = sample().axes[0];
  const auto t = track(ax, balloon_tracking_problem(ax.axis, kParams, kAero, {}), weights(ax.axis));
  EXPECT_EQ(t.names, (std::vector<std::string>{"long-1", "long-2", "long-3", "long-1c", "long-2c",
                                               "long-3c"}));
  // Continuity: the identities of the 1 m/s sweep are those of a sweep 20 times finer
  // (0.05 m/s, where the roots move little between speeds), at every common speed.
  const auto fine_sweep = run_sweep(kParams, kAero, range(1.0, 0.05, 1001), {Axis::longitudinal}, {});
  const auto& fine = fine_sweep.axes[0];
  const auto tf = track(fine, balloon_tracking_problem(ax.axis, kParams, kAero, {}), weights(ax.axis));
  ASSERT_EQ(tf.names, t.names);
  for (std::size_t s = 0; s < ax.points.size(); ++s)
    for (const auto& name : t.names)
      EXPECT_EQ(root_of(ax, t, name, s), root_of(fine, tf, name, 20 * s))
          << name << " at V=" << ax.points[s].V;
  // On the fine sweep above 5 m/s, no branch's root (frequency or decay) moves by more than
  // 0.2 1/s per 0.05 m/s step. The steepest genuine change is the square-root collapse of
  // long-2's frequency at its split near 13.18 m/s, whose last step is 0.148 1/s. Sorting by
  // frequency, as the report does, jumps by about 0.8 1/s in Re where long-1 and long-2
  // exchange their order near 12.5 m/s: the bound tells the two apart.
  constexpr double kMaxStep = 0.2;
  double max_step = 0.0, max_sorted_step = 0.0;
  for (std::size_t s = 80; s + 1 < fine.points.size(); ++s) {
    for (const auto& name : tf.names)
      max_step = std::max(max_step, std::abs(root_of(fine, tf, name, s + 1) -
                                             root_of(fine, tf, name, s)));
    if (fine.points[s].eigen.roots[3].imag() > 0.0 && fine.points[s + 1].eigen.roots[3].imag() > 0.0)
      for (int k = 3; k < 6; ++k)  // the report's order, while all three are complex
        max_sorted_step = std::max(max_sorted_step, std::abs(fine.points[s + 1].eigen.roots[k] -
                                                             fine.points[s].eigen.roots[k]));
  }
  EXPECT_LT(max_step, kMaxStep);
  EXPECT_GT(max_sorted_step, kMaxStep);
  // The frequency crossing 12 -> 13: long-1 goes on rising (0.504 -> 0.679 rad/s) while
  // long-2 falls (0.753 -> 0.300) and splits at 13 -> 14 into two real roots, the larger
  // (-0.806) continuing long-2 and the smaller (-1.909) its partner long-2c.
  EXPECT_NEAR(root_of(ax, t, "long-1", 12).imag(), 0.67914, 1e-4);  // tape 8, V = 13
  EXPECT_NEAR(root_of(ax, t, "long-2", 12).imag(), 0.29985, 1e-4);
  EXPECT_NEAR(root_of(ax, t, "long-2", 13).real(), -0.80603, 1e-4);
  EXPECT_NEAR(root_of(ax, t, "long-2c", 13).real(), -1.9089, 1e-4);
  EXPECT_EQ(root_of(ax, t, "long-2", 13).imag(), 0.0);
  // The instability at 22.362 m/s belongs to long-1 throughout.
  EXPECT_LT(root_of(ax, t, "long-1", 21).real(), 0.0);
  EXPECT_GT(root_of(ax, t, "long-1", 22).real(), 0.0);
}

TEST(ModeTracking, LrcLateralSplitsAtLowSpeed) {
  const auto& ax = sample().axes[1];
  const auto problem = balloon_tracking_problem(ax.axis, kParams, kAero, {});
  const auto t = track(ax, problem, weights(ax.axis));
  // lat-1 (0.069 rad/s at V = 1) splits between 1 and 2 m/s into two real roots.
  EXPECT_GT(root_of(ax, t, "lat-1", 0).imag(), 0.0);
  EXPECT_EQ(root_of(ax, t, "lat-1", 1).imag(), 0.0);
  EXPECT_EQ(root_of(ax, t, "lat-1c", 1).imag(), 0.0);
  EXPECT_GT(root_of(ax, t, "lat-1", 1).real(), root_of(ax, t, "lat-1c", 1).real());
}

// A decoupled synthetic family with known events:
//   x: l^2 + (0.2 - 0.1 V) l + 1 = 0        loses its damping at V = 2 (Hopf, Im = 1)
//   y: l^2 + 0.1 l + (0.25 V^2) = 0          frequency 0.5 V crosses x's at V = 2 ...
//   z: l^2 + 2 l + (1 - 0.5 (V - 3)) = 0     a complex pair meets the real axis at V = 3
//                                            (c = 1) and splits; the larger real root
//                                            crosses 0 at V = 5 (c = 0)
// The coupling is zero, so the true identity of every root is known.
struct Synthetic {
  static SecondOrderSystem at(double V) {
    SecondOrderSystem s;
    s.B.diagonal() << 0.2 - 0.1 * V, 0.1, 2.0;
    s.C.diagonal() << 1.0, 0.25 * V * V, 1.0 - 0.5 * (V - 3.0);
    return s;
  }
  static AxisSweep sweep(const std::vector<double>& speeds) {
    AxisSweep ax;
    for (const double V : speeds) {
      SpeedPoint pt;
      pt.V = V;
      pt.model.system = at(V);
      pt.eigen = solve_quadratic_eigen(pt.model.system);
      ax.points.push_back(pt);
    }
    return ax;
  }
  static TrackingProblem problem() {
    TrackingProblem p;
    p.prefix = "syn";
    p.solve = [](double V) {
      const SecondOrderSystem s = at(V);
      return second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones());
    };
    return p;
  }
};

// The mode vector of a complex root is a null vector of M(lambda) = A l^2 + B l + C, not its
// conjugate (Eigen's complex cross product conjugates). Tolerance: rounding of M's entries.
TEST(ModeVector, IsANullVectorOfTheComplexPencil) {
  const models::BalloonParameters p;
  const auto sweep = run_sweep(p, models::AeroModel::lrc_reference(), {30.0},
                               {Axis::longitudinal, Axis::lateral}, {});
  for (const auto& ax : sweep.axes)
    for (const Complex r : ax.points[0].eigen.roots) {
      const auto& s = ax.points[0].model.system;
      const Eigen::Matrix3cd M =
          s.A.cast<Complex>() * r * r + s.B.cast<Complex>() * r + s.C.cast<Complex>();
      const Eigen::Vector3cd v = mode_vector(s, r, 1.0);
      EXPECT_LT((M * v).norm(), 1e-12 * M.norm()) << axis_name(ax.axis) << " root " << r;
    }
}

TEST(ModeVector, ModeSetsHoldTheVectorOfEveryRootToTheBit) {
  // second_order_modes takes the conjugate of a root's vector for its conjugate root; it
  // must hold exactly what mode_vector() gives for that root (compared bit for bit), on
  // both axes over the sweep, and for a decoupled pencil, whose vectors have exact zeros.
  const auto same_bits = [](const Eigen::Vector3cd& a, const Eigen::Vector3cd& b) {
    return std::memcmp(a.data(), b.data(), sizeof(Complex) * 3) == 0;
  };
  const models::BalloonParameters p;
  std::vector<double> speeds;
  for (double V = 0.5; V <= 60.0; V += 0.5) speeds.push_back(V);
  const auto sweep = run_sweep(p, models::AeroModel::lrc_reference(), speeds,
                               {Axis::longitudinal, Axis::lateral}, {});
  std::vector<std::pair<SecondOrderSystem, std::array<Complex, 6>>> systems;
  for (const auto& ax : sweep.axes)
    for (const auto& pt : ax.points) systems.emplace_back(pt.model.system, pt.eigen.roots);
  SecondOrderSystem decoupled;
  decoupled.B.diagonal() << 0.2, 3.0, -0.1;
  decoupled.C.diagonal() << 4.0, 1.0, 9.0;
  systems.emplace_back(decoupled, solve_quadratic_eigen(decoupled).roots);
  const Eigen::Vector3d w(1.0, 1.0, 7.5);
  for (const auto& [system, roots] : systems) {
    const ModeSet m = second_order_modes(1.0, system, roots, w);
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3cd direct =
          mode_vector(system, roots[static_cast<std::size_t>(k)], 1.0).cwiseProduct(w.cast<Complex>()).normalized();
      EXPECT_TRUE(same_bits(m.vectors.col(k), direct)) << "root " << roots[static_cast<std::size_t>(k)];
    }
  }
}

// Which coordinate a root moves: the largest component of its mode vector.
int coordinate_of(const AxisSweep& ax, std::size_t s, Complex r) {
  Eigen::Vector3cd v = mode_vector(ax.points[s].model.system, r, 1.0);
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(v(i)) > std::abs(v(best))) best = i;
  return best;
}

// Every branch of a decoupled system moves one coordinate throughout.
void expect_branches_keep_their_coordinate(const AxisSweep& ax, const ModeTracking& t) {
  std::map<int, int> coordinate;
  for (std::size_t s = 0; s < ax.points.size(); ++s)
    for (int k = 0; k < 6; ++k) {
      const int b = t.branch_of[s][k];
      const int c = coordinate_of(ax, s, ax.points[s].eigen.roots[k]);
      if (!coordinate.count(b)) coordinate[b] = c;
      EXPECT_EQ(coordinate[b], c) << t.names[b] << " at V=" << ax.points[s].V;
    }
}

TEST(ModeTracking, SyntheticCrossingAndCoalescenceKeepTheirIdentity) {
  // Steps of 0.7 so that no speed falls on an event.
  const auto ax = Synthetic::sweep(range(0.35, 0.7, 10));
  const auto problem = Synthetic::problem();
  const auto t = track(ax, problem, Eigen::Vector3d::Ones());
  // Every branch stays on one coordinate over the whole sweep, through the frequency
  // crossing of x and y at V = 2 and the split of z's pair at V = 3.
  expect_branches_keep_their_coordinate(ax, t);
  // The reverse: swept downwards the two real roots of z merge into a pair at V = 3, the
  // larger taking Im > 0, and every branch still keeps its coordinate.
  std::vector<double> down = range(0.35, 0.7, 10);
  std::reverse(down.begin(), down.end());
  const auto rev = Synthetic::sweep(down);
  const auto tr = track(rev, problem, Eigen::Vector3d::Ones());
  expect_branches_keep_their_coordinate(rev, tr);
  // At the first (highest) speed z's real roots are branches of their own: the larger one
  // continues as the root with Im > 0 below V = 3.
  const auto& top = rev.points.front().eigen.roots;
  int larger_z = -1;
  for (int k = 0; k < 6; ++k)
    if (top[k].imag() == 0.0 && coordinate_of(rev, 0, top[k]) == 2 &&
        (larger_z < 0 || top[k].real() > top[larger_z].real()))
      larger_z = k;
  ASSERT_GE(larger_z, 0);
  const int branch = tr.branch_of[0][larger_z];
  const std::size_t last = rev.points.size() - 1;
  for (int k = 0; k < 6; ++k)
    if (tr.branch_of[last][k] == branch) {
      EXPECT_GT(rev.points[last].eigen.roots[k].imag(), 0.0);
    }

}

// Two trackings are the same: branch names, the branch of every root at every speed, the
// re-solved speeds and the diagnostics, all compared exactly (no tolerance: the steps are
// linked independently and chained in sweep order, whatever the number of threads).
void expect_same_tracking(const ModeTracking& a, const ModeTracking& b, unsigned threads) {
  EXPECT_EQ(a.names, b.names) << threads << " threads";
  EXPECT_EQ(a.branch_of, b.branch_of) << threads << " threads";
  EXPECT_EQ(a.refinements, b.refinements) << threads << " threads";
  ASSERT_EQ(a.diagnostics.size(), b.diagnostics.size()) << threads << " threads";
  for (std::size_t k = 0; k < a.diagnostics.size(); ++k) {
    EXPECT_EQ(a.diagnostics[k].code, b.diagnostics[k].code);
    EXPECT_EQ(a.diagnostics[k].axis, b.diagnostics[k].axis);
    EXPECT_EQ(a.diagnostics[k].speed, b.diagnostics[k].speed);
    EXPECT_EQ(a.diagnostics[k].message, b.diagnostics[k].message);
  }
}

// The report's case over a fine sweep (ambiguous steps re-solved in it), with the report's
// cable and a long one: tracked and classified on one thread and on several, the same.
TEST(ModeTracking, SameOnOneThreadAndOnSeveral) {
  for (const double cable : {61.0, 300.0}) {
    models::BalloonParameters p = kParams;
    p.CLC = cable;
    const SweepResult r =
        run_sweep(p, kAero, range(1.0, 0.05, 600), {Axis::longitudinal, Axis::lateral}, {});
    int refinements = 0;
    for (const auto& ax : r.axes) {
      const TrackingProblem problem = balloon_tracking_problem(ax.axis, p, kAero, {});
      ASSERT_TRUE(problem.concurrent);
      const std::vector<ModeSet> modes = sweep_modes(ax, r.equilibria, balloon_mode_weights(ax.axis, p));
      const auto names = physical_names(ax.axis, modes);
      const ModeTracking serial = track_modes(modes, problem, 1);
      const AxisStability serial_stability =
          classify_stability(modes, serial, problem, r.diagnostics, names, 1);
      refinements += serial.refinements;
      for (const unsigned threads : {2u, 3u, 0u}) {
        const ModeTracking parallel = track_modes(modes, problem, threads);
        expect_same_tracking(serial, parallel, threads);
        const AxisStability stability =
            classify_stability(modes, parallel, problem, r.diagnostics, names, threads);
        EXPECT_EQ(stability.solves, serial_stability.solves);
        ASSERT_EQ(stability.events.size(), serial_stability.events.size());
        for (std::size_t i = 0; i < stability.events.size(); ++i) {
          EXPECT_EQ(stability.events[i].V, serial_stability.events[i].V);
          EXPECT_EQ(stability.events[i].kind, serial_stability.events[i].kind);
        }
        EXPECT_EQ(stability.branch_intervals.size(), serial_stability.branch_intervals.size());
      }
    }
    EXPECT_GT(refinements, 0) << "the sweep has no ambiguous step to re-solve (CLC = " << cable << ")";
  }
}

// A model whose roots jump about with the speed (each speed its own pseudo-random damped
// oscillators) keeps every pairing ambiguous: the tracker stops after its work cap of
// re-solved speeds per step and names each such step in a diagnostic, instead of halving
// down to 1/1024 of every step.
TEST(ModeTracking, AmbiguousPairingStopsAtTheWorkCap) {
  int solves = 0;
  const auto random_system = [](double V) {
    const auto random = [V](int k) {  // in [0, 1), a different number for each V and k
      const double u = std::sin(V * 12.9898 * (k + 1) + 78.233) * 43758.5453;
      return u - std::floor(u);
    };
    // Oscillators of random damping and stiffness along randomly turned axes.
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(6.0 * random(3), Eigen::Vector3d(random(4), random(5), 1.0).normalized())
            .toRotationMatrix();
    Eigen::Vector3d b, c;
    for (int k = 0; k < 3; ++k) b(k) = 0.1 + random(k), c(k) = 1.0 + 3.0 * random(k + 6);
    SecondOrderSystem s;
    s.B = Q * b.asDiagonal() * Q.transpose();
    s.C = Q * c.asDiagonal() * Q.transpose();
    return s;
  };
  const auto system_at = [&solves, &random_system](double V) {
    ++solves;
    return random_system(V);
  };
  AxisSweep sweep;
  for (int i = 0; i < 6; ++i) {
    SpeedPoint pt;
    pt.V = 1.0 + i;
    pt.model.system = system_at(pt.V);
    pt.eigen = solve_quadratic_eigen(pt.model.system);
    sweep.points.push_back(pt);
  }
  solves = 0;
  TrackingProblem problem;
  problem.prefix = "t";
  problem.solve = [&system_at](double V) {
    const SecondOrderSystem s = system_at(V);
    return second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones());
  };
  const ModeTracking t = track(sweep, problem, Eigen::Vector3d::Ones());
  EXPECT_LE(solves, 5 * kMaxRefinementsPerStep);
  {
    // Linked in parallel (the counter is left alone: the solver is not shared then), the
    // same tracking with its diagnostics and re-solved speeds.
    TrackingProblem concurrent = problem;
    concurrent.concurrent = true;
    concurrent.solve = [random_system](double V) {
      const SecondOrderSystem s = random_system(V);
      return second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones());
    };
    const auto modes = sweep_modes(sweep, {}, Eigen::Vector3d::Ones());
    for (const unsigned threads : {1u, 2u, 5u})
      expect_same_tracking(t, track_modes(modes, concurrent, threads), threads);
  }
  EXPECT_EQ(t.refinements, solves);
  EXPECT_FALSE(t.diagnostics.empty());
  for (const auto& d : t.diagnostics) {
    EXPECT_EQ(d.code, "tracking-ambiguous");
    EXPECT_NE(d.message.find("ambiguous"), std::string::npos) << d.message;
  }
  // Every root still belongs to exactly one branch at every speed.
  for (const auto& b : t.branch_of) {
    std::vector<int> sorted = b;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < 6; ++k) EXPECT_EQ(sorted[k], k);
  }
}

}  // namespace
}  // namespace kytoon::linear
