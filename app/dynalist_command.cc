#include "app/dynalist_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/dynalist_deck.h"
#include "app/dynalist_files.h"
#include "app/input_text.h"
#include "app/output_files.h"
#include "app/version.h"
#include "linear/component_synthesis.h"
#include "linear/frequency_response.h"
#include "linear/spectral.h"
#include "models/errors.h"
#include "models/rail_vehicle.h"
#include "render/frf_plot.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using Complex = std::complex<double>;
using nlohmann::json;
using namespace dynalist;

namespace {

// The largest system Segment 3 synthesizes (uncoupled p-coordinates): its dense first-order
// matrices of twice that order stay within a few hundred MB, and its eigenproblem within
// minutes. DYNALIST's own limit was 50 system coordinates.
constexpr long kMaxSynthesisCoordinates = 1000;

// The state of a run, carried from step to step and from case to case, as the 1973
// program's tapes and common blocks were.
struct RunState {
  std::string file;                       // the deck, for messages
  ComponentDataFile cdf;                  // the component data file
  std::optional<ModalData> core;          // modal data in core (IRESP != 0)
  std::optional<ModalData> mdf;           // the modal data file (IRESP = 2)
  bool mdf_written = false;               // this run wrote an M.D.F.
};

// What one case produced, for the terminal and summary.json.
struct CaseOutput {
  std::vector<std::string> lines;         // terminal summary
  json steps = json::array();
  std::vector<std::string> warnings;
  int systems = 0, responses = 0;
};

std::string name_text(double name) { return fmt::format("{:.2f}", name); }

// A root as "re ± im i" (a complex root stands for its conjugate pair).
std::string root_text(Complex l) {
  if (l.imag() == 0) return fmt::format("{:.7g}", l.real());
  return fmt::format("{:.7g} ± {:.7g}i", l.real(), std::abs(l.imag()));
}

// Damping ratio -Re / |lambda| (1 for a zero root, which has no oscillation to damp).
double damping_ratio(Complex l) { return std::abs(l) > 0 ? -l.real() / std::abs(l) : 1.0; }

// The least-damped root: smallest damping ratio (an unstable root first).
int least_damped(const Eigen::VectorXcd& lambda) {
  int best = -1;
  for (int r = 0; r < lambda.size(); ++r)
    if (best < 0 || damping_ratio(lambda[r]) < damping_ratio(lambda[best]) - 1e-9 ||
        (std::abs(damping_ratio(lambda[r]) - damping_ratio(lambda[best])) <= 1e-9 &&
         lambda[r].imag() > lambda[best].imag()))
      best = r;
  return best;
}

int unstable_roots(const Eigen::VectorXcd& lambda) {
  int n = 0;
  for (Eigen::Index r = 0; r < lambda.size(); ++r) n += lambda[r].real() > 0 ? 1 : 0;
  return n;
}

// "; unstable: 2 roots with a positive real part" (nothing when stable).
std::string stability_text(const Eigen::VectorXcd& lambda) {
  const int n = unstable_roots(lambda);
  if (n == 0) return {};
  return fmt::format("; UNSTABLE: {} root{} with a positive real part", n, n == 1 ? "" : "s");
}

json root_json(Complex l) {
  return {{"re", l.real()}, {"im", l.imag()}, {"damping_ratio", damping_ratio(l)},
          {"hz", std::abs(l.imag()) / (2 * std::numbers::pi)}};
}

void write_roots(const fs::path& dir, const Eigen::VectorXcd& lambda) {
  CsvTable t(dir / "roots.csv", {"mode", "re", "im"});
  for (int r = 0; r < lambda.size(); ++r) {
    t.number(r + 1).number(lambda[r].real()).number(lambda[r].imag());
    t.end_row();
  }
  t.write();
}

// Mode shapes in long form: one row per mode and coordinate.
void write_modes(const fs::path& dir, const Eigen::MatrixXcd& shapes, int first_coordinate) {
  CsvTable t(dir / "modes.csv", {"mode", "coord", "re", "im"});
  for (Eigen::Index r = 0; r < shapes.cols(); ++r)
    for (Eigen::Index i = 0; i < shapes.rows(); ++i) {
      t.number(static_cast<double>(r + 1)).number(static_cast<double>(first_coordinate + i))
          .number(shapes(i, r).real()).number(shapes(i, r).imag());
      t.end_row();
    }
  t.write();
}

// A folder name for the n-th output of one kind in a case: "system", "system-2", ...
std::string numbered(const std::string& stem, int n) {
  return n <= 1 ? stem : fmt::format("{}-{}", stem, n);
}

// Modal data of one part alone or of a synthesized system, with its u-coordinate map.
ModalData modal_data(std::string source, linear::ModalSystem sys,
                     const std::vector<const StoredComponent*>& parts) {
  ModalData m;
  m.source = std::move(source);
  m.system = std::move(sys);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    for (int i = 0; i < parts[p]->component.nu(); ++i) {
      m.part_of_u.push_back(static_cast<int>(p));
      m.local_u.push_back(i);
    }
    m.part_names.push_back(parts[p]->component.name);
    m.part_inputs.push_back(parts[p]->generated);
  }
  return m;
}

void keep_response_data(RunState& state, int iresp, ModalData data, json& step) {
  if (iresp == 0) {
    state.core.reset();
    return;
  }
  step["response_data"] = iresp == 2 ? "core and modal data file" : "core";
  if (iresp == 2) {
    state.mdf = data;
    state.mdf->part_inputs.clear();  // a file does not keep the generated forces
    state.mdf_written = true;
  }
  state.core = std::move(data);
}

// ---- Segment 1 ---------------------------------------------------------------------------

void segment1(RunState& state, const Step& step, const Compo& g, const fs::path& dir,
              CaseOutput& out) {
  if (!(std::abs(g.comnam) < 1e6))
    throw InputError(state.file, g.line, "COMNAM",
                     "expected a component name below 1E6 in magnitude, such as 1.00");
  StoredComponent stored;
  if (g.igen != 0) {
    const models::RailComponent rail = g.igen == 1
                                           ? models::generate_car(g.rail, state.file, g.line)
                                           : models::generate_truck(g.rail, state.file, g.line);
    const auto n = rail.m.rows();
    stored.component = linear::make_component(g.comnam, 0, 0, static_cast<int>(n), rail.m,
                                              rail.c, rail.k, Eigen::MatrixXd::Identity(n, n));
    stored.generated = GeneratedInputs{g.igen, rail.wheelsets};
  } else {
    stored.component = linear::make_component(g.comnam, g.ncon, g.nrigs, g.nfree, g.amass,
                                              g.damp, g.stiff, g.phi);
  }
  const linear::Component& c = stored.component;
  const std::string label = linear::component_label(c.name);
  json s = {{"segment", 1}, {"line", step.line}, {"component", c.name},
            {"generated", g.igen == 1 ? "car" : g.igen == 2 ? "truck" : "no"},
            {"nu", c.nu()}, {"ncon", c.ncon}, {"nrigs", c.nrigs}, {"nfree", c.nfree},
            {"modes", c.modes.lambda.size()}};
  std::string line = fmt::format("  {}: {} p-coordinates ({} constraint, {} rigid-body, {} free)",
                                 label, c.order(), c.ncon, c.nrigs, c.nfree);
  if (g.igen != 0) line += g.igen == 1 ? ", generated car" : ", generated truck";
  if (c.nfree > 0) {
    const std::string folder = "component-" + name_text(c.name);
    fs::create_directories(dir / folder);
    write_roots(dir / folder, c.modes.lambda);
    write_modes(dir / folder, c.modes.right.topRows(c.nfree), c.boundary() + 1);
    const int ld = least_damped(c.modes.lambda);
    s["folder"] = folder;
    s["least_damped"] = root_json(c.modes.lambda[ld]);
    s["unstable_roots"] = unstable_roots(c.modes.lambda);
    line += fmt::format("; {} modes, least damped {} (damping ratio {:.4g}){} -> {}/",
                        c.modes.lambda.size(), root_text(c.modes.lambda[ld]),
                        damping_ratio(c.modes.lambda[ld]), stability_text(c.modes.lambda),
                        folder);
  } else {
    line += "; no free coordinates, no modes";
  }
  out.lines.push_back(line);
  if (step.newtap == 0) state.cdf.components.clear();
  state.cdf.add_or_replace(stored);
  const StoredComponent* kept = state.cdf.find(c.name);
  if (step.iresp != 0)
    keep_response_data(state, step.iresp,
                       modal_data(label, linear::component_system(kept->component), {kept}), s);
  else
    state.core.reset();
  out.steps.push_back(s);
}

// ---- Segment 2 ---------------------------------------------------------------------------

void segment2(RunState& state, const Step& step, const Editt& g, CaseOutput& out) {
  const std::size_t n = state.cdf.components.size();
  if (g.nmode2.size() != n)
    throw InputError(state.file, g.line, "NMODE2",
                     fmt::format("gives {} components, but the component data file holds {} "
                                 "(one element per component, in the file's order)",
                                 g.nmode2.size(), n));
  json s = {{"segment", 2}, {"line", step.line}, {"components", json::array()}};
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < n; ++i) {
    linear::Component& c = state.cdf.components[i].component;
    const int total = static_cast<int>(c.modes.lambda.size());
    const int keep = g.nmode2[i];
    const int at = i < g.nmode2_lines.size() ? g.nmode2_lines[i] : g.line;
    if (keep < 0 || keep > total)
      throw InputError(state.file, at, fmt::format("NMODE2({})", i + 1),
                       fmt::format("{} modes to keep, but {} has {} on file", keep,
                                   linear::component_label(c.name), total));
    const std::vector<int> modes =
        i < g.modes.size() ? g.modes[i] : std::vector<int>{};
    if (static_cast<int>(modes.size()) != keep)
      throw InputError(state.file, g.line, fmt::format("MODES(1,{})", i + 1),
                       fmt::format("lists {} modes, but NMODE2({}) = {}", modes.size(), i + 1,
                                   keep));
    std::vector<int> split;
    try {
      split = linear::keep_modes(c, modes);
    } catch (const std::out_of_range& e) {
      throw InputError(state.file, g.line, fmt::format("MODES(1,{})", i + 1), e.what());
    }
    for (int r : split)
      out.warnings.push_back(fmt::format(
          "{}: mode {} is kept without its complex conjugate; the synthesized system is then "
          "complex and its response is not that of a real system",
          linear::component_label(c.name), r));
    s["components"].push_back({{"component", c.name}, {"kept", c.numbers}, {"split_pairs", split}});
    parts.push_back(fmt::format("{} keeps {} of {}", name_text(c.name), keep, total));
  }
  state.core.reset();
  out.lines.push_back("  truncation: " + (parts.empty() ? std::string("no components") : fmt::format("{}", fmt::join(parts, ", "))));
  out.steps.push_back(s);
}

// ---- Segment 3 ---------------------------------------------------------------------------

void segment3(RunState& state, const Step& step, const Syn& g, const fs::path& dir,
              CaseOutput& out) {
  std::vector<const StoredComponent*> parts;
  linear::Assembly a;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < g.prenam.size(); ++i) {
    const StoredComponent* c = state.cdf.find(g.prenam[i]);
    if (c == nullptr) {
      std::vector<std::string> have;
      for (const auto& s : state.cdf.components) have.push_back(name_text(s.component.name));
      throw InputError(state.file, g.line, fmt::format("PRENAM({})", i + 1),
                       fmt::format("no component {} on the component data file ({})",
                                   name_text(g.prenam[i]),
                                   have.empty() ? std::string("it is empty")
                                                : "it holds " + fmt::format("{}", fmt::join(have, ", "))));
    }
    parts.push_back(c);
    a.parts.push_back(&c->component);
    names.push_back(name_text(c->component.name));
  }
  // The synthesis works on dense matrices of twice the uncoupled p-coordinates: bounded
  // before anything is allocated, as the components are.
  long np = 0, nu_all = 0;
  for (const auto* c : a.parts) np += c->order(), nu_all += c->nu();
  if (np > kMaxSynthesisCoordinates || nu_all > 4 * kMaxSynthesisCoordinates)
    throw InputError(state.file, g.line, "PRENAM",
                     fmt::format("the system would have {} uncoupled p-coordinates and {} "
                                 "u-coordinates; kytoon synthesizes systems of at most {} and {}",
                                 np, nu_all, kMaxSynthesisCoordinates,
                                 4 * kMaxSynthesisCoordinates));
  if (g.nrowg > np)
    throw InputError(state.file, g.line, "NROWG",
                     fmt::format("{} constraints on {} p-coordinates: each constraint "
                                 "eliminates one coordinate",
                                 g.nrowg, np));
  a.g = g.g;
  for (int k : g.kdep) a.kdep.push_back(k - 1);
  linear::ModalSystem sys;
  try {
    sys = linear::synthesize(a);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw InputError(state.file, g.line, what.starts_with("KDEP") ? "KDEP" : "G", what);
  }
  ++out.systems;
  const std::string folder = numbered("system", out.systems);
  fs::create_directories(dir / folder);
  write_roots(dir / folder, sys.lambda);
  write_modes(dir / folder, sys.modes_u, 1);
  const int nu = static_cast<int>(sys.state.c.rows());
  const int ld = least_damped(sys.lambda);
  json s = {{"segment", 3}, {"line", step.line}, {"folder", folder}, {"parts", g.prenam},
            {"u_coordinates", nu}, {"constraints", g.nrowg}, {"roots", sys.lambda.size()},
            {"eigenvector_conditioning", sys.conditioning}};
  std::string line = fmt::format("  system: {} parts ({}), {} u-coordinates, {} constraints, {} roots",
                                 parts.size(), fmt::join(names, " "), nu, g.nrowg, sys.lambda.size());
  if (ld >= 0) {
    s["least_damped"] = root_json(sys.lambda[ld]);
    line += fmt::format("; least damped {} (damping ratio {:.4g}, {:.4g} Hz)", root_text(sys.lambda[ld]),
                        damping_ratio(sys.lambda[ld]),
                        std::abs(sys.lambda[ld].imag()) / (2 * std::numbers::pi));
  }
  s["unstable_roots"] = unstable_roots(sys.lambda);
  line += stability_text(sys.lambda);
  out.lines.push_back(line + " -> " + folder + "/");
  keep_response_data(state, step.iresp, modal_data("system", std::move(sys), parts), s);
  out.steps.push_back(s);
}

// ---- Segment 4 ---------------------------------------------------------------------------

// The forces of IGEN != 0: each forced coordinate must be a wheelset coordinate of a
// generated component.
void generated_forces(const RunState& state, const ModalData& data, const Shake& g,
                      linear::HarmonicForces& f) {
  if (data.part_inputs.empty())
    throw InputError(state.file, g.line, "IGEN",
                     "the generated wheel-rail forces are not kept in a modal data file (as in "
                     "the 1973 program): give FORC0, FORC1, FORC2 instead");
  for (std::size_t j = 0; j < g.laxle.size(); ++j) {
    const int u = g.laxle[j] - 1;
    const int part = data.part_of_u[static_cast<std::size_t>(u)];
    const int local = data.local_u[static_cast<std::size_t>(u)];
    const auto& inputs = data.part_inputs[static_cast<std::size_t>(part)];
    bool found = false;
    if (inputs)
      for (const auto& w : inputs->wheelsets) {
        if (w.yaw == local) {
          f.forc0[j] = w.yaw_forc0, f.forc1[j] = w.yaw_forc1, f.forc2[j] = w.yaw_forc2;
          found = true;
        } else if (w.lateral == local) {
          f.forc0[j] = w.lateral_forc0, f.forc1[j] = w.lateral_forc1, f.forc2[j] = w.lateral_forc2;
          found = true;
        }
      }
    if (!found)
      throw InputError(state.file, g.line, fmt::format("LAXLE({})", j + 1),
                       fmt::format("u-coordinate {} is coordinate {} of {} (part {}), not a "
                                   "wheelset coordinate of a generated car or truck (IGEN = 1 "
                                   "takes the forces from those)",
                                   u + 1, local + 1,
                                   linear::component_label(data.part_names[static_cast<std::size_t>(part)]),
                                   part + 1));
  }
}

void segment4(RunState& state, const Step& step, const Shake& g, const fs::path& dir,
              const std::string& title, CaseOutput& out) {
  const ModalData* data = nullptr;
  if (step.iresp == 2) {
    if (!state.mdf)
      throw InputError(state.file, step.line, "IRESP",
                       "IRESP = 2 reads the modal data file, but no earlier step of this run "
                       "wrote one (IRESP = 2 in Segment 1 or 3) and none was given with "
                       "--modal-data");
    data = &*state.mdf;
  } else {
    if (!state.core)
      throw InputError(state.file, step.line, "NTYPE",
                       "Segment 4 needs response data: run Segment 1 or 3 just before with "
                       "IRESP = 1 or 2, or read a modal data file with IRESP = 2 here");
    data = &*state.core;
  }
  const linear::ModalSystem& sys = data->system;
  const int nu = static_cast<int>(sys.state.c.rows());
  const int nmodes = static_cast<int>(sys.lambda.size());
  auto check_coordinates = [&](const std::vector<int>& list, const char* name) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i] < 1 || list[i] > nu)
        throw InputError(state.file, g.line, fmt::format("{}({})", name, i + 1),
                         fmt::format("u-coordinate {} does not exist: the {} has u-coordinates "
                                     "1 to {}",
                                     list[i], data->source, nu));
  };
  check_coordinates(g.laxle, "LAXLE");
  check_coordinates(g.look, "LOOK");
  if (g.naxle < 1) throw InputError(state.file, g.line, "NAXLE", "expected at least one forced coordinate");
  if (g.nlook < 1) throw InputError(state.file, g.line, "NLOOK", "expected at least one observed coordinate");
  if (!(g.omin > 0) || !(g.omax > g.omin))
    throw InputError(state.file, g.line, g.omin > 0 ? "OMAX" : "OMIN",
                     fmt::format("expected 0 < OMIN < OMAX (Hz, a logarithmic scale), found "
                                 "OMIN = {}, OMAX = {}",
                                 g.omin, g.omax));
  if (g.nstep < 1 || g.nstep > 100000)
    throw InputError(state.file, g.line, "NSTEP", "expected 1 to 100000 divisions");
  // The response table holds NLOOK x (NSTEP + 1) complex values: bounded before allocation.
  if (static_cast<double>(g.look.size()) * (g.nstep + 1) > 2e7)
    throw InputError(state.file, g.line, "NSTEP",
                     fmt::format("{} coordinates x {} frequencies is more than the 2e7 "
                                 "response values one call of Segment 4 may compute: observe "
                                 "fewer coordinates or use fewer divisions",
                                 g.look.size(), g.nstep + 1));
  if (g.kind < 0 || g.kind > 2)
    throw InputError(state.file, g.line, "KIND", "expected 0 (displacement), 1 (velocity) or 2 (acceleration)");
  const bool random = g.npsd >= 2;
  if (g.npsd == 1) throw InputError(state.file, g.line, "NPSD", "expected 0 or at least 2 PSD points");
  if (random && g.isin != 0)
    throw InputError(state.file, g.line, "ISIN",
                     "a random (NPSD) and a sinusoidal (ISIN) input cannot be given in one call "
                     "of Segment 4: make two calls");
  if (g.isin != 0 && (!(g.hite > 0) || !(g.hertz > 0)))
    throw InputError(state.file, g.line, !(g.hite > 0) ? "HITE" : "HERTZ",
                     "the sinusoidal input needs HITE > 0 (amplitude) and HERTZ > 0 (its frequency)");
  linear::BrokenLineSpectrum spectrum;
  if (random) {
    try {
      spectrum = linear::BrokenLineSpectrum(g.cycls, g.psd);
    } catch (const std::invalid_argument& e) {
      throw InputError(state.file, g.line, "CYCLS/PSD", e.what());
    }
    if (spectrum.lowest() > g.omin * (1 + 1e-12) || spectrum.highest() < g.omax * (1 - 1e-12))
      throw InputError(state.file, g.line, "CYCLS",
                       fmt::format("the PSD is given from {} to {} Hz but must cover the "
                                   "frequency range OMIN = {} to OMAX = {} Hz",
                                   spectrum.lowest(), spectrum.highest(), g.omin, g.omax));
  }
  if (const int n = unstable_roots(sys.lambda); n > 0)
    out.warnings.push_back(fmt::format(
        "the {} responding at line {} has {} root{} with a positive real part: its frequency "
        "response is the Fourier transform of an unstable system, not a steady state it "
        "reaches",
        data->source, step.line, n, n == 1 ? "" : "s"));
  linear::HarmonicForces forces{g.forc0, g.forc1, g.forc2, g.phase};
  if (g.igen != 0) generated_forces(state, *data, g, forces);

  std::vector<int> look, axle;
  for (int u : g.look) look.push_back(u - 1);
  for (int u : g.laxle) axle.push_back(u - 1);
  // All modes: the Hessenberg solve; MORE modes: the modal sum over MODES.
  std::optional<linear::FrequencyResponse> full;
  std::optional<linear::ModalResponse> modal;
  std::vector<int> kept;
  if (g.more > nmodes)
    throw InputError(state.file, g.line, "MORE",
                     fmt::format("{} modes to keep, but the {} has {}", g.more, data->source,
                                 nmodes));
  // MORE given: the modal sum over MODES (all of them too: MORE = NCOLT sums every mode).
  const bool truncated = g.more > 0;
  if (truncated) {
    if (sys.left_t.rows() != nmodes)
      throw NumericalError(fmt::format(
          "the eigenvectors of the {} are not independent (reciprocal condition {:.3g}), so its "
          "response cannot be formed from a set of its modes: leave MORE and MODES out (the "
          "full response needs no eigenvectors)",
          data->source, sys.conditioning));
    std::vector<bool> listed(static_cast<std::size_t>(nmodes), false);
    for (std::size_t i = 0; i < g.modes.size(); ++i) {
      if (g.modes[i] < 1 || g.modes[i] > nmodes)
        throw InputError(state.file, g.line, fmt::format("MODES({})", i + 1),
                         fmt::format("mode {} does not exist: the {} has modes 1 to {}",
                                     g.modes[i], data->source, nmodes));
      if (listed[static_cast<std::size_t>(g.modes[i] - 1)])
        throw InputError(state.file, g.line, fmt::format("MODES({})", i + 1),
                         fmt::format("mode {} is listed twice", g.modes[i]));
      listed[static_cast<std::size_t>(g.modes[i] - 1)] = true;
      kept.push_back(g.modes[i] - 1);
    }
    if (static_cast<int>(kept.size()) != g.more)
      throw InputError(state.file, g.line, "MODES",
                       fmt::format("lists {} modes, but MORE = {}", kept.size(), g.more));
    linear::ModalResponse m;
    m.lambda.resize(g.more);
    m.cv.resize(static_cast<Eigen::Index>(look.size()), g.more);
    m.wb.resize(g.more, static_cast<Eigen::Index>(axle.size()));
    for (int r = 0; r < g.more; ++r) {
      const int mode = kept[static_cast<std::size_t>(r)];
      m.lambda[r] = sys.lambda[mode];
      // C V is the stored u-shape; w_r^T B a plain (not conjugating) product.
      for (std::size_t i = 0; i < look.size(); ++i)
        m.cv(static_cast<Eigen::Index>(i), r) = sys.modes_u(look[i], mode);
      for (std::size_t j = 0; j < axle.size(); ++j)
        m.wb(r, static_cast<Eigen::Index>(j)) =
            (sys.left_t.row(mode) * sys.state.b.col(axle[j])).value();
    }
    modal = std::move(m);
  } else {
    full.emplace(sys.state, look, axle);
  }

  const std::vector<double> hz = linear::log_frequencies(g.omin, g.omax, g.nstep);
  const std::size_t nf = hz.size(), nl = look.size();
  std::vector<std::vector<Complex>> y(nl, std::vector<Complex>(nf));
  for (std::size_t k = 0; k < nf; ++k) {
    const double w = 2 * std::numbers::pi * hz[k];
    const Eigen::VectorXcd f = forces.at(w);
    Eigen::VectorXcd r = full ? full->response(w, f) : modal->response(w, f);
    r *= std::pow(Complex(0.0, w), g.kind);
    for (std::size_t i = 0; i < nl; ++i) y[i][k] = r[static_cast<Eigen::Index>(i)];
  }

  ++out.responses;
  const std::string folder = numbered("response", out.responses);
  fs::create_directories(dir / folder);
  std::vector<std::string> columns = {"coord", "hz", "log10_hz", "amplitude", "phase_deg"};
  if (random) columns.insert(columns.end(), {"psd_input", "psd_response"});
  if (g.isin != 0) columns.insert(columns.end(), {"sine_input", "sine_response"});
  CsvTable frf(dir / folder / "frf.csv", columns);
  std::vector<double> input_psd(nf), sine(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    if (random) input_psd[k] = spectrum.at(hz[k]);
    // The sinusoidal irregularity keeps the ratio of amplitude to wavelength: HITE at HERTZ,
    // inversely proportional to frequency (docs/dynalist.md, "Sinusoidal input").
    if (g.isin != 0) sine[k] = g.hite * g.hertz / hz[k];
  }
  const char* kind_word[] = {"displacement", "velocity", "acceleration"};
  json mean_squares = json::object();
  std::vector<std::string> ms_text;
  std::optional<CsvTable> ms;
  if (random) ms.emplace(dir / folder / "mean_square.csv", std::vector<std::string>{"coord", "mean_square"});
  for (std::size_t i = 0; i < nl; ++i) {
    render::FrfCurve curve;
    curve.coordinate = fmt::format("u-coordinate {}", g.look[i]);
    curve.response = kind_word[g.kind];
    std::vector<double> psd_r(nf);
    for (std::size_t k = 0; k < nf; ++k) {
      const double amp = std::abs(y[i][k]);
      double phase = std::arg(y[i][k]) * 180 / std::numbers::pi;
      if (phase <= -180) phase += 360;  // (-180, 180]
      frf.number(g.look[i]).number(hz[k]).number(std::log10(hz[k])).number(amp).number(phase);
      curve.hz.push_back(hz[k]);
      curve.amplitude.push_back(amp);
      curve.phase_deg.push_back(phase);
      if (random) {
        psd_r[k] = amp * amp * input_psd[k];
        frf.number(input_psd[k]).number(psd_r[k]);
      }
      if (g.isin != 0) frf.number(sine[k]).number(amp * sine[k]);
      frf.end_row();
    }
    if (random) {
      const double m2 = linear::power_law_integral(hz, psd_r);
      ms->number(g.look[i]).number(m2);
      ms->end_row();
      mean_squares[std::to_string(g.look[i])] = m2;
      ms_text.push_back(fmt::format("u{} {:.4g}", g.look[i], m2));
      curve.psd_input = input_psd;
      curve.psd_response = psd_r;
      curve.mean_square = m2;
    }
    if (g.isin != 0) {
      curve.sine_input = sine;
      for (std::size_t k = 0; k < nf; ++k) curve.sine_response.push_back(curve.amplitude[k] * sine[k]);
    }
    if (g.iplot != 0 && i < g.nplot.size() && g.nplot[i] != 0) {
      render::FrfPlotOptions options;
      options.title = title;
      options.size_inches = g.size;
      try {
        render::write_frf_plot(curve, options, dir / folder / fmt::format("u{}", g.look[i]));
      } catch (const std::invalid_argument& e) {
        throw InputError((dir / folder).string(), 0, "IPLOT", e.what());
      }
    }
  }
  frf.write();
  double input_ms = 0;
  if (random) {
    input_ms = spectrum.integral(g.omin, g.omax);
    ms->text("input").number(input_ms);
    ms->end_row();
    ms->write();
  }
  json s = {{"segment", 4}, {"line", step.line}, {"folder", folder}, {"source", data->source},
            {"kind", kind_word[g.kind]}, {"look", g.look}, {"forced", g.laxle},
            {"frequencies", nf}, {"omin_hz", g.omin}, {"omax_hz", g.omax},
            {"modes_used", truncated ? g.more : nmodes}};
  std::string line = fmt::format("  response: {} at u {} to forces at u {}, {} frequencies {:g}-{:g} Hz",
                                 kind_word[g.kind], fmt::join(g.look, " "), fmt::join(g.laxle, " "),
                                 nf, g.omin, g.omax);
  if (truncated) line += fmt::format(", {} of {} modes", g.more, nmodes);
  if (random) {
    s["mean_square"] = mean_squares;
    s["mean_square_input"] = input_ms;
    line += fmt::format("; mean squares {}, input {:.4g}", fmt::join(ms_text, ", "), input_ms);
  }
  if (g.isin != 0) {
    s["sine"] = {{"hite", g.hite}, {"hertz", g.hertz}};
    line += fmt::format("; sinusoidal input {:g} at {:g} Hz (amplitude proportional to 1/f)", g.hite, g.hertz);
  }
  out.lines.push_back(line + " -> " + folder + "/");
  out.steps.push_back(s);
}

// Writes a data file compactly; a file larger than kytoon reads back (kMaxInputBytes) is
// still written, with a warning.
void write_data_file(const fs::path& file, const json& j, std::vector<std::string>& warnings) {
  const std::string text = j.dump() + "\n";
  if (text.size() > kMaxInputBytes)
    warnings.push_back(fmt::format(
        "{} is {} MB, more than the {} MB that --component-data and --modal-data read back",
        file.filename().string(), text.size() >> 20, kMaxInputBytes >> 20));
  write_text_file(file, text);
}

// Runs one case into `dir`.
CaseOutput run_case(RunState& state, const Case& c, const fs::path& dir) {
  CaseOutput out;
  out.lines.push_back(c.title.empty() ? std::string("(untitled case)") : c.title);
  for (const Step& step : c.steps) {
    try {
      if (const auto* g = std::get_if<Compo>(&step.group)) segment1(state, step, *g, dir, out);
      if (const auto* g = std::get_if<Editt>(&step.group)) segment2(state, step, *g, out);
      if (const auto* g = std::get_if<Syn>(&step.group)) segment3(state, step, *g, dir, out);
      if (const auto* g = std::get_if<Shake>(&step.group)) segment4(state, step, *g, dir, c.title, out);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}:{}: Segment {}: {}", state.file, step.line, step.ntype, e.what()));
    }
  }
  for (const auto& w : out.warnings) out.lines.push_back("  warning: " + w);
  return out;
}

}  // namespace

void run_dynalist_command(const DynalistRequest& request, std::ostream& out) {
  const std::string text = read_input_file(request.deck, "DECK", "a DYNALIST II deck");
  require_utf8(text, request.deck);
  const std::vector<Case> cases = read_deck(text, request.deck);
  RunState state;
  state.file = request.deck;
  if (request.component_data) state.cdf = read_component_data(*request.component_data);
  if (request.modal_data) state.mdf = read_modal_data(*request.modal_data);

  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") / fs::path(request.deck).stem();
  StagedDirectory staged(dir, ResultKind::dynalist, request.force);
  std::vector<CaseOutput> outputs;
  json case_list = json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path rel = cases.size() == 1 ? fs::path() : fs::path(fmt::format("case-{}", i + 1));
    fs::create_directories(staged.path() / rel);
    outputs.push_back(run_case(state, cases[i], staged.path() / rel));
    case_list.push_back({{"folder", rel.string()}, {"title", cases[i].title},
                         {"line", cases[i].line}, {"steps", outputs.back().steps},
                         {"warnings", outputs.back().warnings}});
  }
  json summary = {{"kytoon", kVersion}, {"deck", request.deck}, {"units", "the deck's"},
                  {"cases", case_list}};
  std::vector<std::string> out_warnings;
  if (!state.cdf.components.empty()) {
    write_data_file(staged.path() / kComponentDataName, to_json(state.cdf), out_warnings);
    summary["component_data"] = kComponentDataName;
  }
  if (state.mdf_written) {
    write_data_file(staged.path() / kModalDataName, to_json(*state.mdf), out_warnings);
    summary["modal_data"] = kModalDataName;
  }
  summary["warnings"] = out_warnings;
  write_text_file(staged.path() / "summary.json", summary.dump(2) + "\n");
  staged.commit();
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const fs::path where = cases.size() == 1 ? dir : dir / fmt::format("case-{}", i + 1);
    for (const auto& l : outputs[i].lines) out << l << "\n";
    out << "  results: " << where.lexically_normal().string() << "/\n";
  }
  for (const auto& w : out_warnings) out << "  warning: " << w << "\n";
}

}  // namespace kytoon::app
