#include "app/parameter_use.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::app {

using linear::Axis;

namespace {

bool has(const std::vector<Axis>& axes, Axis a) {
  return std::find(axes.begin(), axes.end(), a) != axes.end();
}

unsigned group_bit(Axis a) { return a == Axis::longitudinal ? models::kLongdta : models::kLatdata; }

const char* group_name(Axis a) { return a == Axis::longitudinal ? "$LONGDTA" : "$LATDATA"; }

bool is_speed_variable(std::string_view name) {
  return name == "VMIN" || name == "DELV" || name == "NVEL";
}

}  // namespace

std::vector<Axis> parse_axes(const std::string& text, const std::string& option) {
  if (text == "longitudinal") return {Axis::longitudinal};
  if (text == "lateral") return {Axis::lateral};
  if (text == "both") return {Axis::longitudinal, Axis::lateral};
  throw InputError("command line", 0, option,
                   fmt::format("expected longitudinal, lateral or both, got '{}'", text));
}

std::string axes_text(const std::vector<Axis>& axes) {
  const bool lon = has(axes, Axis::longitudinal), lat = has(axes, Axis::lateral);
  return lon && lat ? "longitudinal and lateral" : lon ? "longitudinal" : lat ? "lateral" : "no axis";
}

std::vector<Axis> run_axes(const CaseConfig& c, const std::optional<std::string>& option,
                           const std::string& option_name) {
  if (!option) return c.axes;
  const std::vector<Axis> asked = parse_axes(*option, option_name);
  for (const Axis a : asked) {
    if (has(c.axes, a)) continue;
    const std::string origin =
        c.from_deck
            ? fmt::format("case '{}' is a {} case (its group at line {}): {} only", c.title,
                          group_name(c.axes.front()), c.axes_line, axes_text(c.axes))
        : c.axes_line > 0
            ? fmt::format("case '{}' asks for the {} axis only (axes at line {})", c.title,
                          axes_text(c.axes), c.axes_line)
            : fmt::format("case '{}' asks for the {} axis only", c.title, axes_text(c.axes));
    throw InputError(c.source, c.line, option_name,
                     fmt::format("{}: {} has no {} data{}: {}", *option,
                                 c.from_deck ? "the deck" : "the scenario", linear::axis_name(a),
                                 c.from_deck ? fmt::format(" ({})", group_name(a)) : std::string(),
                                 origin));
  }
  return asked;
}

void add_use(ParameterUse& run, const ParameterUse& one_case) {
  for (const Axis a : one_case.linear)
    if (!has(run.linear, a)) run.linear.push_back(a);
  for (const Axis a : one_case.nonlinear)
    if (!has(run.nonlinear, a)) run.nonlinear.push_back(a);
  run.added_mass = one_case.added_mass;
  run.speeds = run.speeds || one_case.speeds;
}

bool nonlinear_model_reads(const models::ParameterInfo& info, Axis axis, sim::AddedMass added_mass) {
  // Read by the linear module only: the increments of the alpha-derivatives (the nonlinear
  // model differentiates its coefficient functions itself), C_L,u, the factor on the linear
  // lateral spring, and the sweep's speeds.
  static constexpr std::array<std::string_view, 8> kLinearOnly = {
      "DELCDA", "DELCLA", "DELCMA", "CLU", "RATIOKY", "VMIN", "DELV", "NVEL"};
  if (std::find(kLinearOnly.begin(), kLinearOnly.end(), info.name) != kLinearOnly.end())
    return false;
  if (info.groups == models::kBoth) return true;
  if ((info.groups & group_bit(axis)) != 0) return true;
  // The lateral motion at the equilibrium's forward and vertical air velocity: the body-axis
  // added mass's Kirchhoff coupling omega x (M_a u) and the Munk moment u x (M_a u).
  return axis == Axis::lateral && added_mass == sim::AddedMass::body &&
         (info.name == "AXMASS" || info.name == "AZMASS");
}

std::string unused_reason(const models::ParameterInfo& info, const ParameterUse& use,
                          const std::string& input) {
  if (is_speed_variable(info.name)) {
    if (use.speeds) return "";
  } else {
    for (const Axis a : use.linear)
      if ((info.groups & group_bit(a)) != 0) return "";
    for (const Axis a : use.nonlinear)
      if (nonlinear_model_reads(info, a, use.added_mass)) return "";
  }
  std::vector<Axis> axes = use.linear;
  for (const Axis a : use.nonlinear)
    if (!has(axes, a)) axes.push_back(a);
  const std::string what =
      is_speed_variable(info.name) ? "a variable of the input's wind-speed sweep"
      : info.groups == models::kLongdta ? "a longitudinal ($LONGDTA) variable"
      : info.groups == models::kLatdata ? "a lateral ($LATDATA) variable"
                                        : "a variable of $LONGDTA and $LATDATA";
  std::string why;
  if (is_speed_variable(info.name))
    why = " (its wind speed comes from --speed or the scenario's [simulation] speed)";
  else if (!use.nonlinear.empty() &&
           std::any_of(use.nonlinear.begin(), use.nonlinear.end(),
                       [&](Axis a) { return (info.groups & group_bit(a)) != 0; }))
    why = " (the nonlinear model does not read it; the linear module's equations do)";
  return fmt::format("{}; this run ({}, {}) does not use it{}", what,
                     std::filesystem::path(input).filename().string(), axes_text(axes), why);
}

void check_overrides_used(const std::vector<std::string>& sets, const ParameterUse& use,
                          const std::string& input) {
  for (const std::string& s : sets) {
    const auto* info = models::find_parameter(s.substr(0, s.find('=')));
    if (info == nullptr) continue;
    if (const std::string why = unused_reason(*info, use, input); !why.empty())
      throw InputError("--set", 0, std::string(info->name), why);
  }
}

}  // namespace kytoon::app
