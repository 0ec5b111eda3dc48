// The linear-versus-nonlinear cross-check of one axis at one wind speed (DESIGN.md, "The
// cross-check contract"), per mode:
//   report      the linear module's root, with the case's options (by default the listing's,
//               which printed the report's tables);
//   consistent  the linear module's root as a rigid-body model with the nonlinear model's
//               aerodynamic axes has it (linear::LinearOptions::consistent(): the pitch
//               rate's drag at the reference point included; docs/validation.md);
//   linearized  the nonlinear model's eigenvalue (sim/linearization.h) matched to the mode;
//   fitted      the growth rate and frequency of the nonlinear response to a perturbation
//               along the linearized eigenvector (sim/response_fit.h).
// Level 1 compares linearized with consistent (meaningful in the report-consistent
// configuration: quasi-static tether, report added mass), Level 2 fitted with linearized;
// the difference of linearized from report is the physics gap (Level 3).
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "linear/axis_model.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "sim/linearization.h"
#include "sim/response_fit.h"
#include "sim/simulation.h"

namespace kytoon::sim {

// Tolerances of the contract, relative to |lambda|.
inline constexpr double kLevel1Tolerance = 5e-3;  // linearized vs consistent
inline constexpr double kLevel2Tolerance = 2e-2;  // fitted vs linearized

struct CrosscheckSettings {
  TetherKind tether = TetherKind::quasi_static;
  int segments = 40;                           // N
  AddedMass added_mass = AddedMass::report;
  linear::AeroAxes aero_axes = linear::AeroAxes::stability;  // of the nonlinear model's loads
  double amplitude_deg = 0.5;                  // of the normalising coordinate at t = 0, deg
  // The fit window ends where the normalising coordinate first exceeds this (a growing
  // mode), deg; measured in docs/validation.md ("Level 2"): at 2 deg the fitted root of the
  // unstable mode moves by 0.1 % of |lambda|.
  double max_amplitude_deg = 2.0;
  // ... or where the decaying response's envelope has fallen to this fraction of its start,
  // above the integrator's noise (its tolerances below act on ~1e-2 rad and m).
  double decay_floor = 1e-3;
  double periods = 8.0;                        // at most this many periods of the mode
  double samples_per_period = 40.0;            // and per e-folding time (x 2)
  double relative_tolerance = 1e-9;            // CVODE
  double absolute_tolerance = 1e-12;           // CVODE (m, m/s, rad, rad/s)
  bool fit = true;                             // false: linearization only (no simulation)
  bool keep_response = false;                  // keep the simulated samples (for a movie)
};

struct CrosscheckMode {
  std::string mode;            // tracked name (linear/mode_tracking.h)
  double V = 0.0;              // m/s
  Complex report, consistent, linearized;
  double mac = 0.0;            // linearized vs report mode vector
  std::string normalising;     // coordinate the perturbation is scaled by ("theta", ...)
  // The fit (valid when `fitted_ok`): root, its spread, the window and the amplitudes.
  bool fitted_ok = false;
  ResponseFit fit;
  double window_begin = 0.0, window_end = 0.0;  // s
  double amplitude_deg = 0.0;                   // at t = 0
  double peak_amplitude_deg = 0.0;              // largest in the window
  std::string fit_failure;                      // why there is no fit (when !fitted_ok)
  // The linear prediction: the report coordinates q(t) = Re(perturbation e^(lambda t)) of
  // the linearized mode as perturbed (lambda = linearized); and, with keep_response, the
  // nonlinear response's samples.
  Eigen::Matrix<Complex, 6, 1> perturbation = Eigen::Matrix<Complex, 6, 1>::Zero();
  std::vector<Sample> response;
  // The whole perturbed simulation as the fit reads it (kept whenever the simulation ran,
  // also when the fit failed): the output times t_k = k dt, s, and the axis's three
  // coordinates (axis_coordinates order: x, z, theta or y, phi, psi) as deviations from the
  // equilibrium, m and rad. The fit window is its first fit.samples samples; the fit's
  // channels are these with the rotations as arcs of `arc_length` (m per rad).
  std::vector<double> record_t;
  std::array<std::vector<double>, 3> record;
  double arc_length = 0.0;                      // m, CBAR / 2
  // |a - b| / |b|.
  double rel_linearized_consistent = 0.0, rel_linearized_report = 0.0;
  double rel_fitted_linearized = 0.0;
  bool level1_applicable = false;  // quasi-static tether, report added mass
  bool level1_pass = false, level2_pass = false;
};

// A mode's response as a table and a plot show it (response_history): the record at every
// output time and, inside the fit window, the fitted sum of exponentials and the envelope of
// the selected pole's term (its other poles included in the sum: harmonics, weakly excited
// modes), rotations in rad.
struct ResponseHistory {
  linear::Axis axis = linear::Axis::longitudinal;
  std::array<std::string, 3> coordinates;  // "x", "z", "theta" or "y", "phi", "psi"
  std::array<bool, 3> rotation{};          // coordinate is an angle (rad), else a length (m)
  std::vector<double> t;                   // s
  std::array<std::vector<double>, 3> response;  // the nonlinear response, m or rad
  std::size_t window = 0;                  // samples [0, window) are the fit window
  // Inside the window (size `window`, empty without a fit): the fitted sum of all poles'
  // terms and the envelope (>= 0) of the selected pole's term, m or rad.
  std::array<std::vector<double>, 3> fitted, envelope;
};

// The history of a mode whose simulation ran (record_t not empty); without a fit
// (fitted_ok false) the window is empty.
ResponseHistory response_history(const CrosscheckMode& mode, linear::Axis axis);

// The nonlinear model the cross-check linearizes at wind speed V: the settings' tether,
// segments, added mass and aerodynamic axes, with the case's Cm,alphadot factor.
SystemConfig crosscheck_system(const CrosscheckSettings& settings,
                               linear::CmAlphadotFactor cm_alphadot, double V);

struct CrosscheckPoint {
  double V = 0.0;
  Linearization linearization;
  std::vector<CrosscheckMode> modes;
};

// `names`: the tracked name of each root with Im >= 0 of the linear module's speed point
// with `report_options` (linear::SpeedPoint::modes order); `wanted`: the names to check
// (empty: all). Throws InputError for a wanted name that is not a mode of the axis at V,
// NumericalError as the linearization and the simulation do.
CrosscheckPoint crosscheck_point(const models::BalloonParameters& p, const models::AeroModel& aero,
                                 linear::Axis axis, double V,
                                 const linear::LinearOptions& report_options,
                                 const std::vector<std::string>& names,
                                 const std::vector<std::string>& wanted,
                                 const CrosscheckSettings& settings);

// One point of a cross-check run, as crosscheck_point takes it: the axis, the speed (m/s), the
// tracked name of each root with Im >= 0 of the linear module's speed point there (its modes'
// order) and the names to check (empty: all).
struct CrosscheckTask {
  linear::Axis axis = linear::Axis::longitudinal;
  double V = 0.0;
  std::vector<std::string> names, wanted;
};

// Called as the work of crosscheck_points finishes, with (finished, total) counting the
// linearizations (one per task) and the modes' simulations; by one thread at a time, with
// `finished` increasing; it must not throw.
using CrosscheckProgress = std::function<void(int finished, int total)>;

// crosscheck_point for each task on `threads` threads (0: the machine's cores): first the
// tasks' linear points and linearizations, then the perturbed simulations of all their modes,
// each on its own copy of its point's system as the linearization left it. So the results (in
// the tasks' order, the modes of each in crosscheck_point's) are the same bit for bit for any
// number of threads, and the same as crosscheck_point's. Throws the error of the first failing
// task in their order, else of the first failing mode.
std::vector<CrosscheckPoint> crosscheck_points(const models::BalloonParameters& p,
                                               const models::AeroModel& aero,
                                               const linear::LinearOptions& report_options,
                                               const std::vector<CrosscheckTask>& tasks,
                                               const CrosscheckSettings& settings, int threads = 1,
                                               const CrosscheckProgress& progress = {});

// The nonlinear response to mode `k` of `lin` perturbed to `amplitude_deg` in coordinate
// `normalising` (a ReportCoordinate), fitted; exposed for the amplitude study. Fills the
// fit fields of `out` (fitted_ok, fit, window, amplitudes, fit_failure).
void fit_mode_response(TetheredSystem& system, const Linearization& lin, linear::Axis axis,
                       int k, int normalising, const CrosscheckSettings& settings,
                       CrosscheckMode& out);

}  // namespace kytoon::sim
