// Tests the lumped tether (sim/lumped_tether.h): the quasi-static chain against the catenary
// and Neumark's flying cable (report eqs. 12-17, 23) as N grows, its spring matrix, the cable
// lying partly on the ground, and the dynamic chain's rest state, AD derivatives and energy.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "models/equilibrium.h"
#include "models/errors.h"
#include "sim/lumped_tether.h"

namespace kytoon::sim {
namespace {

// --- Analytic catenary with both ends given ------------------------------------------------
// Heavy inextensible cable of weight w per length and length l from the origin to (X, 0, Z)
// (z down; heights h = -z). With a = H / w and u = (x - x_v) / a the catenary is
// h = a (cosh u - cosh u1), arc length s = a (sinh u - sinh u1), tension T = w a cosh u, where
// a solves sqrt(l^2 - dh^2) = 2 a sinh(X / (2 a)) and u1 = atanh(dh / l) - X / (2 a).
struct Catenary {
  double a, u1, w;
  Vec3 at(double s) const {
    const double u = std::asinh(std::sinh(u1) + s / a);
    return {a * (u - u1), 0.0, -a * (std::cosh(u) - std::cosh(u1))};
  }
  double tension(double s) const { return w * a * std::sqrt(1.0 + std::pow(std::sinh(u1) + s / a, 2)); }
};

Catenary catenary(double X, double Z, double l, double w) {
  const double dh = -Z, target = std::sqrt(l * l - dh * dh);
  double lo = 1e-3, hi = 1e6;  // 2 a sinh(X / 2a) decreases from infinity to X as a grows
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (2.0 * mid * std::sinh(X / (2.0 * mid)) > target ? lo : hi) = mid;
  }
  const double a = std::sqrt(lo * hi);
  return {a, std::atanh(dh / l) - X / (2.0 * a), w};
}

TetherParameters hanging_chain(int N) {
  TetherParameters p;
  p.segments = N;
  p.drag_coefficient = 0.0;  // no aerodynamics
  p.ground.enabled = false;  // the chain hangs below the winch
  return p;
}

TEST(QuasiStaticTether, HangingChainConvergesToTheCatenaryAtSecondOrder) {
  // A chain of equal links with the weight lumped at the joints is the catenary sampled at
  // the joints up to O(1/N^2) (the lumped load is the trapezoidal rule of the distributed
  // one): each doubling of N must divide the errors by 4. Checked within 3.6 .. 4.4 (the
  // O(1/N^4) remainder moves the ratio by ~4 / N^2 * 4 = 0.6 at N = 5, less above; the
  // first ratio, from N = 5, is excluded). At N = 160 the errors must be below 1e-4 of the
  // scale (l for positions, the tension itself), the 1e-4 of the cross-check contract.
  const Vec3 top(40.0, 0.0, -10.0);
  const double l = 61.0, w = 0.343;
  const Catenary cat = catenary(top.x(), top.z(), l, w);
  ASSERT_NEAR((cat.at(l) - top).norm(), 0.0, 1e-9 * l);  // the reference meets the end
  std::array<double, 3> previous{};
  for (int N : {5, 10, 20, 40, 80, 160}) {
    SCOPED_TRACE(fmt::format("N = {}", N));
    const LumpedTether tether(hanging_chain(N));
    const QuasiStaticSolution s = solve_quasi_static(tether, top, 0.0);
    double position_error = 0.0;
    for (int j = 0; j <= N; ++j)
      position_error = std::max(position_error,
                                (s.nodes[static_cast<std::size_t>(j)] - cat.at(j * l / N)).norm());
    const std::array<double, 3> e{position_error / l, std::abs(s.T1 / cat.tension(l) - 1.0),
                                  std::abs(s.T0 / cat.tension(0.0) - 1.0)};
    if (N > 10) {
      for (std::size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(previous[i] / e[i], 4.0, 0.4) << i;
    }
    if (N == 160) {
      for (double v : e) EXPECT_LT(v, 1e-4);
    }
    previous = e;
  }
}

// --- Neumark's flying cable at the LRC reference conditions ---------------------------------
struct NeumarkCase {
  double V;
  models::Equilibrium eq;
  models::CableSprings k;
  double kyy;
};

NeumarkCase neumark_case(double V) {
  Diagnostics diagnostics;
  NeumarkCase c{V, models::solve_equilibrium(models::BalloonParameters{},
                                             models::AeroModel::lrc_reference(), V, diagnostics),
                {}, 0.0};
  c.k = models::longitudinal_springs(c.eq.cable, c.eq.tether);
  c.kyy = models::lateral_spring(c.eq.cable, c.eq.tether);
  return c;
}

Vec3 attachment_of(const models::CableEquilibrium& e) { return {e.x1, 0.0, -e.z1}; }

// -dF/dr_N by central differences of the quasi-static force on the balloon, warm-started at
// the solution `at`. Step 1 mm: the statics are nonlinear on the scale of the slack
// l - |r_N| >= 0.7 m at V >= 10 m/s, so the O(h^2) truncation is ~(h / slack)^2 = 2e-6 of k;
// the force is solved to ~1e-11 of a node load (< 1e-10 N), i.e. < 1e-7 N/m after dividing
// by 2h. Both are far below the discretisation errors (>= 1e-5) the table shows.
Eigen::Matrix3d finite_difference_springs(const LumpedTether& t, const QuasiStaticSolution& at,
                                          double V) {
  constexpr double h = 1e-3;
  const Vec3 r = at.nodes.back();
  Eigen::Matrix3d K;
  for (int j = 0; j < 3; ++j) {
    const Vec3 dr = h * Vec3::Unit(j);
    const Vec3 fp = solve_quasi_static(t, r + dr, V, &at).force_on_balloon;
    const Vec3 fm = solve_quasi_static(t, r - dr, V, &at).force_on_balloon;
    K.col(j) = -(fp - fm) / (2.0 * h);
  }
  return K;
}

TEST(QuasiStaticTether, ReproducesNeumarksCableAndSpringsAsNGrows) {
  // At the report's equilibrium attachment point for V = 10, 20, 30 m/s the chain's T0,
  // gamma0, T1, gamma1 and its springs (finite differences, Neumark's axes: x downwind, z up,
  // so k_xz = -K_xz, k_zx = -K_zx of the earth-axes z-down matrix) converge to Neumark's at
  // second order (the lumping is a trapezoidal rule): ratio of successive errors 4 within
  // 10 % (the O(1/N^4) remainder, from N = 10 on), and below 1e-4 relative at N = 160. The
  // analytic spring matrix (implicit differentiation of the Newton system) must equal the
  // finite differences to 1e-5 of the largest spring (the finite-difference error above).
  // KYTOON_TETHER_TABLE=<file> writes the table (docs/tether-convergence.md).
  const std::vector<int> sizes{5, 10, 20, 40, 80, 160};
  const char* names[] = {"T0", "gamma0", "T1", "gamma1", "k_xx", "k_xz", "k_zx", "k_zz", "k_yy"};
  std::string table;
  for (double V : {10.0, 20.0, 30.0}) {
    SCOPED_TRACE(fmt::format("V = {} m/s", V));
    const NeumarkCase c = neumark_case(V);
    const auto& e = c.eq.tether;
    ASSERT_FALSE(e.on_ground);
    const std::array<double, 9> reference{e.T0, e.gamma0, e.T1, e.gamma1, c.k.kxx,
                                          c.k.kxz, c.k.kzx, c.k.kzz, c.kyy};
    table += fmt::format(
        "\n### V = {} m/s (attachment x1 = {:.4f} m, z1 = {:.4f} m up)\n\nNeumark: T0 = {:.4f} N, "
        "gamma0 = {:.4f} deg, T1 = {:.4f} N, gamma1 = {:.4f} deg, k_xx = {:.4f}, k_xz = {:.4f}, "
        "k_zx = {:.4f}, k_zz = {:.4f}, k_yy = {:.4f} N/m\n\n| N |",
        V, e.x1, e.z1, e.T0, e.gamma0 * 180.0 / M_PI, e.T1, e.gamma1 * 180.0 / M_PI, c.k.kxx,
        c.k.kxz, c.k.kzx, c.k.kzz, c.kyy);
    for (const char* n : names) table += fmt::format(" {} |", n);
    table += " order |\n|---|";
    for (std::size_t i = 0; i <= std::size(names); ++i) table += "---|";
    table += "\n";
    std::array<double, 9> previous{};
    for (int N : sizes) {
      SCOPED_TRACE(fmt::format("N = {}", N));
      const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, N));
      const QuasiStaticSolution s = solve_quasi_static(t, attachment_of(e), V);
      const Eigen::Matrix3d K = finite_difference_springs(t, s, V);
      const double scale = K.cwiseAbs().maxCoeff();
      EXPECT_LT((K - s.stiffness).cwiseAbs().maxCoeff(), 1e-5 * scale);
      const std::array<double, 9> value{s.T0, s.gamma0, s.T1, s.gamma1, K(0, 0),
                                        -K(0, 2), -K(2, 0), K(2, 2), K(1, 1)};
      std::array<double, 9> error{};
      double worst = 0.0, worst_previous = 0.0;
      table += fmt::format("| {} |", N);
      for (std::size_t i = 0; i < error.size(); ++i) {
        error[i] = value[i] / reference[i] - 1.0;
        table += fmt::format(" {:.2e} |", error[i]);
        worst = std::max(worst, std::abs(error[i]));
        worst_previous = std::max(worst_previous, std::abs(previous[i]));
        if (N >= 20) {
          EXPECT_NEAR(previous[i] / error[i], 4.0, 0.4) << names[i];
        }
        if (N == sizes.back()) {
          EXPECT_LT(std::abs(error[i]), 1e-4) << names[i];
        }
      }
      table += N == sizes.front() ? std::string(" |\n")
                                  : fmt::format(" {:.2f} |\n", std::log2(worst_previous / worst));
      previous = error;
    }
  }
  if (const char* path = std::getenv("KYTOON_TETHER_TABLE")) {
    std::ofstream out(path);
    out << "# Quasi-static lumped tether against Neumark's flying cable\n\n"
           "Relative error (lumped / Neumark - 1) of the tether tensions and angles at both ends "
           "and of the tether springs at the LRC reference conditions (61 m cable, w = 0.343 N/m, "
           "d = 0.0141 m, C_Dc = 1.17, rho = 1.225 kg/m^3), the attachment point being the "
           "report's equilibrium (`models::solve_equilibrium`) at each wind speed. The springs "
           "are central finite differences (1 mm) of the force on the balloon with respect to "
           "the attachment position, in Neumark's axes (x downwind, z up; k_yy lateral). "
           "`order` is log2 of the ratio of the largest error to that of the previous N: the "
           "convergence is second order (trapezoidal lumping of weight and drag).\n\n"
           "Produced by (from the source folder, after building):\n\n"
           "    KYTOON_TETHER_TABLE=docs/tether-convergence.md build/tests/sim_lumped_tether_test "
           "--gtest_filter='*ReproducesNeumark*'\n"
        << table;
  }
}

// --- Cable partly on the ground -------------------------------------------------------------
TEST(QuasiStaticTether, SlackCableLiesOnTheGroundAtLowWind) {
  // V = 2 m/s, attachment 50 m downwind at 20 m height: 61 m of cable for a 53.9 m chord, the
  // report's program fails here (limitation 1). The chain must converge with part of it on
  // the ground and:
  //  - the whole cable in equilibrium: weight + drag + contacts = winch pull + balloon's pull, to the
  //    solver's tolerance (1e-11 of a node load per node, times N: 1e-8 N bounds it);
  //  - the contacts carry the grounded nodes' weight: between (n_g - 1) and n_g node weights
  //    (the touch-down node is partly held by the rising cable), plus the downward pull of
  //    the first segment, which rises from the winch at z = 0 to the resting nodes:
  //    T0 * radius / L0;
  //  - no node deeper than the static sinking, with the same allowance for that pull.
  const int N = 40;
  const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, N));
  const Vec3 top(50.0, 0.0, -20.0);
  const QuasiStaticSolution s = solve_quasi_static(t, top, 2.0);
  Vec3 contact = Vec3::Zero();
  int grounded = 0;
  double deepest = -1.0;
  for (int j = 1; j < N; ++j) {
    const Vec3& f = s.contact_forces[static_cast<std::size_t>(j)];
    contact += f;
    if (f.norm() > 0.0) ++grounded;
    deepest = std::max(deepest, s.nodes[static_cast<std::size_t>(j)].z() + t.node_radius());
  }
  ASSERT_GE(grounded, 5) << "the slack must lie on the ground";
  EXPECT_LT(grounded, N - 5) << "the upper cable must fly";
  const Vec3 weight(0.0, 0.0, t.parameters().weight_per_length * t.parameters().length);
  Vec3 drag = Vec3::Zero();  // the wind's normal drag on each segment (as in the model)
  for (int seg = 0; seg < N; ++seg) {
    const Vec3 d = s.nodes[static_cast<std::size_t>(seg + 1)] - s.nodes[static_cast<std::size_t>(seg)];
    drag += d.norm() * tether_detail::normal_drag<double>(d.normalized(), Vec3(2.0, 0.0, 0.0),
                                                          t.drag_factor());
  }
  EXPECT_GT(drag.norm(), 0.1);  // the wind matters at this tolerance
  EXPECT_LT((weight + drag + contact - s.winch_pull - s.force_on_balloon).norm(), 1e-8);
  const double allowance = s.T0 * t.node_radius() / t.segment_length();
  EXPECT_LE(-contact.z(), grounded * t.node_weight() + allowance);
  EXPECT_GE(-contact.z(), (grounded - 1) * t.node_weight());
  EXPECT_LE(deepest, t.parameters().ground.sinking * (1.0 + allowance / t.node_weight()));
  EXPECT_NEAR(std::abs(contact.x()) + std::abs(contact.y()), 0.0, 1e-12);  // no friction at rest
  // The grounded cable runs straight downwind from the winch: the pull on the winch is
  // nearly horizontal (elevation below the first segment's rise, radius / L0).
  EXPECT_LT(s.gamma0, t.node_radius() / t.segment_length());
  EXPECT_GT(s.winch_pull.x(), 0.0);
}

TEST(QuasiStaticTether, GroundedCableWithoutWindMatchesTheTouchDownCatenary) {
  // V = 0: the flying part is a catenary with a horizontal tangent at the touch-down point,
  // the grounded part carries its horizontal tension H to the winch: with a = H / w and D
  // the horizontal span of the flying part, Z = a (cosh(D/a) - 1), l - grounded = a sinh(D/a),
  // X = grounded + D; T0 = H, T1 = H + w Z. The chain rests on node spheres of the cable
  // radius sunk by their static sinking, i.e. its grounded part runs at the height
  // radius - sinking = 6 mm: the reference uses that height for the touch-down (Z reduced by
  // it; H moves by 1.2e-3 relative for these 6 mm, the tension being that sensitive to the
  // lift of a nearly slack cable). What remains is the O(1/N^2) lumping (coefficient ~2 in
  // the flying-cable table: 1.8e-2 at N = 5) down to a floor set by the touch-down: the node
  // nearest to it is partly carried by the ground, which moves the touch-down within one
  // segment and H by amounts that oscillate with N (observed |error| <= 8e-5 for N = 160 and
  // 320). Bound: max(2 / N^2, 1e-4) (observed 4.6e-3, 1.1e-3, 2.3e-4, 4.3e-5 at N = 20 .. 160).
  const double l = 61.0, w = 0.343, X = 50.0;
  for (int N : {20, 40, 80, 160}) {
    SCOPED_TRACE(fmt::format("N = {}", N));
    const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, N));
    const double Z = 20.0 - (t.node_radius() - t.parameters().ground.sinking);
    auto miss = [&](double a) {
      const double c = 1.0 + Z / a;
      return a * std::acosh(c) - X + l - a * std::sqrt(c * c - 1.0);
    };
    double lo = 0.1, hi = 1e3;
    ASSERT_LT(miss(lo) * miss(hi), 0.0);
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (miss(mid) * miss(lo) > 0.0 ? lo : hi) = mid;
    }
    const double H = w * lo;
    const QuasiStaticSolution s = solve_quasi_static(t, Vec3(X, 0.0, -20.0), 0.0);
    const double bound = std::max(2.0 / (N * N), 1e-4);
    EXPECT_NEAR(s.T0 / H, 1.0, bound);
    EXPECT_NEAR(s.T1 / (H + w * Z), 1.0, bound);
  }
}

// The analytic touch-down solution without wind (as in the test above): a = H / w for the
// attachment at horizontal distance X and height Z above the resting nodes, cable length l.
double touch_down_a(double X, double Z, double l) {
  auto miss = [&](double a) {
    const double c = 1.0 + Z / a;
    return a * std::acosh(c) - X + l - a * std::sqrt(c * c - 1.0);
  };
  double lo = 1e-6, hi = 1e6;
  for (int i = 0; i < 300; ++i) {
    const double mid = std::sqrt(lo * hi);
    (miss(mid) < 0.0 ? lo : hi) = mid;
  }
  return lo;
}

TEST(QuasiStaticTether, LongCableWithMostOfItOnTheGround) {
  // 400 m of cable with 40-75 % of it on the ground (l < X + h: a taut solution exists), at
  // V = 0 and 2 m/s. The solve starts from the analytic touch-down solution; the old parabola
  // guess failed (line search) in this regime. Checks, N = 20:
  //  - force balance of the whole cable (weight + drag + contacts + end forces) < 1e-8 N;
  //  - grounded nodes within the penalty sinking of the ground (allowance as above for the
  //    first segment, which rises from the winch at z = 0);
  //  - the grounded part straight along the wind (y = 0, at the resting level) and taut with
  //    a constant tension (to 1e-8 relative: no drag on segments along the wind, no
  //    friction; the node next to the touch-down is lifted by ~1e-6 m, which tilts its
  //    segment by ~1e-7 rad and changes its tension by ~1e-9), equal to the horizontal tension of the lifted part at the touch-down within
  //    one segment's drag c_d V^2 L0 (the horizontal load on the touch-down node); at V = 0 the
  //    horizontal tension is the same in every segment.
  const double l = 400.0;
  for (double V : {0.0, 2.0}) {
    for (const Vec3& top : {Vec3(300, 0, -150), Vec3(360, 0, -60), Vec3(350, 0, -100)}) {
      SCOPED_TRACE(fmt::format("V = {}, top ({}, {})", V, top.x(), top.z()));
      models::BalloonParameters bp;
      bp.CLC = l;
      const int N = 20;
      const LumpedTether t(TetherParameters::from(bp, N));
      const QuasiStaticSolution s = solve_quasi_static(t, top, V);
      EXPECT_LT(s.iterations, 15);
      Vec3 contact = Vec3::Zero(), drag = Vec3::Zero();
      int last_grounded = 0;
      const double level = t.parameters().ground.sinking - t.node_radius();
      const double allowance = s.T0 * t.node_radius() / t.segment_length();
      for (int j = 1; j < N; ++j) {
        const Vec3& f = s.contact_forces[static_cast<std::size_t>(j)];
        const Vec3& r = s.nodes[static_cast<std::size_t>(j)];
        contact += f;
        if (f.norm() > 0.0) {
          EXPECT_EQ(last_grounded, j - 1) << "the grounded nodes are contiguous from the winch";
          last_grounded = j;
          EXPECT_LE(r.z() + t.node_radius(),
                    t.parameters().ground.sinking * (1.0 + allowance / t.node_weight()));
          EXPECT_NEAR(r.y(), 0.0, 1e-9);
        }
      }
      ASSERT_GE(last_grounded, N / 3) << "most of the slack must lie on the ground";
      for (int seg = 0; seg < N; ++seg) {
        const Vec3 d = s.nodes[static_cast<std::size_t>(seg + 1)] - s.nodes[static_cast<std::size_t>(seg)];
        drag += d.norm() * tether_detail::normal_drag<double>(d.normalized(), Vec3(V, 0.0, 0.0),
                                                              t.drag_factor());
      }
      const Vec3 weight(0.0, 0.0, t.parameters().weight_per_length * l);
      EXPECT_LT((weight + drag + contact - s.winch_pull - s.force_on_balloon).norm(), 1e-8);
      // Straight and taut on the ground: segments 1 .. last_grounded - 1 join resting nodes.
      const double H = s.tensions[1];
      EXPECT_GT(H, 0.0);
      for (int seg = 1; seg < last_grounded; ++seg) {
        EXPECT_NEAR(s.tensions[seg] / H, 1.0, 1e-8) << seg;
        EXPECT_NEAR(s.nodes[static_cast<std::size_t>(seg)].z(), level, 1e-2 * t.parameters().ground.sinking);
      }
      const Vec3 lift = s.nodes[static_cast<std::size_t>(last_grounded + 1)] -
                        s.nodes[static_cast<std::size_t>(last_grounded)];
      const double H_lift = s.tensions[last_grounded] * lift.x() / lift.norm();
      EXPECT_NEAR(H_lift, H, t.drag_factor() * V * V * t.segment_length() + 1e-9 * H);
      if (V == 0.0) {  // against the analytic touch-down catenary: within the lumping
        const double a = touch_down_a(top.x(), level - top.z(), l);
        const double w = t.parameters().weight_per_length;
        EXPECT_NEAR(H / (w * a), 1.0, 0.1);
        EXPECT_NEAR(s.T1 / (w * (a + level - top.z())), 1.0, 0.02);
      }
    }
  }
}

TEST(QuasiStaticTether, LongGroundedCableConvergesAsNGrows) {
  // T1 for N = 20, 40, 80, 160 against the analytic touch-down catenary at V = 0 (its
  // attachment 300 m out, 150 m up, and 360 m out, 60 m up). Observed relative errors
  // 6.1e-3, 1.4e-3, 2.1e-4, 7.2e-5 (orders 2.2, 2.7, 1.5: the lumping's second order) for
  // (300, -150); for (360, -60) 6.4e-3, 3.3e-3, 3.7e-3, 5.6e-4 (orders 1.0, -0.2, 2.7): the
  // error oscillates with N where the touch-down falls between nodes (the touch-down node is
  // partly carried by the ground, as in the 61 m test above), about first order on average.
  // The same attachments at V = 2 must converge too. Checked: error below 2 / N, and below
  // 2e-3 at N = 160.
  const double l = 400.0;
  for (const Vec3& top : {Vec3(300, 0, -150), Vec3(360, 0, -60)}) {
    SCOPED_TRACE(fmt::format("top ({}, {})", top.x(), top.z()));
    std::vector<double> errors;
    for (int N : {20, 40, 80, 160}) {
      models::BalloonParameters bp;
      bp.CLC = l;
      const LumpedTether t(TetherParameters::from(bp, N));
      const double level = t.parameters().ground.sinking - t.node_radius();
      const double Z = level - top.z();
      const double T1 = t.parameters().weight_per_length * (touch_down_a(top.x(), Z, l) + Z);
      const QuasiStaticSolution s = solve_quasi_static(t, top, 0.0);
      errors.push_back(std::abs(s.T1 / T1 - 1.0));
      EXPECT_LT(errors.back(), 2.0 / N) << N;
      // The same attachment with wind converges too.
      EXPECT_NO_THROW(solve_quasi_static(t, top, 2.0)) << N;
    }
    EXPECT_LT(errors.back(), 2e-3);
    std::string line;
    for (std::size_t i = 0; i < errors.size(); ++i)
      line += fmt::format(" {:.2e}", errors[i]) +
              (i > 0 ? fmt::format(" (order {:.2f})", std::log2(errors[i - 1] / errors[i])) : "");
    RecordProperty(fmt::format("T1_errors_{}_{}", top.x(), -top.z()), line);
    std::printf("T1 relative errors, top (%g, %g), N = 20 .. 160:%s\n", top.x(), top.z(),
                line.c_str());
  }
}

TEST(QuasiStaticTether, TooMuchSlackForATautCableFailsWithAnExplanation) {
  // 400 m of cable to an attachment 50 m out and 200 m up (or 10 / 100, 50 / 230): the cable
  // is longer than the horizontal distance plus the height, so no taut cable reaches: a cable
  // with a straight grounded part is monotone in x and z. Without wind the horizontal tension
  // is the same in all segments, so it is zero: the flying part hangs vertically and 150 m of
  // cable lie slack in no definite shape on the frictionless ground of the statics (no
  // isolated equilibrium, Newton's matrix singular); at 2 m/s the drag (0.04 N/m, an eighth
  // of the weight) cannot hold that slack in a taut cable either (the drift of the flying part
  // is at most c_d V^2 / w of its length). The failure must say so.
  models::BalloonParameters bp;
  bp.CLC = 400.0;
  const LumpedTether t(TetherParameters::from(bp, 20));
  for (double V : {0.0, 2.0}) {
    for (const Vec3& top : {Vec3(50, 0, -200), Vec3(10, 0, -100), Vec3(50, 0, -230)}) {
      SCOPED_TRACE(fmt::format("V = {}, top ({}, {})", V, top.x(), top.z()));
      try {
        solve_quasi_static(t, top, V);
        ADD_FAILURE() << "expected no equilibrium";
      } catch (const NumericalError& e) {
        EXPECT_NE(std::string(e.what()).find("longer than the horizontal distance plus the height"),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(QuasiStaticTether, FailuresAreTypedAndNameTheAttachment) {
  const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, 10));
  try {
    solve_quasi_static(t, Vec3(70.0, 0.0, -10.0), 10.0);
    FAIL() << "an attachment out of reach must fail";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("attachment (70, 0, -10)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(solve_quasi_static(t, Vec3(NAN, 0.0, -10.0), 10.0), InputError);
  TetherParameters bad;
  bad.segments = 0;
  EXPECT_THROW(LumpedTether{bad}, InputError);
}

// --- The solve against a dense reference of the same equations --------------------------------
// The node equilibrium and segment constraints of the header written out once more, over all
// unknowns at once, with a dynamic automatic-differentiation scalar whose independent variables
// are the unknowns X, the attachment r_N and the node winds: the residual R, the force on the
// balloon F and the winch pull P with their dense derivatives, factorised by the dense LU.
using AdN = Eigen::AutoDiffScalar<Eigen::VectorXd>;

struct DenseReference {
  Eigen::VectorXd R;
  Eigen::MatrixXd R_X, R_r, R_w;  // n x n, n x 3, n x 3 (N + 1)
  Vec3 F, P;
  Eigen::MatrixXd F_X, F_r, F_w, P_X, P_r, P_w;
};

DenseReference dense_reference(const LumpedTether& t, double EA, const Eigen::VectorXd& X,
                               const Vec3& top, const TetherWind& wind) {
  const int N = t.segments(), m = N - 1, n = 3 * m + N, D = n + 3 + 3 * (N + 1);
  const auto constant = [&](double v) { return AdN(v, Eigen::VectorXd::Zero(D)); };
  const auto variable = [&](double v, int k) { return AdN(v, Eigen::VectorXd::Unit(D, k)); };
  VectorX<AdN> x(n);
  for (int i = 0; i < n; ++i) x[i] = variable(X[i], i);
  Vector3<AdN> r_top, zero;
  for (int i = 0; i < 3; ++i) {
    r_top[i] = variable(top[i], n + i);
    zero[i] = constant(0.0);
  }
  const auto node = [&](int j) -> Vector3<AdN> {
    if (j == 0) return zero;
    if (j == N) return r_top;
    return x.segment<3>(3 * (j - 1));
  };
  // Node j's wind: the field at the node, continued to first order by its gradient, plus an
  // independent increment (value 0) for the sensitivities.
  std::vector<Vector3<AdN>> w(static_cast<std::size_t>(N + 1));
  for (int j = 0; j <= N; ++j) {
    const Vector3<AdN> r = node(j);
    const Vec3 r0(r[0].value(), r[1].value(), r[2].value());
    const NodeWind nw = wind(j, r0);
    for (int i = 0; i < 3; ++i) {
      AdN wi = constant(nw.velocity[i]) + variable(0.0, n + 3 + 3 * j + i);
      for (int k = 0; k < 3; ++k) wi += nw.gradient(i, k) * (r[k] - r0[k]);
      w[static_cast<std::size_t>(j)][i] = wi;
    }
  }
  const double L0 = t.segment_length(), hw = 0.5 * t.node_weight(), cd = t.drag_factor();
  VectorX<AdN> R(n);
  for (int i = 0; i < n; ++i) R[i] = constant(0.0);
  Vector3<AdN> F, P;
  for (int seg = 0; seg < N; ++seg) {
    const Vector3<AdN> d = node(seg + 1) - node(seg);
    const AdN lambda = sqrt(d.squaredNorm());
    const Vector3<AdN> e = d / lambda;
    const AdN& q = x[3 * m + seg];
    Vector3<AdN> on_a = q * d + (0.5 * lambda) * tether_detail::normal_drag<AdN>(
                                                     e, w[static_cast<std::size_t>(seg)], cd);
    Vector3<AdN> on_b = -q * d + (0.5 * lambda) * tether_detail::normal_drag<AdN>(
                                                      e, w[static_cast<std::size_t>(seg + 1)], cd);
    on_a.z() += hw;
    on_b.z() += hw;
    if (seg >= 1) R.segment<3>(3 * (seg - 1)) += on_a;
    if (seg + 1 <= m) R.segment<3>(3 * seg) += on_b;
    R[3 * m + seg] = std::isinf(EA) ? AdN(lambda - L0) : AdN(lambda - L0 - L0 * q * lambda / EA);
    if (seg == 0) P = on_a;
    if (seg == N - 1) F = on_b;
  }
  for (int j = 1; j <= m; ++j)
    R.segment<3>(3 * (j - 1)) += tether_detail::node_ground_force<AdN>(t, node(j), zero);

  const auto derivatives = [&](const AdN& a) -> Eigen::VectorXd {
    return a.derivatives().size() == D ? a.derivatives() : Eigen::VectorXd::Zero(D);
  };
  DenseReference out;
  out.R.resize(n);
  Eigen::MatrixXd dR(n, D), dF(3, D), dP(3, D);
  for (int i = 0; i < n; ++i) {
    out.R[i] = R[i].value();
    dR.row(i) = derivatives(R[i]).transpose();
  }
  for (int i = 0; i < 3; ++i) {
    out.F[i] = F[i].value();
    out.P[i] = P[i].value();
    dF.row(i) = derivatives(F[i]).transpose();
    dP.row(i) = derivatives(P[i]).transpose();
  }
  const int nw = D - n - 3;
  out.R_X = dR.leftCols(n), out.R_r = dR.middleCols(n, 3), out.R_w = dR.rightCols(nw);
  out.F_X = dF.leftCols(n), out.F_r = dF.middleCols(n, 3), out.F_w = dF.rightCols(nw);
  out.P_X = dP.leftCols(n), out.P_r = dP.middleCols(n, 3), out.P_w = dP.rightCols(nw);
  return out;
}

// Checks a solve against the dense reference:
//  - the reference's residual at the solution meets the convergence test (every node force
//    below tolerance * (node weight + node drag at V), every constraint below tolerance * L0);
//  - Newton with the dense LU from there converges to X_ref, and the solution is within the
//    first-order bound that test sets: |X - X_ref|_i <= sum_k |J^-1|_ik s_k tolerance (s_k the
//    scales of the test), and F within |dF/dX J^-1| s tolerance, plus rounding (1e-14 of the
//    value: the dense solve's own floor, a few eps amplified by the tensions over the loads);
//  - the spring matrix K, the winch pull's d/dr_N and the sensitivities to the node winds are
//    the dense implicit differentiation of the same residual. The solver takes them at its
//    last Newton point, which its final correction moved by less than the bound above: they
//    must agree to kappa * eps + tolerance relative (kappa the Newton matrix's condition
//    number, the rounding of two different factorisations), times 100 for the constants;
//  - a warm start from the solution at an attachment 0.2 m away reaches the same solution to
//    the first-order bound of the two solutions' own residuals (their rounding floor), not
//    of the tolerance: the final correction makes the result independent of the start.
void expect_dense_reference(const LumpedTether& t, const Vec3& top, const TetherWind& wind,
                            double EA) {
  QuasiStaticOptions o;
  o.axial_stiffness = EA;
  o.wind_sensitivity = true;
  const QuasiStaticSolution s = solve_quasi_static(t, top, wind, nullptr, o);
  const int N = t.segments(), m = N - 1, n = 3 * m + N;
  ASSERT_EQ(s.unknowns.size(), n);
  const double force_scale =
      t.node_weight() + t.drag_factor() * wind.speed * wind.speed * t.segment_length();
  Eigen::VectorXd scale(n);
  scale.head(3 * m).setConstant(force_scale);
  scale.tail(N).setConstant(t.segment_length());
  const auto scaled_norm = [&](const Eigen::VectorXd& R) {
    return R.cwiseQuotient(scale).lpNorm<Eigen::Infinity>();
  };

  const DenseReference at = dense_reference(t, EA, s.unknowns, top, wind);
  EXPECT_LE(scaled_norm(at.R), o.tolerance);
  const Eigen::MatrixXd J_inverse = at.R_X.inverse();
  Eigen::VectorXd X_ref = s.unknowns;
  for (int it = 0; it < 3; ++it) {
    const DenseReference r = dense_reference(t, EA, X_ref, top, wind);
    X_ref -= r.R_X.partialPivLu().solve(r.R);
  }
  const DenseReference ref = dense_reference(t, EA, X_ref, top, wind);
  EXPECT_LT(scaled_norm(ref.R), 1e-13);  // the dense Newton's floor
  const Eigen::VectorXd bound = J_inverse.cwiseAbs() * scale * o.tolerance;
  for (int i = 0; i < n; ++i)
    EXPECT_LE(std::abs(s.unknowns[i] - X_ref[i]), bound[i] + 1e-14 * std::abs(X_ref[i]))
        << "unknown " << i;
  const Eigen::Vector3d F_bound = (at.F_X * J_inverse).cwiseAbs() * scale * o.tolerance;
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(std::abs(s.force_on_balloon[i] - ref.F[i]),
              F_bound[i] + 1e-14 * ref.F.norm())
        << "force component " << i;
  EXPECT_LE((s.winch_pull - ref.P).norm(),
            ((at.P_X * J_inverse).cwiseAbs() * scale * o.tolerance).norm() + 1e-14 * ref.P.norm());

  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(at.R_X);
  const double kappa = svd.singularValues()(0) / svd.singularValues()(n - 1);
  const double eps = std::numeric_limits<double>::epsilon();
  const double relative = 100.0 * (kappa * eps + o.tolerance);
  const auto expect_close = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                const char* what) {
    ASSERT_EQ(a.rows(), b.rows()) << what;
    ASSERT_EQ(a.cols(), b.cols()) << what;
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), relative * b.cwiseAbs().maxCoeff())
        << what << " (condition number " << kappa << ")\n"
        << a << "\nagainst\n"
        << b;
  };
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(at.R_X);
  const Eigen::MatrixXd dX_r = lu.solve(-at.R_r), dX_w = lu.solve(-at.R_w);
  expect_close(s.stiffness, -(at.F_r + at.F_X * dX_r), "spring matrix");
  expect_close(s.pull_stiffness, at.P_r + at.P_X * dX_r, "winch pull's d/dr_N");
  expect_close(s.wind_force, at.F_w + at.F_X * dX_w, "dF/dw");
  expect_close(s.wind_pull, at.P_w + at.P_X * dX_w, "d winch pull/dw");
  expect_close(s.unknowns_rate, dX_r, "unknowns' rate");

  const Vec3 elsewhere = top + Vec3(0.12, 0.0, 0.16);
  const QuasiStaticSolution near = solve_quasi_static(t, elsewhere, wind, nullptr, o);
  const QuasiStaticSolution warm = solve_quasi_static(t, top, wind, &near, o);
  const Eigen::VectorXd floor_bound = J_inverse.cwiseAbs() * scale * (s.residual + warm.residual);
  for (int i = 0; i < n; ++i)
    EXPECT_LE(std::abs(warm.unknowns[i] - s.unknowns[i]),
              floor_bound[i] + 1e-14 * std::abs(s.unknowns[i]))
        << "warm-started unknown " << i;
}

TEST(QuasiStaticTether, SolveMatchesADenseReferenceOfTheSameEquations) {
  // High wind (the report's equilibrium at 30 m/s, the cable in the air) and low wind with
  // the slack on the ground (2 m/s, 50 m out and 20 m up), inextensible and extensible
  // (EA = 1.5e5 N); and a sheared wind with a side component, whose gradient enters the
  // Newton matrix and the spring matrix (15 m/s at the winch plus 1 %/m of height downwind,
  // 2 m/s across).
  const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, 16));
  const Vec3 high = attachment_of(neumark_case(30.0).eq.tether);
  const Vec3 mid = attachment_of(neumark_case(15.0).eq.tether);
  TetherWind shear;
  shear.speed = 15.0;
  shear.at = [](int, const Vec3& r) {
    NodeWind w;
    w.velocity = Vec3(15.0 * (1.0 - 0.01 * r.z()), 2.0, 0.0);
    w.gradient(0, 2) = -0.15;
    return w;
  };
  for (double EA : {std::numeric_limits<double>::infinity(), 1.5e5}) {
    SCOPED_TRACE(fmt::format("EA = {} N", EA));
    {
      SCOPED_TRACE("30 m/s");
      expect_dense_reference(t, high, TetherWind::uniform(30.0), EA);
    }
    {
      SCOPED_TRACE("2 m/s, on the ground");
      const Vec3 low(50.0, 0.0, -20.0);
      const QuasiStaticSolution s = solve_quasi_static(t, low, 2.0);
      int grounded = 0;
      for (const Vec3& f : s.contact_forces) grounded += f.norm() > 0.0 ? 1 : 0;
      ASSERT_GE(grounded, 3) << "the contact must take part";
      expect_dense_reference(t, low, TetherWind::uniform(2.0), EA);
    }
    {
      SCOPED_TRACE("sheared wind with a side component");
      expect_dense_reference(t, mid, shear, EA);
    }
  }
}

// --- Dynamic tether --------------------------------------------------------------------------
TEST(DynamicTether, StartsAtRestInEquilibrium) {
  // From equilibrium_dynamic_state the accelerations vanish to the quasi-static solver's
  // residual: 1e-11 of a node load over a node mass, i.e. ~1e-11 (g + drag/m) < 1e-8 m/s^2
  // (2e-7 m/s^2 allows for the drag at 30 m/s being up to 10 node weights and the rounding of
  // the stretched lengths, EA * 1e-16 / m). The force on the balloon equals the solve's, and
  // each segment is stretched by T / EA. Cases: flying (V = 20) and grounded (V = 2).
  struct Case {
    double V;
    Vec3 top;
  };
  const NeumarkCase c20 = neumark_case(20.0);
  // Also 400 m of cable with 45 % of it on the ground (the touch-down guess) at V = 0 and 2.
  struct LongCase {
    double V;
    Vec3 top;
    double length;
  };
  for (const LongCase& k : {LongCase{20.0, attachment_of(c20.eq.tether), 61.0},
                            LongCase{2.0, Vec3(50, 0, -20), 61.0},
                            LongCase{2.0, Vec3(300, 0, -150), 400.0},
                            LongCase{0.0, Vec3(300, 0, -150), 400.0}}) {
    SCOPED_TRACE(fmt::format("V = {}, length {}", k.V, k.length));
    models::BalloonParameters bp;
    bp.CLC = k.length;
    const LumpedTether t(TetherParameters::from(bp, 20));
    QuasiStaticSolution s;
    const Eigen::VectorXd y = equilibrium_dynamic_state(t, k.top, k.V, &s);
    ASSERT_EQ(y.size(), dynamic_state_size(t));
    Eigen::VectorXd ydot;
    Vec3 force;
    dynamic_derivatives<double>(t, y, k.top, Vec3::Zero(), k.V, ydot, force);
    const int m = t.interior_nodes();
    EXPECT_EQ(ydot.head(3 * m).lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_LT(ydot.tail(3 * m).lpNorm<Eigen::Infinity>(), 2e-7);
    EXPECT_LT((force - s.force_on_balloon).norm(), 1e-9 * s.T1);
    for (int seg = 0; seg < t.segments(); ++seg) {
      const double stretched = (s.nodes[static_cast<std::size_t>(seg + 1)] -
                                s.nodes[static_cast<std::size_t>(seg)]).norm();
      EXPECT_NEAR(stretched, t.segment_length() * (1.0 + s.tensions[seg] / t.parameters().axial_stiffness),
                  1e-12 * t.segment_length());  // solved to 1e-11 L0 in the constraint
    }
  }
}

TEST(DynamicTether, ReportsTheGroundsForceOnItsNodes) {
  // At rest on the ground (2 m/s, the attachment 50 m out and 20 m up: several nodes lie on
  // it) the nodes are where the quasi-static solve put them and do not move, so the ground's
  // forces are the solve's contact forces: their magnitudes add up to the same total, to
  // the rounding of a sum of 20 terms (1e-12 relative). In flight (20 m/s) no node touches.
  models::BalloonParameters bp;
  const LumpedTether t(TetherParameters::from(bp, 20));
  const NeumarkCase c20 = neumark_case(20.0);
  for (const auto& [V, top] : {std::pair{2.0, Vec3(50, 0, -20)},
                               std::pair{20.0, attachment_of(c20.eq.tether)}}) {
    SCOPED_TRACE(fmt::format("V = {}", V));
    QuasiStaticSolution s;
    const Eigen::VectorXd y = equilibrium_dynamic_state(t, top, V, &s);
    double expected = 0.0;
    for (const Vec3& f : s.contact_forces) expected += f.norm();
    const std::vector<Vec3> wind(static_cast<std::size_t>(t.segments() + 1), Vec3(V, 0.0, 0.0));
    Eigen::VectorXd ydot;
    Vec3 force;
    double ground = -1.0;
    dynamic_derivatives<double>(t, y, top, Vec3::Zero(), wind, ydot, force, &ground);
    if (V < 10.0) {
      ASSERT_GT(expected, 0.0) << "the cable must lie on the ground";
      EXPECT_NEAR(ground, expected, 1e-12 * expected);
    } else {
      EXPECT_EQ(ground, 0.0);
    }
  }
}

// An elastic cable held nearly straight up (the balloon at 2.5 m/s pulls the attachment
// 3.5 mm beyond the unstretched length): from its straight start Newton stalled at a
// scaled residual of 0.62; the solve continues from a sagging cable instead. Its solution
// is the one a start from a nearby solved cable reaches, to the solve's tolerance (nodes
// within 1e-9 of the segment length: 1e-11 of a node load over stiffnesses of EA/L0).
TEST(DynamicTether, NearlyStraightElasticCableIsSolvedFromAColdStart) {
  const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, 40),
                       std::make_shared<const GroundContact>());
  QuasiStaticOptions o;
  o.axial_stiffness = t.parameters().axial_stiffness;
  for (const double z : {-60.93, -60.95}) {
    SCOPED_TRACE(z);
    const Vec3 top(2.99444, 0.0, z);
    ASSERT_GT(top.norm(), t.parameters().length);
    const QuasiStaticSolution near = solve_quasi_static(t, Vec3(2.99221, 0.0, -60.9154), 2.5,
                                                        nullptr, o);
    const QuasiStaticSolution cold = solve_quasi_static(t, top, 2.5, nullptr, o);
    const QuasiStaticSolution warm = solve_quasi_static(t, top, 2.5, &near, o);
    EXPECT_LE(cold.residual, o.tolerance * 1e3);
    for (std::size_t j = 0; j < cold.nodes.size(); ++j)
      EXPECT_LT((cold.nodes[j] - warm.nodes[j]).norm(), 1e-9 * t.segment_length()) << j;
    EXPECT_NEAR(cold.T1, warm.T1, 1e-9 * warm.T1);
  }
}

TEST(DynamicTether, AutoDiffJacobianMatchesFiniteDifferences) {
  // The same template with Eigen's AutoDiffScalar gives the right-hand side's Jacobian with
  // respect to the state and the attachment position and velocity. Central differences with
  // h = 1e-6 (m, m/s) have a truncation ~h^2 |f'''| and a rounding ~eps |f| / h: with
  // |f| ~ EA / m ~ 1e6 m/s^2 per m of stretch, ~1e-4 of the largest entry (~1e6 s^-2) is
  // their bound. A perturbed state (1 cm, 0.1 m/s) exercises drag and damping on moving
  // nodes; V = 2 with the cable on the ground exercises the contact and friction.
  using Ad = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const LumpedTether t(TetherParameters::from(models::BalloonParameters{}, 8));
  const Vec3 top(50.0, 0.0, -20.0);
  Eigen::VectorXd y = equilibrium_dynamic_state(t, top, 2.0);
  const int n = static_cast<int>(y.size());
  for (int i = 0; i < n; ++i) y[i] += (i < n / 2 ? 0.01 : 0.1) * std::sin(1.7 * i);
  const Vec3 v_top(0.3, -0.2, 0.1);
  const int vars = n + 6;
  VectorX<Ad> ya(n);
  for (int i = 0; i < n; ++i) ya[i] = Ad(y[i], Eigen::VectorXd::Unit(vars, i));
  Vector3<Ad> ra, va;
  for (int i = 0; i < 3; ++i) {
    ra[i] = Ad(top[i], Eigen::VectorXd::Unit(vars, n + i));
    va[i] = Ad(v_top[i], Eigen::VectorXd::Unit(vars, n + 3 + i));
  }
  VectorX<Ad> ydot_a;
  Vector3<Ad> force_a;
  dynamic_derivatives<Ad>(t, ya, ra, va, 2.0, ydot_a, force_a);
  auto evaluate = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd ydot;
    Vec3 f;
    dynamic_derivatives<double>(t, Eigen::VectorXd(x.head(n)), Vec3(x.segment<3>(n)),
                                Vec3(x.tail<3>()), 2.0, ydot, f);
    Eigen::VectorXd out(n + 3);
    out << ydot, f;
    return out;
  };
  Eigen::VectorXd x(vars);
  x << y, top, v_top;
  const Eigen::VectorXd f0 = evaluate(x);
  Eigen::MatrixXd ad(n + 3, vars), fd(n + 3, vars);
  for (int i = 0; i < n; ++i) {
    // The same operations in another order: values agree to rounding (1e-12 relative).
    ASSERT_NEAR(ydot_a[i].value(), f0[i], 1e-12 * std::max(1.0, std::abs(f0[i])));
    ad.row(i) = ydot_a[i].derivatives().transpose();
  }
  for (int i = 0; i < 3; ++i) ad.row(n + i) = force_a[i].derivatives().transpose();
  const double h = 1e-6;
  for (int j = 0; j < vars; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    fd.col(j) = (evaluate(xp) - evaluate(xm)) / (2.0 * h);
  }
  EXPECT_LT((ad - fd).cwiseAbs().maxCoeff(), 1e-4 * ad.cwiseAbs().maxCoeff());
}

// Classical RK4 on the dynamic tether with a fixed attachment.
Eigen::VectorXd rk4_step(const LumpedTether& t, const Eigen::VectorXd& y, const Vec3& top,
                         double V, double h) {
  auto f = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd d;
    Vec3 force;
    dynamic_derivatives<double>(t, s, top, Vec3::Zero(), V, d, force);
    return d;
  };
  const Eigen::VectorXd k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2),
                        k4 = f(y + h * k3);
  return y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// A swinging chain: the hanging equilibrium between the winch and (40, 0, -10) with a
// sideways (1 m/s) and an along-chord (0.05 m/s) velocity profile, the latter stretching the
// segments so that the axial damping has work to do. 0.05 m/s keeps every segment taut (the
// axial wave's strain 0.05 / sqrt(EA / mu) = 2.4e-5 is below the static 7e-5): a segment
// going slack makes the right-hand side only continuous, and RK4 then loses its order.
Eigen::VectorXd swinging_chain(const LumpedTether& t, const Vec3& top) {
  Eigen::VectorXd y = equilibrium_dynamic_state(t, top, 0.0);
  const int N = t.segments();
  for (int j = 1; j < N; ++j) {
    const double u = static_cast<double>(j) / N;
    y.segment<3>(velocity_index(t, j)) =
        Vec3(0.05 * std::sin(2.0 * M_PI * u), 1.0 * std::sin(M_PI * u), 0.0);
  }
  return y;
}

TEST(DynamicTether, EnergyIsConservedWithoutDampingAndDecreasesWithIt) {
  // No wind, no drag, no ground. Undamped: RK4 with h = 1e-4 s against the highest axial
  // frequency 2 sqrt(EA / (L0 m)) = 680 rad/s (omega h = 0.068). Its energy error is O(h^4):
  // measured 6.5e-11 of the kinetic energy given at h = 1e-4 and 3.1e-12 at h = 5e-5 (a
  // factor 21, i.e. the fourth order plus rounding). 1e-9 of the kinetic energy bounds the
  // drift with a margin of 15. Damped (C = 150 N s): the energy must never rise by more than
  // that bound between samples, and must have lost much more (> 100 times; measured 1e-3 of
  // the kinetic energy) by the end. Every segment must stay taut (see swinging_chain).
  const Vec3 top(40.0, 0.0, -10.0);
  const double h = 1e-4, duration = 2.0;
  const int steps = static_cast<int>(duration / h), samples = 100;
  double drift_bound = 0.0;
  for (double C : {0.0, 150.0}) {
    SCOPED_TRACE(fmt::format("C = {} N s", C));
    TetherParameters p = hanging_chain(10);
    p.axial_damping = C;
    const LumpedTether t(p);
    Eigen::VectorXd y = swinging_chain(t, top);
    const double E0 = dynamic_energy(t, y, top);
    const double E_rest = dynamic_energy(t, equilibrium_dynamic_state(t, top, 0.0), top);
    const double kinetic = E0 - E_rest;
    ASSERT_GT(kinetic, 0.0);
    if (C == 0.0) drift_bound = 1e-9 * kinetic;
    double E_previous = E0, max_rise = 0.0, max_drift = 0.0;
    for (int i = 1; i <= steps; ++i) {
      y = rk4_step(t, y, top, 0.0, h);
      for (int seg = 0; seg < t.segments(); ++seg) {
        const Vec3 a = seg == 0 ? Vec3::Zero() : Vec3(y.segment<3>(position_index(t, seg)));
        const Vec3 b = seg + 1 == t.segments() ? top : Vec3(y.segment<3>(position_index(t, seg + 1)));
        ASSERT_GT((b - a).norm(), t.segment_length()) << "segment " << seg << " went slack";
      }
      if (i % (steps / samples) == 0) {
        const double E = dynamic_energy(t, y, top);
        max_rise = std::max(max_rise, E - E_previous);
        max_drift = std::max(max_drift, std::abs(E - E0));
        E_previous = E;
      }
    }
    if (C == 0.0) {
      EXPECT_LT(max_drift, drift_bound) << "kinetic energy given " << kinetic << " J";
    } else {
      EXPECT_LT(max_rise, drift_bound);
      EXPECT_LT(E_previous, E0 - 100.0 * drift_bound);
    }
  }
}

}  // namespace
}  // namespace kytoon::sim
