// One case to run, as read from a scenario file (TOML) or a card deck of the report, before
// the command line's --set overrides. Filled by the readers, checked by validate_case().
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "linear/axis_model.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"

namespace kytoon::app {

// The [simulation] table of a scenario (docs/simulation.md): settings of `kytoon simulate`
// that a command-line option overrides. Absent values keep the simulator's defaults.
struct SimulationSettings {
  std::optional<double> speed, duration, output_interval, tether_interval;  // m/s, s, s, s
  std::optional<std::string> tether;      // "quasi-static" | "dynamic"
  std::optional<int> nodes;               // segments
  std::optional<std::string> added_mass;  // "report" | "body"
  std::optional<double> rtol, atol, ea, axial_damping;  // -, -, N, N s
  std::optional<bool> hull_contact;
  std::optional<bool> munk_moment;               // DynamicsOptions::munk_moment
  std::optional<bool> rates_at_reference_point;  // DynamicsOptions::rates_at_reference_point
  // Axes of the nonlinear model's force coefficients (default: the case's options.aero_axes).
  std::optional<linear::AeroAxes> aero_axes;
  std::optional<double> pitch_deg, yaw_deg, roll_deg, gust;  // deg, deg, deg, m/s
  std::optional<std::vector<double>> offset;                 // m, earth axes (3 values)
  std::map<std::string, int> set_at;                         // key -> line, for messages
};

// The [hull] table of a scenario (docs/scenario.md): the hull's half-profile that movies
// and mode plots draw. Empty: the LRC drawing scaled to CBAR and S (render/balloon_outline.h).
struct HullTable {
  std::vector<std::array<double, 2>> profile;  // [s, r]: station aft of the nose, radius, m
  std::optional<double> reference_station;     // station of the reference point R, m
  int line = 0;                                // line of `profile`, for messages
  bool empty() const { return profile.empty(); }
};

struct CaseConfig {
  std::string title;   // the identification card, or the scenario's title
  std::string source;  // the file the case came from
  int line = 0;        // line of that file where the case starts
  models::BalloonParameters params;                         // report defaults, then input
  models::AeroModel aero = models::AeroModel::lrc_reference();
  std::optional<std::vector<double>> speed_list;            // explicit speeds, m/s
  std::vector<linear::Axis> axes;                           // axes the input asks for
  // Where the axes come from, for messages: a deck's group (its line) or a scenario's
  // `axes` key (its line; 0: not given, both axes by default).
  bool from_deck = false;
  int axes_line = 0;
  linear::LinearOptions options;
  // Where each parameter given by the input was set: NAMELIST name -> line (for messages).
  std::map<std::string, int> set_at;
  // Source of each coefficient that is not the report's curve fit: name -> description.
  std::map<std::string, std::string> aero_overrides;
  SimulationSettings simulation;  // the [simulation] table, if any
  HullTable hull;                 // the [hull] table, if any (decks have none)
};

// The wind speeds of a case: the explicit list if given, else VMIN + i DELV, i < NVEL, as
// decimal_steps gives them.
std::vector<double> case_speeds(const CaseConfig& c);

// first + i step for i = 0 .. count-1, each the double nearest its decimal value when first
// and step have short decimal forms (0.5 and 0.05 give 0.85, not binary's
// 0.8500000000000001); else the binary sums.
std::vector<double> decimal_steps(double first, double step, int count);

// Checks what the models cannot run with (throws InputError naming file, line and key):
// every NAMELIST variable finite and in its range (models::check_parameter_value: NVEL an
// integer in 1 .. kMaxSpeeds, positive speeds, DELV, lengths, area, density, masses and
// inertias, cable weight, drag coefficient and diameter > 0 as report limitation 5), the
// last speed at most kMaxWindSpeed, an explicit list of 1 .. kMaxSpeeds speeds.
void validate_case(const CaseConfig& c);

}  // namespace kytoon::app
