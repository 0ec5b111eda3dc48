// The motion a movie shows, as plain data for the scene (render/balloon_scene.h): the pose of
// the balloon (c.m. and attitude, earth axes of sim/frames.h) and the tether's points at each
// frame time, from
//  (a) a linear mode of a `kytoon sweep` result: the equilibrium at V plus
//      Re(A e^(lambda t) v) in the report's coordinates (stability axes at the c.m.), with the
//      tether as Neumark's equilibrium shape whose points follow the confluence point in
//      proportion to their height above the winch;
//  (b) a trajectory of `kytoon simulate` (trajectory.csv, tether.csv; the tether's samples
//      interpolated in time between its sampling instants);
//  (c) a cross-check's nonlinear response and its linear prediction.
#pragma once

#include <Eigen/Geometry>
#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "models/balloon_parameters.h"
#include "render/balloon_outline.h"
#include "sim/crosscheck.h"

namespace kytoon::app {

struct PoseFrame {
  double t = 0.0;                     // s
  Eigen::Vector3d cm_E = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // q_EB
  std::vector<Eigen::Vector3d> tether;  // winch .. confluence point, earth axes, m
};

struct Motion {
  std::string source;                 // "linear mode", "nonlinear trajectory"
  std::string mode;                   // e.g. "long-3" (empty for a trajectory)
  double V = 0.0;                     // wind speed, m/s
  std::optional<std::complex<double>> lambda;  // the mode's root, 1/s
  std::string lambda_label = "lambda";          // how the heads-up display names it
  std::vector<PoseFrame> frames;
  std::vector<std::string> notes;
  // The balloon drawn (render/balloon_outline.h); unset: balloon_drawing() of the movie's
  // parameters, the LRC drawing scaled to their CBAR and S.
  std::optional<render::BalloonDrawing> drawing;
};

// The mode's ratios as tape 8 / modes.csv give them: per degree of the third coordinate
// (theta or psi): longitudinal x/theta, z/theta in m/deg; lateral y/psi m/deg, phi/psi
// deg/deg.
struct LinearModeInput {
  bool longitudinal = true;
  std::complex<double> root;
  std::array<std::complex<double>, 3> ratios;
  double V = 0.0;             // m/s
  double alpha = 0.0;         // trim angle of attack = pitch at equilibrium, rad
  double x1 = 0.0, z1 = 0.0;  // confluence point: downwind of and above the winch, m
  double T1 = 0.0, gamma1 = 0.0;  // tether tension (N) and angle (rad) at the balloon
  // The case's balloon (its hull table, or the LRC drawing scaled to its CBAR and S).
  render::BalloonDrawing drawing = render::reference_drawing();
  // Set when V lies between the sweep's rows and the mode was solved there: says so.
  std::string solved_note;
};

// (a). `amplitude_deg`: of the third coordinate at t = 0; `steady`: drop Re(lambda) so the
// shape neither grows nor decays.
Motion linear_mode_motion(const models::BalloonParameters& p, const LinearModeInput& m,
                          const std::string& name, double amplitude_deg, bool steady,
                          const std::vector<double>& times);

// Reads the mode `name` at `speed` of a sweep result's case folder: modes.csv, aero.csv
// (trim), tether.csv (x1, z1, T1, gamma1) and summary.json (the parameters, the hull table).
// A speed between two rows of the mode is solved there (app/mode_at_speed.h: the mode,
// trim and tether of the linear model at that speed); one outside its rows is refused.
// Throws InputError naming the file and what is there.
LinearModeInput read_case_mode(const std::filesystem::path& case_dir, const std::string& name,
                               double speed, models::BalloonParameters& parameters);

// The name of the mode with the largest Re(lambda) at `speed` over both axes of a case folder.
std::string least_stable_mode(const std::filesystem::path& case_dir, double speed);

// (b). Reads DIR/trajectory.csv, DIR/tether.csv and DIR/summary.json; `times` beyond the
// trajectory are an InputError. The parameters come from summary.json when it has them,
// else the LRC reference balloon's (noted).
Motion trajectory_motion(const std::filesystem::path& dir, const std::vector<double>& times,
                         models::BalloonParameters& parameters);
// (c). The cross-check's nonlinear response of one mode (kept with keep_response) resampled
// at `times` (held at its last sample beyond it), and the linear prediction
// Re(perturbation e^(lambda t)) about the equilibrium as the ghost. InputError if the mode
// has no response.
std::pair<Motion, Motion> crosscheck_motions(const sim::CrosscheckMode& m,
                                             const sim::StaticEquilibrium& eq,
                                             const std::vector<double>& times);

// Linear in position and the tether's points (same count), spherical in attitude, between
// the frames around t (clamped to the first and last).
PoseFrame interpolate_pose(const std::vector<PoseFrame>& frames, double t);

// The trajectory's time span, s.
double trajectory_duration(const std::filesystem::path& dir);

}  // namespace kytoon::app
