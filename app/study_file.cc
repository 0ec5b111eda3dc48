#include "app/study_file.h"

#include <boost/math/distributions/normal.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <random>
#include <toml++/toml.h>
#include <tuple>
#include <utility>

#include "app/input_text.h"
#include "app/namelist_deck.h"
#include "app/number_text.h"
#include "app/toml_reader.h"
#include "models/balloon_parameters.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxValues = 100000;  // values of one list or range

// The scenario key of a NAMELIST variable: a scenario gives the speeds in [speeds], which
// its reader applies after [parameters].
std::string speed_key(const std::string& name, bool scenario) {
  if (scenario && (name == "VMIN" || name == "DELV" || name == "NVEL")) {
    std::string k = "speeds.";
    for (char ch : name) k += static_cast<char>(ch - 'A' + 'a');
    return k;
  }
  return "parameters." + name;
}

struct StudyReader : TomlReader {
  // A whole number in [lo, hi].
  std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo,
                       std::int64_t hi) const {
    const double x = number(n, key);
    if (x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
      fail(n, key, fmt::format("expected a whole number in {} .. {}, got {}", lo, hi, x));
    return static_cast<std::int64_t>(x);
  }

  std::vector<linear::Axis> axes(const toml::node& n, const std::string& key) const {
    std::vector<std::string> names;
    if (const auto* a = n.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) names.push_back(string(*a->get(i), key));
    } else {
      names.push_back(string(n, key));
    }
    std::vector<linear::Axis> out;
    for (const auto& s : names) {
      if (s == "longitudinal" || s == "both") out.push_back(linear::Axis::longitudinal);
      if (s == "lateral" || s == "both") out.push_back(linear::Axis::lateral);
      if (s != "longitudinal" && s != "lateral" && s != "both")
        fail(n, key, fmt::format("expected \"longitudinal\", \"lateral\" or \"both\", got \"{}\"", s));
    }
    if (out.empty()) fail(n, key, "expected at least one axis");
    return out;
  }

  // The parameter's name as a scenario key; InputError if it is none.
  void resolve_name(StudyParameter& p, const toml::node& at, bool scenario) const {
    const std::string key = p.where + ".name";
    if (p.name.find('.') == std::string::npos) {
      const auto* info = models::find_parameter(p.name);
      if (!info)
        fail(at, key,
             fmt::format("'{}' is not a NAMELIST variable (did you mean '{}'?) nor a scenario key "
                         "such as options.aero_axes or aero.CD.coefficients[0]",
                         p.name, models::nearest_parameter_name(p.name)));
      p.name = std::string(info->name);
      p.key = speed_key(p.name, scenario);
      p.namelist = true;
      return;
    }
    p.key = p.name;
    if (!scenario && p.key.rfind("parameters.", 0) != 0)
      fail(at, key,
           fmt::format("'{}': a card deck base takes NAMELIST variables only; give a scenario "
                       "(.toml) base to vary its options or aero tables",
                       p.name));
    if (p.key.rfind("parameters.", 0) == 0) {
      const auto* info = models::find_parameter(p.key.substr(11));
      if (!info)
        fail(at, key, fmt::format("'{}' is not a NAMELIST variable", p.key.substr(11)));
      p.name = std::string(info->name);
      p.key = speed_key(p.name, scenario);
      p.namelist = true;
    }
  }

  StudyParameter parameter(const toml::table& t, const std::string& where, bool scenario) const {
    check_keys(t, where, {"name", "values", "range", "draw"});
    StudyParameter p;
    p.line = line_of(t);
    p.where = where;
    const auto* name = t.get("name");
    if (!name) throw InputError(file, p.line, where + ".name", "every parameter needs a name");
    p.name = string(*name, where + ".name");
    resolve_name(p, *name, scenario);
    const int given = (t.contains("values") ? 1 : 0) + (t.contains("range") ? 1 : 0) +
                      (t.contains("draw") ? 1 : 0);
    if (given != 1)
      throw InputError(file, p.line, where,
                       fmt::format("parameter {}: give exactly one of values, range or draw", p.name));
    if (const auto* v = t.get("values")) {
      const auto* a = v->as_array();
      if (!a || a->empty())
        fail(*v, where + ".values", "expected a non-empty array of numbers or strings");
      if (a->size() > kMaxValues)
        fail(*v, where + ".values", fmt::format("at most {} values", kMaxValues));
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto& e = *a->get(i);
        const std::string k = fmt::format("{}.values[{}]", where, i);
        if (e.is_string() && !p.namelist) p.values.emplace_back(string(e, k));
        else p.values.emplace_back(number(e, k));
      }
    }
    if (const auto* r = t.get("range")) {
      const std::string k = where + ".range";
      const auto& rt = table(*r, k);
      check_keys(rt, k, {"from", "to", "count", "step"});
      const auto* from = rt.get("from");
      const auto* to = rt.get("to");
      if (!from || !to) fail(*r, k, "a range needs from and to, and count or step");
      const double a = number(*from, k + ".from"), b = number(*to, k + ".to");
      const auto* count = rt.get("count");
      const auto* step = rt.get("step");
      if ((count != nullptr) == (step != nullptr)) fail(*r, k, "give either count or step");
      if (count) {
        const auto n = integer(*count, k + ".count", 1, static_cast<std::int64_t>(kMaxValues));
        if (n == 1 && a != b) fail(*count, k + ".count", "a range from one value to another needs count >= 2");
        for (std::int64_t i = 0; i < n; ++i)
          p.values.emplace_back(n == 1 ? a
                                       : i == n - 1 ? b
                                                    : a + (b - a) * static_cast<double>(i) /
                                                              static_cast<double>(n - 1));
      } else {
        const double h = number(*step, k + ".step");
        if (h == 0 || (b - a) / h < 0)
          fail(*step, k + ".step", fmt::format("expected a step that goes from {} towards {}", a, b));
        const double n = std::floor((b - a) / h * (1 + 1e-12)) + 1;  // the end within rounding
        if (n > static_cast<double>(kMaxValues))
          fail(*step, k + ".step", fmt::format("{} values; at most {}", n, kMaxValues));
        for (double x : decimal_steps(a, h, static_cast<int>(n))) p.values.emplace_back(x);
      }
    }
    if (const auto* d = t.get("draw")) {
      const std::string k = where + ".draw";
      const auto& dt = table(*d, k);
      check_keys(dt, k, {"distribution", "low", "high", "mean", "sd"});
      const auto* dist = dt.get("distribution");
      if (!dist) fail(*d, k + ".distribution", "expected uniform, normal or truncated-normal");
      const std::string kind = string(*dist, k + ".distribution");
      StudyDraw draw;
      const auto need = [&](const char* key) {
        const auto* n = dt.get(key);
        if (!n) fail(*d, k + "." + key, fmt::format("a {} draw needs {}", kind, key));
        return number(*n, k + "." + key);
      };
      const auto only = [&](std::initializer_list<std::string_view> keys) {
        check_keys(dt, k, keys);
      };
      if (kind == "uniform") {
        only({"distribution", "low", "high"});
        draw.kind = StudyDraw::Kind::uniform;
        draw.low = need("low");
        draw.high = need("high");
        if (!(draw.low < draw.high)) fail(*d, k + ".high", "expected high > low");
      } else if (kind == "normal" || kind == "truncated-normal") {
        draw.mean = need("mean");
        draw.sd = need("sd");
        if (!(draw.sd > 0)) fail(*d, k + ".sd", "expected a standard deviation > 0");
        if (kind == "normal") {
          only({"distribution", "mean", "sd"});
          draw.kind = StudyDraw::Kind::normal;
        } else {
          draw.kind = StudyDraw::Kind::truncated_normal;
          draw.low = need("low");
          draw.high = need("high");
          if (!(draw.low < draw.high)) fail(*d, k + ".high", "expected high > low");
          // Bounds so far out that no double lies between them are no distribution.
          const boost::math::normal_distribution<double> unit;
          double a = (draw.low - draw.mean) / draw.sd, b = (draw.high - draw.mean) / draw.sd;
          if (a > 0) std::tie(a, b) = std::pair{-b, -a};
          const double mass = boost::math::cdf(unit, b) - boost::math::cdf(unit, a);
          if (!(mass > 1e-300) || !std::isfinite(mass))
            fail(*d, k, "the bounds hold no probability of the normal distribution that a "
                        "double can draw from (more than 37 standard deviations out)");
        }
      } else {
        fail(*dist, k + ".distribution",
             fmt::format("expected \"uniform\", \"normal\" or \"truncated-normal\", got \"{}\"", kind));
      }
      if (!p.namelist && p.key.rfind("options.", 0) == 0)
        fail(*d, k, "an option takes a list of its values, not a draw");
      p.draw = draw;
    }
    return p;
  }

  void compute(const toml::table& t, StudyCompute& c) const {
    const std::string w = "compute";
    c.line = line_of(t);
    std::string kind = "critical-speeds";
    if (const auto* k = t.get("kind")) kind = string(*k, w + ".kind");
    if (kind == "critical-speeds") {
      c.kind = StudyCompute::Kind::critical_speeds;
      check_keys(t, w, {"kind", "axes", "model", "tether", "added_mass", "nodes"});
    } else if (kind == "crosscheck") {
      c.kind = StudyCompute::Kind::crosscheck;
      check_keys(t, w, {"kind", "axes", "speeds", "mode", "tether", "added_mass", "nodes"});
    } else if (kind == "simulation") {
      c.kind = StudyCompute::Kind::simulation;
      check_keys(t, w, {"kind", "speed", "duration", "tether", "added_mass", "nodes", "pitch_deg",
                        "yaw_deg", "roll_deg", "gust", "turbulence", "seed"});
    } else {
      fail(*t.get("kind"), w + ".kind",
           fmt::format("expected \"critical-speeds\", \"crosscheck\" or \"simulation\", got \"{}\"", kind));
    }
    if (const auto* n = t.get("axes")) c.axes = axes(*n, w + ".axes");
    if (const auto* n = t.get("speeds")) {
      const auto* a = n->as_array();
      if (!a || a->empty() || a->size() > 100)
        fail(*n, w + ".speeds", "expected an array of 1 to 100 wind speeds, m/s");
      for (std::size_t i = 0; i < a->size(); ++i) {
        const double v = number(*a->get(i), fmt::format("{}.speeds[{}]", w, i));
        if (!(v > 0 && v <= models::kMaxWindSpeed))
          fail(*a->get(i), fmt::format("{}.speeds[{}]", w, i),
               fmt::format("expected a wind speed in (0, {:g}] m/s", models::kMaxWindSpeed));
        c.speeds.push_back(v);
      }
    }
    if (c.kind == StudyCompute::Kind::crosscheck && c.speeds.empty())
      throw InputError(file, c.line, w + ".speeds", "a crosscheck study needs its speeds, m/s");
    if (const auto* n = t.get("mode")) {
      c.mode = string(*n, w + ".mode");
      if (c.mode == "all")
        fail(*n, w + ".mode",
             "a study checks one mode a speed: least-stable or a tracked name (long-1, lat-2, ...)");
    }
    const auto choice = [&](const char* key, std::initializer_list<std::string_view> allowed,
                            std::optional<std::string>& out) {
      const auto* n = t.get(key);
      if (!n) return;
      out = string(*n, w + "." + key);
      for (auto a : allowed)
        if (a == *out) return;
      fail(*n, w + "." + key,
           fmt::format("expected {}, got \"{}\"", fmt::join(allowed, " or "), *out));
    };
    choice("tether", {"quasi-static", "dynamic"}, c.tether);
    choice("added_mass", {"report", "body"}, c.added_mass);
    std::optional<std::string> turbulence;
    choice("turbulence", {"light", "moderate", "severe"}, turbulence);
    c.turbulence = turbulence.value_or("");
    if (const auto* n = t.get("nodes")) c.nodes = static_cast<int>(integer(*n, w + ".nodes", 2, 200));
    if (const auto* n = t.get("model")) {
      c.model = string(*n, w + ".model");
      if (c.model != "report" && c.model != "linearized")
        fail(*n, w + ".model", fmt::format("expected \"report\" or \"linearized\", got \"{}\"", c.model));
    }
    if (c.kind == StudyCompute::Kind::critical_speeds && c.model == "report")
      for (const char* k : {"tether", "added_mass", "nodes"})
        if (const auto* n = t.get(k))
          fail(*n, w + "." + k, "a setting of the nonlinear model: give model = \"linearized\"");
    if (const auto* n = t.get("seed"))
      c.seed = static_cast<std::uint64_t>(integer(*n, w + ".seed", 0, std::int64_t{1} << 53));
    // In the ranges `kytoon simulate` takes them in (app/simulate_command.cc).
    const auto num = [&](const char* key, std::optional<double>& out, double lo, double hi,
                         bool lo_open, const char* unit) {
      const auto* n = t.get(key);
      if (!n) return;
      const double x = number(*n, w + "." + key);
      if ((lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi))
        fail(*n, w + "." + key,
             fmt::format("expected {} {:g} and <= {:g}{}, got {}", lo_open ? ">" : ">=", lo, hi,
                         unit, x));
      out = x;
    };
    num("speed", c.speed, 0, models::kMaxWindSpeed, true, " m/s");
    num("duration", c.duration, 0, 1e7, true, " s");
    num("pitch_deg", c.pitch_deg, -90, 90, false, " deg");
    num("yaw_deg", c.yaw_deg, -180, 180, false, " deg");
    num("roll_deg", c.roll_deg, -90, 90, false, " deg");
    num("gust", c.gust, -1000, 1000, false, " m/s");
  }
};

std::string resolve_base(const std::string& study_file, const std::string& base) {
  const fs::path b(base);
  if (b.is_absolute()) return base;
  return (fs::path(study_file).parent_path() / b).lexically_normal().string();
}

}  // namespace

StudyDefinition read_study(const std::string& path) {
  const std::string text = read_input_file(path, "", "a study file (.toml)");
  return parse_study(text, path);
}

StudyDefinition parse_study(std::string_view text, const std::string& path) {
  require_utf8(text, path);
  const toml::table root = parse_toml(text, path);
  const StudyReader r{{path}};
  r.check_keys(root, "", {"title", "base", "case", "combine", "samples", "seed", "parameter",
                          "compute", "plot"});
  StudyDefinition s;
  s.file = path;
  if (const auto* n = root.get("title")) s.title = r.string(*n, "title");
  if (s.title.empty()) s.title = fs::path(path).stem().string();
  const auto* base = root.get("base");
  if (!base)
    throw InputError(path, 1, "base", "the study needs a base: a scenario (.toml) or card deck");
  const std::string base_name = r.string(*base, "base");
  s.base = resolve_base(path, base_name);
  s.base_is_scenario = s.base.size() >= 5 && s.base.compare(s.base.size() - 5, 5, ".toml") == 0;
  try {
    s.base_text = read_input_file(s.base, "", "a scenario file (.toml) or a card deck of the report");
    require_utf8(s.base_text, s.base);
  } catch (const InputError& e) {
    throw InputError(path, line_of(*base), "base", e.what());
  }
  if (const auto* n = root.get("case"))
    s.base_case = static_cast<std::size_t>(r.integer(*n, "case", 1, 1000) - 1);
  if (const auto* n = root.get("combine")) {
    const std::string c = r.string(*n, "combine");
    if (c != "grid" && c != "zip")
      r.fail(*n, "combine", fmt::format("expected \"grid\" or \"zip\", got \"{}\"", c));
    s.zip = c == "zip";
  }
  const auto* params = root.get("parameter");
  if (!params)
    throw InputError(path, 1, "parameter", "the study varies nothing: add [[parameter]] tables");
  const auto* arr = params->as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty())
    r.fail(*params, "parameter", "expected [[parameter]] tables");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    StudyParameter p = r.parameter(*arr->get(i)->as_table(), fmt::format("parameter[{}]", i + 1),
                                   s.base_is_scenario);
    for (const auto& q : s.parameters)
      if (q.key == p.key)
        throw InputError(path, p.line, p.where + ".name",
                         fmt::format("{} is varied twice (also at line {})", p.name, q.line));
    s.parameters.push_back(std::move(p));
  }
  bool random = false;
  std::size_t grid = 1, zipped = 0;
  for (const auto& p : s.parameters) {
    if (p.draw) {
      random = true;
      continue;
    }
    if (s.zip) {
      if (zipped && p.values.size() != zipped)
        throw InputError(path, p.line, p.where + ".values",
                         fmt::format("combine = \"zip\" takes lists of one length: {} has {} "
                                     "values, the first list {}",
                                     p.name, p.values.size(), zipped));
      zipped = p.values.size();
    } else {
      grid = p.values.size() > kMaxStudyCases / grid ? kMaxStudyCases + 1 : grid * p.values.size();
    }
  }
  if (s.zip) grid = std::max<std::size_t>(zipped, 1);
  if (const auto* n = root.get("samples")) {
    if (!random) r.fail(*n, "samples", "samples counts random draws; no parameter has a draw");
    s.samples = static_cast<std::size_t>(r.integer(*n, "samples", 1, static_cast<std::int64_t>(kMaxStudyCases)));
  } else if (random) {
    throw InputError(path, 1, "samples", "a study with random draws needs samples = N");
  }
  if (const auto* n = root.get("seed"))
    s.seed = static_cast<std::uint64_t>(r.integer(*n, "seed", 0, std::int64_t{1} << 53));
  if (grid > kMaxStudyCases || s.samples > kMaxStudyCases / grid)
    throw InputError(path, 1, "parameter",
                     fmt::format("more than {} cases (the grid times the samples)", kMaxStudyCases));
  if (const auto* n = root.get("compute")) r.compute(r.table(*n, "compute"), s.compute);
  if (const auto* n = root.get("plot")) {
    const auto& t = r.table(*n, "plot");
    s.plot.line = line_of(t);
    r.check_keys(t, "plot", {"results", "x", "series"});
    if (const auto* v = t.get("results")) {
      const auto* a = v->as_array();
      if (!a || a->empty()) r.fail(*v, "plot.results", "expected an array of result columns");
      for (std::size_t i = 0; i < a->size(); ++i)
        s.plot.results.push_back(r.string(*a->get(i), fmt::format("plot.results[{}]", i)));
    }
    const auto param = [&](const char* key, std::string& out) {
      const auto* v = t.get(key);
      if (!v) return;
      out = r.string(*v, std::string("plot.") + key);
      for (const auto& p : s.parameters)
        if (p.name == out || p.key == out) {
          out = p.name;
          return;
        }
      r.fail(*v, std::string("plot.") + key, fmt::format("'{}' is not a parameter of the study", out));
    };
    param("x", s.plot.x);
    param("series", s.plot.series);
  }
  // The base and the first case must read: a base that cannot be run is the study's error.
  std::vector<CaseConfig> cases = s.base_is_scenario ? read_scenario(s.base_text, s.base)
                                                     : read_card_deck(s.base_text, s.base);
  if (s.base_case >= cases.size())
    throw InputError(path, 1, "case", fmt::format("the base {} has {} case{}", s.base,
                                                  cases.size(), cases.size() == 1 ? "" : "s"));
  s.axes = s.compute.axes.empty() ? cases[s.base_case].axes : s.compute.axes;
  for (auto a : s.axes) {
    const auto& base_axes = cases[s.base_case].axes;
    if (std::find(base_axes.begin(), base_axes.end(), a) == base_axes.end())
      throw InputError(path, s.compute.line, "compute.axes",
                       fmt::format("the base {} has no {} data", s.base, linear::axis_name(a)));
  }
  return s;
}

std::vector<StudyCase> study_cases(const StudyDefinition& s) {
  std::vector<std::size_t> listed;
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (!s.parameters[j].draw) listed.push_back(j);
  std::size_t grid = 1;
  if (s.zip) grid = listed.empty() ? 1 : s.parameters[listed.front()].values.size();
  else
    for (auto j : listed) grid *= s.parameters[j].values.size();
  std::vector<StudyCase> out;
  out.reserve(grid * s.samples);
  std::mt19937_64 rng(s.seed);
  const boost::math::normal_distribution<double> unit;
  // u in (0, 1): the top 53 bits, offset by half a step (never 0 or 1).
  const auto uniform = [&] {
    return (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53;
  };
  for (std::size_t g = 0; g < grid; ++g) {
    StudyCase base;
    base.values.resize(s.parameters.size());
    std::size_t rest = g;
    for (std::size_t k = listed.size(); k-- > 0;) {
      const auto& values = s.parameters[listed[k]].values;
      const std::size_t i = s.zip ? g : rest % values.size();
      if (!s.zip) rest /= values.size();
      base.values[listed[k]] = values[i];
    }
    for (std::size_t m = 0; m < s.samples; ++m) {
      StudyCase c = base;
      for (std::size_t j = 0; j < s.parameters.size(); ++j) {
        const auto& d = s.parameters[j].draw;
        if (!d) continue;
        const double u = uniform();
        double x = 0;
        switch (d->kind) {
          case StudyDraw::Kind::uniform: x = d->low + (d->high - d->low) * u; break;
          case StudyDraw::Kind::normal: x = d->mean + d->sd * boost::math::quantile(unit, u); break;
          case StudyDraw::Kind::truncated_normal: {
            // In standard deviations; an interval above the mean is drawn as its mirror image
            // below it, where the distribution function keeps its digits in the far tail.
            double a = (d->low - d->mean) / d->sd, b = (d->high - d->mean) / d->sd;
            const bool mirror = a > 0;
            if (mirror) std::tie(a, b) = std::pair{-b, -a};
            const double pa = boost::math::cdf(unit, a), pb = boost::math::cdf(unit, b);
            const double z = boost::math::quantile(unit, pa + (pb - pa) * u);
            x = d->mean + d->sd * (mirror ? -z : z);
            x = std::clamp(x, d->low, d->high);  // rounding at a bound
            break;
          }
        }
        c.values[j] = x;
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

StudyCase probe_case(const StudyDefinition& s) {
  StudyCase c;
  for (const auto& p : s.parameters) {
    if (!p.draw) {
      c.values.push_back(p.values.front());
      continue;
    }
    const StudyDraw& d = *p.draw;
    c.values.emplace_back(d.kind == StudyDraw::Kind::uniform ? 0.5 * (d.low + d.high)
                          : d.kind == StudyDraw::Kind::normal ? d.mean
                                                              : std::clamp(d.mean, d.low, d.high));
  }
  return c;
}

CaseConfig study_case_config(const StudyDefinition& s, const StudyCase& c) {
  const auto named = [&](const InputError& e, std::size_t j) {
    const auto& p = s.parameters[j];
    return InputError(s.file, p.line, p.where, fmt::format("{} = {}: {}", p.name,
                                                           study_value_text(c.values[j]), e.detail()));
  };
  // Which parameter a message of the base's reader is about.
  const auto owner = [&](const InputError& e) {
    for (std::size_t j = 0; j < s.parameters.size(); ++j)
      if (e.key() == s.parameters[j].key || e.key() == s.parameters[j].name) return j;
    return s.parameters.size();
  };
  if (s.base_is_scenario) {
    std::vector<KeyOverride> overrides;
    for (std::size_t j = 0; j < s.parameters.size(); ++j)
      overrides.push_back({s.parameters[j].key, c.values[j]});
    try {
      return read_scenario_case(s.base_text, s.base, s.base_case, overrides);
    } catch (const InputError& e) {
      if (const std::size_t j = owner(e); j < s.parameters.size()) throw named(e, j);
      throw;
    }
  }
  std::vector<CaseConfig> cases = read_card_deck(s.base_text, s.base);
  CaseConfig config = std::move(cases.at(s.base_case));
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const auto& p = s.parameters[j];
    const auto* info = models::find_parameter(p.name);
    const double* x = std::get_if<double>(&c.values[j]);
    if (!info || !x)
      throw InputError(s.file, p.line, p.where, "a card deck base takes numbers of NAMELIST variables");
    if (const std::string bad = models::check_parameter_value(*info, *x); !bad.empty())
      throw InputError(s.file, p.line, p.where, fmt::format("{} = {}: {}", p.name, study_value_text(*x), bad));
    models::set_parameter(config.params, *info, *x);
    const std::string canonical(info->name);
    if (canonical == "VMIN" || canonical == "DELV" || canonical == "NVEL") config.speed_list.reset();
    config.set_at[canonical] = 0;
  }
  return config;
}

std::string study_value_text(const StudyValue& v) {
  if (const double* x = std::get_if<double>(&v)) return shortest_text(*x);
  return std::get<std::string>(v);
}

}  // namespace kytoon::app
