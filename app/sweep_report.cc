#include "app/sweep_report.h"

#include <Eigen/Core>
#include <boost/version.hpp>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "app/classic_listing.h"
#include "app/output_files.h"
#include "app/version.h"
#include "sim/linearized_sweep.h"

namespace kytoon::app {

nlohmann::json parameters_json(const CaseConfig& c) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& info : models::parameter_table())
    params[std::string(info.name)] = {{"value", models::get_parameter(c.params, info)},
                                      {"unit", info.unit},
                                      {"given", c.set_at.count(std::string(info.name)) > 0}};
  return params;
}

bool read_parameters_json(const nlohmann::json& params, models::BalloonParameters& p) {
  if (!params.is_object()) return false;
  for (const auto& info : models::parameter_table()) {
    const auto it = params.find(std::string(info.name));
    if (it == params.end() || !it->is_object() || !it->contains("value") ||
        !(*it)["value"].is_number())
      return false;
    models::set_parameter(p, info, (*it)["value"].get<double>());
  }
  return true;
}

nlohmann::json options_json(const linear::LinearOptions& o) {
  return {{"cm_alphadot", linear::option_name(o.cm_alphadot)},
          {"aero_axes", linear::option_name(o.aero_axes)},
          {"pitch_rate_drag", linear::option_name(o.pitch_rate_drag)}};
}

namespace fs = std::filesystem;
using linear::Axis;
using linear::Complex;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::vector<std::string> with_v(const std::vector<std::string_view>& names) {
  std::vector<std::string> c{"V"};
  for (auto n : names) c.emplace_back(n);
  return c;
}

// One row of mode_table.csv: frequencies, damping ratio, period, and the time to half or
// double amplitude (empty where not defined: period of a real root, halving of a growth).
void write_mode_table_row(CsvTable& t, double V, const std::string& mode,
                          const std::string& name, Complex r) {
  const double wn = std::abs(r), two_pi = 2.0 * std::numbers::pi;
  t.number(V).text(mode).text(name).number(r.real()).number(r.imag());
  t.number(r.imag() / two_pi).number(wn / two_pi);
  if (wn > 0.0) t.number(-r.real() / wn); else t.text("");
  if (r.imag() > 0.0) t.number(two_pi / r.imag()); else t.text("");
  if (r.real() < 0.0) t.number(std::log(2.0) / -r.real()); else t.text("");
  if (r.real() > 0.0) t.number(std::log(2.0) / r.real()); else t.text("");
  t.end_row();
}

void write_axis(const CaseRun& run, std::size_t a, const fs::path& dir) {
  const linear::AxisSweep& ax = run.sweep.axes[a];
  const linear::ModeTracking& tr = run.tracking[a];
  const auto& coords = linear::coordinates(ax.axis);
  const std::string q1(coords[0]), q2(coords[1]);
  // Lateral phi/psi is written in deg/deg (the tape-8 number is rad/deg, see docs).
  const double second_scale = ax.axis == Axis::lateral ? kDeg : 1.0;

  const auto& parts = linear::shape_components(ax.axis);
  // The 1973 model's points carry its own tables; another model has its ModeSets only.
  const bool report = run.model.value("name", std::string("report")) == "report";
  const Eigen::Vector3d weights = linear::balloon_mode_weights(ax.axis, run.config.params);
  std::vector<std::string> mode_columns = {
      "V", "re", "im", q1 + "_re", q1 + "_im", q2 + "_re", q2 + "_im", "mode", "name",
      "share_" + std::string(parts[0]), "share_" + std::string(parts[1]),
      "share_" + std::string(parts[2])};
  if (!report) mode_columns.push_back("share_tether");
  CsvTable roots(dir / "roots.csv", {"V", "re", "im", "mode", "name"});
  CsvTable modes(dir / "modes.csv", mode_columns);
  CsvTable table(dir / "mode_table.csv",
                 {"V", "mode", "name", "re", "im", "damped_freq_hz", "natural_freq_hz",
                  "damping_ratio", "period_s", "time_to_half_s", "time_to_double_s"});
  CsvTable critical(dir / "critical.csv", {"mode", "V", "re", "im", "kind"});
  for (const auto& c : run.crossings[a]) {
    critical.text(c.mode).number(c.V).number(c.root.real()).number(c.root.imag());
    critical.text(c.oscillatory ? "oscillatory" : "divergence");
    critical.end_row();
  }
  CsvTable aero(dir / "aero.csv", with_v(linear::aero_columns(ax.axis)));
  CsvTable springs(dir / "springs.csv", with_v(linear::spring_columns(ax.axis)));
  CsvTable uncoupled(dir / "uncoupled.csv", {"V", "eq", "re", "im"});
  CsvTable tether(dir / "tether.csv",
                  {"V", "x1", "z1", "gamma0_deg", "T0", "gamma1_deg", "T1", "cable_drag"});
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const linear::ModeSet& set = run.modes[a][i];
    const double V = set.V;
    const auto& eq = run.sweep.equilibria[i];
    std::size_t next_mode = 0;  // pt.modes holds the roots with Im >= 0, in root order
    for (std::size_t k = 0; k < static_cast<std::size_t>(set.size()); ++k) {
      const Complex r = set.roots(static_cast<Eigen::Index>(k));
      const std::string& branch = tr.names[static_cast<std::size_t>(tr.branch_of[i][k])];
      const std::string& name = run.names[a][i][k];
      roots.number(V).number(r.real()).number(r.imag()).text(branch).text(name);
      roots.end_row();
      if (r.imag() < 0.0) continue;
      modes.number(V).number(r.real()).number(r.imag());
      if (report) {
        const auto& m = ax.points[i].modes.at(next_mode++);
        modes.number(m.ratio(0).real()).number(m.ratio(0).imag());
        modes.number(m.ratio(1).real() * second_scale).number(m.ratio(1).imag() * second_scale);
      } else if (const auto ratio = sim::tape8_ratios(set, static_cast<int>(k), ax.axis, weights);
                 ratio && ratio->allFinite()) {
        modes.number((*ratio)(0).real()).number((*ratio)(0).imag());
        modes.number((*ratio)(1).real()).number((*ratio)(1).imag());
      } else {  // the mode does not move theta (psi): no tape-8 ratios
        for (int c = 0; c < 4; ++c) modes.text("");
      }
      modes.text(branch).text(name);
      const linear::ModeShares sh = linear::mode_shares(ax.axis, set, static_cast<int>(k));
      for (const double v : sh.balloon) modes.number(v);
      if (!report) modes.number(sh.tether);
      modes.end_row();
      write_mode_table_row(table, V, branch, name, r);
    }
    const auto& t = eq.tether;
    tether.number(V).number(t.x1).number(t.z1).number(t.gamma0 * kDeg).number(t.T0);
    tether.number(t.gamma1 * kDeg).number(t.T1).number(eq.cable.drag_per_length);
    tether.end_row();
    if (!report) continue;
    const auto& pt = ax.points[i];
    aero.number(pt.V);
    for (double v : pt.model.aero) aero.number(v);
    aero.end_row();
    springs.number(pt.V);
    for (double v : pt.model.springs) springs.number(v);
    springs.end_row();
    for (std::size_t k = 0; k < 6; ++k) {
      uncoupled.number(pt.V).text(coords[k / 2]);
      uncoupled.number(pt.uncoupled[k].real()).number(pt.uncoupled[k].imag());
      uncoupled.end_row();
    }
  }
  for (const CsvTable* t : {&roots, &modes, &table, &critical, &tether}) t->write();
  if (report)
    for (const CsvTable* t : {&aero, &springs, &uncoupled}) t->write();
}

}  // namespace

nlohmann::json complex_json(std::complex<double> z) { return {{"re", z.real()}, {"im", z.imag()}}; }

nlohmann::json case_summary(const CaseRun& run, const Axis* axis) {
  using nlohmann::json;
  const CaseConfig& c = run.config;
  json j;
  j["kytoon"] = {{"version", kVersion},
                 {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                                       EIGEN_MINOR_VERSION)},
                 {"boost", fmt::format("{}.{}.{}", BOOST_VERSION / 100000,
                                       BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)}};
  j["case"] = {{"title", c.title}, {"source", c.source}, {"line", c.line}};
  const json params = parameters_json(c);
  json aero = json::object();
  for (auto name : models::AeroModel::names()) {
    const std::string n(name);
    aero[n] = {{"function", c.aero.find(name)->describe()},
               {"given", c.aero_overrides.count(n) > 0}};
  }
  j["inputs"] = {
      {"parameters", params},
      {"aero_about_reference_point", aero},
      {"speeds", run.speeds},
      {"options", options_json(c.options)}};
  j["model"] = run.model;
  json axes = json::array();
  for (const auto& a : run.sweep.axes)
    if (!axis || a.axis == *axis) axes.push_back(linear::axis_name(a.axis));
  j["axes"] = axes;

  // Trim range over the sweep.
  std::size_t imin = 0, imax = 0;
  const auto& eqs = run.sweep.equilibria;
  for (std::size_t i = 0; i < eqs.size(); ++i) {
    if (eqs[i].trim.alpha < eqs[imin].trim.alpha) imin = i;
    if (eqs[i].trim.alpha > eqs[imax].trim.alpha) imax = i;
  }
  if (!eqs.empty())
    j["trim"] = {{"alpha_min_deg", eqs[imin].trim.alpha * kDeg}, {"V_at_min", eqs[imin].V},
                 {"alpha_max_deg", eqs[imax].trim.alpha * kDeg}, {"V_at_max", eqs[imax].V}};

  json least = json::object();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    const auto& ax = run.sweep.axes[a];
    if (axis && ax.axis != *axis) continue;
    const auto& tr = run.tracking[a];
    const auto& sets = run.modes[a];
    std::size_t best_s = 0;
    int best_k = -1;
    for (std::size_t s = 0; s < sets.size(); ++s)
      for (int k = 0; k < sets[s].size(); ++k) {
        const Complex r = sets[s].roots(k);
        if (r.imag() >= 0.0 && (best_k < 0 || r.real() > sets[best_s].roots(best_k).real()))
          best_s = s, best_k = k;
      }
    if (best_k >= 0)
      least[std::string(linear::axis_name(ax.axis))] = {
          {"V", sets[best_s].V},
          {"mode", tr.names[static_cast<std::size_t>(tr.branch_of[best_s][static_cast<std::size_t>(best_k)])]},
          {"name", run.names[a][best_s][static_cast<std::size_t>(best_k)]},
          {"root", complex_json(sets[best_s].roots(best_k))}};
  }
  j["least_stable_root"] = least;

  json crit = json::array();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a)
    for (const auto& cs : run.crossings[a])
      if (!axis || run.sweep.axes[a].axis == *axis)
      crit.push_back({{"axis", linear::axis_name(run.sweep.axes[a].axis)},
                      {"mode", cs.mode},
                      {"V", cs.V},
                      {"root", complex_json(cs.root)},
                      {"kind", cs.oscillatory ? "oscillatory" : "divergence"},
                      {"direction", cs.onset ? "unstable above" : "stable above"}});
  j["critical_speeds"] = crit;
  json refinements = json::object();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a)
    if (!axis || run.sweep.axes[a].axis == *axis)
      refinements[std::string(linear::axis_name(run.sweep.axes[a].axis))] =
          run.tracking[a].refinements;
  j["tracking_refinements"] = refinements;

  json diags = json::array();
  for (const auto& d : run.sweep.diagnostics)
    if (!axis || d.axis.empty() || d.axis == linear::axis_name(*axis))
      diags.push_back({{"code", d.code}, {"axis", d.axis}, {"V", d.speed}, {"message", d.message}});
  j["diagnostics"] = diags;
  return j;
}

void write_case(const CaseRun& run, const fs::path& dir, bool classic) {
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    const auto& ax = run.sweep.axes[a];
    const fs::path sub = dir / std::string(linear::axis_name(ax.axis));
    fs::create_directories(sub);
    write_axis(run, a, sub);
    write_text_file(sub / "summary.json", case_summary(run, &ax.axis).dump(2) + "\n");
    if (classic) write_classic_listings(run.config, run.sweep, ax, sub);
  }
  write_text_file(dir / "summary.json", case_summary(run, nullptr).dump(2) + "\n");
}

std::string terminal_summary(const CaseRun& run, const fs::path& dir) {
  std::string s = fmt::format("{}\n  input {}; results in {}/\n", run.config.title,
                              run.config.source, dir.string());
  if (run.model.contains("description"))
    s += fmt::format("  model: {}\n", run.model["description"].get<std::string>());
  const auto j = case_summary(run, nullptr);
  if (!run.speeds.empty())
    s += fmt::format("  {} wind speeds, {:g} .. {:g} m/s\n", run.speeds.size(), run.speeds.front(),
                     run.speeds.back());
  if (j.contains("trim"))
    s += fmt::format("  trim angle of attack {:.3f} deg (V = {:g} m/s) .. {:.3f} deg (V = {:g} m/s)\n",
                     j["trim"]["alpha_min_deg"].get<double>(), j["trim"]["V_at_min"].get<double>(),
                     j["trim"]["alpha_max_deg"].get<double>(), j["trim"]["V_at_max"].get<double>());
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    const auto& ax = run.sweep.axes[a];
    const std::string name(linear::axis_name(ax.axis));
    const auto& l = j["least_stable_root"][name];
    s += fmt::format("  {}: least-stable root {:.6g} {:+.6g}i 1/s, {}, at V = {:g} m/s", name,
                     l["root"]["re"].get<double>(), l["root"]["im"].get<double>(),
                     linear::describe_mode(l["name"].get<std::string>(), l["mode"].get<std::string>()),
                     l["V"].get<double>());
    std::string crit;
    for (const auto& c : run.crossings[a])
        crit += fmt::format("{}critical speed {:.6f} m/s, mode {} ({}, Im = {:.5g} rad/s, {})",
                            crit.empty() ? "" : "; ", c.V, c.mode,
                            c.oscillatory ? "oscillatory" : "divergence", c.root.imag(),
                            c.onset ? "unstable above" : "stable above");
    if (crit.empty())
      s += l["root"]["re"].get<double>() < 0.0 ? "; stable over the whole sweep\n"
                                               : "; unstable over the whole sweep\n";
    else
      s += "\n    " + crit + "\n";
  }
  if (!run.sweep.diagnostics.empty())
    s += fmt::format("  {} diagnostic message(s): see summary.json (first: {})\n",
                     run.sweep.diagnostics.size(), run.sweep.diagnostics.front().message);
  return s;
}

}  // namespace kytoon::app
