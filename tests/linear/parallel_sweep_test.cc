// Tests that the sweep's speeds solved in parallel give the serial sweep bit for bit, and
// that an error is that of the lowest failing speed, as a loop in speed order reports it.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "linear/sweep.h"
#include "models/errors.h"
#include "models/parallel.h"

namespace kytoon::linear {
namespace {

std::vector<double> speeds(double lo, double step, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + step * i);
  return v;
}

TEST(ParallelSweep, EqualsTheSerialSweepBitForBit) {
  const models::BalloonParameters p;
  const models::AeroModel aero = models::AeroModel::lrc_reference();
  // Below 0.5 m/s the sweep also writes diagnostics: their order must be the speeds'.
  const std::vector<double> V = speeds(0.25, 0.5, 103);
  const std::vector<Axis> axes = {Axis::longitudinal, Axis::lateral};
  const SweepResult serial = run_sweep(p, aero, V, axes, {}, 1);
  for (const unsigned threads : {2u, 3u, 0u}) {
    const SweepResult parallel = run_sweep(p, aero, V, axes, {}, threads);
    ASSERT_EQ(parallel.equilibria.size(), V.size());
    for (std::size_t i = 0; i < V.size(); ++i) {
      EXPECT_EQ(parallel.equilibria[i].tether.gamma0, serial.equilibria[i].tether.gamma0);
      EXPECT_EQ(parallel.equilibria[i].trim.alpha, serial.equilibria[i].trim.alpha);
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const auto& r = parallel.axes[a].points[i].eigen.roots;
        const auto& s = serial.axes[a].points[i].eigen.roots;
        ASSERT_EQ(r.size(), s.size());
        for (std::size_t k = 0; k < r.size(); ++k) EXPECT_EQ(r[k], s[k]) << V[i];
      }
    }
    ASSERT_EQ(parallel.diagnostics.size(), serial.diagnostics.size());
    for (std::size_t k = 0; k < serial.diagnostics.size(); ++k)
      EXPECT_EQ(parallel.diagnostics[k].message, serial.diagnostics[k].message);
  }
  EXPECT_FALSE(serial.diagnostics.empty());
}

TEST(ParallelFor, RunsEveryIndexOnceAndRethrowsTheLowestFailure) {
  std::vector<std::atomic<int>> runs(200);
  EXPECT_THROW(
      {
        try {
          models::parallel_for(runs.size(), 2, [&](std::size_t i) {
            ++runs[i];
            if (i == 150 || i == 37 || i == 90) throw std::runtime_error(std::to_string(i));
          });
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), "37");
          throw;
        }
      },
      std::runtime_error);
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
}

TEST(ParallelSweep, ReportsTheLowestSpeedThatCannotTrim) {
  models::BalloonParameters p;
  p.BUOY = 0.5 * p.WTS;  // heavier than air: no lift to raise the cable at low speed (limitation 3)
  const models::AeroModel aero = models::AeroModel::lrc_reference();
  for (const unsigned threads : {1u, 2u}) {
    try {
      (void)run_sweep(p, aero, speeds(1.0, 1.0, 40), {Axis::longitudinal}, {}, threads);
      ADD_FAILURE() << "a balloon heavier than air flew at 1 m/s";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("V = 1 m/s"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace kytoon::linear
