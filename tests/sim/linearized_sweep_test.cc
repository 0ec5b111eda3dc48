// Tests the sweep of the linearized nonlinear model (sim/linearized_sweep.h): in the
// report-consistent configuration (quasi-static tether, report added mass, the consistent
// options of the linear module: Level 1 of sim/crosscheck.h) it reproduces the linear
// module's roots, mode vectors, tracked names and critical speed over a sweep; with the
// dynamic tether its mode sets have the counts and the form the tracker needs; the start of
// the static solve does not change the result; and the dynamic tether's nearly straight
// cable at low wind has its equilibrium.
#include "sim/linearized_sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "linear/mode_tracking.h"
#include "linear/stability_events.h"
#include "sim/crosscheck.h"

namespace kytoon::sim {
namespace {

using linear::Axis;

const models::BalloonParameters kParams;
const models::AeroModel kAero = models::AeroModel::lrc_reference();

std::vector<double> speeds_5_to_50() {
  std::vector<double> v;
  for (int i = 1; i <= 10; ++i) v.push_back(5.0 * i);
  return v;
}

struct Tracked {
  std::vector<linear::ModeSet> modes;
  linear::ModeTracking tracking;
  std::vector<linear::StabilityEvent> crossings;  // the zero crossings of Re, by V
};

Tracked track(const std::vector<linear::ModeSet>& modes, const linear::TrackingProblem& problem) {
  Tracked t{modes, linear::track_modes(modes, problem), {}};
  for (const auto& e : linear::classify_stability(t.modes, t.tracking, problem, {}).events)
    if (e.kind == linear::EventKind::crossing) t.crossings.push_back(e);
  return t;
}

// The tracked name of root k at speed s.
const std::string& branch(const Tracked& t, std::size_t s, int k) {
  return t.tracking.names[static_cast<std::size_t>(t.tracking.branch_of[s][static_cast<std::size_t>(k)])];
}

// Level 1 over a sweep: each of the 6 roots of each axis at each speed within
// kLevel1Tolerance (0.5 % of |lambda|, the cross-check contract; measured at N = 40 at most
// 3.3e-4 longitudinal at 5 m/s and 1.3e-5 lateral, the tether's discretization) of the
// linear module's with the consistent
// options, the same mode (MAC of the weighted balloon vectors above 0.999, as
// Linearization.Level1AgreesWithTheLinearModuleWithinHalfAPercent asks of the matched
// pairs), and tracked under the same name; the critical speed of the linear module's is
// the linearized model's to within what the Level-1 tolerance on the root allows.
TEST(LinearizedSweep, QuasiStaticSweepReproducesTheLinearModule) {
  const auto speeds = speeds_5_to_50();
  const std::vector<Axis> axes{Axis::longitudinal, Axis::lateral};
  const linear::LinearOptions consistent = linear::LinearOptions::consistent();
  LinearizedModel model;  // quasi-static, N = 40, report added mass, stability axes
  const LinearizedSweep lin = run_linearized_sweep(kParams, kAero, speeds, axes, model);
  const linear::SweepResult ref = linear::run_sweep(kParams, kAero, speeds, axes, consistent);
  ASSERT_EQ(lin.points.size(), speeds.size());
  for (std::size_t a = 0; a < axes.size(); ++a) {
    SCOPED_TRACE(linear::axis_name(axes[a]));
    const Eigen::Vector3d w = linear::balloon_mode_weights(axes[a], kParams);
    const Tracked mine = track(lin.modes[a], tracking_problem(lin, axes[a]));
    const Tracked theirs =
        track(linear::sweep_modes(ref.axes[a], ref.equilibria, w),
              linear::balloon_tracking_problem(axes[a], kParams, kAero, consistent));
    EXPECT_TRUE(mine.tracking.diagnostics.empty());
    for (std::size_t s = 0; s < speeds.size(); ++s) {
      const linear::ModeSet &m = mine.modes[s], &r = theirs.modes[s];
      ASSERT_EQ(m.size(), 6);
      for (int i = 0; i < 6; ++i) {
        // The linearized root nearest the linear module's root i.
        int best = 0;
        for (int k = 1; k < 6; ++k)
          if (std::abs(m.roots(k) - r.roots(i)) < std::abs(m.roots(best) - r.roots(i))) best = k;
        const std::string where = fmt::format("V = {} root {}", speeds[s], i);
        EXPECT_LE(std::abs(m.roots(best) - r.roots(i)) / std::abs(r.roots(i)),
                  kLevel1Tolerance)
            << where;
        EXPECT_GT(linear::mac(m.vectors.col(best), r.vectors.col(i)), 0.999) << where;
        EXPECT_EQ(branch(mine, s, best), branch(theirs, s, i)) << where;
      }
    }
    ASSERT_EQ(mine.crossings.size(), theirs.crossings.size());
    for (std::size_t c = 0; c < theirs.crossings.size(); ++c) {
      const linear::StabilityEvent &x = mine.crossings[c], &y = theirs.crossings[c];
      const std::string& mode = y.branches.front().mode;
      EXPECT_EQ(x.branches.front().mode, mode);
      EXPECT_EQ(x.branches.front().unstable_above, y.branches.front().unstable_above);
      // A root within kLevel1Tolerance |lambda| moves Re by at most that much, which moves the
      // zero of Re by that over the slope dRe/dV of the branch there (the linear module's,
      // from its roots at the speeds of the sweep on either side of the crossing).
      std::size_t s = 0;
      while (speeds[s + 1] < y.V) ++s;
      auto re_of = [&](std::size_t at) {
        for (int k = 0; k < 6; ++k)
          if (branch(theirs, at, k) == mode) return theirs.modes[at].roots(k).real();
        return std::nan("");
      };
      const double slope = (re_of(s + 1) - re_of(s)) / (speeds[s + 1] - speeds[s]);
      const double bound = kLevel1Tolerance * std::abs(y.root) / std::abs(slope);
      EXPECT_NEAR(x.V, y.V, bound) << mode;
      // Measured: 22.7449 m/s for the consistent linear module (the listing's 22.362 moves
      // with the pitch rate's drag), 22.7479 m/s linearized (N = 40), 1 % of the bound.
      EXPECT_NEAR(x.V, y.V, 0.1 * bound) << mode;
    }
  }
  // The reference balloon's longitudinal instability is there in both.
  const Tracked longitudinal = track(lin.modes[0], tracking_problem(lin, Axis::longitudinal));
  ASSERT_EQ(longitudinal.crossings.size(), 1u);
  EXPECT_EQ(longitudinal.crossings[0].branches.front().mode, "long-1");
  EXPECT_EQ(longitudinal.crossings[0].branches.front().name, "swing");
  EXPECT_TRUE(longitudinal.crossings[0].branches.front().unstable_above);
}

// The dynamic tether: the counts of the header (the balloon's 6 roots with those of the
// kTrackedTetherModes lowest tether modes, all of them where the tether has fewer), unit
// vectors with the axis's tether rows, conjugate pairs complete, the report's order, and
// the roots left out stable.
TEST(LinearizedSweep, DynamicTetherModeSets) {
  LinearizedModel model;
  model.tether = TetherKind::dynamic;
  model.segments = 10;
  model.added_mass = AddedMass::body;
  const LinearizedSweep sweep = run_linearized_sweep(kParams, kAero, {5.0, 20.0, 45.0},
                                                     {Axis::longitudinal, Axis::lateral}, model);
  const int nodes = model.segments - 1;
  for (std::size_t a = 0; a < 2; ++a) {
    const int rows = 3 + nodes * (a == 0 ? 2 : 1);
    const int kept = std::min(6 + 2 * kTrackedTetherModes, 6 + 2 * (a == 0 ? 2 : 1) * nodes);
    for (std::size_t s = 0; s < 3; ++s) {
      const linear::ModeSet& m = sweep.modes[a][s];
      SCOPED_TRACE(fmt::format("axis {} V = {}", a, m.V));
      ASSERT_EQ(m.size(), kept);
      ASSERT_EQ(m.vectors.rows(), rows);
      EXPECT_GT(m.tether_elevation, 0.0);
      EXPECT_LT(m.tether_elevation, M_PI / 2);
      for (int k = 0; k < m.size(); ++k) {
        EXPECT_NEAR(m.vectors.col(k).norm(), 1.0, 1e-12);
        if (m.roots(k).imag() == 0.0) continue;
        int partners = 0;  // Eigen's real Schur form gives exact conjugates
        for (int j = 0; j < m.size(); ++j) partners += m.roots(j) == std::conj(m.roots(k));
        EXPECT_EQ(partners, 1) << m.roots(k);
      }
      for (int k = 0; k + 1 < m.size(); ++k)  // Im ascending, equal Im by Re descending
        EXPECT_TRUE(m.roots(k).imag() < m.roots(k + 1).imag() ||
                    (m.roots(k).imag() == m.roots(k + 1).imag() &&
                     m.roots(k).real() >= m.roots(k + 1).real()));
      EXPECT_LT(sweep.points[s].untracked_max_re[a], 0.0);
    }
  }
  EXPECT_TRUE(sweep.diagnostics.empty() ||
              std::none_of(sweep.diagnostics.begin(), sweep.diagnostics.end(),
                           [](const Diagnostic& d) { return d.code == "untracked-unstable"; }));
}

// The static solve's start (the report's equilibrium, or a neighbouring speed's moved by the
// report's change) only changes the path of Newton: the roots agree to the solve's
// tolerance (accelerations 1e-10 of BUOY/TMASS; the roots move by ~1e-9 of |lambda|).
TEST(LinearizedSweep, StartOfTheStaticSolveDoesNotChangeTheRoots) {
  LinearizedModel model;
  model.tether = TetherKind::dynamic;
  model.segments = 10;
  LinearizedSolver cold(kParams, kAero, model, {Axis::longitudinal});
  LinearizedSolver warm(kParams, kAero, model, {Axis::longitudinal});
  warm.solve(17.0);
  const linear::ModeSet a = cold.solve(20.0).modes[0], b = warm.solve(20.0).modes[0];
  ASSERT_EQ(a.size(), b.size());
  for (int k = 0; k < a.size(); ++k)
    EXPECT_LE(std::abs(a.roots(k) - b.roots(k)), 1e-7 * std::abs(a.roots(k))) << k;
  EXPECT_EQ(warm.linearizations(), 2);
  warm.solve(20.0);  // kept: not linearized again
  EXPECT_EQ(warm.linearizations(), 2);
}

// At low wind the balloon holds the elastic cable nearly straight up, its chord longer than
// its unstretched length: speeds where the quasi-static solve of the dynamic tether's rest
// state used to stall (0.5, 2.5 and 3.25 m/s at N = 40, 1.5 m/s at N = 80). Linearizing
// checks the equilibrium's residual against kEquilibriumResidualBound.
TEST(LinearizedSweep, DynamicTetherEquilibriumAtLowWind) {
  for (const auto& [V, N] : {std::pair{0.5, 40}, std::pair{2.5, 40}, std::pair{3.25, 40},
                             std::pair{1.5, 80}}) {
    SCOPED_TRACE(fmt::format("V = {} N = {}", V, N));
    LinearizedModel model;
    model.tether = TetherKind::dynamic;
    model.segments = N;
    TetheredSystem system(kParams, kAero, system_config(model, V));
    const Linearization lin = linearize(system);
    EXPECT_LE(lin.residual, kEquilibriumResidualBound);
    const models::Equilibrium e = equilibrium_record(system);
    // Nearly straight: the chord within 1e-3 of the cable's length (where the quasi-static
    // solve's continuation starts), the attachment within 10 % of it downwind.
    EXPECT_GT(std::hypot(e.tether.x1, e.tether.z1), (1.0 - 1e-3) * kParams.CLC);
    EXPECT_LT(e.tether.x1, 0.1 * kParams.CLC);
  }
}

}  // namespace
}  // namespace kytoon::sim
