#include "app/sweep_report.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <boost/version.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <exception>
#include <functional>
#include <numbers>
#include <numeric>
#include <utility>

#include "app/classic_listing.h"
#include "app/csv_file.h"
#include "app/hull_input.h"
#include "app/json_writer.h"
#include "app/output_files.h"
#include "app/version.h"
#include "models/parallel.h"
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

// The texts of a speed's V and of the real and imaginary parts of its six roots, which
// roots.csv, modes.csv, mode_table.csv and margins.csv all write (and the other tables V):
// formatted once, before the tables. A root's conjugate takes its partner's texts, the
// imaginary part negated. (A model with more roots has its others formatted where written.)
class SpeedTexts {
 public:
  NumberText V;
  const NumberText& re(std::size_t k) const { return k < 6 ? re_[k] : none_; }
  const NumberText& im(std::size_t k) const { return k < 6 ? im_[k] : none_; }

  static SpeedTexts of(const linear::ModeSet& set) {
    SpeedTexts t;
    t.V = NumberText::of(set.V);
    if (set.size() != 6) return t;
    // Ascending Im: the conjugate of root k (Im < 0) is root 5 - k.
    for (int k = 5; k >= 0; --k) {
      const Complex r = set.roots(k);
      const auto i = static_cast<std::size_t>(k), p = static_cast<std::size_t>(5 - k);
      if (r.imag() < 0.0 && p > i && set.roots(5 - k) == std::conj(r)) {
        t.re_[i] = t.re_[p];
        t.im_[i] = t.im_[p].negated();
      } else {
        t.re_[i] = NumberText::of(r.real());
        t.im_[i] = NumberText::of(r.imag());
      }
    }
    return t;
  }

 private:
  std::array<NumberText, 6> re_, im_;
  static inline const NumberText none_{};
};

// The SpeedTexts of every speed of axis a, on every core.
std::vector<SpeedTexts> speed_texts(const CaseRun& run, std::size_t a) {
  std::vector<SpeedTexts> texts(run.modes[a].size());
  models::parallel_for(texts.size(), 0,
                       [&](std::size_t i) { texts[i] = SpeedTexts::of(run.modes[a][i]); });
  return texts;
}

// One row of mode_table.csv: frequencies, damping ratio, period, and the time to half or
// double amplitude (empty where not defined: period of a real root, halving of a growth).
void write_mode_table_row(CsvTable& t, double V, const std::string& mode,
                          const std::string& name, Complex r, const SpeedTexts& texts,
                          std::size_t k) {
  const double wn = std::abs(r), two_pi = 2.0 * std::numbers::pi;
  t.number(V, texts.V).text(mode).text(name);
  t.number(r.real(), texts.re(k)).number(r.imag(), texts.im(k));
  t.number(r.imag() / two_pi).number(wn / two_pi);
  if (wn > 0.0) t.number(-r.real() / wn); else t.text("");
  if (r.imag() > 0.0) t.number(two_pi / r.imag()); else t.text("");
  if (r.real() < 0.0) t.number(std::log(2.0) / -r.real()); else t.text("");
  if (r.real() > 0.0) t.number(std::log(2.0) / r.real()); else t.text("");
  t.end_row();
}

// How a branch's stability differs on the two sides of an event.
std::string direction_text(bool unstable_below, bool unstable_above) {
  if (unstable_below == unstable_above)
    return unstable_above ? "unstable on both sides" : "stable on both sides";
  return unstable_above ? "unstable above" : "stable above";
}

std::string crossing_kind(const linear::StabilityEvent& e) {
  return e.kind != linear::EventKind::crossing ? "" : e.oscillatory ? "oscillatory" : "divergence";
}

nlohmann::json optional_json(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

void number_or_empty(CsvTable& t, const std::optional<double>& x) {
  if (x) t.number(*x);
  else t.text("");
}

bool is_report_model(const CaseRun& run) {
  return run.model.value("name", std::string("report")) == "report";
}

void write_critical_and_events(const linear::AxisStability& st, const fs::path& dir) {
  CsvTable critical(dir / "critical.csv",
                    {"mode", "V", "re", "im", "kind", "name", "direction", "valid", "reason"});
  CsvTable events(dir / "events.csv",
                  {"event", "V", "kind", "mode", "name", "re", "im", "direction", "below_re",
                   "below_im", "above_re", "above_im", "V_lo", "lo_re", "lo_im", "V_hi", "hi_re",
                   "hi_im", "valid", "reason", "detail"});
  for (std::size_t i = 0; i < st.events.size(); ++i) {
    const auto& e = st.events[i];
    const bool finite_root = e.kind == linear::EventKind::crossing ||
                             e.kind == linear::EventKind::merge ||
                             e.kind == linear::EventKind::split;
    if (e.kind == linear::EventKind::crossing) {
      const auto& b = e.branches.front();
      critical.text(b.mode).number(e.V).number(e.root.real()).number(e.root.imag());
      critical.text(crossing_kind(e)).text(b.name);
      critical.text(direction_text(b.unstable_below, b.unstable_above));
      critical.text(e.valid ? "yes" : "no").text(csv_cell(e.invalid_reason));
      critical.end_row();
    }
    for (const auto& b : e.branches) {
      events.number(static_cast<double>(i + 1)).number(e.V);
      events.text(e.kind == linear::EventKind::crossing
                      ? fmt::format("crossing-{}", crossing_kind(e))
                      : std::string(linear::event_kind_name(e.kind)));
      events.text(b.mode).text(b.name);
      if (finite_root) events.number(e.root.real()).number(e.root.imag());
      else events.text("").text("");
      events.text(direction_text(b.unstable_below, b.unstable_above));
      events.number(b.below.real()).number(b.below.imag()).number(b.above.real()).number(b.above.imag());
      events.number(e.V_lo).number(b.at_lo.real()).number(b.at_lo.imag());
      events.number(e.V_hi).number(b.at_hi.real()).number(b.at_hi.imag());
      events.text(e.valid ? "yes" : "no").text(csv_cell(e.invalid_reason)).text(csv_cell(e.reason));
      events.end_row();
    }
  }
  critical.write();
  events.write();
}

void write_margins(const std::vector<linear::SpeedMargin>& margins,
                   const std::vector<SpeedTexts>& texts, const fs::path& dir) {
  CsvTable t(dir / "margins.csv",
             {"V", "mode", "name", "re", "im", "damping_ratio", "time_to_double_s",
              "time_to_half_s", "nearest_neutral_mode", "nearest_neutral_name",
              "nearest_neutral_re", "nearest_neutral_im", "nearest_neutral_damping_ratio",
              "near_neutral", "valid", "reason"});
  for (std::size_t i = 0; i < margins.size(); ++i) {
    const auto& m = margins[i];
    // The root's texts where it is one of the speed's six.
    static const SpeedTexts kNone{};
    const SpeedTexts& tx = i < texts.size() ? texts[i] : kNone;
    const auto root = [](const linear::MarginMode& r) {
      return r.root >= 0 ? static_cast<std::size_t>(r.root) : std::size_t{6};
    };
    const auto& l = m.least_stable;
    t.number(m.V, tx.V).text(l.mode).text(l.name);
    t.number(l.lambda.real(), tx.re(root(l))).number(l.lambda.imag(), tx.im(root(l)));
    number_or_empty(t, l.damping_ratio);
    number_or_empty(t, m.time_to_double);
    number_or_empty(t, m.time_to_half);
    const auto& nn = m.nearest_neutral;
    if (nn.root >= 0) {
      t.text(nn.mode).text(nn.name);
      t.number(nn.lambda.real(), tx.re(root(nn))).number(nn.lambda.imag(), tx.im(root(nn)));
      number_or_empty(t, nn.damping_ratio);
    } else {
      t.text("").text("").text("").text("").text("");
    }
    t.text(m.near_neutral ? "yes" : "no").text(m.valid ? "yes" : "no").text(csv_cell(m.invalid_reason));
    t.end_row();
  }
  t.write();
}

// The branch (tracked mode) of root k at speed i of axis a.
const std::string& branch_name(const CaseRun& run, std::size_t a, std::size_t i, std::size_t k) {
  const linear::ModeTracking& tr = run.tracking[a];
  return tr.names[static_cast<std::size_t>(tr.branch_of[i][k])];
}

// roots.csv: every root of every speed.
void write_roots(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                 const fs::path& dir) {
  CsvTable roots(dir / "roots.csv", {"V", "re", "im", "mode", "name"});
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const linear::ModeSet& set = run.modes[a][i];
    for (std::size_t k = 0; k < static_cast<std::size_t>(set.size()); ++k) {
      const Complex r = set.roots(static_cast<Eigen::Index>(k));
      roots.number(set.V, texts[i].V);
      roots.number(r.real(), texts[i].re(k)).number(r.imag(), texts[i].im(k));
      roots.text(branch_name(run, a, i, k)).text(run.names[a][i][k]);
      roots.end_row();
    }
  }
  roots.write();
}

// modes.csv: the roots with Im >= 0, their modal ratios and the shares of the motion.
void write_modes(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                 const fs::path& dir) {
  const linear::AxisSweep& ax = run.sweep.axes[a];
  const auto& coords = linear::coordinates(ax.axis);
  const std::string q1(coords[0]), q2(coords[1]);
  // Lateral phi/psi is written in deg/deg (the tape-8 number is rad/deg, see docs).
  const double second_scale = ax.axis == Axis::lateral ? kDeg : 1.0;

  const auto& parts = linear::shape_components(ax.axis);
  const bool report = is_report_model(run);
  const Eigen::Vector3d weights = linear::balloon_mode_weights(ax.axis, run.config.params);
  std::vector<std::string> mode_columns = {
      "V", "re", "im", q1 + "_re", q1 + "_im", q2 + "_re", q2 + "_im", "mode", "name",
      "share_" + std::string(parts[0]), "share_" + std::string(parts[1]),
      "share_" + std::string(parts[2])};
  if (!report) mode_columns.push_back("share_tether");
  CsvTable modes(dir / "modes.csv", mode_columns);
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const linear::ModeSet& set = run.modes[a][i];
    const double V = set.V;
    std::size_t next_mode = 0;  // pt.modes holds the roots with Im >= 0, in root order
    for (std::size_t k = 0; k < static_cast<std::size_t>(set.size()); ++k) {
      const Complex r = set.roots(static_cast<Eigen::Index>(k));
      if (r.imag() < 0.0) continue;
      modes.number(V, texts[i].V);
      modes.number(r.real(), texts[i].re(k)).number(r.imag(), texts[i].im(k));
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
      modes.text(branch_name(run, a, i, k)).text(run.names[a][i][k]);
      const linear::ModeShares sh = linear::mode_shares(ax.axis, set, static_cast<int>(k));
      for (const double v : sh.balloon) modes.number(v);
      if (!report) modes.number(sh.tether);
      modes.end_row();
    }
  }
  modes.write();
}

// mode_table.csv: frequencies, damping and times of the roots with Im >= 0.
void write_mode_table(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                      const fs::path& dir) {
  CsvTable table(dir / "mode_table.csv",
                 {"V", "mode", "name", "re", "im", "damped_freq_hz", "natural_freq_hz",
                  "damping_ratio", "period_s", "time_to_half_s", "time_to_double_s"});
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const linear::ModeSet& set = run.modes[a][i];
    for (std::size_t k = 0; k < static_cast<std::size_t>(set.size()); ++k) {
      const Complex r = set.roots(static_cast<Eigen::Index>(k));
      if (r.imag() < 0.0) continue;
      write_mode_table_row(table, set.V, branch_name(run, a, i, k), run.names[a][i][k], r,
                           texts[i], k);
    }
  }
  table.write();
}

// tether.csv: the tether's equilibrium at each speed.
void write_tether(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                  const fs::path& dir) {
  CsvTable tether(dir / "tether.csv",
                  {"V", "x1", "z1", "gamma0_deg", "T0", "gamma1_deg", "T1", "cable_drag"});
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const double V = run.modes[a][i].V;
    const auto& eq = run.sweep.equilibria[i];
    const auto& t = eq.tether;
    tether.number(V, texts[i].V).number(t.x1).number(t.z1).number(t.gamma0 * kDeg).number(t.T0);
    tether.number(t.gamma1 * kDeg).number(t.T1).number(eq.cable.drag_per_length);
    tether.end_row();
  }
  tether.write();
}

// The 1973 model's own tables (its points; another model has its ModeSets only):
// aero.csv, springs.csv, uncoupled.csv.
// aero.csv or springs.csv: V and one of the model's value lists at each speed.
template <class Values>
void write_point_table(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                       const fs::path& file, const std::vector<std::string_view>& columns,
                       Values values) {
  const linear::AxisSweep& ax = run.sweep.axes[a];
  CsvTable table(file, with_v(columns));
  for (std::size_t i = 0; i < run.modes[a].size(); ++i) {
    const auto& pt = ax.points[i];
    table.number(pt.V, texts[i].V);
    for (double v : values(pt.model)) table.number(v);
    table.end_row();
  }
  table.write();
}

void write_aero(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                const fs::path& dir) {
  write_point_table(run, a, texts, dir / "aero.csv", linear::aero_columns(run.sweep.axes[a].axis),
                    [](const linear::AxisModel& m) -> const auto& { return m.aero; });
}

void write_springs(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                   const fs::path& dir) {
  write_point_table(run, a, texts, dir / "springs.csv", linear::spring_columns(run.sweep.axes[a].axis),
                    [](const linear::AxisModel& m) -> const auto& { return m.springs; });
}

void write_uncoupled(const CaseRun& run, std::size_t a, const std::vector<SpeedTexts>& texts,
                     const fs::path& dir) {
  const linear::AxisSweep& ax = run.sweep.axes[a];
  const auto& coords = linear::coordinates(ax.axis);
  CsvTable uncoupled(dir / "uncoupled.csv", {"V", "eq", "re", "im"});
  for (std::size_t i = 0; i < run.modes[a].size(); ++i)
    for (std::size_t k = 0; k < 6; ++k) {
      const auto& pt = ax.points[i];
      uncoupled.number(pt.V, texts[i].V).text(coords[k / 2]);
      uncoupled.number(pt.uncoupled[k].real()).number(pt.uncoupled[k].imag());
      uncoupled.end_row();
    }
  uncoupled.write();
}

}  // namespace

nlohmann::json complex_json(std::complex<double> z) { return {{"re", z.real()}, {"im", z.imag()}}; }

namespace {

// The trim range over the sweep (null without speeds).
nlohmann::json trim_json(const CaseRun& run) {
  const auto& eqs = run.sweep.equilibria;
  if (eqs.empty()) return nullptr;
  std::size_t imin = 0, imax = 0;
  for (std::size_t i = 0; i < eqs.size(); ++i) {
    if (eqs[i].trim.alpha < eqs[imin].trim.alpha) imin = i;
    if (eqs[i].trim.alpha > eqs[imax].trim.alpha) imax = i;
  }
  return {{"alpha_min_deg", eqs[imin].trim.alpha * kDeg}, {"V_at_min", eqs[imin].V},
          {"alpha_max_deg", eqs[imax].trim.alpha * kDeg}, {"V_at_max", eqs[imax].V}};
}

// The least-stable root over an axis's sweep, and over the speeds where the model holds
// (null if no speed has a root).
nlohmann::json least_stable_json(const std::vector<linear::SpeedMargin>& mg) {
  using nlohmann::json;
  const auto largest = [&](bool valid_only) {
    const linear::SpeedMargin* best = nullptr;
    for (const auto& m : mg)
      if (m.least_stable.root >= 0 && (!valid_only || m.valid) &&
          (!best || m.least_stable.lambda.real() > best->least_stable.lambda.real()))
        best = &m;
    return best;
  };
  const auto least_json = [](const linear::SpeedMargin& m) {
    return json{{"V", m.V},
                {"mode", m.least_stable.mode},
                {"name", m.least_stable.name},
                {"root", complex_json(m.least_stable.lambda)},
                {"valid", m.valid},
                {"invalid_reason", m.invalid_reason}};
  };
  const auto* best = largest(false);
  if (!best) return nullptr;
  json l = least_json(*best);
  const auto* valid_best = largest(true);
  l["where_valid"] = !best->valid && valid_best ? least_json(*valid_best) : json(nullptr);
  return l;
}

}  // namespace

namespace {

// The summary but its "margins" (an entry a speed: margins_json builds them as a json value,
// write_margins_json writes the same text directly).
nlohmann::json summary_without_margins(const CaseRun& run, const Axis* axis) {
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
      {"hull", hull_json(c.hull)},
      {"speeds", run.speeds},
      {"options", options_json(c.options)}};
  j["model"] = run.model;
  json axes = json::array();
  for (const auto& a : run.sweep.axes)
    if (!axis || a.axis == *axis) axes.push_back(linear::axis_name(a.axis));
  j["axes"] = axes;

  if (json t = trim_json(run); !t.is_null()) j["trim"] = std::move(t);

  json least = json::object();
  json crit = json::array(), events = json::array(), intervals = json::array();
  json regions = json::array();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    const auto& ax = run.sweep.axes[a];
    if (axis && ax.axis != *axis) continue;
    const std::string axis_text(linear::axis_name(ax.axis));
    const auto& st = run.stability[a];
    const auto& mg = run.margins[a];

    if (json l = least_stable_json(mg); !l.is_null()) least[axis_text] = std::move(l);

    for (const auto& r : st.invalid_regions)
      regions.push_back({{"axis", axis_text}, {"code", r.code}, {"reason", r.reason},
                         {"lo", r.lo}, {"hi", r.hi}, {"from_lowest", r.from_lowest},
                         {"to_highest", r.to_highest}, {"refined", r.refined}});

    for (std::size_t i = 0; i < st.events.size(); ++i) {
      const auto& e = st.events[i];
      const bool finite_root = e.kind == linear::EventKind::crossing ||
                               e.kind == linear::EventKind::merge ||
                               e.kind == linear::EventKind::split;
      json branches = json::array();
      for (const auto& b : e.branches)
        branches.push_back({{"mode", b.mode}, {"name", b.name},
                            {"below", complex_json(b.below)}, {"above", complex_json(b.above)},
                            {"at_lo", complex_json(b.at_lo)}, {"at_hi", complex_json(b.at_hi)},
                            {"unstable_below", b.unstable_below},
                            {"unstable_above", b.unstable_above},
                            {"direction", direction_text(b.unstable_below, b.unstable_above)}});
      json ev = {{"axis", axis_text},
                 {"event", i + 1},
                 {"kind", linear::event_kind_name(e.kind)},
                 {"V", e.V},
                 {"V_lo", e.V_lo},
                 {"V_hi", e.V_hi},
                 {"root", finite_root ? complex_json(e.root) : json(nullptr)},
                 {"branches", branches},
                 {"detail", e.reason},
                 {"valid", e.valid},
                 {"invalid_reason", e.invalid_reason}};
      if (e.kind == linear::EventKind::crossing) ev["crossing"] = crossing_kind(e);
      if (e.kind == linear::EventKind::through_infinity) ev["offset"] = e.offset;
      events.push_back(ev);
      if (e.kind == linear::EventKind::crossing) {
        const auto& b = e.branches.front();
        crit.push_back({{"axis", axis_text},
                        {"mode", b.mode},
                        {"name", b.name},
                        {"V", e.V},
                        {"root", complex_json(e.root)},
                        {"kind", crossing_kind(e)},
                        {"direction", direction_text(b.unstable_below, b.unstable_above)},
                        {"valid", e.valid},
                        {"invalid_reason", e.invalid_reason}});
      }
    }

    const auto end_json = [](const linear::IntervalEnd& e) {
      return json{{"V", e.V},
                  {"end", linear::end_kind_name(e.kind)},
                  {"mode", e.mode},
                  {"event", e.event >= 0 ? json(e.event + 1) : json(nullptr)},
                  {"valid", e.valid},
                  {"invalid_reason", e.invalid_reason}};
    };
    for (const auto& u : st.intervals) {
      json branches = json::array();
      for (const auto& b : u.branches)
        branches.push_back({{"mode", b.mode}, {"name", b.name}, {"oscillatory", b.oscillatory},
                            {"lo", end_json(b.lo)}, {"hi", end_json(b.hi)}});
      intervals.push_back({{"axis", axis_text}, {"lo", end_json(u.lo)}, {"hi", end_json(u.hi)},
                           {"branches", branches}});
    }
  }
  j["least_stable_root"] = std::move(least);
  j["invalid_regions"] = std::move(regions);
  j["instability_intervals"] = std::move(intervals);
  j["critical_speeds"] = std::move(crit);
  j["events"] = std::move(events);
  j["near_neutral_damping"] = linear::kNearNeutralDamping;
  json refinements = json::object();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a)
    if (!axis || run.sweep.axes[a].axis == *axis)
      refinements[std::string(linear::axis_name(run.sweep.axes[a].axis))] =
          run.tracking[a].refinements;
  j["tracking_refinements"] = std::move(refinements);

  json diags = json::array();
  for (const auto& d : run.sweep.diagnostics)
    if (!axis || d.axis.empty() || d.axis == linear::axis_name(*axis))
      diags.push_back({{"code", d.code}, {"axis", d.axis}, {"V", d.speed}, {"message", d.message}});
  j["diagnostics"] = std::move(diags);
  return j;
}

// The margins of the axes of a summary, one entry a speed.
nlohmann::json margins_json(const CaseRun& run, const Axis* axis) {
  using nlohmann::json;
  json margins = json::array();
  const auto mode_json = [](const linear::MarginMode& m) {
    if (m.root < 0) return json(nullptr);
    json e = json::object();
    e["mode"] = m.mode;
    e["name"] = m.name;
    json& root = e["root"];
    root["re"] = m.lambda.real();
    root["im"] = m.lambda.imag();
    e["damping_ratio"] = optional_json(m.damping_ratio);
    return e;
  };
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    if (axis && run.sweep.axes[a].axis != *axis) continue;
    const std::string axis_text(linear::axis_name(run.sweep.axes[a].axis));
    // One entry a speed: built in place (an initializer list would copy every member).
    for (const auto& m : run.margins[a]) {
      json& e = margins.emplace_back(json::object());
      e["axis"] = axis_text;
      e["V"] = m.V;
      e["least_stable"] = mode_json(m.least_stable);
      e["time_to_double_s"] = optional_json(m.time_to_double);
      e["time_to_half_s"] = optional_json(m.time_to_half);
      e["nearest_neutral"] = mode_json(m.nearest_neutral);
      e["near_neutral"] = m.near_neutral;
      e["valid"] = m.valid;
      e["invalid_reason"] = m.invalid_reason;
    }
  }
  return margins;
}

// The text of margins_json(run, axis) as dump(2) writes it inside the summary, written
// without its tree; the keys in the sorted order of nlohmann's objects.
void write_margins_json(JsonWriter& w, const CaseRun& run, const Axis* axis) {
  const auto mode = [&w](const linear::MarginMode& m) {
    if (m.root < 0) {
      w.null();
      return;
    }
    w.begin_object();
    w.key("damping_ratio").number(m.damping_ratio);
    w.key("mode").string(m.mode);
    w.key("name").string(m.name);
    w.key("root").begin_object();
    w.key("im").number(m.lambda.imag());
    w.key("re").number(m.lambda.real());
    w.end_object();
    w.end_object();
  };
  w.begin_array();
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    if (axis && run.sweep.axes[a].axis != *axis) continue;
    const std::string_view axis_text = linear::axis_name(run.sweep.axes[a].axis);
    for (const auto& m : run.margins[a]) {
      w.begin_object();
      w.key("V").number(m.V);
      w.key("axis").string(axis_text);
      w.key("invalid_reason").string(m.invalid_reason);
      w.key("least_stable");
      mode(m.least_stable);
      w.key("near_neutral").boolean(m.near_neutral);
      w.key("nearest_neutral");
      mode(m.nearest_neutral);
      w.key("time_to_double_s").number(m.time_to_double);
      w.key("time_to_half_s").number(m.time_to_half);
      w.key("valid").boolean(m.valid);
      w.end_object();
    }
  }
  w.end_array();
}

}  // namespace

nlohmann::json case_summary(const CaseRun& run, const Axis* axis) {
  nlohmann::json j = summary_without_margins(run, axis);
  j["margins"] = margins_json(run, axis);
  return j;
}

std::string summary_text(const CaseRun& run, const Axis* axis) {
  nlohmann::json j = summary_without_margins(run, axis);
  j["margins"] = nullptr;  // its place among the sorted keys; written below
  std::string text;
  // About the size of the file: a few hundred bytes of margins a speed.
  text.reserve(8192 + 720 * run.speeds.size() * (axis ? 1 : run.sweep.axes.size()));
  JsonWriter w(text);
  w.begin_object();
  for (const auto& [name, value] : j.items()) {
    w.key(name);
    if (name == "margins") write_margins_json(w, run, axis);
    else w.value(value);
  }
  w.end_object();
  text += '\n';
  return text;
}

namespace {

// One file of the result (a table, a group of small tables, a summary) to be written.
struct WriteTask {
  double bytes;                 // about its size: the largest are started first
  std::function<void()> write;
};

}  // namespace

void write_case(const CaseRun& run, const fs::path& dir, bool classic) {
  std::vector<fs::path> subs;
  for (const auto& ax : run.sweep.axes) {
    subs.push_back(dir / std::string(linear::axis_name(ax.axis)));
    fs::create_directories(subs.back());
  }
  // Every table and every summary is independent of the others: each is a task, and the
  // tasks are shared out over the machine's cores, the largest first (by the bytes a speed
  // of each writes), so that those that end last are small. With one axis the axis's summary
  // is the case's (the same axes, the same diagnostics): one text, one file of two names.
  const bool report = is_report_model(run);
  const double n = static_cast<double>(run.speeds.size());
  const std::size_t axes = run.sweep.axes.size();
  std::vector<std::vector<SpeedTexts>> all_texts;
  for (std::size_t a = 0; a < axes; ++a) all_texts.push_back(speed_texts(run, a));
  std::vector<WriteTask> tasks;  // in the order of the files: that of their errors
  for (std::size_t a = 0; a < axes; ++a) {
    const fs::path& sub = subs[a];
    const std::vector<SpeedTexts>& tx = all_texts[a];
    tasks.push_back({360.0 * n, [&run, &sub, &tx, a] { write_roots(run, a, tx, sub); }});
    tasks.push_back({700.0 * n, [&run, &sub, &tx, a] { write_modes(run, a, tx, sub); }});
    tasks.push_back({500.0 * n, [&run, &sub, &tx, a] { write_mode_table(run, a, tx, sub); }});
    tasks.push_back({180.0 * n + 1000.0, [&run, &sub, &tx, a] {
                       write_critical_and_events(run.stability[a], sub);
                       write_margins(run.margins[a], tx, sub);
                     }});
    tasks.push_back({140.0 * n, [&run, &sub, &tx, a] { write_tether(run, a, tx, sub); }});
    if (report) {
      tasks.push_back({210.0 * n, [&run, &sub, &tx, a] { write_aero(run, a, tx, sub); }});
      tasks.push_back({200.0 * n, [&run, &sub, &tx, a] { write_springs(run, a, tx, sub); }});
      tasks.push_back({290.0 * n, [&run, &sub, &tx, a] { write_uncoupled(run, a, tx, sub); }});
    }
    if (classic)
      tasks.push_back({1000.0 * n, [&run, &sub, a] {
                         write_classic_listings(run.config, run.sweep, run.sweep.axes[a], sub);
                       }});
    if (axes > 1)
      tasks.push_back({700.0 * n, [&run, &sub, a] {
                         write_text_file(sub / "summary.json",
                                         summary_text(run, &run.sweep.axes[a].axis));
                       }});
  }
  tasks.push_back({700.0 * n * static_cast<double>(axes), [&] {
                     const std::string whole = summary_text(run, nullptr);
                     write_text_file(dir / "summary.json", whole);
                     if (axes == 1)
                       write_second_name(dir / "summary.json", subs[0] / "summary.json", whole);
                   }});
  std::vector<std::size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return tasks[x].bytes > tasks[y].bytes;
  });
  // When tasks fail, the error reported is that of the first failing file in file order
  // (whatever the order they ran in).
  std::vector<std::exception_ptr> errors(tasks.size());
  models::parallel_for(order.size(), 0, [&](std::size_t i) {
    try {
      tasks[order[i]].write();
    } catch (...) {
      errors[order[i]] = std::current_exception();
    }
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

namespace {

constexpr const char* kNotValidHere = "  [model not valid here]";

// A speed to the refinement's 1e-6 m/s, without trailing zeros: 22.361694, 26.515272, 3.
std::string vtext(double V) {
  std::string t = fmt::format("{:.6f}", V);
  while (t.back() == '0') t.pop_back();
  if (t.back() == '.') t.pop_back();
  return t;
}

std::string root_text(Complex r) {
  return r.imag() == 0.0 ? fmt::format("{:.5g}", r.real())
                         : fmt::format("{:.5g} {:+.5g}i", r.real(), r.imag());
}

std::string region_text(const linear::InvalidRegion& r) {
  std::string where;
  if (r.from_lowest && r.to_highest) where = "over the whole sweep";
  else if (r.from_lowest) where = fmt::format("{} {} m/s", r.refined ? "below" : "up to", vtext(r.hi));
  else if (r.to_highest) where = fmt::format("{} {} m/s", r.refined ? "above" : "from", vtext(r.lo));
  else where = fmt::format("from {} to {} m/s", vtext(r.lo), vtext(r.hi));
  return fmt::format("model not valid {}: {}", where, r.reason);
}

std::string end_text(const linear::IntervalEnd& e, const std::vector<double>& speeds) {
  if (e.kind == linear::EndKind::sweep_end)
    return fmt::format("the {} speed ({} m/s)", !speeds.empty() && e.V == speeds.front() ? "first" : "last",
                       vtext(e.V));
  const char* what = e.kind == linear::EndKind::crossing           ? "a crossing"
                     : e.kind == linear::EndKind::through_infinity ? "through infinity"
                     : e.kind == linear::EndKind::merge            ? "a merge"
                     : e.kind == linear::EndKind::split            ? "a split"
                                                                   : "not classified";
  return fmt::format("{} m/s ({})", vtext(e.V), what);
}

std::string ends_mark(const linear::IntervalEnd& lo, const linear::IntervalEnd& hi) {
  if (!lo.valid && !hi.valid) return kNotValidHere;
  if (!lo.valid) return fmt::format("  [model not valid at {} m/s]", vtext(lo.V));
  if (!hi.valid) return fmt::format("  [model not valid at {} m/s]", vtext(hi.V));
  return "";
}

std::string branch_text(const linear::BranchInterval& b) {
  return fmt::format("{}, {}", linear::describe_mode(b.name, b.mode),
                     b.oscillatory ? "oscillatory" : "a real root");
}

// The roots of an event's branches on one side: "a real root 2614.3", "real roots 2614.3 and
// -2618.6", "a complex pair -2.1264 +- 2616.5i".
std::string side_text(const std::vector<Complex>& roots) {
  if (roots.size() == 2 && roots[0].imag() != 0.0 && std::abs(roots[0] - std::conj(roots[1])) <=
                                                          1e-9 * std::abs(roots[0]))
    return fmt::format("a complex pair {:.5g} +- {:.5g}i", roots[0].real(), std::abs(roots[0].imag()));
  std::string t;
  bool all_real = true;
  for (std::size_t i = 0; i < roots.size(); ++i) {
    all_real = all_real && roots[i].imag() == 0.0;
    t += i == 0 ? "" : i + 1 == roots.size() ? " and " : ", ";
    t += root_text(roots[i]);
  }
  return fmt::format("{}{}", all_real ? (roots.size() == 1 ? "a real root " : "real roots ") : "roots ", t);
}

std::string event_text(const linear::StabilityEvent& e) {
  using linear::EventKind;
  const auto& b0 = e.branches.front();
  std::string t;
  std::vector<std::string> who;
  for (const auto& b : e.branches) who.push_back(linear::describe_mode(b.name, b.mode));
  const auto joined = [&]() {
    std::string w;
    for (std::size_t i = 0; i < who.size(); ++i) {
      w += i == 0 ? "" : i + 1 == who.size() ? " and " : ", ";
      w += who[i];
    }
    return w;
  };
  switch (e.kind) {
    case EventKind::crossing:
      t = fmt::format("critical speed {} m/s: {}, ", vtext(e.V), who[0]);
      t += e.oscillatory ? fmt::format("oscillatory (Hopf), Im = {:.5g} rad/s", e.root.imag())
                         : std::string("divergence (a real root through 0)");
      t += ", " + direction_text(b0.unstable_below, b0.unstable_above);
      break;
    case EventKind::through_infinity: {
      std::vector<Complex> at_lo, below, above, at_hi;
      for (const auto& b : e.branches) {
        at_lo.push_back(b.at_lo), below.push_back(b.below);
        above.push_back(b.above), at_hi.push_back(b.at_hi);
      }
      // "real roots 1.5 and -6.2 at 26 m/s, 2614 and -2618 just below": the kind once if it
      // is the same on both.
      const auto pair_text = [](const std::vector<Complex>& far, const std::string& where_far,
                                const std::vector<Complex>& near, const std::string& where_near,
                                bool near_first) {
        std::string a = side_text(near_first ? near : far), b = side_text(near_first ? far : near);
        for (const char* kind : {"a real root ", "real roots ", "a complex pair ", "roots "})
          if (a.rfind(kind, 0) == 0 && b.rfind(kind, 0) == 0) {
            b = b.substr(std::string_view(kind).size());
            break;
          }
        return fmt::format("{} {}, {} {}", a, near_first ? where_near : where_far, b,
                           near_first ? where_far : where_near);
      };
      t = fmt::format("{} m/s: {} {} through infinity, not a crossing: {}{}\n      below: {}; "
                      "above: {}",
                      vtext(e.V), joined(), e.branches.size() == 1 ? "passes" : "pass", e.reason,
                      e.valid ? "" : kNotValidHere,
                      pair_text(at_lo, fmt::format("at {} m/s", vtext(e.V_lo)), below, "just below", false),
                      pair_text(at_hi, fmt::format("at {} m/s", vtext(e.V_hi)), above, "just above", true));
      for (const auto& b : e.branches)
        if (b.unstable_below != b.unstable_above)
          t += fmt::format("; {} {}", b.mode, b.unstable_above ? "stable below, unstable above"
                                                              : "unstable below, stable above");
      return t;
    }
    case EventKind::merge:
    case EventKind::split:
      t = fmt::format("{} m/s: {} {} at {:.5g} 1/s, not a crossing ({})", vtext(e.V), joined(),
                      e.kind == EventKind::merge ? "merge into a complex pair"
                                                 : "split into two real roots",
                      e.root.real(), direction_text(b0.unstable_below, b0.unstable_above));
      break;
    case EventKind::unresolved:
      t = fmt::format("{} m/s: {}: a change of stability not classified: {}", vtext(e.V), who[0],
                      e.reason);
      break;
  }
  if (!e.valid) t += kNotValidHere;
  return t;
}

std::string margin_mode_text(const linear::MarginMode& m) {
  return linear::describe_mode(m.name, m.mode);
}

// "near neutral: sway (lat-2) damping ratio 0.00077 at 3 m/s, below 0.01": the smallest
// |damping ratio| of the near-neutral speeds where the model holds (else of all, marked);
// "" if there is none.
std::string near_neutral_text(const std::vector<linear::SpeedMargin>& margins) {
  const linear::SpeedMargin* best = nullptr;
  for (const bool valid_only : {true, false}) {
    for (const auto& m : margins)
      if (m.near_neutral && (!valid_only || m.valid) &&
          (!best || std::abs(*m.nearest_neutral.damping_ratio) <
                        std::abs(*best->nearest_neutral.damping_ratio)))
        best = &m;
    if (best) break;
  }
  if (!best) return "";
  return fmt::format("near neutral: {} damping ratio {:.2g} at {:g} m/s, below {:g}{}",
                     margin_mode_text(best->nearest_neutral), *best->nearest_neutral.damping_ratio,
                     best->V, linear::kNearNeutralDamping, best->valid ? "" : kNotValidHere);
}

}  // namespace

std::string terminal_summary(const CaseRun& run, const fs::path& dir) {
  std::string s = fmt::format("{}\n  input {}; results in {}/\n", run.config.title,
                              run.config.source, dir.string());
  if (run.model.contains("description"))
    s += fmt::format("  model: {}\n", run.model["description"].get<std::string>());
  if (!run.speeds.empty())
    s += fmt::format("  {} wind speeds, {:g} .. {:g} m/s\n", run.speeds.size(), run.speeds.front(),
                     run.speeds.back());
  if (const nlohmann::json t = trim_json(run); !t.is_null())
    s += fmt::format("  trim angle of attack {:.3f} deg (V = {:g} m/s) .. {:.3f} deg (V = {:g} m/s)\n",
                     t["alpha_min_deg"].get<double>(), t["V_at_min"].get<double>(),
                     t["alpha_max_deg"].get<double>(), t["V_at_max"].get<double>());
  for (std::size_t a = 0; a < run.sweep.axes.size(); ++a) {
    const auto& ax = run.sweep.axes[a];
    const auto& st = run.stability[a];
    const std::string name(linear::axis_name(ax.axis));
    s += fmt::format("  {}:\n", name);
    // Where the model does not hold comes first: everything below is read against it.
    for (const auto& r : st.invalid_regions) s += fmt::format("    {}\n", region_text(r));
    const std::string near = near_neutral_text(run.margins[a]);
    if (st.intervals.empty()) {
      s += fmt::format("    stable over the whole sweep{}{}\n", near.empty() ? "" : "; ", near);
    } else {
      for (const auto& u : st.intervals) {
        s += fmt::format("    unstable from {} to {}", end_text(u.lo, run.speeds),
                         end_text(u.hi, run.speeds));
        if (u.branches.size() == 1) {
          s += fmt::format(": {}{}\n", branch_text(u.branches.front()), ends_mark(u.lo, u.hi));
          continue;
        }
        s += fmt::format("{}\n", ends_mark(u.lo, u.hi));
        for (const auto& b : u.branches)
          s += fmt::format("      {}: from {} to {}\n", branch_text(b), end_text(b.lo, run.speeds),
                           end_text(b.hi, run.speeds));
      }
    }
    for (const auto& e : st.events) s += fmt::format("    {}\n", event_text(e));
    const nlohmann::json l = least_stable_json(run.margins[a]);
    if (!l.is_null()) {
      // "0.289694 +2.17115i 1/s, swing (long-1), at V = 51 m/s" (a real root without "+0i").
      const auto least_text = [](const nlohmann::json& x) {
        const double re = x["root"]["re"].get<double>(), im = x["root"]["im"].get<double>();
        return fmt::format("{} 1/s, {}, at V = {:g} m/s",
                           im == 0.0 ? fmt::format("{:.6g}", re) : fmt::format("{:.6g} {:+.6g}i", re, im),
                           linear::describe_mode(x["name"].get<std::string>(), x["mode"].get<std::string>()),
                           x["V"].get<double>());
      };
      s += "    least-stable root " + least_text(l);
      if (!l["valid"].get<bool>()) {
        s += kNotValidHere;
        if (const auto& w = l["where_valid"]; !w.is_null()) s += "; where it holds " + least_text(w);
      }
      s += "\n";
    }
    if (!st.intervals.empty() && !near.empty()) s += fmt::format("    {}\n", near);
  }
  // The diagnostics by code: how many speeds, over which range.
  std::vector<std::string> codes;
  for (const auto& d : run.sweep.diagnostics)
    if (std::find(codes.begin(), codes.end(), d.code) == codes.end()) codes.push_back(d.code);
  if (!codes.empty()) {
    std::string list;
    for (const auto& code : codes) {
      std::size_t count = 0;
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& d : run.sweep.diagnostics)
        if (d.code == code) ++count, lo = std::min(lo, d.speed), hi = std::max(hi, d.speed);
      list += fmt::format("{}{} ({} at {})", list.empty() ? "" : "; ", code, count,
                          lo == hi ? fmt::format("{:g} m/s", lo) : fmt::format("{:g} .. {:g} m/s", lo, hi));
    }
    s += fmt::format("  {} diagnostic message(s) in summary.json: {}\n", run.sweep.diagnostics.size(), list);
  }
  return s;
}

}  // namespace kytoon::app
