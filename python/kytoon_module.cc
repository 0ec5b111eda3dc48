// The compiled part of the Python module `kytoon` (docs/python.md): scenarios as the commands
// read them, and the commands' computations in memory, their results converted to Python
// (numbers as float64 arrays, text as lists of str, JSON documents as dicts). Composition
// only: every result comes from app/, linear/ and sim/; the long computations run without
// the GIL. The pure-Python layer (kytoon/__init__.py) gives the public functions, their
// documentation, argument checks and the error classes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <algorithm>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <limits>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "app/case_config.h"
#include "app/case_selection.h"
#include "app/crosscheck_command.h"
#include "app/csv_file.h"
#include "app/dynalist_command.h"
#include "app/output_files.h"
#include "app/parameter_use.h"
#include "app/scenario_file.h"
#include "app/simulate_command.h"
#include "app/sweep_command.h"
#include "app/sweep_report.h"
#include "models/errors.h"
#include "render/lazy_library.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;

namespace kytoon::python {
namespace {

// One case of an input, with the NAME=VALUE overrides given from Python (applied by the
// commands' own --set path when the case is run).
struct Scenario {
  app::CaseConfig base;           // as the reader gave it
  std::vector<std::string> sets;  // overrides, in order
  std::string input;              // the file (or the name of a dict's text), for messages
  std::size_t number = 1;         // the case's number in its input, 1-based
  std::size_t count = 1;          // the input's cases
  std::string text;               // the TOML text of a scenario built from a dict, else ""

  app::CaseConfig applied() const {
    app::CaseConfig c = base;
    for (const auto& s : sets) app::apply_parameter_override(s, c);
    return c;
  }
};

// A JSON value as plain Python values (dict, list, str, float, int, bool, None).
py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    case json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case json::value_t::string: return py::str(j.get<std::string>());
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

// A cell as the number it spells, exactly (shortest round-trip text reads back as the double
// written), or nothing if it is not a whole number.
std::optional<double> cell_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return x;
}

// A CSV table kytoon wrote, as {column: values}: a column whose every non-empty cell is a
// number becomes a float64 array (an empty cell NaN), any other a list of str.
py::dict table_to_python(const app::CsvFile& f) {
  py::dict out;
  for (std::size_t c = 0; c < f.header.size(); ++c) {
    bool numeric = true, any = false;
    for (const auto& row : f.rows) {
      if (row[c].empty()) continue;
      any = true;
      if (!cell_number(row[c])) {
        numeric = false;
        break;
      }
    }
    if (numeric && any) {
      py::array_t<double> a(static_cast<py::ssize_t>(f.rows.size()));
      auto m = a.mutable_unchecked<1>();
      for (std::size_t r = 0; r < f.rows.size(); ++r)
        m(static_cast<py::ssize_t>(r)) =
            cell_number(f.rows[r][c]).value_or(std::numeric_limits<double>::quiet_NaN());
      out[py::str(f.header[c])] = a;
    } else {
      py::list l;
      for (const auto& row : f.rows) l.append(py::str(row[c]));
      out[py::str(f.header[c])] = l;
    }
  }
  return out;
}

py::dict read_table(const fs::path& file) {
  return table_to_python(app::read_csv(file, "table", "a CSV table written by kytoon"));
}

// Every CSV table in `dir` (not below it), by its name without ".csv".
py::dict tables_in(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  py::dict out;
  for (const auto& f : files) out[py::str(f.stem().string())] = read_table(f);
  return out;
}

// A private folder for the tables of one sweep, removed when done.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<unsigned> serial{0};
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() /
            fmt::format("kytoon-python-{}-{}-{}", ::getpid(), now, serial++);
    fs::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Scenario make_scenario(const app::CaseConfig& c, const std::string& input, std::size_t number,
                       std::size_t count, const std::string& text) {
  Scenario s;
  s.base = c;
  s.input = input;
  s.number = number;
  s.count = count;
  s.text = text;
  return s;
}

std::vector<Scenario> chosen(const std::vector<app::CaseConfig>& cases, const std::string& input,
                             const std::optional<std::string>& choice, const std::string& text) {
  const app::CaseChoice c = app::choose_cases(app::case_labels(cases), choice, input);
  std::vector<Scenario> out;
  for (const std::size_t i : c.indices)
    out.push_back(make_scenario(cases[i], input, i + 1, cases.size(), text));
  return out;
}

std::vector<Scenario> load(const std::string& path, const std::optional<std::string>& choice) {
  std::vector<app::CaseConfig> cases;
  {
    py::gil_scoped_release release;
    cases = app::load_input(path);
  }
  return chosen(cases, path, choice, "");
}

std::vector<Scenario> read_text(const std::string& text, const std::string& name,
                                const std::optional<std::string>& choice) {
  return chosen(app::read_scenario(text, name), name, choice, text);
}

// A copy with further overrides, each checked as --set checks it.
Scenario with_sets(const Scenario& s, const std::vector<std::string>& sets) {
  Scenario out = s;
  out.sets.insert(out.sets.end(), sets.begin(), sets.end());
  out.applied();  // throws InputError on a bad name or value
  return out;
}

py::list axes_list(const std::vector<linear::Axis>& axes) {
  py::list l;
  for (const auto a : axes) l.append(py::str(std::string(linear::axis_name(a))));
  return l;
}

// `kytoon sweep` of one case, in memory (the tables as write_case writes them, read back from
// a private folder): the 1973 model, or with `model` the one it names (app::sweep_case).
py::dict sweep_tables(const Scenario& s, const std::optional<std::string>& axis,
                      const std::vector<std::string>& extra_sets,
                      const std::optional<app::SweepRequest>& model) {
  std::vector<std::string> sets = s.sets;
  sets.insert(sets.end(), extra_sets.begin(), extra_sets.end());
  std::optional<app::CaseRun> run;
  ScratchFolder scratch;
  {
    py::gil_scoped_release release;
    app::CaseConfig c = s.base;
    for (const auto& x : sets) app::apply_parameter_override(x, c);
    c.axes = app::run_axes(c, axis);
    // The 1973 model reads the axes' NAMELIST groups; the linearized one the nonlinear model's.
    const sim::AddedMass added =
        model && model->added_mass == "body" ? sim::AddedMass::body : sim::AddedMass::report;
    app::check_overrides_used(sets,
                              model ? app::ParameterUse{{}, c.axes, added, true}
                                    : app::ParameterUse{c.axes, {}, sim::AddedMass::report, true},
                              s.input);
    app::validate_case(c);
    run = model ? app::sweep_case(std::move(c), *model) : app::sweep_report_case(std::move(c));
    app::write_case(*run, scratch.path(), false);
  }
  py::dict out;
  for (const auto& ax : run->sweep.axes) {
    const std::string name(linear::axis_name(ax.axis));
    py::dict d = tables_in(scratch.path() / name);
    d["summary"] = to_python(app::case_summary(*run, &ax.axis));
    out[py::str(name)] = d;
  }
  return out;
}

py::dict sweep_report(const Scenario& s, const std::optional<std::string>& axis,
                      const std::vector<std::string>& extra_sets) {
  return sweep_tables(s, axis, extra_sets, std::nullopt);
}

// `kytoon sweep --model linearized` with its settings.
py::dict sweep_linearized(const Scenario& s, const std::optional<std::string>& axis,
                          const std::vector<std::string>& extra_sets,
                          const std::optional<std::string>& tether,
                          const std::optional<std::string>& added_mass,
                          const std::optional<int>& nodes,
                          const std::optional<std::string>& aero_axes) {
  app::SweepRequest r;
  r.input = s.input;
  r.model = "linearized";
  r.tether = tether;
  r.added_mass = added_mass;
  r.nodes = nodes;
  r.aero_axes = aero_axes;
  return sweep_tables(s, axis, extra_sets, r);
}

// The command line's options of `kytoon simulate` from Python's keyword arguments: `options`
// maps an option without its dashes (speed, pitch, no_hull_contact, ...) to its value.
app::SimulateRequest simulate_request(const Scenario& s, const py::dict& options,
                                      const std::vector<std::string>& extra_sets) {
  app::SimulateRequest r;
  r.input = s.input;
  r.sets = s.sets;
  r.sets.insert(r.sets.end(), extra_sets.begin(), extra_sets.end());
  sim::SimulationConfig& c = r.config;
  app::WindRequest& w = r.wind;
  for (const auto& [key, value] : options) {
    const std::string k = py::cast<std::string>(key);
    std::string option = "--" + k;
    std::replace(option.begin(), option.end(), '_', '-');
    const auto number = [&] { return py::cast<double>(value); };
    const auto text = [&] { return py::cast<std::string>(value); };
    if (k == "speed") c.wind_speed = number();
    else if (k == "duration") c.duration = number();
    else if (k == "output_interval") c.output_interval = number();
    else if (k == "tether_interval") r.tether_output_interval = number();
    else if (k == "rtol") c.relative_tolerance = number();
    else if (k == "atol") c.absolute_tolerance = number();
    else if (k == "ea") c.axial_stiffness = number();
    else if (k == "axial_damping") c.axial_damping = number();
    else if (k == "pitch") c.disturbance.pitch_deg = number();
    else if (k == "yaw") c.disturbance.yaw_deg = number();
    else if (k == "roll") c.disturbance.roll_deg = number();
    else if (k == "gust") c.disturbance.gust = number();
    else if (k == "nodes") c.segments = py::cast<int>(value);
    else if (k == "offset") {
      const auto v = py::cast<std::vector<double>>(value);
      c.disturbance.offset = {v.at(0), v.at(1), v.at(2)};
    } else if (k == "no_hull_contact") c.hull_contact = false;
    else if (k == "munk_moment") c.dynamics.munk_moment = true;
    else if (k == "rates_at_reference_point") c.dynamics.rates_at_reference_point = true;
    else if (k == "aero_axes")
      c.dynamics.aero_axes = text() == "wind" ? linear::AeroAxes::wind : linear::AeroAxes::stability;
    else if (k == "tether") r.tether = text();
    else if (k == "added_mass") r.added_mass = text();
    else if (k == "jacobian") r.jacobian = text();
    else if (k == "turbulence") w.turbulence = text();
    else if (k == "intensity") w.intensity = number();
    else if (k == "spectrum") w.spectrum = text();
    else if (k == "seed") w.seed = py::cast<std::uint64_t>(value);
    else if (k == "profile") w.profile = text();
    else if (k == "profile_exponent") w.profile_exponent = number();
    else if (k == "roughness") w.roughness = number();
    else if (k == "reference_height") w.reference_height = number();
    else if (k == "gust_shape") w.gust_shape = text();
    else if (k == "gust_u") w.gust_u = number();
    else if (k == "gust_v") w.gust_v = number();
    else if (k == "gust_w") w.gust_w = number();
    else if (k == "gust_start") w.gust_start = number();
    else if (k == "gust_duration") w.gust_duration = number();
    else if (k == "gust_frequency") w.gust_frequency = number();
    else if (k == "gust_uniform") w.gust_uniform = true;
    else throw py::value_error("simulate: unknown setting '" + k + "'");
    r.given.insert(option);
  }
  return r;
}

// Columns of per-sample values as float64 arrays.
py::array_t<double> column(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict simulate(const Scenario& s, const py::dict& options,
                  const std::vector<std::string>& extra_sets) {
  const app::SimulateRequest r = simulate_request(s, options, extra_sets);
  std::optional<app::SimulationRun> run;
  {
    py::gil_scoped_release release;
    run = app::simulate_case(r, s.base);
  }
  const auto& samples = run->result.samples;
  // trajectory.csv's columns, in its units.
  const char* names[] = {"t", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg", "p", "q", "r",
                         "airspeed", "alpha_deg", "beta_deg", "tension_top", "tension_winch",
                         "contact_force", "u", "v", "w"};
  std::vector<std::vector<double>> cols(std::size(names));
  for (const auto& x : samples) {
    const double row[] = {x.t, x.cm_E.x(), x.cm_E.y(), x.cm_E.z(), x.euler_deg.x(),
                          x.euler_deg.y(), x.euler_deg.z(), x.rates_B.x(), x.rates_B.y(),
                          x.rates_B.z(), x.airspeed, x.alpha_deg, x.beta_deg, x.tension_top,
                          x.tension_winch, x.contact_force, x.wind_uvw.x(), x.wind_uvw.y(),
                          x.wind_uvw.z()};
    for (std::size_t k = 0; k < cols.size(); ++k) cols[k].push_back(row[k]);
  }
  py::dict trajectory;
  for (std::size_t k = 0; k < cols.size(); ++k) trajectory[names[k]] = column(cols[k]);
  // tether.csv's rows: the nodes of the samples at the tether interval.
  std::vector<double> tt, node, tx, ty, tz;
  for (const std::size_t i :
       app::tether_sample_indices(samples, app::tether_interval_of(r, run->config))) {
    const auto& x = samples[i];
    for (std::size_t k = 0; k < x.nodes.size(); ++k) {
      tt.push_back(x.t);
      node.push_back(static_cast<double>(k));
      tx.push_back(x.nodes[k].x());
      ty.push_back(x.nodes[k].y());
      tz.push_back(x.nodes[k].z());
    }
  }
  py::dict tether;
  tether["t"] = column(tt);
  tether["node"] = column(node);
  tether["x"] = column(tx);
  tether["y"] = column(ty);
  tether["z"] = column(tz);
  py::dict out;
  out["trajectory"] = trajectory;
  out["tether"] = tether;
  out["summary"] = to_python(run->summary);
  out["response"] = to_python(run->summary.at("response"));
  return out;
}

// The shared settings of `kytoon crosscheck` and `kytoon linearize`.
app::CrosscheckRequest check_request(const Scenario& s, const std::vector<double>& speeds,
                                     const std::optional<std::string>& axis,
                                     const std::string& tether, int nodes,
                                     const std::string& added_mass, const std::string& aero_axes,
                                     const std::vector<std::string>& extra_sets) {
  app::CrosscheckRequest r;
  r.input = s.input;
  r.sets = s.sets;
  r.sets.insert(r.sets.end(), extra_sets.begin(), extra_sets.end());
  r.speeds = speeds;
  r.axis = axis;
  r.tether = tether;
  r.settings.segments = nodes;
  r.added_mass = added_mass;
  r.aero_axes = aero_axes;
  return r;
}

py::dict linearize(const Scenario& s, double speed, const std::optional<std::string>& axis,
                   const std::string& tether, int nodes, const std::string& added_mass,
                   const std::string& aero_axes, const std::vector<std::string>& extra_sets) {
  const app::CrosscheckRequest r =
      check_request(s, {speed}, axis, tether, nodes, added_mass, aero_axes, extra_sets);
  std::optional<app::LinearizationRun> run;
  {
    py::gil_scoped_release release;
    run = app::linearization_case(r, s.base);
  }
  const sim::Linearization& lin = run->linearization;
  const auto n = static_cast<py::ssize_t>(lin.size());
  py::array_t<double> a({n, n});
  py::array_t<std::complex<double>> values(n), vectors({n, n});
  auto am = a.mutable_unchecked<2>();
  auto vm = values.mutable_unchecked<1>();
  auto em = vectors.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    vm(i) = lin.eigenvalues(i);
    for (py::ssize_t j = 0; j < n; ++j) {
      am(i, j) = lin.state_matrix(i, j);
      em(i, j) = lin.eigenvectors(i, j);
    }
  }
  py::dict out;
  out["state_matrix"] = a;
  out["states"] = run->states;
  out["eigenvalues"] = values;
  out["eigenvectors"] = vectors;
  out["document"] = to_python(run->document);
  return out;
}

py::dict crosscheck(const Scenario& s, const std::vector<double>& speeds,
                    const std::optional<std::string>& axis, const std::string& mode,
                    const std::string& tether, int nodes, const std::string& added_mass,
                    const std::string& aero_axes, double amplitude, double max_amplitude,
                    bool fit, int threads, const std::vector<std::string>& extra_sets) {
  app::CrosscheckRequest r =
      check_request(s, speeds, axis, tether, nodes, added_mass, aero_axes, extra_sets);
  r.mode = mode;
  r.settings.amplitude_deg = amplitude;
  r.settings.max_amplitude_deg = max_amplitude;
  r.settings.fit = fit;
  r.threads = threads;
  json document;
  {
    py::gil_scoped_release release;
    document = app::crosscheck_case(r, s.base);
  }
  return to_python(document);
}

// `kytoon dynalist DECK --out DIR`: the command's files, and what it printed.
std::string dynalist(const std::string& deck, const std::string& out, bool force,
                     const std::optional<std::string>& component_data,
                     const std::optional<std::string>& modal_data) {
  app::DynalistRequest r;
  r.deck = deck;
  r.out = out;
  r.force = force;
  r.component_data = component_data;
  r.modal_data = modal_data;
  std::ostringstream printed;
  py::gil_scoped_release release;
  app::run_dynalist_command(r, printed);
  return printed.str();
}

}  // namespace
}  // namespace kytoon::python

PYBIND11_MODULE(_kytoon, m) {
  using namespace kytoon::python;
  m.doc() = "kytoon's compiled core; use the package `kytoon` (docs/python.md).";

  // kytoon's failures as the package's error classes (kytoon/__init__.py), raised with the
  // message the command line prints; no other C++ text reaches the user.
  py::register_exception_translator([](std::exception_ptr p) {
    const auto raise = [](const char* cls, py::tuple args) {
      const py::object type = py::module_::import("kytoon").attr(cls);
      PyErr_SetObject(type.ptr(), args.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const kytoon::InputError& e) {
      raise("InputError", py::make_tuple(e.what(), e.file(), e.line(), e.key(), e.detail()));
    } catch (const kytoon::NumericalError& e) {
      raise("NumericalError", py::make_tuple(e.what()));
    } catch (const std::filesystem::filesystem_error& e) {
      raise("Error", py::make_tuple(fmt::format(
                         "{}{}: {}", e.path1().string(),
                         e.path2().empty() ? "" : " (and " + e.path2().string() + ")",
                         e.code().message())));
    } catch (const kytoon::render::LibraryUnavailable& e) {
      raise("Error", py::make_tuple(std::string(e.what())));
    }
  });

  py::class_<Scenario>(m, "_Scenario")
      .def_property_readonly("title", [](const Scenario& s) { return s.base.title; })
      .def_property_readonly("source", [](const Scenario& s) { return s.base.source; })
      .def_property_readonly("line", [](const Scenario& s) { return s.base.line; })
      .def_property_readonly("number", [](const Scenario& s) { return s.number; })
      .def_property_readonly("cases", [](const Scenario& s) { return s.count; })
      .def_property_readonly("sets", [](const Scenario& s) { return s.sets; })
      .def_property_readonly("text", [](const Scenario& s) { return s.text; })
      .def_property_readonly("axes", [](const Scenario& s) { return axes_list(s.base.axes); })
      .def_property_readonly("speeds",
                             [](const Scenario& s) { return column(kytoon::app::case_speeds(s.applied())); })
      .def_property_readonly("parameters", [](const Scenario& s) {
        return to_python(kytoon::app::parameters_json(s.applied()));
      });

  m.def("_load", &load, py::arg("path"), py::arg("choice"));
  m.def("_read_text", &read_text, py::arg("text"), py::arg("name"), py::arg("choice"));
  m.def("_with_sets", &with_sets, py::arg("scenario"), py::arg("sets"));
  m.def("_sweep_report", &sweep_report);
  m.def("_sweep_linearized", &sweep_linearized);
  m.def("_simulate", &simulate);
  m.def("_linearize", &linearize);
  m.def("_crosscheck", &crosscheck);
  m.def("_dynalist", &dynalist);
  m.def("_read_table", [](const std::string& path) { return read_table(path); });
}
