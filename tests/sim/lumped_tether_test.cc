// exploratory
#include <gtest/gtest.h>
#include <cmath>
#include <fmt/format.h>
#include "models/equilibrium.h"
#include "sim/lumped_tether.h"

namespace kytoon::sim {
namespace {

TEST(Explore, Lrc) {
  for (double V : {10.0, 20.0, 30.0}) {
    Diagnostics diags;
    const auto eq = models::solve_equilibrium(models::BalloonParameters{}, models::AeroModel::lrc_reference(), V, diags);
    const auto& c = eq.tether;
    const auto kl = models::longitudinal_springs(eq.cable, c);
    const double kyy = models::lateral_spring(eq.cable, c);
    fmt::print("V={} T1={} g1={} T0={} g0={} x1={} z1={} kxx={} kxz={} kzx={} kzz={} kyy={} onground={}\n", V, c.T1, c.gamma1, c.T0, c.gamma0, c.x1, c.z1, kl.kxx, kl.kxz, kl.kzx, kl.kzz, kyy, c.on_ground);
    for (int N : {5, 10, 20, 40, 80, 160}) {
      LumpedTether t(TetherParameters::from(models::BalloonParameters{}, N));
      const auto s = solve_quasi_static(t, Vec3(c.x1, 0, -c.z1), V);
      const auto& K = s.stiffness;
      fmt::print("  N={} it={} res={:.2e} dT1={:.3e} dg1={:.3e} dT0={:.3e} dg0={:.3e} kxx={:.3e} kxz={:.3e} kzx={:.3e} kzz={:.3e} kyy={:.3e}\n", N, s.iterations, s.residual,
        s.T1/c.T1-1, s.gamma1/c.gamma1-1, s.T0/c.T0-1, s.gamma0/c.gamma0-1,
        K(0,0)/kl.kxx-1, -K(0,2)/kl.kxz-1, -K(2,0)/kl.kzx-1, K(2,2)/kl.kzz-1, K(1,1)/kyy-1);
    }
  }
}
}  // namespace
}  // namespace kytoon::sim
