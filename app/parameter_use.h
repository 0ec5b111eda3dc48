// What a run reads of its input: the axes it runs (the input's own, or an explicit --axis
// the input has data for) and the NAMELIST variables its models use, so that a --set
// NAME=VALUE the run would ignore is refused instead of accepted without effect
// (docs/parameters.md, "Which runs use which variables").
//
// The linear module of an axis reads exactly the variables of that axis's NAMELIST group
// (LONGDTA: the longitudinal program STABTY, LATDATA: the lateral STBLTY2; the variables of
// both groups serve both). The nonlinear model (sim/) reads every variable but DELCDA,
// DELCLA, DELCMA, CLU, RATIOKY and the wind-speed sweep VMIN, DELV, NVEL; at its equilibrium,
// symmetric about the vertical plane of the wind, its longitudinal motion never involves a
// LATDATA-only variable, and its lateral motion involves the LONGDTA-only variables only
// through the body-axis added mass (AXMASS, AZMASS in the Kirchhoff coupling and the Munk
// moment). tests/app/parameter_use_test.cc checks each statement against the models.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/case_config.h"
#include "linear/axis_model.h"
#include "models/balloon_parameters.h"
#include "sim/balloon_dynamics.h"

namespace kytoon::app {

// "longitudinal", "lateral" or "both" as a list of axes; InputError naming `option` else.
std::vector<linear::Axis> parse_axes(const std::string& text, const std::string& option);

// The axes of a run of case `c`: the axes of `option` (longitudinal, lateral or both) when
// given, each of which the case must have data for (a $LONGDTA deck has no lateral data, a
// $LATDATA deck no longitudinal; a scenario has the axes its `axes` key lists, by default
// both), else the case's own. Throws InputError (the case's file and line, key --axis)
// naming what the input lacks.
std::vector<linear::Axis> run_axes(const CaseConfig& c, const std::optional<std::string>& option,
                                   const std::string& option_name = "--axis");

// "longitudinal", "lateral" or "longitudinal and lateral".
std::string axes_text(const std::vector<linear::Axis>& axes);

// What the results of a run come from.
struct ParameterUse {
  std::vector<linear::Axis> linear;     // axes of the linear module's results
  std::vector<linear::Axis> nonlinear;  // axes of the nonlinear model's results
  sim::AddedMass added_mass = sim::AddedMass::report;  // of the nonlinear model
  bool speeds = false;  // the case's wind speeds (VMIN, DELV, NVEL) make or name the results
};

// The use of a run of several cases (a --set applies to each): what any of them uses. The
// cases share the nonlinear model's added mass (a command-line option).
void add_use(ParameterUse& run, const ParameterUse& one_case);

// Whether the nonlinear model's results of `axis` depend on variable `info`.
bool nonlinear_model_reads(const models::ParameterInfo& info, linear::Axis axis,
                           sim::AddedMass added_mass);

// Empty if the run uses variable `info`, else what to tell the user: "a lateral ($LATDATA)
// variable; this run (lrc-longitudinal.deck, longitudinal) does not use it". `input` names
// the input.
std::string unused_reason(const models::ParameterInfo& info, const ParameterUse& use,
                          const std::string& input);

// Throws InputError("--set", 0, NAME, unused_reason(...)) for the first assignment of `sets`
// (NAME=VALUE) whose variable the run does not use. Names that are not variables are left to
// apply_parameter_override(), which reports them.
void check_overrides_used(const std::vector<std::string>& sets, const ParameterUse& use,
                          const std::string& input);

}  // namespace kytoon::app
