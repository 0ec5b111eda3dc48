// `kytoon plot DIR`: reading the sweep tables into plain plot data, and writing the plots.
#include "app/plot_command.h"

#include "app/case_selection.h"
#include "app/csv_file.h"
#include "app/output_files.h"
#include "app/simulation_plot.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAxes[] = {"longitudinal", "lateral"};
constexpr const char* kSweepFolder = "a table of a `kytoon sweep` result";

std::vector<render::RootBranch> read_roots(const fs::path& file, bool& has_mode) {
  const CsvFile csv = read_csv(file, "", kSweepFolder);
  const std::size_t cv = require_column(csv, "V"), cre = require_column(csv, "re"),
                    cim = require_column(csv, "im"), cmode = csv.column("mode"),
                    cname = csv.column("name");
  has_mode = csv.has("mode");
  const bool has_name = csv.has("name");
  if (csv.rows.empty()) throw InputError(file.string(), 0, "", "expected rows of roots, found none");
  std::vector<render::RootBranch> branches;
  std::map<std::string, std::size_t> index;
  double speed = std::nan("");
  std::size_t k = 0;  // root index at the current speed (no mode column)
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double v = csv_number(csv, i, cv), re = csv_number(csv, i, cre),
                 im = csv_number(csv, i, cim);
    std::size_t b = 0;
    if (has_mode) {
      const std::string& mode = csv.rows[i][cmode];
      if (mode.empty()) throw InputError(file.string(), csv.lines[i], "mode", "expected a mode name, got an empty cell");
      auto it = index.find(mode);
      if (it == index.end()) {
        it = index.emplace(mode, branches.size()).first;
        branches.push_back({mode, {}, {}, {}, {}});
      }
      b = it->second;
    } else {
      k = v == speed ? k + 1 : 0;
      speed = v;
      if (k == branches.size()) branches.push_back({fmt::format("root {}", k + 1), {}, {}, {}, {}});
      b = k;
    }
    branches[b].V.push_back(v);
    branches[b].re.push_back(re);
    branches[b].im.push_back(im);
    // The names along the branch, where it is drawn (Im >= 0), each once, in order.
    if (has_name && render::is_drawn_root(re, im)) {
      auto& names = branches[b].names;
      const std::string& name = csv.rows[i][cname];
      if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
    }
  }
  return branches;
}

std::vector<render::CriticalMark> read_critical_csv(const fs::path& file) {
  const CsvFile csv = read_csv(file, "", kSweepFolder);
  const std::size_t cv = require_column(csv, "V"), cre = require_column(csv, "re"),
                    cim = require_column(csv, "im");
  std::vector<render::CriticalMark> out;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    render::CriticalMark m;
    m.V = csv_number(csv, i, cv);
    m.re = csv_number(csv, i, cre);
    m.im = csv_number(csv, i, cim);
    if (csv.has("mode")) m.mode = csv.rows[i][csv.column("mode")];
    m.kind = csv.has("kind") ? csv.rows[i][csv.column("kind")] : "oscillatory";
    if (m.kind != "oscillatory" && m.kind != "divergence")
      throw InputError(file.string(), csv.lines[i], "kind",
                       fmt::format("expected oscillatory or divergence, got '{}'", m.kind));
    out.push_back(std::move(m));
  }
  return out;
}

std::optional<nlohmann::json> read_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  return read_result_json(file, "", "the summary.json of a `kytoon sweep` result");
}

// Critical speeds of one axis from a summary.json (used when critical.csv is absent).
std::vector<render::CriticalMark> critical_from_summary(const nlohmann::json& j,
                                                        const std::string& axis,
                                                        const fs::path& file) {
  std::vector<render::CriticalMark> out;
  if (!j.contains("critical_speeds")) return out;
  try {
    for (const auto& c : j.at("critical_speeds")) {
      if (c.contains("axis") && c.at("axis").get<std::string>() != axis) continue;
      render::CriticalMark m;
      m.V = c.at("V").get<double>();
      m.re = c.at("root").at("re").get<double>();
      m.im = c.at("root").at("im").get<double>();
      m.kind = c.value("kind", std::string("oscillatory"));
      m.mode = c.value("mode", std::string());
      out.push_back(std::move(m));
    }
  } catch (const nlohmann::json::exception&) {
    throw InputError(file.string(), 0, "critical_speeds",
                     "expected entries with numbers V, root.re and root.im and texts kind and "
                     "mode");
  }
  return out;
}

bool is_axis_folder(const fs::path& p) { return fs::is_regular_file(p / "roots.csv"); }

void check_range(const std::optional<std::pair<double, double>>& r, const char* option) {
  if (r && !(std::isfinite(r->first) && std::isfinite(r->second) && r->first < r->second &&
              std::abs(r->first) <= kMaxPlotRange && std::abs(r->second) <= kMaxPlotRange))
    throw InputError("command line", 0, option,
                     fmt::format("expected finite LO < HI within +-{:g}, got {} {}",
                                 kMaxPlotRange, r->first, r->second));
}

std::string off_text(int n, const char* one, const char* many) {
  if (n == 0) return fmt::format("all {} on scale", many);
  return fmt::format("{} {} off scale", n, n == 1 ? one : many);
}

}  // namespace

render::RootPlotData read_axis_plot_data(const fs::path& axis_dir, std::ostream* notes) {
  render::RootPlotData data;
  const std::string axis = axis_dir.filename().string();
  data.axis = axis;
  bool has_mode = false;
  data.branches = read_roots(axis_dir / "roots.csv", has_mode);
  if (!has_mode && notes)
    *notes << fmt::format("  note: {} has no mode column: each root index (sorted by Im) is its "
                          "own branch, not a tracked mode\n", (axis_dir / "roots.csv").string());

  std::optional<nlohmann::json> summary;
  fs::path summary_file;
  for (const auto& candidate : {axis_dir / "summary.json", axis_dir.parent_path() / "summary.json"}) {
    summary = read_json(candidate);
    if (summary) {
      summary_file = candidate;
      break;
    }
  }
  if (summary) {
    const auto& j = *summary;
    if (j.contains("case") && j.at("case").is_object() && j.at("case").contains("title")) {
      if (!j.at("case").at("title").is_string())
        throw InputError(summary_file.string(), 0, "case.title", "expected a string");
      data.title = j.at("case").at("title").get<std::string>();
    }
  }
  if (fs::is_regular_file(axis_dir / "critical.csv")) {
    data.critical = read_critical_csv(axis_dir / "critical.csv");
  } else if (summary) {
    data.critical = critical_from_summary(*summary, axis, summary_file);
  }
  return data;
}

void write_axis_plots(const fs::path& axis_dir, const PlotRequest& request, std::ostream& out) {
  write_axis_plots(axis_dir, axis_dir, axis_dir, request, out);
}

void write_axis_plots(const fs::path& axis_dir, const fs::path& plot_dir, const fs::path& shown_dir,
                      const PlotRequest& request, std::ostream& out) {
  check_range(request.v_range, "--v-range");
  check_range(request.re_range, "--re-range");
  check_range(request.im_range, "--im-range");
  const render::RootPlotData data = read_axis_plot_data(axis_dir, &out);
  if (request.v_range) {
    // A window holding none of the sweep's speeds would draw empty panels.
    const std::vector<double> speeds = render::sweep_speeds(data);
    const double lo = request.v_range->first, hi = request.v_range->second;
    if (!speeds.empty() && std::none_of(speeds.begin(), speeds.end(),
                                        [&](double V) { return V >= lo && V <= hi; }))
      throw InputError("command line", 0, "--v-range",
                       fmt::format("no speed of the sweep in {} lies in {} .. {} m/s; it covers "
                                   "{} .. {} m/s",
                                   axis_dir.string(), lo, hi,
                                   *std::min_element(speeds.begin(), speeds.end()),
                                   *std::max_element(speeds.begin(), speeds.end())));
  }
  render::RootPlotOptions o;
  o.symbol_cycling = request.symbol_cycling;
  o.v_range = request.v_range;
  o.re_range = request.re_range;
  o.im_range = request.im_range;
  render::PlotReport speed, locus;
  try {
    speed = render::write_speed_plot(data, o, plot_dir / "speed_plot");
    locus = render::write_root_locus(data, o, plot_dir / "root_locus");
  } catch (const std::invalid_argument& e) {
    throw InputError((axis_dir / "roots.csv").string(), 0, "", e.what());
  }
  const fs::path dir = shown_dir.lexically_normal();
  out << fmt::format("  wrote {}.{{png,svg}}: {} branches; {}, {}\n",
                     (dir / "speed_plot").string(), data.branches.size(),
                     off_text(speed.off_scale_im, "frequency", "frequencies"),
                     off_text(speed.off_scale_re, "growth rate", "growth rates"));
  out << fmt::format("  wrote {}.{{png,svg}}: {}\n", (dir / "root_locus").string(),
                     off_text(locus.off_scale, "root", "roots"));
}

namespace {

// The folder of the whole sweep result that `dir` (an axis folder, a case folder or the
// result itself) belongs to: the highest of it and its two parents that is a sweep result.
fs::path sweep_root(const fs::path& dir) {
  fs::path shown = dir.lexically_normal();
  if (shown.filename().empty()) shown = shown.parent_path();
  std::error_code ec;
  fs::path abs = fs::absolute(shown, ec).lexically_normal();
  fs::path root = shown;
  for (int level = 1; level <= 2; ++level) {
    abs = abs.parent_path();
    shown = shown.has_parent_path() && shown.filename() != ".." ? shown.parent_path() : abs;
    if (result_kind(abs) == ResultKind::sweep) root = shown;
  }
  return root;
}

}  // namespace

void run_plot_command(const PlotRequest& request, std::ostream& out) {
  // A simulation result (or a case folder of one): its time histories; a folder of neither
  // kind is refused naming both (app/simulation_plot.h).
  if (is_simulation_folder(request.dir)) return run_simulation_plot_command(request, std::nullopt, out);
  check_plot_folder(request.dir);
  check_range(request.v_range, "--v-range");
  check_range(request.re_range, "--re-range");
  check_range(request.im_range, "--im-range");
  const fs::path dir(request.dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(request.dir, 0, "DIR", "expected a folder written by kytoon sweep");
  std::vector<fs::path> axis_dirs;
  auto add_axes = [&](const fs::path& d) {
    for (const char* a : kAxes)
      if (is_axis_folder(d / a)) axis_dirs.push_back(d / a);
  };
  if (is_axis_folder(dir)) {
    axis_dirs.push_back(dir);
  } else {
    add_axes(dir);
    std::vector<std::pair<long, fs::path>> cases;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      const auto number = case_folder_number(name);  // case-N-<slug>, or case-N
      if (!e.is_directory() || !number) continue;
      cases.emplace_back(static_cast<long>(*number), e.path());
    }
    std::sort(cases.begin(), cases.end());
    for (const auto& c : cases) add_axes(c.second);
  }
  if (axis_dirs.empty())
    throw InputError(request.dir, 0, "DIR",
                     "holds no sweep result: expected roots.csv in longitudinal/ or lateral/ "
                     "(or case-N-<slug>/<axis>/); run kytoon sweep first");
  const fs::path root = sweep_root(dir);
  const fs::path plots = request.out ? fs::path(*request.out) : fs::path(root.string() + "-plots");
  StagedDirectory staged(plots, ResultKind::plot, request.force, WriteMode::merge);
  std::ostringstream lines;  // printed once the plots are in place
  const fs::path root_abs = fs::absolute(root).lexically_normal();
  for (const auto& a : axis_dirs) {
    fs::path rel = fs::absolute(a).lexically_normal().lexically_relative(root_abs);
    if (rel == ".") rel.clear();
    fs::create_directories(staged.path() / rel);
    write_axis_plots(a, staged.path() / rel, plots / rel, request, lines);
  }
  staged.commit();
  out << lines.str();
}

}  // namespace kytoon::app
