// A mode of a `kytoon sweep` result at a wind speed between two of its rows: the linear
// model solved at that speed with the case's own inputs (summary.json "inputs": the
// parameters, the aerodynamic coefficients and the options), by the functions the sweep uses
// (linear::run_sweep over the speed and its two neighbouring rows, the mode sets of
// linear::point_modes), and the mode identified by continuity: the root at the row below
// that modes.csv names is followed to V by linear::link_modes, as the sweep's tracking
// follows it from row to row.
//
// Before any of it is trusted, the solution at the two neighbouring rows must reproduce the
// roots modes.csv gives there (to kRowReproduction): a result whose inputs cannot be read
// back (the linearized model, coefficients given in a scenario that has changed since) is
// refused with the reason.
#pragma once

#include <array>
#include <complex>
#include <filesystem>
#include <string>

#include "linear/axis_model.h"

namespace kytoon::app {

// Relative agreement of a re-solved root with the same root read from modes.csv (written
// in shortest round-trip form): the sweep is bit for bit the same whatever its threads, so
// only the solver's order of operations over another speed list may differ, by a few ulp.
inline constexpr double kRowReproduction = 1e-8;

// A row of modes.csv next to the requested speed: its speed, root and tracked name.
struct ModeRow {
  double V = 0.0;               // m/s
  std::complex<double> root;    // 1/s, Im >= 0
  std::string branch;           // the `mode` column, e.g. long-2
};

struct ModeAtSpeed {
  double V = 0.0;               // m/s
  std::complex<double> root;    // 1/s, Im >= 0 (the upper root of a pair)
  // As modes.csv gives them: longitudinal x/theta, z/theta m/deg, 1; lateral y/psi m/deg,
  // phi/psi deg/deg, 1.
  std::array<std::complex<double>, 3> ratios;
  std::string branch;           // the tracked name continued from the row below
  std::string name;             // the physical name at V (linear/mode_names.h)
  double alpha_deg = 0.0;       // trim angle of attack, deg
  double x1 = 0.0, z1 = 0.0;    // confluence point downwind of and above the winch, m
  double T1 = 0.0;              // tether tension at the balloon, N
  double gamma1_deg = 0.0;      // tether angle above the horizontal at the balloon, deg
  ModeRow below, above;         // the neighbouring rows
  std::string note;             // one line: solved at V, between which rows, tracked from where
};

// Solves the mode of `below` (the row of the mode just below V; `above` the one just above)
// at V for the case folder `case_dir` and its axis. Throws InputError naming the file and
// key when the inputs cannot be read or do not reproduce the rows, NumericalError if the
// solve fails.
ModeAtSpeed solve_mode_between_rows(const std::filesystem::path& case_dir, linear::Axis axis,
                                    const ModeRow& below, const ModeRow& above, double V);

}  // namespace kytoon::app
