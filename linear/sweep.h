// Linear stability over a range of wind speeds (the velocity loop of STABTY and STBLTY2):
// at each speed the equilibrium is solved once and shared by the longitudinal and lateral
// models; then all 2n roots, the modal ratios of the roots with Im >= 0 (tape 8), the
// uncoupled roots (tape 33) and the report's conditioning diagnostics.
#pragma once

#include <functional>
#include <vector>

#include "linear/axis_model.h"
#include "linear/quadratic_eigen.h"
#include "models/diagnostics.h"
#include "models/equilibrium.h"

namespace kytoon::linear {

// Conditioning limits of the report (limitations 8 and 9).
inline constexpr double kMassConditionLimit = 1e4;
inline constexpr double kCompanionConditionLimit = 1e6;

struct ModalRatio {
  Complex root;            // lambda, 1/s
  Eigen::Vector3cd ratio;  // tape-8 normalisation, see modal_ratios()
};

struct SpeedPoint {
  double V = 0.0;  // wind speed, m/s
  AxisModel model;
  QuadraticEigenSolution eigen;
  std::vector<ModalRatio> modes;      // the roots with Im >= 0, in eigen.roots order
  std::array<Complex, 6> uncoupled;   // tape 33
};

struct AxisSweep {
  Axis axis = Axis::longitudinal;
  std::vector<SpeedPoint> points;  // one per speed, in sweep order
};

struct SweepResult {
  std::vector<models::Equilibrium> equilibria;  // one per speed (tapes 30 and 32)
  std::vector<AxisSweep> axes;                  // in the order asked
  Diagnostics diagnostics;
};

// One axis at one solved equilibrium; appends conditioning diagnostics.
SpeedPoint solve_speed_point(Axis axis, const models::BalloonParameters& p,
                             const models::AeroModel& aero, const models::Equilibrium& eq,
                             const LinearOptions& options, Diagnostics& diagnostics);

// The full sweep of at most models::kMaxSpeeds speeds (InputError beyond), the speeds
// solved on `threads` threads (0: one per core; the result is the same bit for bit whatever
// the number). Throws InputError / NumericalError as the solvers do, with the speed in the
// message: that of the lowest speed that failed.
//
// `per_speed`, if given, is the caller's own work on each speed inside the same parallel
// loop: per_speed(result, i) runs once for every speed i, on any thread, as soon as speed i
// is solved; it may read that speed's equilibrium and points (result.equilibria[i],
// result.axes[a].points[i]) and write only slots of its own for speed i.
using SpeedTask = std::function<void(const SweepResult& result, std::size_t speed)>;
SweepResult run_sweep(const models::BalloonParameters& p, const models::AeroModel& aero,
                      const std::vector<double>& speeds, const std::vector<Axis>& axes,
                      const LinearOptions& options, unsigned threads = 0,
                      const SpeedTask& per_speed = {});

}  // namespace kytoon::linear
