// Tests the classification of stability events along tracked branches (crossings, passes
// through infinity, merges and splits, unresolved sign changes), the instability intervals
// and the invalid regions, on constructed systems whose events are known exactly and on the
// report's case and the LRC balloon with 300 m of cable (partly on the ground).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "linear/stability_events.h"

namespace kytoon::linear {
namespace {

using Family = std::function<SecondOrderSystem(double V)>;

std::vector<double> range(double v0, double dv, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = v0 + i * dv;
  return v;
}

ModeSet modes_at(const Family& f, double V) {
  const SecondOrderSystem s = f(V);
  return second_order_modes(V, s, solve_quadratic_eigen(s).roots, Eigen::Vector3d::Ones());
}

TrackingProblem problem_of(const Family& f) {
  TrackingProblem p;
  p.prefix = "syn";
  p.solve = [f](double V) { return modes_at(f, V); };
  return p;
}

struct Classified {
  std::vector<ModeSet> points;
  ModeTracking tracking;
  AxisStability stability;
};

Classified classify(const Family& f, const std::vector<double>& speeds, const TrackingProblem& p,
                    const Diagnostics& diagnostics = {}) {
  Classified c;
  for (const double V : speeds) c.points.push_back(modes_at(f, V));
  c.tracking = track_modes(c.points, p);
  c.stability = classify_stability(c.points, c.tracking, p, diagnostics);
  return c;
}

// The events, for failure messages.
std::string dump(const AxisStability& st) {
  std::string out;
  for (const auto& e : st.events) {
    out += std::string(event_kind_name(e.kind)) + " V=" + std::to_string(e.V) + ":";
    for (const auto& b : e.branches)
      out += " " + b.mode + " (" + std::to_string(b.below.real()) + std::to_string(b.below.imag()) +
             "i -> " + std::to_string(b.above.real()) + std::to_string(b.above.imag()) + "i)";
    out += " " + e.reason + "\n";
  }
  return out;
}

std::vector<const StabilityEvent*> of_kind(const AxisStability& st, EventKind kind) {
  std::vector<const StabilityEvent*> out;
  for (const auto& e : st.events)
    if (e.kind == kind) out.push_back(&e);
  return out;
}

// The branch that moves coordinate `i` of a decoupled family at the first speed (the root
// with Im >= 0, the larger if both are real).
std::string branch_on(const Classified& c, int i) {
  const ModeSet& m = c.points.front();
  int best = -1;
  for (int k = 0; k < m.size(); ++k) {
    if (m.roots(k).imag() < 0.0) continue;
    int coordinate = 0;
    for (int r = 1; r < 3; ++r)
      if (std::abs(m.vectors(r, k)) > std::abs(m.vectors(coordinate, k))) coordinate = r;
    if (coordinate == i && (best < 0 || m.roots(k).real() > m.roots(best).real())) best = k;
  }
  return c.tracking.names[static_cast<std::size_t>(c.tracking.branch_of[0][static_cast<std::size_t>(best)])];
}

// Decoupled:
//   x: l^2 + (0.2 - 0.1 V) l + 1 = 0      Hopf at V = 2, Im = 1, unstable above
//   y: l^2 + 0.1 l + 0.25 V^2 = 0          always damped
//   z: l^2 + 2 l + (1 - 0.5 (V - 3)) = 0   splits at V = 3 (Re = -1: no sign of Re changes,
//                                          not reported); its larger real root crosses 0
//                                          at V = 5: a divergence, unstable above
SecondOrderSystem hopf_and_divergence(double V) {
  SecondOrderSystem s;
  s.B.diagonal() << 0.2 - 0.1 * V, 0.1, 2.0;
  s.C.diagonal() << 1.0, 0.25 * V * V, 1.0 - 0.5 * (V - 3.0);
  return s;
}

TEST(StabilityEvents, HopfCrossingAndDivergenceAtTheirExactSpeeds) {
  // Steps of 0.7 so that no speed falls on an event.
  const auto c = classify(hopf_and_divergence, range(0.35, 0.7, 10), problem_of(hopf_and_divergence));
  const auto& st = c.stability;
  ASSERT_EQ(st.events.size(), 2u) << dump(st);
  const auto& hopf = st.events[0];
  EXPECT_EQ(hopf.kind, EventKind::crossing);
  EXPECT_TRUE(hopf.oscillatory);
  // TOMS 748 stops once the bracket is within kCrossingTolerance: V to 1e-6, and the root
  // there (b = 0.1 (2 - V), Im = sqrt(1 - b^2/4)) to b's change over it, 1e-7.
  EXPECT_NEAR(hopf.V, 2.0, kCrossingTolerance);
  EXPECT_NEAR(hopf.root.imag(), 1.0, 1e-7);
  EXPECT_LE(std::abs(hopf.root.real()), 1e-7);
  EXPECT_EQ(hopf.branches.front().mode, branch_on(c, 0));
  EXPECT_FALSE(hopf.branches.front().unstable_below);
  EXPECT_TRUE(hopf.branches.front().unstable_above);
  EXPECT_TRUE(hopf.valid);
  const auto& divergence = st.events[1];
  EXPECT_EQ(divergence.kind, EventKind::crossing);
  EXPECT_FALSE(divergence.oscillatory);
  EXPECT_NEAR(divergence.V, 5.0, kCrossingTolerance);
  EXPECT_EQ(divergence.root.imag(), 0.0);
  EXPECT_EQ(divergence.branches.front().mode, branch_on(c, 2));
  EXPECT_TRUE(divergence.branches.front().unstable_above);

  // Unstable to the last speed: x from 2, z from 5; one interval, open at 2, closed at the
  // last speed.
  ASSERT_EQ(st.branch_intervals.size(), 2u);
  ASSERT_EQ(st.intervals.size(), 1u);
  const auto& u = st.intervals.front();
  EXPECT_EQ(u.lo.kind, EndKind::crossing);
  EXPECT_NEAR(u.lo.V, 2.0, kCrossingTolerance);
  EXPECT_EQ(u.lo.mode, branch_on(c, 0));
  EXPECT_EQ(u.hi.kind, EndKind::sweep_end);
  EXPECT_EQ(u.hi.V, c.points.back().V);
  ASSERT_EQ(u.branches.size(), 2u);
  EXPECT_TRUE(u.branches[0].oscillatory);
  EXPECT_NEAR(u.branches[1].lo.V, 5.0, kCrossingTolerance);
  EXPECT_FALSE(u.branches[1].oscillatory);
}

TEST(StabilityEvents, ADescendingSweepFindsTheSameEvents) {
  std::vector<double> down = range(0.35, 0.7, 10);
  std::reverse(down.begin(), down.end());
  const auto st = classify(hopf_and_divergence, down, problem_of(hopf_and_divergence)).stability;
  ASSERT_EQ(st.events.size(), 2u) << dump(st);
  EXPECT_NEAR(st.events[0].V, 2.0, kCrossingTolerance);
  EXPECT_TRUE(st.events[0].branches.front().unstable_above);  // "above" is in speed
  EXPECT_NEAR(st.events[1].V, 5.0, kCrossingTolerance);
  ASSERT_EQ(st.intervals.size(), 1u);
  EXPECT_EQ(st.intervals[0].hi.kind, EndKind::sweep_end);
  EXPECT_EQ(st.intervals[0].hi.V, down.front());
}

// Third equation (V - 4) l^2 + l + 1 = 0, the others damped oscillators: the leading matrix is
// singular at V = 4. Below, one root -1/(V - 4) + ... is large and positive (the product of the
// roots, 1/(V - 4), is negative); it passes through infinity at V = 4 and comes back large and
// negative, rising to meet the other real root (-1 at V = 4) at V = 4.25, where the
// discriminant 1 - 4 (V - 4) is 0 and the double root is -1 / (2 (V - 4)) = -2.
SecondOrderSystem singular_mass(double V) {
  SecondOrderSystem s;
  s.A.diagonal() << 1.0, 1.0, V - 4.0;
  s.B.diagonal() << 0.5, 0.3, 1.0;
  s.C.diagonal() << 1.0, 4.0, 1.0;
  return s;
}

void expect_through_infinity_at_4(const Classified& c, double tolerance) {
  const auto& st = c.stability;
  SCOPED_TRACE(dump(st));
  EXPECT_TRUE(of_kind(st, EventKind::crossing).empty()) << "a pole is not a crossing";
  const auto poles = of_kind(st, EventKind::through_infinity);
  ASSERT_EQ(poles.size(), 1u);
  const auto& pole = *poles.front();
  EXPECT_NEAR(pole.V, 4.0, tolerance);
  ASSERT_EQ(pole.branches.size(), 1u);  // a simple zero of det A: one real root
  const auto& b = pole.branches.front();
  EXPECT_EQ(b.mode, branch_on(c, 2));
  // Just below, the root is about -1/(V - 4) > 0, just above about -1/(V - 4) < 0.
  EXPECT_GT(b.below.real(), 100.0);
  EXPECT_LT(b.above.real(), -100.0);
  EXPECT_TRUE(b.unstable_below);
  EXPECT_FALSE(b.unstable_above);
  EXPECT_EQ(pole.root, Complex(0.0, 0.0));
  // What the branch does after it: it merges at V = 4.25 with the root from -1 (the step
  // holds the pole, so the merge is reported), at the double root -2.
  const auto merges = of_kind(st, EventKind::merge);
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_NEAR(merges.front()->V, 4.25, kCrossingTolerance);
  // The double root: -1/(2 a) moves by 2/a^2 * da = 32 * 1e-6 over the bracket; the two
  // real roots there differ by ~sqrt of the discriminant's change, sqrt(4e-6) / a = 8e-3.
  EXPECT_NEAR(merges.front()->root.real(), -2.0, 5e-3);
  EXPECT_EQ(merges.front()->branches.size(), 2u);
  const bool pole_branch_merges =
      merges.front()->branches[0].mode == b.mode || merges.front()->branches[1].mode == b.mode;
  EXPECT_TRUE(pole_branch_merges);
  // Unstable from the first speed to the pole.
  ASSERT_EQ(st.intervals.size(), 1u);
  EXPECT_EQ(st.intervals[0].lo.kind, EndKind::sweep_end);
  EXPECT_EQ(st.intervals[0].lo.V, c.points.front().V);
  EXPECT_EQ(st.intervals[0].hi.kind, EndKind::through_infinity);
  EXPECT_NEAR(st.intervals[0].hi.V, 4.0, tolerance);
  ASSERT_EQ(st.intervals[0].branches.size(), 1u);
  EXPECT_FALSE(st.intervals[0].branches[0].oscillatory);
}

TEST(StabilityEvents, ARootThroughInfinityAtASingularLeadingMatrix) {
  // With det A given, the speed is its zero, refined to 1e-9 m/s.
  TrackingProblem p = problem_of(singular_mass);
  p.singularities.push_back({"the mass matrix is singular", [](double V) { return V - 4.0; }});
  const auto c = classify(singular_mass, range(2.3, 0.4, 9), p);
  expect_through_infinity_at_4(c, 1e-9);
  EXPECT_EQ(of_kind(c.stability, EventKind::through_infinity).front()->reason,
            "the mass matrix is singular");
}

TEST(StabilityEvents, ARootThroughInfinityFoundFromTheRootsAlone) {
  // Without it (as for a first-order model), the sign change of Re is refined as a crossing
  // would be, the refined point fails the zero test and |lambda| grows towards it from both
  // sides: the speed to kCrossingTolerance.
  const auto c = classify(singular_mass, range(2.3, 0.4, 9), problem_of(singular_mass));
  expect_through_infinity_at_4(c, kCrossingTolerance);
}

// Third equation l^2 - 2 l + (0.5 + 0.25 V) = 0: two real roots 1 +- sqrt(0.5 - 0.25 V), both
// positive, merge at V = 2 into 1 +- i sqrt(0.25 V - 0.5): unstable throughout, the
// instability changes from divergence to oscillation there.
SecondOrderSystem unstable_merge(double V) {
  SecondOrderSystem s;
  s.B.diagonal() << 0.5, 0.3, -2.0;
  s.C.diagonal() << 1.0, 4.0, 0.5 + 0.25 * V;
  return s;
}

TEST(StabilityEvents, AMergeWithReAboveZeroIsReportedAsSuch) {
  const auto c = classify(unstable_merge, range(0.3, 0.5, 10), problem_of(unstable_merge));
  const auto& st = c.stability;
  ASSERT_EQ(st.events.size(), 1u);
  const auto& m = st.events.front();
  EXPECT_EQ(m.kind, EventKind::merge);
  EXPECT_NEAR(m.V, 2.0, kCrossingTolerance);
  // At the end of a 1e-6 bracket the two real roots are 1 +- sqrt(0.25 * 1e-6) = 1 +- 5e-4.
  EXPECT_NEAR(m.root.real(), 1.0, 5e-4);
  ASSERT_EQ(m.branches.size(), 2u);
  EXPECT_EQ(m.branches[0].mode, branch_on(c, 2));  // the larger takes Im > 0
  EXPECT_GT(m.branches[0].above.imag(), 0.0);
  EXPECT_LT(m.branches[1].above.imag(), 0.0);
  // Unstable from the first speed to the last: the larger branch throughout, its partner
  // (counted on its own while real) until the merge.
  ASSERT_EQ(st.intervals.size(), 1u);
  EXPECT_EQ(st.intervals[0].lo.kind, EndKind::sweep_end);
  EXPECT_EQ(st.intervals[0].hi.kind, EndKind::sweep_end);
  EXPECT_EQ(st.intervals[0].lo.V, 0.3);
  EXPECT_EQ(st.intervals[0].hi.V, c.points.back().V);
  ASSERT_EQ(st.branch_intervals.size(), 2u);
  const auto& partner = st.branch_intervals[0].mode == m.branches[1].mode ? st.branch_intervals[0]
                                                                         : st.branch_intervals[1];
  EXPECT_EQ(partner.hi.kind, EndKind::merge);
  EXPECT_NEAR(partner.hi.V, 2.0, kCrossingTolerance);
}

TEST(StabilityEvents, ASplitWithReAboveZeroIsReportedAsSuch) {
  // The same pencil with the speed reversed, c = 1.5 - 0.25 V: a complex pair 1 +- i ...
  // splits at V = 2 into two positive real roots.
  const Family split = [](double V) { return unstable_merge(4.0 - V); };
  const auto st = classify(split, range(0.3, 0.5, 10), problem_of(split)).stability;
  ASSERT_EQ(st.events.size(), 1u);
  EXPECT_EQ(st.events.front().kind, EventKind::split);
  EXPECT_NEAR(st.events.front().V, 2.0, kCrossingTolerance);
  ASSERT_EQ(st.intervals.size(), 1u);
}

TEST(StabilityEvents, AJumpOfReIsNeverACrossing) {
  // Damping -0.2 below V = 3 and +0.2 above: Re jumps from +0.1 to -0.1 without passing
  // through 0. The sign change is refined to V = 3, where |Re| = 0.1 fails the zero test and
  // |lambda| = 1 does not grow: an unresolved event, never a crossing of another root.
  const Family jump = [](double V) {
    SecondOrderSystem s;
    s.B.diagonal() << (V < 3.0 ? -0.2 : 0.2), 0.5, 0.3;
    s.C.diagonal() << 1.0, 4.0, 9.0;
    return s;
  };
  const auto st = classify(jump, range(0.3, 0.7, 9), problem_of(jump)).stability;
  EXPECT_TRUE(of_kind(st, EventKind::crossing).empty());
  const auto unresolved = of_kind(st, EventKind::unresolved);
  ASSERT_EQ(unresolved.size(), 1u);
  EXPECT_NEAR(unresolved.front()->V, 3.0, kCrossingTolerance);
  EXPECT_NE(unresolved.front()->reason.find("without passing through 0"), std::string::npos);
  ASSERT_EQ(st.intervals.size(), 1u);
  EXPECT_EQ(st.intervals[0].lo.kind, EndKind::sweep_end);
  EXPECT_EQ(st.intervals[0].hi.kind, EndKind::unresolved);
}

TEST(StabilityEvents, EventsInsideAnInvalidRegionAreMarked) {
  // The model does not hold below V = 2.5 (as with the cable on the ground); the problem
  // gives its diagnostics at any speed, so the region's end is refined to 1e-6 m/s. The
  // Hopf crossing at 2 is inside, the divergence at 5 outside. A table-extrapolated
  // diagnostic does not make a region.
  const auto speeds = range(0.35, 0.7, 10);
  const auto diagnostics_at = [](double V) {
    Diagnostics d;
    if (V < 2.5) d.push_back({"cable-on-ground", "", V, "on the ground"});
    if (V > 6.0) d.push_back({"table-extrapolated", "", V, "beyond the table"});
    return d;
  };
  Diagnostics sweep;
  for (const double V : speeds)
    for (const auto& d : diagnostics_at(V)) sweep.push_back(d);
  TrackingProblem p = problem_of(hopf_and_divergence);
  p.diagnostics = diagnostics_at;
  const auto st = classify(hopf_and_divergence, speeds, p, sweep).stability;
  ASSERT_EQ(st.invalid_regions.size(), 1u);
  const auto& r = st.invalid_regions.front();
  EXPECT_EQ(r.code, "cable-on-ground");
  EXPECT_TRUE(r.from_lowest);
  EXPECT_FALSE(r.to_highest);
  EXPECT_TRUE(r.refined);
  EXPECT_EQ(r.lo, 0.35);
  EXPECT_NEAR(r.hi, 2.5, kCrossingTolerance);
  EXPECT_NE(r.reason.find("report limitation 1"), std::string::npos) << r.reason;
  ASSERT_EQ(st.events.size(), 2u) << dump(st);
  EXPECT_FALSE(st.events[0].valid);
  EXPECT_EQ(st.events[0].invalid_reason, r.reason);
  EXPECT_TRUE(st.events[1].valid);
  ASSERT_EQ(st.intervals.size(), 1u);
  EXPECT_FALSE(st.intervals[0].lo.valid);
  EXPECT_TRUE(st.intervals[0].hi.valid);

  // Without the diagnostics at any speed the region ends at the last sweep speed with the
  // code (2.45), not refined.
  TrackingProblem q = problem_of(hopf_and_divergence);
  const auto unrefined = classify(hopf_and_divergence, speeds, q, sweep).stability;
  ASSERT_EQ(unrefined.invalid_regions.size(), 1u);
  EXPECT_FALSE(unrefined.invalid_regions[0].refined);
  EXPECT_EQ(unrefined.invalid_regions[0].hi, speeds[3]);
  EXPECT_FALSE(unrefined.events[0].valid);  // 2 is below 2.45
  // Diagnostics of the other axis do not count.
  Diagnostics lateral = sweep;
  for (auto& d : lateral) d.axis = "lateral";
  EXPECT_TRUE(invalid_regions(classify(hopf_and_divergence, speeds, q).points, q, lateral).empty());
}

// The report's case and the LRC balloon with 300 m of cable, both axes, 1 .. 51 m/s.
struct Balloon {
  SweepResult sweep;
  std::vector<std::vector<ModeSet>> modes;
  std::vector<ModeTracking> tracking;
  std::vector<AxisStability> stability;
};

Balloon balloon(const models::BalloonParameters& p) {
  const auto aero = models::AeroModel::lrc_reference();
  Balloon b;
  b.sweep = run_sweep(p, aero, range(1.0, 1.0, 51), {Axis::longitudinal, Axis::lateral}, {});
  for (const auto& ax : b.sweep.axes) {
    const auto problem = balloon_tracking_problem(ax.axis, p, aero, {});
    b.modes.push_back(sweep_modes(ax, b.sweep.equilibria, balloon_mode_weights(ax.axis, p)));
    b.tracking.push_back(track_modes(b.modes.back(), problem));
    b.stability.push_back(classify_stability(b.modes.back(), b.tracking.back(), problem,
                                             b.sweep.diagnostics));
  }
  return b;
}

TEST(StabilityEvents, TheReportsCaseHasExactlyOneCriticalSpeed) {
  const Balloon b = balloon(models::BalloonParameters{});
  const auto& lon = b.stability[0];
  EXPECT_TRUE(lon.invalid_regions.empty());
  ASSERT_EQ(lon.events.size(), 1u);
  const auto& c = lon.events.front();
  EXPECT_EQ(c.kind, EventKind::crossing);
  EXPECT_EQ(c.branches.front().mode, "long-1");
  EXPECT_EQ(c.branches.front().name, "swing");
  EXPECT_TRUE(c.oscillatory);
  EXPECT_TRUE(c.branches.front().unstable_above);
  EXPECT_TRUE(c.valid);
  // The report's 22.362 m/s and 1.1406 rad/s, to their printed digits.
  EXPECT_NEAR(c.V, 22.362, 5e-4);
  EXPECT_NEAR(c.root.imag(), 1.1406, 5e-5);
  // An independent estimate to 1e-4 m/s: a sweep at 0.01 m/s around the crossing, the zero
  // of Re by linear interpolation (its error ~ h^2 Re''/8 ~ 1e-8 m/s).
  const auto fine = run_sweep(models::BalloonParameters{}, models::AeroModel::lrc_reference(),
                              range(22.30, 0.01, 13), {Axis::longitudinal}, {});
  double V_fine = NAN;
  for (std::size_t s = 0; s + 1 < fine.axes[0].points.size(); ++s) {
    auto max_re = [&](std::size_t k) {
      double m = -INFINITY;
      for (const Complex r : fine.axes[0].points[k].eigen.roots) m = std::max(m, r.real());
      return m;
    };
    const double lo = max_re(s), hi = max_re(s + 1);
    if (lo < 0 && hi >= 0) V_fine = fine.axes[0].points[s].V + 0.01 * lo / (lo - hi);
  }
  EXPECT_NEAR(c.V, V_fine, 1e-4);
  // At the refined speed the branch is neutral: over the 1e-6 m/s bracket Re moves by
  // dRe/dV * 1e-6 ~ 2e-8 1/s.
  EXPECT_LT(std::abs(c.root.real()), 1e-7);
  // Unstable from the crossing to the last speed; the lateral axis has no event.
  ASSERT_EQ(lon.intervals.size(), 1u);
  EXPECT_EQ(lon.intervals[0].lo.event, 0);
  EXPECT_EQ(lon.intervals[0].hi.kind, EndKind::sweep_end);
  EXPECT_TRUE(b.stability[1].events.empty());
  EXPECT_TRUE(b.stability[1].intervals.empty());
}

TEST(StabilityEvents, CableOnTheGroundGivesAnInvalidRegionAndAPoleNotACrossing) {
  models::BalloonParameters p;
  p.CLC = 300.0;
  const Balloon b = balloon(p);
  const auto& lon = b.stability[0];
  // Limitation 1 below about 29.34 m/s (the sweep flags 1 .. 29 m/s; the end is refined
  // between 29 and 30).
  ASSERT_EQ(lon.invalid_regions.size(), 1u);
  const auto& r = lon.invalid_regions.front();
  EXPECT_EQ(r.code, "cable-on-ground");
  EXPECT_TRUE(r.from_lowest);
  EXPECT_GT(r.hi, 29.0);
  EXPECT_LT(r.hi, 30.0);
  // No crossing near 27 m/s: long-1 (a positive real root from the first speed) and long-2
  // pass through infinity where Delta of eq. (17), the springs' denominator, is 0, and come
  // back as a complex pair -1.86 +- 3.83i at 27 m/s.
  for (const auto* c : of_kind(lon, EventKind::crossing)) {
    EXPECT_GT(std::abs(c->V - 27.0), 0.5) << c->V;
    EXPECT_LE(std::abs(c->root.real()), kZeroBound * std::abs(c->root)) << c->V;
    EXPECT_EQ(c->branches.front().mode, "long-4");
  }
  EXPECT_EQ(of_kind(lon, EventKind::crossing).size(), 3u);  // long-4: 25.69, 28.58, 34.36
  const auto poles = of_kind(lon, EventKind::through_infinity);
  ASSERT_EQ(poles.size(), 1u);
  const auto& pole = *poles.front();
  EXPECT_GT(pole.V, 26.0);
  EXPECT_LT(pole.V, 27.0);
  EXPECT_NE(pole.reason.find("eq. (17)"), std::string::npos) << pole.reason;
  ASSERT_EQ(pole.branches.size(), 2u);
  EXPECT_EQ(pole.branches[0].mode, "long-1");
  EXPECT_EQ(pole.branches[1].mode, "long-2");
  EXPECT_TRUE(pole.branches[0].unstable_below);
  EXPECT_FALSE(pole.branches[0].unstable_above);
  EXPECT_EQ(pole.branches[0].below.imag(), 0.0);  // a real pair below ...
  EXPECT_NE(pole.branches[0].above.imag(), 0.0);  // ... a complex pair above
  EXPECT_FALSE(pole.valid);
  // The 1973 mass matrix itself stays regular: det A = m_x m_z I_y over the sweep.
  for (const auto& pt : b.sweep.axes[0].points) EXPECT_GT(pt.model.leading_determinant, 0.0);
  // Unstable from the first speed, long-1 a real root, to the pole.
  ASSERT_FALSE(lon.intervals.empty());
  const auto& first = lon.intervals.front();
  EXPECT_EQ(first.lo.kind, EndKind::sweep_end);
  EXPECT_EQ(first.lo.V, 1.0);
  EXPECT_FALSE(first.lo.valid);
  const auto& long1 = first.branches.front();
  EXPECT_EQ(long1.mode, "long-1");
  EXPECT_FALSE(long1.oscillatory);
  EXPECT_EQ(long1.hi.kind, EndKind::through_infinity);
  EXPECT_EQ(long1.hi.V, pole.V);
}

}  // namespace
}  // namespace kytoon::linear
