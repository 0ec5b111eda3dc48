#include "app/scenario_file.h"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <numbers>
#include <toml++/toml.h>

#include "app/input_text.h"
#include "app/toml_reader.h"
#include "app/namelist_deck.h"
#include "models/errors.h"
#include "app/simulate_command.h"
#include "render/balloon_outline.h"
#include "sim/simulation.h"

namespace kytoon::app {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr std::size_t kMaxCases = 1000;  // [[case]] tables of one scenario
constexpr std::size_t kMaxHullStations = 1000;  // [s, r] pairs of a [hull] profile

struct Reader : TomlReader {
  void read_parameters(const toml::table& t, const std::string& where, CaseConfig& c) const {
    for (auto&& [k, v] : t) {
      const std::string name(k.str());
      const auto* info = models::find_parameter(name);
      if (!info)
        throw InputError(file, static_cast<int>(k.source().begin.line), where + "." + name,
                         fmt::format("unknown NAMELIST variable; did you mean '{}'?",
                                     models::nearest_parameter_name(name)));
      const double x = number(v, std::string(info->name));
      if (const std::string what = models::check_parameter_value(*info, x); !what.empty())
        fail(v, std::string(info->name), what);  // the NAMELIST name, as decks and --set
      models::set_parameter(c.params, *info, x);
      c.set_at[std::string(info->name)] = line_of(v);
    }
  }

  void read_speeds(const toml::table& t, const std::string& where, CaseConfig& c) const {
    check_keys(t, where, {"vmin", "delv", "nvel", "list"});
    const bool has_range = t.contains("vmin") || t.contains("delv") || t.contains("nvel");
    if (const auto* l = t.get("list")) {
      if (has_range)
        fail(*l, where + ".list", "give either list or vmin/delv/nvel, not both");
      c.speed_list = numbers(*l, where + ".list", static_cast<std::size_t>(models::kMaxSpeeds));
      const auto* a = l->as_array();
      for (std::size_t i = 0; i < a->size(); ++i)
        number_in(*a->get(i), fmt::format("{}.list[{}]", where, i), 0.0, models::kMaxWindSpeed,
                  true, "a wind speed in m/s");
      c.set_at["speeds.list"] = line_of(*l);
      return;
    }
    c.speed_list.reset();
    for (auto [key, name] : {std::pair{"vmin", "VMIN"}, std::pair{"delv", "DELV"},
                             std::pair{"nvel", "NVEL"}})
      if (const auto* n = t.get(key)) {
        const double x = number(*n, name);
        const auto& info = *models::find_parameter(name);
        if (const std::string what = models::check_parameter_value(info, x); !what.empty())
          fail(*n, name, what);  // the NAMELIST name, as validate_case() names it
        models::set_parameter(c.params, info, x);
        c.set_at[name] = line_of(*n);
      }
  }

  // One option: a string naming one of `choices` (the first is the default).
  template <class E>
  void read_choice(const toml::table& t, const std::string& where, const char* key,
                   std::initializer_list<std::pair<const char*, E>> choices, E& out) const {
    const auto* n = t.get(key);
    if (!n) return;
    const std::string s = string(*n, where + "." + key);
    std::string names;
    for (const auto& [name, value] : choices) {
      if (s == name) {
        out = value;
        return;
      }
      names += fmt::format("{}\"{}\"", names.empty() ? "" : " or ", name);
    }
    fail(*n, where + "." + key, fmt::format("expected {}, got \"{}\"", names, s));
  }

  void read_options(const toml::table& t, const std::string& where, CaseConfig& c) const {
    if (const auto* n = t.get("lateral_drag"))
      fail(*n, where + ".lateral_drag",
           "there is no such option: the lateral equations follow the axes of the aerodynamic "
           "data, aero_axes = \"stability\" (the report's, default) or \"wind\"");
    check_keys(t, where, {"cm_alphadot", "aero_axes", "pitch_rate_drag"});
    read_choice(t, where, "cm_alphadot",
                {std::pair{"listing", linear::CmAlphadotFactor::listing},
                 std::pair{"equation", linear::CmAlphadotFactor::equation}},
                c.options.cm_alphadot);
    read_aero_axes(t, where, c.options.aero_axes);
    read_choice(t, where, "pitch_rate_drag",
                {std::pair{"listing", linear::PitchRateDrag::listing},
                 std::pair{"reference_point", linear::PitchRateDrag::reference_point}},
                c.options.pitch_rate_drag);
  }

  void read_aero_axes(const toml::table& t, const std::string& where,
                      linear::AeroAxes& out) const {
    read_choice(t, where, "aero_axes",
                {std::pair{"stability", linear::AeroAxes::stability},
                 std::pair{"wind", linear::AeroAxes::wind}},
                out);
  }

  // alpha0 in rad, or alpha0_deg in degrees (same for arrays: alpha / alpha_deg).
  double angle(const toml::table& t, const std::string& where, const char* rad_key) const {
    const std::string deg_key = std::string(rad_key) + "_deg";
    const auto* r = t.get(rad_key);
    const auto* d = t.get(deg_key);
    if (r && d) fail(*d, where + "." + deg_key, fmt::format("give {} or {}, not both", rad_key, deg_key));
    if (r) return number(*r, where + "." + rad_key);
    if (d) return number(*d, where + "." + deg_key) * kRad;
    return 0.0;
  }

  void read_aero(const toml::table& t, const std::string& where, CaseConfig& c) const {
    for (auto&& [k, v] : t) {
      const std::string name(k.str()), key = where + "." + name;
      models::Coefficient* coef = c.aero.find(name);
      if (!coef)
        throw InputError(file, static_cast<int>(k.source().begin.line), key,
                         fmt::format("unknown coefficient; did you mean '{}'? (valid: {})",
                                     models::nearest_word(name, models::AeroModel::names()),
                                     fmt::join(models::AeroModel::names(), ", ")));
      const toml::table& ct = table(v, key);
      const auto* kind_node = ct.get("kind");
      if (!kind_node) fail(v, key + ".kind", "missing: expected \"polynomial\", \"sine\" or \"table\"");
      const std::string kind = string(*kind_node, key + ".kind");
      if (kind == "polynomial") {
        check_keys(ct, key, {"kind", "alpha0", "alpha0_deg", "coefficients"});
        const auto* cs = ct.get("coefficients");
        if (!cs) fail(ct, key + ".coefficients", "missing: expected an array of numbers (per rad^k)");
        try {
          *coef = models::Coefficient::polynomial(
              angle(ct, key, "alpha0"),
              numbers(*cs, key + ".coefficients", models::kMaxPolynomialTerms));
        } catch (const std::invalid_argument& e) {
          fail(v, key, e.what());
        }
      } else if (kind == "sine") {
        check_keys(ct, key, {"kind", "offset", "amplitude", "multiple"});
        const auto get = [&](const char* n, double dflt) {
          const auto* x = ct.get(n);
          return x ? number(*x, key + "." + n) : dflt;
        };
        *coef = models::Coefficient::sine(get("offset", 0.0), get("amplitude", 0.0),
                                          get("multiple", 1.0));  // finite: number()
      } else if (kind == "table") {
        check_keys(ct, key, {"kind", "alpha", "alpha_deg", "values", "interpolant"});
        const auto* a = ct.get("alpha");
        const auto* ad = ct.get("alpha_deg");
        const auto* vals = ct.get("values");
        if (!(a || ad)) fail(ct, key + ".alpha_deg", "missing: expected the table's angles");
        if (a && ad) fail(*ad, key + ".alpha_deg", "give alpha or alpha_deg, not both");
        if (!vals) fail(ct, key + ".values", "missing: expected the table's values");
        std::vector<double> alpha = a ? numbers(*a, key + ".alpha", models::kMaxTablePoints)
                                      : numbers(*ad, key + ".alpha_deg", models::kMaxTablePoints);
        if (ad)
          for (double& x : alpha) x *= kRad;
        auto interpolant = models::Interpolant::makima;
        if (const auto* in = ct.get("interpolant")) {
          const std::string s = string(*in, key + ".interpolant");
          if (s == "pchip")
            interpolant = models::Interpolant::pchip;
          else if (s != "makima")
            fail(*in, key + ".interpolant",
                 fmt::format("expected \"makima\" or \"pchip\", got \"{}\"", s));
        }
        try {
          *coef = models::Coefficient::table(
              std::move(alpha), numbers(*vals, key + ".values", models::kMaxTablePoints),
              interpolant);
        } catch (const std::invalid_argument& e) {
          fail(v, key, e.what());
        }
      } else {
        fail(*kind_node, key + ".kind",
             fmt::format("expected \"polynomial\", \"sine\" or \"table\", got \"{}\"", kind));
      }
      c.aero_overrides[name] = coef->describe();
    }
  }

  void read_axes(const toml::node& n, const std::string& key, CaseConfig& c) const {
    const auto* a = n.as_array();
    std::vector<std::string> names;
    if (a) {
      for (std::size_t i = 0; i < a->size(); ++i)
        names.push_back(string(*a->get(i), fmt::format("{}[{}]", key, i)));
    } else {
      names.push_back(string(n, key));
    }
    c.axes.clear();
    c.axes_line = line_of(n);
    for (const auto& s : names) {
      if (s == "longitudinal")
        c.axes.push_back(linear::Axis::longitudinal);
      else if (s == "lateral")
        c.axes.push_back(linear::Axis::lateral);
      else if (s == "both") {
        c.axes.push_back(linear::Axis::longitudinal);
        c.axes.push_back(linear::Axis::lateral);
      } else {
        fail(n, key, fmt::format("expected \"longitudinal\", \"lateral\" or \"both\", got \"{}\"", s));
      }
    }
  }

  void read_simulation(const toml::table& t, const std::string& where, CaseConfig& c) const {
    check_keys(t, where,
               {"speed", "duration", "output_interval", "tether_interval", "tether", "nodes",
                "added_mass", "rtol", "atol", "ea", "axial_damping", "hull_contact", "munk_moment",
                "rates_at_reference_point", "aero_axes", "disturbance"});
    auto& s = c.simulation;
    // Ranges: docs/scenario.md, "Limits".
    const auto num = [&](const char* key, std::optional<double>& out, double lo, double hi,
                         bool lo_open, std::string_view what) {
      if (const auto* n = t.get(key)) {
        out = number_in(*n, where + "." + key, lo, hi, lo_open, what);
        s.set_at[key] = line_of(*n);
      }
    };
    num("speed", s.speed, 0.0, models::kMaxWindSpeed, true, "a wind speed in m/s");
    // The same ranges as kytoon simulate's options (app/simulate_command.cc).
    num("duration", s.duration, 0.0, sim::kMaxDuration, true, "a duration in s");
    num("output_interval", s.output_interval, 0.0, sim::kMaxDuration, true, "an interval in s");
    num("tether_interval", s.tether_interval, 0.0, sim::kMaxDuration, true, "an interval in s");
    num("rtol", s.rtol, 0.0, 0.1, true, "a relative tolerance");
    num("atol", s.atol, 0.0, 1.0, true, "an absolute tolerance");
    num("ea", s.ea, 0.0, 1e12, true, "an axial stiffness EA in N");
    num("axial_damping", s.axial_damping, 0.0, 1e12, false, "an axial damping in N s");
    if (const auto* n = t.get("atol"); n && !(number(*n, where + ".atol") < 1.0))
      fail(*n, where + ".atol", "expected an absolute tolerance in (0, 1), got 1");
    const sim::SimulationConfig defaults;
    const double duration = s.duration.value_or(defaults.duration);
    if (const double interval = s.output_interval.value_or(defaults.output_interval);
        !(duration / interval <= static_cast<double>(sim::kMaxSamples))) {
      const char* at = t.contains("output_interval") ? "output_interval" : "duration";
      fail(*t.get(at), where + "." + at,
           fmt::format("a duration of {:g} s in steps of {:g} s is {:.3g} samples; at most {} "
                       "are allowed",
                       duration, interval, duration / interval, sim::kMaxSamples));
    }
    if (const auto* n = t.get("nodes")) {
      const double x = number_in(*n, where + ".nodes", 2.0, kMaxTetherSegments, false,
                                 "an integer number of tether segments");
      if (x != std::floor(x))
        fail(*n, where + ".nodes",
             fmt::format("expected an integer number of tether segments, got {:g}", x));
      s.nodes = static_cast<int>(x);
      s.set_at["nodes"] = line_of(*n);
    }
    const auto choice = [&](const char* key, std::initializer_list<std::string_view> allowed,
                            std::optional<std::string>& out) {
      if (const auto* n = t.get(key)) {
        const std::string v = string(*n, where + "." + key);
        bool ok = false;
        for (auto a : allowed) ok = ok || a == v;
        if (!ok)
          fail(*n, where + "." + key,
               fmt::format("expected one of {}, got \"{}\"", fmt::join(allowed, ", "), v));
        out = v;
      }
    };
    choice("tether", {"quasi-static", "dynamic"}, s.tether);
    choice("added_mass", {"report", "body"}, s.added_mass);
    const auto flag = [&](const char* key, std::optional<bool>& out) {
      if (const auto* n = t.get(key)) {
        const auto b = n->value_exact<bool>();
        if (!b) fail(*n, where + "." + key, "expected true or false");
        out = *b;
      }
    };
    flag("hull_contact", s.hull_contact);
    flag("munk_moment", s.munk_moment);
    flag("rates_at_reference_point", s.rates_at_reference_point);
    if (t.contains("aero_axes")) {
      linear::AeroAxes axes = linear::AeroAxes::stability;
      read_aero_axes(t, where, axes);
      s.aero_axes = axes;
      s.set_at["aero_axes"] = line_of(*t.get("aero_axes"));
    }
    if (const auto* n = t.get("disturbance")) {
      const std::string w = where + ".disturbance";
      const toml::table& d = table(*n, w);
      check_keys(d, w, {"pitch_deg", "yaw_deg", "roll_deg", "gust", "offset"});
      const auto dnum = [&](const char* key, std::optional<double>& out, double limit,
                            std::string_view what) {
        if (const auto* x = d.get(key)) {
          out = number_in(*x, w + "." + key, -limit, limit, false, what);
          s.set_at[std::string("disturbance.") + key] = line_of(*x);
        }
      };
      dnum("pitch_deg", s.pitch_deg, 90.0, "an angle in deg");
      dnum("yaw_deg", s.yaw_deg, 180.0, "an angle in deg");
      dnum("roll_deg", s.roll_deg, 90.0, "an angle in deg");
      dnum("gust", s.gust, models::kMaxWindSpeed, "a change of the wind speed in m/s");
      if (const auto* x = d.get("offset")) {
        auto v = numbers(*x, w + ".offset", 3);
        if (v.size() != 3) fail(*x, w + ".offset", "expected 3 numbers [dx, dy, dz] in m");
        for (std::size_t i = 0; i < 3; ++i)
          number_in(*x->as_array()->get(i), fmt::format("{}.offset[{}]", w, i), -1e4, 1e4, false,
                    "a displacement in m");
        s.offset = v;
        s.set_at["disturbance.offset"] = line_of(*x);
      }
    }
  }

  // [hull]: profile = [[s, r], ...] from the nose to the tail, optional reference_station.
  void read_hull(const toml::table& t, const std::string& where, CaseConfig& c) const {
    check_keys(t, where, {"profile", "reference_station"});
    const auto* n = t.get("profile");
    if (!n)
      fail(t, where + ".profile",
           "missing: expected the hull's half-profile, an array of [s, r] pairs in m (station "
           "aft of the nose, radius), from [0, 0] at the nose to the tail");
    const std::string key = where + ".profile";
    const auto* a = n->as_array();
    if (!a) fail(*n, key, fmt::format("expected an array of [s, r] pairs, got {}", type_name(*n)));
    if (a->size() > kMaxHullStations)
      fail(*n, key, fmt::format("{} stations; at most {} are allowed", a->size(), kMaxHullStations));
    HullTable h;
    h.line = line_of(*n);
    std::vector<render::HullStation> stations;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string k = fmt::format("{}[{}]", key, i);
      const auto* pair = a->get(i)->as_array();
      if (!pair || pair->size() != 2)
        fail(*a->get(i), k, "expected a pair [s, r]: the station aft of the nose and the radius, m");
      const double s = number(*pair->get(0), k + "[0]"), r = number(*pair->get(1), k + "[1]");
      h.profile.push_back({s, r});
      stations.push_back({s, r});
    }
    std::optional<std::size_t> bad;
    if (const auto problem = render::hull_table_problem(stations, &bad))
      fail(bad ? *a->get(*bad) : *n, bad ? fmt::format("{}[{}]", key, *bad) : key, *problem);
    if (const auto* rs = t.get("reference_station"))
      h.reference_station = number_in(*rs, where + ".reference_station", 0.0,
                                      stations.back().s, false,
                                      "a station in m between the nose and the tail");
    c.hull = std::move(h);
  }

  // The settings common to the top level and to each [[case]].
  void read_settings(const toml::table& t, const std::string& where, CaseConfig& c) const {
    const auto sub = [&](const char* k) { return where.empty() ? std::string(k) : where + "." + k; };
    if (const auto* n = t.get("title")) c.title = string(*n, sub("title"));
    if (const auto* n = t.get("axes")) read_axes(*n, sub("axes"), c);
    if (const auto* n = t.get("parameters")) read_parameters(table(*n, sub("parameters")), sub("parameters"), c);
    if (const auto* n = t.get("speeds")) read_speeds(table(*n, sub("speeds")), sub("speeds"), c);
    if (const auto* n = t.get("options")) read_options(table(*n, sub("options")), sub("options"), c);
    if (const auto* n = t.get("aero")) read_aero(table(*n, sub("aero")), sub("aero"), c);
    if (const auto* n = t.get("simulation"))
      read_simulation(table(*n, sub("simulation")), sub("simulation"), c);
    if (const auto* n = t.get("hull")) read_hull(table(*n, sub("hull")), sub("hull"), c);
  }
};

}  // namespace

namespace {

std::vector<CaseConfig> read_root(const toml::table& root, const std::string& file) {
  const Reader r{{file}};
  r.check_keys(root, "",
               {"title", "axes", "parameters", "speeds", "options", "aero", "simulation", "hull",
                "case"});
  CaseConfig base;
  base.source = file;
  base.line = 1;
  base.axes = {linear::Axis::longitudinal, linear::Axis::lateral};
  r.read_settings(root, "", base);
  if (base.title.empty()) base.title = file;

  const auto* cases = root.get("case");
  if (!cases) return {base};
  const auto* arr = cases->as_array();
  if (!arr || !arr->is_array_of_tables())
    r.fail(*cases, "case", "expected an array of tables: write each case as [[case]]");
  if (arr->size() > kMaxCases)
    r.fail(*cases, "case", fmt::format("{} cases; a scenario may hold at most {}", arr->size(),
                                       kMaxCases));
  std::vector<CaseConfig> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& t = *arr->get(i)->as_table();
    const std::string where = fmt::format("case[{}]", i + 1);
    r.check_keys(t, where, {"title", "axes", "parameters", "speeds", "options", "aero", "simulation",
                           "hull"});
    CaseConfig c = base;
    c.line = line_of(t);
    c.title = fmt::format("{} - case {}", base.title, i + 1);
    r.read_settings(t, where, c);
    out.push_back(std::move(c));
  }
  if (out.empty()) r.fail(*cases, "case", "the [[case]] array is empty");
  return out;
}

// The tables a key override may set a value in, and whether a missing one is created.
bool creatable_table(std::string_view name) {
  return name == "parameters" || name == "options" || name == "simulation" || name == "speeds";
}

// Sets `o` in `t` (the chosen case's table, or the top level's; `fallback`, if not null, the
// top level, where an aero table of a case without its own is found). InputError with no
// file, naming the key, if the path is not one a scenario has.
void set_override(toml::table& t, toml::table* fallback, const KeyOverride& o) {
  const auto fail = [&](const std::string& what) { throw InputError("", 0, o.key, what); };
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = o.key.find('.', start);
    parts.push_back(o.key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts)
    if (p.empty()) fail("expected a key path such as parameters.CLC or aero.CD.coefficients[0]");
  // An element of an array at the end: NAME[k].
  std::string last = parts.back();
  std::optional<std::size_t> element;
  if (const auto open = last.find('['); open != std::string::npos) {
    std::size_t k = 0, i = open + 1;
    bool digits = false;
    for (; i < last.size() && last[i] >= '0' && last[i] <= '9'; ++i, digits = true)
      k = std::min<std::size_t>(k * 10 + static_cast<std::size_t>(last[i] - '0'), 1u << 30);
    if (!digits || i + 1 != last.size() || last[i] != ']')
      fail("expected an array element written NAME[k], k = 0, 1, ...");
    element = k;
    last = last.substr(0, open);
    parts.back() = last;
  }
  const std::string& head = parts.front();
  const bool aero = head == "aero";
  if (!creatable_table(head) && !aero)
    fail("expected a key of [parameters], [options], [speeds], [simulation] or [aero.NAME]");
  if (parts.size() != (aero ? 3u : 2u))
    fail(aero ? "expected aero.NAME.KEY, e.g. aero.CD.coefficients[0] or aero.CLB.amplitude"
              : fmt::format("expected {}.KEY", head));
  toml::table* table = nullptr;
  if (aero) {
    // The coefficient's own table, in the case or at the top level: its form must be given.
    for (toml::table* where : {&t, fallback}) {
      if (!where || table) continue;
      if (auto* a = where->get_as<toml::table>("aero")) table = a->get_as<toml::table>(parts[1]);
    }
    if (!table)
      fail(fmt::format("the base scenario gives no [aero.{}] table to vary; give the "
                       "coefficient's form there, or vary its increment (a DELC... variable)",
                       parts[1]));
  } else {
    if (!t.contains(head)) t.insert(head, toml::table{});
    table = t.get_as<toml::table>(head);
    if (!table) fail(fmt::format("the base scenario's {} is not a table", head));
  }
  if (element) {
    auto* arr = table->get_as<toml::array>(last);
    if (!arr)
      fail(fmt::format("the base scenario's {} has no array {} to take an element of",
                       fmt::join(std::vector<std::string>(parts.begin(), parts.end() - 1), "."),
                       last));
    if (*element >= arr->size())
      fail(fmt::format("element {} of an array of {}", *element, arr->size()));
    const auto at = arr->cbegin() + static_cast<std::ptrdiff_t>(*element);
    if (const double* x = std::get_if<double>(&o.value)) arr->replace(at, *x);
    else arr->replace(at, std::get<std::string>(o.value));
    return;
  }
  // VMIN, DELV or NVEL replace an explicit speed list, as --set does.
  if (head == "speeds" && last != "list") table->erase("list");
  if (const double* x = std::get_if<double>(&o.value)) table->insert_or_assign(last, *x);
  else table->insert_or_assign(last, std::get<std::string>(o.value));
}

}  // namespace

std::vector<CaseConfig> read_scenario(std::string_view text, const std::string& file) {
  return read_root(parse_toml(text, file), file);
}

CaseConfig read_scenario_case(std::string_view text, const std::string& file,
                              std::size_t case_index, const std::vector<KeyOverride>& overrides) {
  toml::table root = parse_toml(text, file);
  toml::table* target = &root;
  if (auto* cases = root.get_as<toml::array>("case"); cases && cases->is_array_of_tables()) {
    if (case_index >= cases->size())
      throw InputError(file, 0, "case", fmt::format("the scenario has {} cases, not {}",
                                                    cases->size(), case_index + 1));
    target = cases->get(case_index)->as_table();
  } else if (case_index > 0) {
    throw InputError(file, 0, "case", "the scenario has one case");
  }
  for (const auto& o : overrides) set_override(*target, target == &root ? nullptr : &root, o);
  std::vector<CaseConfig> cases = read_root(root, file);
  return std::move(cases[std::min(case_index, cases.size() - 1)]);
}

std::vector<CaseConfig> load_input(const std::string& path) {
  const std::string text =
      read_input_file(path, "", "a scenario file (.toml) or a card deck of the report");
  require_utf8(text, path);
  const bool toml = path.size() >= 5 && path.compare(path.size() - 5, 5, ".toml") == 0;
  return toml ? read_scenario(text, path) : read_card_deck(text, path);
}

}  // namespace kytoon::app
