// `kytoon plot DIR` of a simulation result: reading trajectory.csv and summary.json into the
// time histories' plain data, and writing the figures into the result.
#include "app/simulation_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/case_selection.h"
#include "app/csv_file.h"
#include "app/output_files.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr const char* kSimulationFolder = "a table of a `kytoon simulate` result";
constexpr const char* kAxes[] = {"longitudinal", "lateral"};

bool has_trajectory(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "trajectory.csv", ec);
}

bool has_roots(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_regular_file(dir / "roots.csv", ec)) return true;
  for (const char* a : kAxes)
    if (fs::is_regular_file(dir / a / "roots.csv", ec)) return true;
  return false;
}

// The simulation result that `dir` belongs to: `dir` itself, or its parent when `dir` is a
// case folder of it.
fs::path simulation_root(const fs::path& dir) {
  fs::path shown = dir.lexically_normal();
  if (shown.filename().empty()) shown = shown.parent_path();
  if (result_kind(dir) == ResultKind::simulate && !has_trajectory(dir)) return shown;
  std::error_code ec;
  const fs::path parent = fs::absolute(shown, ec).lexically_normal().parent_path();
  if (case_folder_number(shown.filename().string()) && result_kind(parent) == ResultKind::simulate &&
      !has_trajectory(parent))
    return shown.has_parent_path() && shown.filename() != ".." ? shown.parent_path() : parent;
  return shown;
}

// The value of summary.json at `key` (a path of object keys) and the key's dotted name, or
// null if it is absent or null.
const nlohmann::json* value_at(const nlohmann::json& j, std::initializer_list<const char*> key,
                               std::string& name) {
  const nlohmann::json* at = &j;
  for (const char* k : key) {
    if (!name.empty()) name += '.';
    name += k;
    if (!at->is_object() || !at->contains(k) || (*at)[k].is_null()) return nullptr;
    at = &(*at)[k];
  }
  return at;
}

// A number of summary.json at `key`, or nothing if absent; InputError if it is there but not
// a finite number.
std::optional<double> number_at(const nlohmann::json& j, std::initializer_list<const char*> key,
                                const fs::path& file) {
  std::string name;
  const nlohmann::json* at = value_at(j, key, name);
  if (!at) return std::nullopt;
  if (!at->is_number() || !std::isfinite(at->get<double>()))
    throw InputError(file.string(), 0, name, "expected a finite number");
  return at->get<double>();
}

std::optional<std::string> text_at(const nlohmann::json& j, std::initializer_list<const char*> key,
                                   const fs::path& file) {
  std::string name;
  const nlohmann::json* at = value_at(j, key, name);
  if (!at) return std::nullopt;
  if (!at->is_string()) throw InputError(file.string(), 0, name, "expected a text");
  return at->get<std::string>();
}

// The texts one after the other with `separator` between them.
std::string join(const std::vector<std::string>& texts, const char* separator) {
  std::string s;
  for (std::size_t k = 0; k < texts.size(); ++k) {
    if (k > 0) s += separator;
    s += texts[k];
  }
  return s;
}

// "+5", "-0.5": a signed number of a disturbance.
std::string signed_text(double x) { return fmt::format("{}{:g}", x > 0 ? "+" : "", x); }

void refuse_root_plot_options(const PlotRequest& request) {
  const char* why = "applies to the root plots of a sweep result, not to the time histories of "
                    "a simulation";
  if (request.symbol_cycling) throw InputError("command line", 0, "--symbols", why);
  if (request.v_range) throw InputError("command line", 0, "--v-range", why);
  if (request.re_range) throw InputError("command line", 0, "--re-range", why);
  if (request.im_range) throw InputError("command line", 0, "--im-range", why);
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec1, ec2;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a), ec1);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b), ec2);
  return !ec1 && !ec2 && ca == cb;
}

}  // namespace

bool is_simulation_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (result_kind(dir) == ResultKind::simulate) return true;
  return has_trajectory(dir) && result_kind(simulation_root(dir)) == ResultKind::simulate;
}

void check_plot_folder(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  const char* expected = "expected a result folder of kytoon sweep (roots.csv in longitudinal/ or "
                         "lateral/, or in case-N-<slug>/<axis>/) or of kytoon simulate "
                         "(trajectory.csv and summary.json)";
  if (!fs::exists(d, ec)) throw InputError(dir, 0, "DIR", fmt::format("does not exist: {}", expected));
  if (!fs::is_directory(d, ec))
    throw InputError(dir, 0, "DIR", fmt::format("is a file, not a folder: {}", expected));
  if (is_simulation_folder(d) || has_roots(d)) return;
  for (const auto& e : fs::directory_iterator(d, ec))
    if (case_folder_number(e.path().filename().string()) && e.is_directory(ec) && has_roots(e.path()))
      return;
  throw InputError(dir, 0, "DIR",
                   fmt::format("holds neither a sweep result nor a simulation result: {}; run "
                               "kytoon sweep or kytoon simulate first",
                               expected));
}

render::TimeHistory read_time_history(const fs::path& file) {
  const CsvFile csv = read_csv(file, "", kSimulationFolder);
  const std::size_t ct = require_column(csv, "t"), cx = require_column(csv, "x"),
                    cy = require_column(csv, "y"), cz = require_column(csv, "z"),
                    croll = require_column(csv, "roll_deg"), cpitch = require_column(csv, "pitch_deg"),
                    cyaw = require_column(csv, "yaw_deg"), cp = require_column(csv, "p"),
                    cq = require_column(csv, "q"), cr = require_column(csv, "r"),
                    ctop = require_column(csv, "tension_top"),
                    cwinch = require_column(csv, "tension_winch");
  if (csv.rows.empty())
    throw InputError(file.string(), 0, "", "expected rows of samples, found none");
  render::TimeHistory h;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv_number(csv, i, ct);
    if (!h.t.empty() && t < h.t.back())
      throw InputError(file.string(), csv.lines[i], "t",
                       fmt::format("expected times that do not decrease, got {} after {}", t,
                                   h.t.back()));
    h.t.push_back(t);
    h.x.push_back(csv_number(csv, i, cx));
    h.y.push_back(csv_number(csv, i, cy));
    h.altitude.push_back(-csv_number(csv, i, cz));
    h.roll_deg.push_back(csv_number(csv, i, croll));
    h.pitch_deg.push_back(csv_number(csv, i, cpitch));
    h.yaw_deg.push_back(csv_number(csv, i, cyaw));
    h.p.push_back(csv_number(csv, i, cp) * kDeg);
    h.q.push_back(csv_number(csv, i, cq) * kDeg);
    h.r.push_back(csv_number(csv, i, cr) * kDeg);
    h.tension_top.push_back(csv_number(csv, i, ctop));
    h.tension_winch.push_back(csv_number(csv, i, cwinch));
  }
  return h;
}

render::TimeHistoryOptions time_history_options(const nlohmann::json& j, const fs::path& file) {
  render::TimeHistoryOptions o;
  const auto V = number_at(j, {"simulation", "wind_speed"}, file);
  const auto tether = text_at(j, {"simulation", "tether"}, file);
  if (!V || !tether)
    throw InputError(file.string(), 0, !V ? "simulation.wind_speed" : "simulation.tether",
                     "is missing: expected the summary.json of a `kytoon simulate` result");
  o.case_title = text_at(j, {"case", "title"}, file).value_or("");
  const auto segments = number_at(j, {"simulation", "segments"}, file);
  o.run = fmt::format("V = {:g} m/s, {} tether{}", *V, *tether,
                      segments ? fmt::format(" ({:g} segments)", *segments) : "");

  // What moves the balloon: the disturbance at t = 0, then the wind beyond its mean.
  std::vector<std::string> parts;
  std::vector<std::string> start;
  for (const auto& [key, name] : {std::pair{"pitch_deg", "pitch"}, std::pair{"yaw_deg", "yaw"},
                                  std::pair{"roll_deg", "roll"}})
    if (const auto a = number_at(j, {"simulation", "disturbance", key}, file); a && *a != 0)
      start.push_back(fmt::format("{} {} deg", name, signed_text(*a)));
  if (j.contains("simulation") && j["simulation"].is_object() &&
      j["simulation"].contains("disturbance") && j["simulation"]["disturbance"].is_object() &&
      j["simulation"]["disturbance"].contains("offset")) {
    const nlohmann::json& off = j["simulation"]["disturbance"]["offset"];
    if (!off.is_array() || off.size() != 3 || !off[0].is_number() || !off[1].is_number() ||
        !off[2].is_number())
      throw InputError(file.string(), 0, "simulation.disturbance.offset",
                       "expected three numbers (m)");
    const double dx = off[0].get<double>(), dy = off[1].get<double>(), dz = off[2].get<double>();
    if (dx != 0 || dy != 0 || dz != 0)
      start.push_back(fmt::format("c.m. offset ({:g}, {:g}, {:g}) m", dx, dy, dz));
  }
  if (const auto g = number_at(j, {"simulation", "disturbance", "gust"}, file); g && *g != 0)
    start.push_back(fmt::format("wind step {} m/s", signed_text(*g)));
  if (start.empty()) {
    parts.push_back("from the static equilibrium");
  } else {
    parts.push_back(join(start, ", ") + " at t = 0");
  }
  if (const auto spectrum = text_at(j, {"simulation", "wind", "turbulence", "spectrum"}, file)) {
    const auto severity = text_at(j, {"simulation", "wind", "turbulence", "severity"}, file);
    const auto sigma = number_at(j, {"simulation", "wind", "turbulence", "sigma_u"}, file);
    const auto seed = number_at(j, {"simulation", "wind", "seed"}, file);
    parts.push_back(fmt::format("{} {} turbulence{}",
                                severity ? *severity
                                : sigma  ? fmt::format("\u03c3u = {:g} m/s", *sigma)
                                         : std::string(),
                                *spectrum, seed ? fmt::format(" (seed {:g})", *seed) : ""));
  }
  if (const auto profile = text_at(j, {"simulation", "wind", "profile", "kind"}, file);
      profile && *profile != "uniform")
    parts.push_back(*profile + " profile");
  if (const auto shape = text_at(j, {"simulation", "wind", "gust", "shape"}, file)) {
    std::vector<std::string> c;
    for (const char* k : {"u", "v", "w"})
      if (const auto x = number_at(j, {"simulation", "wind", "gust", k}, file); x && *x != 0)
        c.push_back(fmt::format("{} {:g}", k, *x));
    const std::string comps = join(c, ", ");
    const auto at = number_at(j, {"simulation", "wind", "gust", "start"}, file);
    parts.push_back(fmt::format("{} gust{}{}", *shape, comps.empty() ? std::string() : fmt::format(" ({} m/s)", comps),
                                at ? fmt::format(" at t = {:g} s", *at) : ""));
  }
  o.conditions = join(parts, "; ");
  return o;
}

std::string write_time_history_files(const render::TimeHistory& h,
                                     const render::TimeHistoryOptions& o, const fs::path& plot_dir,
                                     const fs::path& shown_dir) {
  render::write_time_history_plots(h, o, plot_dir);
  return fmt::format("  wrote {}.{{png,svg}}\n",
                     (shown_dir.lexically_normal() / "time_history_{attitude,position,rates,tension}")
                         .string());
}

void run_simulation_plot_command(const PlotRequest& request,
                                 const std::optional<std::string>& case_choice, std::ostream& out) {
  refuse_root_plot_options(request);
  const fs::path dir(request.dir);
  if (!is_simulation_folder(dir)) {
    check_plot_folder(request.dir);  // neither kind: says what was expected
    throw InputError(request.dir, 0, "--case",
                     "applies to a simulation result of several cases; for a sweep result give "
                     "its case folder as DIR");
  }
  const fs::path root = simulation_root(dir);
  const std::vector<CaseLabel> labels = result_cases(root);
  const bool case_folder = !same_folder(root, dir);
  std::vector<std::size_t> chosen;
  if (case_folder) {
    if (case_choice)
      throw InputError(request.dir, 0, "--case",
                       fmt::format("is one case folder of {}: give that folder as DIR to choose "
                                   "among its cases",
                                   root.string()));
    const std::string name = dir.lexically_normal().filename().empty()
                                 ? dir.lexically_normal().parent_path().filename().string()
                                 : dir.lexically_normal().filename().string();
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i].folder == name) chosen.push_back(i);
    if (chosen.empty())
      throw InputError(request.dir, 0, "DIR",
                       fmt::format("is not listed among the cases of {} (its summary.json)",
                                   root.string()));
  } else if (case_choice) {
    chosen = choose_cases(labels, case_choice, root.string()).indices;
  } else {
    for (std::size_t i = 0; i < labels.size(); ++i) chosen.push_back(i);
  }
  // Into the simulation result itself (its own files, listed in its marker), or a plot folder.
  const bool elsewhere = request.out && !same_folder(*request.out, root);
  const fs::path target = elsewhere ? fs::path(*request.out) : root;
  const ResultKind kind = elsewhere ? ResultKind::plot : ResultKind::simulate;
  try {
    check_output_folder(target, kind, elsewhere && request.force, elsewhere ? "--out" : "DIR");
  } catch (const InputError& e) {
    if (elsewhere) throw;
    // The simulation folder itself cannot take the figures: say where else they can go.
    throw InputError(e.file(), e.line(), e.key(),
                     e.detail() + ", or give --out OTHER to write the figures elsewhere");
  }
  StagedDirectory staged(target, kind, elsewhere && request.force, WriteMode::merge);
  std::string printed;
  for (const std::size_t i : chosen) {
    const fs::path rel = labels[i].folder;
    const fs::path case_dir = root / rel;
    if (!has_trajectory(case_dir))
      throw InputError((case_dir / "trajectory.csv").string(), 0, "DIR",
                       "is missing: expected the trajectory of a `kytoon simulate` result");
    const render::TimeHistory h = read_time_history(case_dir / "trajectory.csv");
    const nlohmann::json summary = read_result_json(
        case_dir / "summary.json", "", "the summary.json of a `kytoon simulate` result");
    const render::TimeHistoryOptions o = time_history_options(summary, case_dir / "summary.json");
    fs::create_directories(staged.path() / rel);
    if (labels.size() > 1) printed += fmt::format("case {} '{}'\n", i + 1, labels[i].title);
    try {
      printed += write_time_history_files(h, o, staged.path() / rel, target / rel);
    } catch (const std::invalid_argument& e) {
      throw InputError((case_dir / "trajectory.csv").string(), 0, "", e.what());
    }
  }
  staged.commit();
  out << printed;
}

}  // namespace kytoon::app
