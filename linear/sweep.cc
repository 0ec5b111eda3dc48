#include "linear/sweep.h"

#include <fmt/format.h>

#include "models/errors.h"
#include "models/parallel.h"

namespace kytoon::linear {

SpeedPoint solve_speed_point(Axis axis, const models::BalloonParameters& p,
                             const models::AeroModel& aero, const models::Equilibrium& eq,
                             const LinearOptions& options, Diagnostics& diagnostics) {
  SpeedPoint pt;
  pt.V = eq.V;
  pt.modes.reserve(6);
  pt.model = axis_model(axis, p, aero, eq, options);
  try {
    pt.eigen = solve_quadratic_eigen(pt.model.system);
    for (const Complex r : pt.eigen.roots)
      if (r.imag() >= 0.0) pt.modes.push_back({r, modal_ratios(pt.model.system, r)});
  } catch (const NumericalError& e) {
    throw NumericalError(
        fmt::format("{} model at V = {} m/s: {}", axis_name(axis), eq.V, e.what()));
  }
  pt.uncoupled = uncoupled_roots(pt.model.system);
  const std::string ax(axis_name(axis));
  if (pt.eigen.cond_mass > kMassConditionLimit)
    diagnostics.push_back({"condition-a-matrix", ax, eq.V,
                           fmt::format("CONDITION NUMBER OF A-MATRIX = {:.2E} (V = {} m/s)",
                                       pt.eigen.cond_mass, eq.V)});
  if (pt.eigen.cond_companion > kCompanionConditionLimit)
    diagnostics.push_back(
        {"condition-eigenvalue-matrix", ax, eq.V,
         fmt::format("CONDITION NUMBER OF EIGENVALUE MATRIX = {:.2E} (V = {} m/s): about {:.0f} "
                     "significant figures may be lost",
                     pt.eigen.cond_companion, eq.V, std::log10(pt.eigen.cond_companion))});
  return pt;
}

SweepResult run_sweep(const models::BalloonParameters& p, const models::AeroModel& aero,
                      const std::vector<double>& speeds, const std::vector<Axis>& axes,
                      const LinearOptions& options, unsigned threads,
                      const SpeedTask& per_speed) {
  if (speeds.size() > static_cast<std::size_t>(models::kMaxSpeeds))
    throw InputError("", 0, "speeds",
                     fmt::format("{} wind speeds; a sweep may have at most {}", speeds.size(),
                                 models::kMaxSpeeds));
  // Every speed is independent (trim and cable start afresh): solved in parallel, each into
  // its own slot, with its diagnostics merged in speed order afterwards.
  SweepResult out;
  out.equilibria.resize(speeds.size());
  for (const Axis axis : axes) out.axes.push_back({axis, std::vector<SpeedPoint>(speeds.size())});
  std::vector<Diagnostics> diagnostics(speeds.size());
  models::parallel_for(speeds.size(), threads, [&](std::size_t i) {
    const double V = speeds[i];
    try {
      out.equilibria[i] = models::solve_equilibrium(p, aero, V, diagnostics[i]);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("equilibrium at V = {} m/s: {}", V, e.what()));
    }
    for (auto& ax : out.axes)
      ax.points[i] = solve_speed_point(ax.axis, p, aero, out.equilibria[i], options, diagnostics[i]);
    if (per_speed) per_speed(out, i);
  });
  for (auto& d : diagnostics)
    out.diagnostics.insert(out.diagnostics.end(), std::make_move_iterator(d.begin()),
                           std::make_move_iterator(d.end()));
  return out;
}

}  // namespace kytoon::linear
