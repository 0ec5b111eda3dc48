// Tests the physical mode names (linear/mode_names.h): that each name says what the mode's
// shape is, and that the names stay on the same physical modes when the cable length, the
// structural c.m. height and the sweep's range change, where the tracked aliases (long-1,
// lat-2, ...) move from one mode to another.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "linear/mode_names.h"

namespace kytoon::linear {
namespace {

const models::AeroModel kAero = models::AeroModel::lrc_reference();

std::vector<double> range(double v0, double dv, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = v0 + i * dv;
  return v;
}

// One axis of a sweep, tracked and named.
struct Named {
  std::vector<ModeSet> modes;
  ModeTracking tracking;
  std::vector<std::vector<std::string>> names;
};

Named named(const models::BalloonParameters& p, Axis axis, const std::vector<double>& speeds) {
  const SweepResult r = run_sweep(p, kAero, speeds, {axis}, {});
  Named n;
  n.modes = sweep_modes(r.axes.front(), r.equilibria, balloon_mode_weights(axis, p));
  n.tracking = track_modes(n.modes, balloon_tracking_problem(axis, p, kAero, {}));
  n.names = physical_names(axis, n.modes);
  return n;
}

// The name without its "-aperiodic" and "-2" parts.
std::string base_of(const std::string& name) {
  std::string b = name.substr(0, name.find('-'));
  return b;
}

// Every name says the shape: its component carries the largest share (or the tether more
// than half), "-aperiodic" exactly for real roots, a conjugate pair shares its name, and two
// modes of one speed never do.
void expect_names_describe_shapes(Axis axis, const Named& n, const std::string& what) {
  const auto& parts = shape_components(axis);
  for (std::size_t s = 0; s < n.modes.size(); ++s) {
    const ModeSet& m = n.modes[s];
    std::set<std::string> seen;
    for (int k = 0; k < m.size(); ++k) {
      const std::string& name = n.names[s][static_cast<std::size_t>(k)];
      const ModeShares sh = mode_shares(axis, m, k);
      const auto top = std::max_element(sh.balloon.begin(), sh.balloon.end()) - sh.balloon.begin();
      EXPECT_EQ(base_of(name), std::string(parts[static_cast<std::size_t>(top)]))
          << what << " V=" << m.V << " root " << m.roots[k];
      EXPECT_EQ(name.find("-aperiodic") != std::string::npos, m.roots[k].imag() == 0.0)
          << what << " V=" << m.V << " " << name;
      if (m.roots[k].imag() >= 0.0) {
        EXPECT_TRUE(seen.insert(name).second) << what << " V=" << m.V << " " << name;
      }
      if (m.roots[k].imag() < 0.0) {
        int partner = -1;
        for (int j = 0; j < m.size(); ++j)
          if (std::abs(m.roots[j] - std::conj(m.roots[k])) <= 1e-12 * std::abs(m.roots[k])) partner = j;
        ASSERT_GE(partner, 0);
        EXPECT_EQ(name, n.names[s][static_cast<std::size_t>(partner)]);
      }
    }
  }
}

// The name of the root equal to r at speed index s.
std::string name_of(const Named& n, std::size_t s, Complex r) {
  for (int k = 0; k < n.modes[s].size(); ++k)
    if (n.modes[s].roots[k] == r) return n.names[s][static_cast<std::size_t>(k)];
  return "";
}

TEST(ModeNames, TheReferenceBalloonsModes) {
  const models::BalloonParameters p;
  const Named lon = named(p, Axis::longitudinal, range(1.0, 1.0, 51));
  const Named lat = named(p, Axis::lateral, range(1.0, 1.0, 51));
  expect_names_describe_shapes(Axis::longitudinal, lon, "longitudinal");
  expect_names_describe_shapes(Axis::lateral, lat, "lateral");
  // long-1, the oscillation that loses its damping at 22.362 m/s, is the balloon swinging
  // across its tether at every speed (its swing share is 0.90 .. 1.00); the slow lateral
  // oscillation lat-2 sways from 2 m/s on (at 1 m/s it is mostly yaw); lat-3 rolls.
  for (std::size_t s = 0; s < lon.modes.size(); ++s)
    for (int k = 0; k < 6; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::string& lname = lon.tracking.names[static_cast<std::size_t>(lon.tracking.branch_of[s][kk])];
      if (lname == "long-1") {
        EXPECT_EQ(lon.names[s][kk], "swing") << lon.modes[s].V;
      }
      const std::string& tname = lat.tracking.names[static_cast<std::size_t>(lat.tracking.branch_of[s][kk])];
      if (tname == "lat-2" && lat.modes[s].V >= 2.0) {
        EXPECT_EQ(lat.names[s][kk], "sway") << lat.modes[s].V;
      }
      if (tname == "lat-3") {
        EXPECT_EQ(lat.names[s][kk], "roll") << lat.modes[s].V;
      }
    }
}

// CLC 30 ... 300 m, SHR +-50 % and three speed ranges, both axes: the names describe the
// shapes; every oscillation whose damping changes sign is the swing (longitudinal: in every
// configuration, its alias long-1, long-2 or long-4) or the sway (lateral: the short cables,
// near 4 m/s); and the name of a root does not depend on where the sweep starts or on its
// step.
TEST(ModeNames, StayOnTheSamePhysicalModesAcrossParametersAndSweepRanges) {
  const std::vector<std::vector<double>> ranges = {range(1.0, 1.0, 51), range(5.0, 1.0, 47),
                                                   range(10.0, 0.5, 61)};
  std::map<Axis, std::set<std::string>> critical_aliases;
  std::map<Axis, int> hopf_total;
  for (const double clc : {30.0, 61.0, 100.0, 200.0, 300.0})
    for (const double shr : {0.19, 0.38, 0.57})
      for (const Axis axis : {Axis::longitudinal, Axis::lateral}) {
        models::BalloonParameters p;
        p.CLC = clc;
        p.SHR = shr;
        const std::string expected = axis == Axis::longitudinal ? "swing" : "sway";
        std::vector<Named> runs;
        for (const auto& speeds : ranges) runs.push_back(named(p, axis, speeds));
        const std::string what = std::string(axis_name(axis)) + " CLC=" + std::to_string(clc) +
                                 " SHR=" + std::to_string(shr);
        int hopf = 0;
        for (std::size_t r = 0; r < runs.size(); ++r) {
          const Named& n = runs[r];
          expect_names_describe_shapes(axis, n, what);
          // Every change of sign of Re on a branch that stays oscillatory on both sides (a
          // Hopf crossing between the two speeds).
          for (std::size_t s = 0; s + 1 < n.modes.size(); ++s)
            for (int i = 0; i < 6; ++i) {
              const int b = n.tracking.branch_of[s][static_cast<std::size_t>(i)];
              int j = 0;
              while (n.tracking.branch_of[s + 1][static_cast<std::size_t>(j)] != b) ++j;
              const Complex r0 = n.modes[s].roots[i], r1 = n.modes[s + 1].roots[j];
              if (r0.imag() <= 0.0 || r1.imag() <= 0.0 || (r0.real() < 0.0) == (r1.real() < 0.0))
                continue;
              ++hopf;
              EXPECT_EQ(n.names[s][static_cast<std::size_t>(i)], expected) << what << " V=" << n.modes[s].V;
              EXPECT_EQ(n.names[s + 1][static_cast<std::size_t>(j)], expected)
                  << what << " V=" << n.modes[s + 1].V;
              if (r == 0) critical_aliases[axis].insert(n.tracking.names[static_cast<std::size_t>(b)]);
            }
          // The same root at the same speed has the same name in every range.
          for (std::size_t s = 0; s < n.modes.size(); ++s)
            for (std::size_t q = 0; q < runs[0].modes.size(); ++q)
              if (runs[0].modes[q].V == n.modes[s].V) {
                for (int k = 0; k < 6; ++k)
                  EXPECT_EQ(name_of(runs[0], q, n.modes[s].roots[k]), n.names[s][static_cast<std::size_t>(k)])
                      << what << " V=" << n.modes[s].V;
              }
        }
        if (axis == Axis::longitudinal) {
          EXPECT_GT(hopf, 0) << what << ": every configuration loses the swing's damping";
        }
        hopf_total[axis] += hopf;
      }
  // The positional aliases of that one physical mode differ between the configurations.
  EXPECT_GE(critical_aliases[Axis::longitudinal].size(), 2u);
  EXPECT_GT(hopf_total[Axis::lateral], 0) << "the 30 m cable's sway loses its damping";
}

}  // namespace
}  // namespace kytoon::linear
