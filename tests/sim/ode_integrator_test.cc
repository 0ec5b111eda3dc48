// Tests the integrator's banded solve (sim/ode_integrator.h) on a chain of masses whose state
// is laid out as the dynamic tether's (all positions, then all velocities: not banded as it
// stands): the node-by-node ordering's bandwidths, the same motion as the dense solve with an
// analytic Jacobian and with CVODE's own band difference quotient, the exact solution of the
// chain's slowest mode, a Jacobian entry outside the band as an error naming it, and bad
// layouts as errors.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/errors.h"
#include "sim/ode_integrator.h"

namespace kytoon::sim {
namespace {

// m x_j'' = k (x_{j-1} - 2 x_j + x_{j+1}) + c (v_{j-1} - 2 v_j + v_{j+1}), j = 1 .. n, with
// x_0 = x_{n+1} = 0: y = [x_1 .. x_n, v_1 .. v_n].
struct Chain {
  int n = 12;
  double k = 400.0, c = 0.8, m = 1.0;  // N/m, N s/m, kg
  double x(const double* y, int j) const { return j < 1 || j > n ? 0.0 : y[j - 1]; }
  double v(const double* y, int j) const { return j < 1 || j > n ? 0.0 : y[n + j - 1]; }
  void rhs(const double* y, double* dy) const {
    for (int j = 1; j <= n; ++j) {
      dy[j - 1] = v(y, j);
      dy[n + j - 1] = (k * (x(y, j - 1) - 2.0 * x(y, j) + x(y, j + 1)) +
                       c * (v(y, j - 1) - 2.0 * v(y, j) + v(y, j + 1))) / m;
    }
  }
  void jacobian(Eigen::Map<Eigen::MatrixXd> J) const {
    J.setZero();
    for (int j = 1; j <= n; ++j) {
      J(j - 1, n + j - 1) = 1.0;
      for (int i = std::max(1, j - 1); i <= std::min(n, j + 1); ++i) {
        const double w = i == j ? -2.0 : 1.0;
        J(n + j - 1, i - 1) = w * k / m;
        J(n + j - 1, n + i - 1) = w * c / m;
      }
    }
  }
  std::vector<std::vector<int>> rows_of_columns() const {
    std::vector<std::vector<int>> rows(static_cast<std::size_t>(2 * n));
    for (int j = 1; j <= n; ++j)
      for (int i = std::max(1, j - 1); i <= std::min(n, j + 1); ++i) {
        rows[static_cast<std::size_t>(j - 1)].push_back(n + i - 1);      // x_j moves a_i
        rows[static_cast<std::size_t>(n + j - 1)].push_back(n + i - 1);  // v_j moves a_i
      }
    for (int j = 1; j <= n; ++j) rows[static_cast<std::size_t>(n + j - 1)].push_back(j - 1);
    return rows;
  }
  std::vector<int> node_order() const {
    std::vector<int> order;
    for (int j = 1; j <= n; ++j) {
      order.push_back(j - 1);
      order.push_back(n + j - 1);
    }
    return order;
  }
  // The slowest mode, x_j = sin(pi j / (n + 1)) at rest: each node follows
  // exp(-zeta w t) cos(w_d t) + zeta w / w_d exp(-zeta w t) sin(w_d t) times its shape.
  std::vector<double> mode_start() const {
    std::vector<double> y(static_cast<std::size_t>(2 * n), 0.0);
    for (int j = 1; j <= n; ++j) y[static_cast<std::size_t>(j - 1)] = std::sin(M_PI * j / (n + 1));
    return y;
  }
  double mode_amplitude(double t) const {
    const double lambda = 4.0 * std::pow(std::sin(M_PI / (2.0 * (n + 1))), 2);  // of the stencil
    const double w = std::sqrt(lambda * k / m), zeta = 0.5 * lambda * c / (m * w);
    const double wd = w * std::sqrt(1.0 - zeta * zeta);
    return std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
  }
};

constexpr double kRtol = 1e-8, kAtol = 1e-10;

std::vector<double> run(const Chain& chain, std::optional<BandLayout> band, bool analytic,
                        double t_end, IntegratorStats* stats = nullptr) {
  OdeIntegrator ode(static_cast<std::size_t>(2 * chain.n),
                    [&](double, const double* y, double* dy) { chain.rhs(y, dy); }, kRtol, kAtol,
                    std::move(band));
  if (analytic)
    ode.set_jacobian([&](double, const double*, Eigen::Map<Eigen::MatrixXd> J) { chain.jacobian(J); });
  ode.reset(0.0, chain.mode_start());
  std::vector<double> y;
  ode.advance(t_end, y);
  if (stats) *stats = ode.stats();
  return y;
}

TEST(OdeIntegrator, NodeOrderingOfAChainIsBanded) {
  const Chain chain;
  const BandLayout b = band_for(chain.node_order(), chain.rows_of_columns());
  // Node j's pair (x_j, v_j) at 2 j - 2, 2 j - 1 moves the accelerations a_{j-1} .. a_{j+1}
  // at 2 j - 3 .. 2 j + 1: x_j reaches 3 below (a_{j+1}), v_j 2 above (a_{j-1}).
  EXPECT_EQ(b.lower, 3);
  EXPECT_EQ(b.upper, 2);
  // In the caller's ordering the accelerations are n entries from the positions: x_j moves
  // a_{j+1} at n + j (n + 1 below), and v_j moves x_j (n above).
  std::vector<int> identity(static_cast<std::size_t>(2 * chain.n));
  for (int i = 0; i < 2 * chain.n; ++i) identity[static_cast<std::size_t>(i)] = i;
  const BandLayout wide = band_for(identity, chain.rows_of_columns());
  EXPECT_EQ(wide.upper, chain.n);
  EXPECT_EQ(wide.lower, chain.n + 1);
}

TEST(OdeIntegrator, BandedSolveGivesTheDenseSolveAndTheExactMode) {
  const Chain chain;
  const BandLayout band = band_for(chain.node_order(), chain.rows_of_columns());
  const double t_end = 3.0;  // ~ 2.3 periods of the slowest mode
  IntegratorStats banded_stats;
  const std::vector<double> dense = run(chain, std::nullopt, true, t_end);
  const std::vector<double> banded = run(chain, band, true, t_end, &banded_stats);
  const std::vector<double> banded_dq = run(chain, band, false, t_end);
  EXPECT_NE(banded_stats.linear_solver.find("banded"), std::string::npos);
  const double A = chain.mode_amplitude(t_end);
  for (int j = 1; j <= chain.n; ++j) {
    const auto i = static_cast<std::size_t>(j - 1);
    // Each run holds its local errors to rtol |x| + atol over ~1e3 steps; their global errors
    // and differences stay within 1e3 times one step's allowance on a unit amplitude.
    const double bound = 1e3 * (kRtol + kAtol);
    EXPECT_NEAR(banded[i], dense[i], bound) << "node " << j;
    EXPECT_NEAR(banded_dq[i], dense[i], bound) << "node " << j;
    EXPECT_NEAR(banded[i], A * std::sin(M_PI * j / (chain.n + 1)), bound) << "node " << j;
  }
}

TEST(OdeIntegrator, JacobianEntryOutsideTheBandIsANumericalError) {
  const Chain chain;
  BandLayout narrow = band_for(chain.node_order(), chain.rows_of_columns());
  narrow.lower = 2;  // one diagonal short of the chain's coupling
  try {
    run(chain, narrow, true, 1.0);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the linear solver's band"), std::string::npos)
        << e.what();
  }
}

TEST(OdeIntegrator, BadBandLayoutIsRejected) {
  const Chain chain;
  const auto make = [&](BandLayout b) {
    OdeIntegrator ode(static_cast<std::size_t>(2 * chain.n),
                      [&](double, const double* y, double* dy) { chain.rhs(y, dy); }, kRtol,
                      kAtol, std::move(b));
  };
  BandLayout b = band_for(chain.node_order(), chain.rows_of_columns());
  BandLayout repeated = b;
  repeated.order[1] = repeated.order[0];
  EXPECT_THROW(make(repeated), std::invalid_argument);
  BandLayout short_order = b;
  short_order.order.pop_back();
  EXPECT_THROW(make(short_order), std::invalid_argument);
  BandLayout too_wide = b;
  too_wide.upper = 2 * chain.n;
  EXPECT_THROW(make(too_wide), std::invalid_argument);
  EXPECT_THROW(band_for(repeated.order, chain.rows_of_columns()), std::invalid_argument);
}

}  // namespace
}  // namespace kytoon::sim
