#include "app/study_command.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <unistd.h>

#include "app/crosscheck_command.h"
#include "app/csv_file.h"
#include "app/heap_tuning.h"
#include "app/input_text.h"
#include "app/mpi_transport.h"
#include "app/number_text.h"
#include "app/output_files.h"
#include "app/simulate_command.h"
#include "app/study_plot.h"
#include "app/sweep_command.h"
#include "app/version.h"
#include "models/errors.h"
#include "models/parallel.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kJournal = "journal.csv";
const std::vector<std::string> kFinalFiles = {"study.csv", "study.json", "study.png", "study.svg"};

// 64-bit FNV-1a of a text: the fingerprint of what a rank read.
std::uint64_t fingerprint(std::string_view text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  return h;
}

// What a study folder's rows depend on: the study file's text and its base's.
nlohmann::json inputs_json(const StudyDefinition& s, const std::string& study_text) {
  return {{"study_file", s.file}, {"study_text", study_text}, {"base", s.base},
          {"base_text", s.base_text}};
}

// The [compute] table as the cases ran it (unset settings left out).
nlohmann::json compute_json(const StudyDefinition& s) {
  const StudyCompute& k = s.compute;
  const char* kinds[] = {"critical-speeds", "crosscheck", "simulation"};
  nlohmann::json axes = nlohmann::json::array();
  for (auto a : s.axes) axes.push_back(linear::axis_name(a));
  nlohmann::json j = {{"kind", kinds[static_cast<int>(k.kind)]}, {"axes", axes}};
  if (k.kind == StudyCompute::Kind::critical_speeds) j["model"] = k.model;
  if (k.kind == StudyCompute::Kind::crosscheck) {
    j["speeds"] = k.speeds;
    j["mode"] = k.mode;
  }
  {
    if (k.tether) j["tether"] = *k.tether;
    if (k.added_mass) j["added_mass"] = *k.added_mass;
    if (k.nodes) j["nodes"] = *k.nodes;
  }
  for (const auto& [key, v] : {std::pair{"speed", k.speed}, std::pair{"duration", k.duration},
                               std::pair{"pitch_deg", k.pitch_deg}, std::pair{"yaw_deg", k.yaw_deg},
                               std::pair{"roll_deg", k.roll_deg}, std::pair{"gust", k.gust}})
    if (v) j[key] = *v;
  if (!k.turbulence.empty()) {
    j["turbulence"] = k.turbulence;
    j["seed"] = k.seed;
  }
  return j;
}

// Message tags between the ranks.
// kHello: a rank's study read (or not) and its fingerprint; kGo / kStop: rank 0's answer.
enum Tag : int { kReady = 1, kResult = 2, kCase = 3, kStop = 4, kHello = 5, kGo = 6 };

constexpr const char* kInputs = "inputs.json";  // the study and base texts of the folder

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += csv_cell(cells[i]);
  }
  return line + "\n";
}

const char* const kSimulationQuantities[] = {"pitch_deg", "yaw_deg", "roll_deg", "tension_winch",
                                             "tension_top"};
const char* const kStatistics[] = {"mean", "min", "max", "peak", "rms"};
const char* const kCriticalColumns[] = {"critical_speed", "critical_mode", "critical_name",
                                        "critical_im", "unstable_at_lowest", "least_stable_V",
                                        "least_stable_mode", "least_stable_name",
                                        "least_stable_re", "least_stable_im"};
const char* const kCrosscheckColumns[] = {"mode", "name", "report_re", "report_im",
                                          "linearized_re", "linearized_im", "fitted_re",
                                          "fitted_im", "mac", "level1", "level2"};

// How many result columns a case has (result_columns' count, without their names).
std::size_t result_count(const StudyDefinition& s) {
  switch (s.compute.kind) {
    case StudyCompute::Kind::critical_speeds: return s.axes.size() * std::size(kCriticalColumns);
    case StudyCompute::Kind::crosscheck:
      return s.axes.size() * s.compute.speeds.size() * std::size(kCrosscheckColumns);
    case StudyCompute::Kind::simulation:
      return std::size(kSimulationQuantities) * std::size(kStatistics);
  }
  return 0;
}

std::vector<std::string> result_columns(const StudyDefinition& s) {
  const std::vector<linear::Axis>& axes = s.axes;
  std::vector<std::string> cols;
  switch (s.compute.kind) {
    case StudyCompute::Kind::critical_speeds:
      for (auto a : axes)
        for (const char* c : kCriticalColumns)
          cols.push_back(fmt::format("{}.{}", linear::axis_name(a), c));
      break;
    case StudyCompute::Kind::crosscheck:
      for (auto a : axes)
        for (double v : s.compute.speeds)
          for (const char* c : kCrosscheckColumns)
            cols.push_back(fmt::format("{}.V{}.{}", linear::axis_name(a), shortest_text(v), c));
      break;
    case StudyCompute::Kind::simulation:
      for (const char* q : kSimulationQuantities)
        for (const char* st : kStatistics) cols.push_back(fmt::format("{}.{}", q, st));
      break;
  }
  return cols;
}

// The sweep's critical speed (the lowest crossing where a branch becomes unstable with
// increasing speed, where the model holds) and least-stable root (over the speeds where the
// model holds) of each axis.
std::vector<std::string> critical_cells(const CaseRun& run, const std::vector<linear::Axis>& axes) {
  std::vector<std::string> cells;
  for (auto want : axes) {
    std::size_t a = 0;
    while (a < run.sweep.axes.size() && run.sweep.axes[a].axis != want) ++a;
    if (a == run.sweep.axes.size())
      throw NumericalError(fmt::format("the sweep has no {} axis", linear::axis_name(want)));
    const auto& st = run.stability[a];
    const linear::StabilityEvent* first = nullptr;
    for (const auto& e : st.events)
      if (e.kind == linear::EventKind::crossing && e.valid && !e.branches.empty() &&
          e.branches.front().unstable_above && !e.branches.front().unstable_below) {
        first = &e;
        break;
      }
    if (first) {
      cells.push_back(shortest_text(first->V));
      cells.push_back(first->branches.front().mode);
      cells.push_back(first->branches.front().name);
      cells.push_back(shortest_text(first->root.imag()));
    } else {
      cells.insert(cells.end(), 4, "");
    }
    bool at_lowest = false;
    for (const auto& u : st.intervals)
      at_lowest = at_lowest || (u.lo.kind == linear::EndKind::sweep_end && u.lo.valid &&
                                u.lo.V == run.speeds.front());
    cells.push_back(at_lowest ? "yes" : "no");
    const linear::SpeedMargin* best = nullptr;
    for (const auto& m : run.margins[a])
      if (m.least_stable.root >= 0 && m.valid &&
          (!best || m.least_stable.lambda.real() > best->least_stable.lambda.real()))
        best = &m;
    if (best) {
      cells.push_back(shortest_text(best->V));
      cells.push_back(best->least_stable.mode);
      cells.push_back(best->least_stable.name);
      cells.push_back(shortest_text(best->least_stable.lambda.real()));
      cells.push_back(shortest_text(best->least_stable.lambda.imag()));
    } else {
      cells.insert(cells.end(), 5, "");
    }
  }
  return cells;
}

std::string json_number_cell(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "";
  return shortest_text(j[key].get<double>());
}

std::vector<std::string> crosscheck_cells(const StudyDefinition& s, const nlohmann::json& doc,
                                          const std::vector<linear::Axis>& axes) {
  std::vector<std::string> cells;
  const nlohmann::json& modes = doc.at("modes");
  for (auto a : axes)
    for (double v : s.compute.speeds) {
      const nlohmann::json* m = nullptr;
      for (const auto& x : modes)
        if (x.value("axis", "") == linear::axis_name(a) && x.value("V", -1.0) == v) {
          m = &x;
          break;
        }
      if (!m) {
        cells.insert(cells.end(), std::size(kCrosscheckColumns), "");
        continue;
      }
      const auto sub = [&](const char* k) { return m->contains(k) ? (*m)[k] : nlohmann::json(); };
      cells.push_back(m->value("mode", ""));
      cells.push_back(m->value("name", ""));
      for (const char* k : {"report", "linearized", "fitted"}) {
        cells.push_back(json_number_cell(sub(k), "re"));
        cells.push_back(json_number_cell(sub(k), "im"));
      }
      cells.push_back(json_number_cell(*m, "mac"));
      cells.push_back(m->value("level1", ""));
      cells.push_back(m->value("level2", ""));
    }
  return cells;
}

std::vector<std::string> simulation_cells(const nlohmann::json& response) {
  std::vector<std::string> cells;
  for (const char* q : kSimulationQuantities)
    for (const char* st : kStatistics) {
      if (!response.contains(q)) throw NumericalError(fmt::format("the run's response has no {}", q));
      cells.push_back(json_number_cell(response[q], st));
    }
  return cells;
}

std::vector<std::string> compute_results(const StudyDefinition& s, const StudyCase& sc,
                                         const std::vector<linear::Axis>& axes) {
  CaseConfig c = study_case_config(s, sc);
  const StudyCompute& k = s.compute;
  switch (k.kind) {
    case StudyCompute::Kind::critical_speeds: {
      c.axes = axes;
      validate_case(c);
      if (k.model == "report") return critical_cells(sweep_report_case(std::move(c)), axes);
      SweepRequest r;
      r.input = s.base;
      r.model = k.model;
      r.tether = k.tether;
      r.added_mass = k.added_mass;
      r.nodes = k.nodes;
      return critical_cells(sweep_case(std::move(c), r), axes);
    }
    case StudyCompute::Kind::crosscheck: {
      CrosscheckRequest r;
      r.input = s.base;
      r.axis = axes.size() == 2 ? "both" : std::string(linear::axis_name(axes.front()));
      r.speeds = k.speeds;
      r.mode = k.mode;
      r.tether = k.tether.value_or("quasi-static");
      r.added_mass = k.added_mass.value_or("report");
      if (k.nodes) r.settings.segments = *k.nodes;
      r.threads = 1;
      return crosscheck_cells(s, crosscheck_case(r, std::move(c)), axes);
    }
    case StudyCompute::Kind::simulation: {
      SimulateRequest r;
      r.input = s.base;
      r.tether = k.tether.value_or("quasi-static");
      r.added_mass = k.added_mass.value_or("report");
      const auto give = [&](const char* option, const std::optional<double>& v, double& into) {
        if (!v) return;
        into = *v;
        r.given.insert(option);
      };
      give("--speed", k.speed, r.config.wind_speed);
      give("--duration", k.duration, r.config.duration);
      give("--pitch", k.pitch_deg, r.config.disturbance.pitch_deg);
      give("--yaw", k.yaw_deg, r.config.disturbance.yaw_deg);
      give("--roll", k.roll_deg, r.config.disturbance.roll_deg);
      give("--gust", k.gust, r.config.disturbance.gust);
      if (k.nodes) {
        r.config.segments = *k.nodes;
        r.given.insert("--nodes");
      }
      if (k.tether) r.given.insert("--tether");
      if (k.added_mass) r.given.insert("--added-mass");
      if (!k.turbulence.empty()) {
        r.wind.turbulence = k.turbulence;
        r.wind.seed = k.seed;
        r.given.insert("--turbulence");
        r.given.insert("--seed");
      }
      const SimulationRun run = simulate_case(r, std::move(c));
      return simulation_cells(run.summary.at("response"));
    }
  }
  return {};
}

}  // namespace

std::vector<std::string> study_columns(const StudyDefinition& study) {
  std::vector<std::string> cols = {"case"};
  for (const auto& p : study.parameters) cols.push_back(p.name);
  cols.push_back("status");
  cols.push_back("error");
  for (auto& c : result_columns(study)) cols.push_back(std::move(c));
  return cols;
}

std::vector<std::string> run_study_case(const StudyDefinition& study, std::size_t index,
                                        const StudyCase& c) {
  std::vector<std::string> row = {std::to_string(index + 1)};
  for (const auto& v : c.values) row.push_back(study_value_text(v));
  const std::size_t results = result_count(study);
  const models::LoopThreadLimit one(1);  // the cases run side by side, each on its thread
  std::string error;
  try {
    std::vector<std::string> r = compute_results(study, c, study.axes);
    if (r.size() != results) throw NumericalError("the case gave the wrong number of results");
    row.push_back("ok");
    row.push_back("");
    row.insert(row.end(), r.begin(), r.end());
    return row;
  } catch (const InputError& e) {
    error = e.what();
  } catch (const NumericalError& e) {
    error = e.what();
  } catch (const std::bad_alloc&) {
    error = "out of memory";
  } catch (const std::exception& e) {
    error = fmt::format("internal error: {}", e.what());
  }
  row.push_back("failed");
  row.push_back(error);
  row.insert(row.end(), results, "");
  return row;
}

namespace {

// The finished rows of a study folder (journal.csv, or study.csv of a finished study),
// checked against the study: same columns, and each row's parameter values those of its case.
// `complete`, if given, receives the length of the table's complete rows (without a last row
// cut short).
std::map<std::size_t, std::string> finished_rows(const fs::path& dir, const StudyDefinition& study,
                                                 const std::vector<StudyCase>& cases,
                                                 const std::vector<std::string>& columns,
                                                 std::uintmax_t* complete = nullptr) {
  std::map<std::size_t, std::string> rows;
  const bool journal = fs::exists(dir / kJournal);
  const fs::path file = journal ? dir / kJournal : dir / "study.csv";
  if (!fs::exists(file)) return rows;
  std::string text = read_input_file(file.string(), "--resume", "the study's table");
  // A row cut short when the process was killed while writing it: not a finished case.
  if (const auto end = text.rfind('\n'); end != std::string::npos) text.resize(end + 1);
  else text.clear();
  if (complete) *complete = text.size();
  if (text.empty()) return rows;
  const CsvFile csv = parse_csv(text, file);
  std::vector<std::string> expected = columns;
  if (journal) expected.push_back("seconds");
  if (csv.header != expected)
    throw InputError(file.string(), 1, "--resume",
                     "its columns are not those of this study: the study file changed since the "
                     "folder was written; start again with --force");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& cells = csv.rows[r];
    std::size_t n = 0;
    bool ok = !cells[0].empty() && cells[0].size() < 10;
    for (char ch : cells[0]) ok = ok && ch >= '0' && ch <= '9';
    if (ok) n = std::stoul(cells[0]);
    if (!ok || n < 1 || n > cases.size())
      throw InputError(file.string(), csv.lines[r], "case",
                       fmt::format("expected a case number 1 .. {}", cases.size()));
    for (std::size_t j = 0; j < study.parameters.size(); ++j)
      if (cells[1 + j] != study_value_text(cases[n - 1].values[j]))
        throw InputError(file.string(), csv.lines[r], study.parameters[j].name,
                         fmt::format("case {} was run with {} = {}, the study file now gives {}: "
                                     "the study changed; start again with --force",
                                     n, study.parameters[j].name, cells[1 + j],
                                     study_value_text(cases[n - 1].values[j])));
    // The row as study.csv writes it, then (from the journal) the seconds it took.
    const std::vector<std::string> row(cells.begin(),
                                       cells.begin() + static_cast<std::ptrdiff_t>(columns.size()));
    rows[n - 1] = csv_line(row) + (journal ? cells.back() : std::string());
  }
  return rows;
}

// The cases still to run and what has finished, shared by the threads of rank 0 and its
// MPI loop; each finished case goes to the journal at once (one write of one line).
class Ledger {
 public:
  Ledger(std::deque<std::size_t> pending, int journal_fd, std::size_t total, std::size_t already,
         bool show_progress)
      : pending_(std::move(pending)), fd_(journal_fd), total_(total), done_(already),
        progress_(show_progress), start_(Clock::now()) {}

  std::optional<std::size_t> next() {
    std::lock_guard lock(mutex_);
    if (pending_.empty()) return std::nullopt;
    const std::size_t i = pending_.front();
    pending_.pop_front();
    return i;
  }

  void finish(const std::string& journal_line, bool failed) {
    std::lock_guard lock(mutex_);
    std::size_t off = 0;
    while (off < journal_line.size()) {
      const ssize_t w = ::write(fd_, journal_line.data() + off, journal_line.size() - off);
      if (w < 0) {
        if (errno == EINTR) continue;
        if (!write_error_) write_error_ = std::string(std::strerror(errno));
        break;
      }
      off += static_cast<std::size_t>(w);
    }
    ++done_;
    ++run_;
    if (failed) ++failed_;
    show();
  }

  void show() {
    if (!progress_) return;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    const double left = run_ > 0 ? t / static_cast<double>(run_) * static_cast<double>(total_ - done_) : 0;
    std::cerr << fmt::format("\r  study: {} / {} cases{}, {:.0f} s{}   ", done_, total_,
                             failed_ ? fmt::format(" ({} failed)", failed_) : "", t,
                             run_ > 0 && done_ < total_ ? fmt::format(", about {:.0f} s left", left) : "")
              << std::flush;
  }

  void end_progress() {
    if (progress_) std::cerr << "\n";
  }

  std::optional<std::string> write_error() {
    std::lock_guard lock(mutex_);
    return write_error_;
  }

 private:
  std::mutex mutex_;
  std::deque<std::size_t> pending_;
  int fd_;
  std::size_t total_, done_, run_ = 0, failed_ = 0;
  bool progress_;
  Clock::time_point start_;
  std::optional<std::string> write_error_;
};

// One case as a journal line: its row and the seconds it took.
std::pair<std::string, bool> journal_entry(const StudyDefinition& s, const std::vector<StudyCase>& cases,
                                           std::size_t i) {
  const auto t0 = Clock::now();
  std::vector<std::string> row = run_study_case(s, i, cases[i]);
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool failed = row[1 + s.parameters.size()] == "failed";
  std::string line = csv_line(row);
  line.pop_back();
  return {line + "," + fmt::format("{:.6f}", sec) + "\n", failed};
}

// What can be checked before any case runs: the keys every case sets (on a probe case), every
// listed value (a NAMELIST variable's range; a scenario key's value through the reader), and
// the plot's columns. Random draws are not checked: one out of range is a failed case.
void check_before_running(const StudyDefinition& s, const std::vector<std::string>& columns) {
  const StudyCase probe = probe_case(s);
  study_case_config(s, probe);
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const auto& p = s.parameters[j];
    const auto* info = p.namelist ? models::find_parameter(p.name) : nullptr;
    std::set<std::string> seen;
    for (const auto& v : p.values) {
      if (!seen.insert(study_value_text(v)).second) continue;
      if (info) {
        if (const double* x = std::get_if<double>(&v))
          if (const std::string bad = models::check_parameter_value(*info, *x); !bad.empty())
            throw InputError(s.file, p.line, p.where,
                             fmt::format("{} = {}: {}", p.name, study_value_text(v), bad));
        continue;
      }
      StudyCase c = probe;
      c.values[j] = v;
      study_case_config(s, c);
    }
  }
  for (const auto& r : s.plot.results)
    if (std::find(columns.begin(), columns.end(), r) == columns.end())
      throw InputError(s.file, s.plot.line, "plot.results",
                       fmt::format("'{}' is not a column of study.csv (its columns: {})", r,
                                   fmt::join(columns, ", ")));
}

unsigned threads_of(const StudyRequest& r, bool mpi) {
  if (r.threads < 0 || r.threads > kMaxStudyThreads)
    throw InputError("command line", 0, "--threads",
                     fmt::format("expected 0 .. {}, got {}", kMaxStudyThreads, r.threads));
  if (r.threads > 0) return static_cast<unsigned>(r.threads);
  return mpi ? 1u : std::max(1u, std::thread::hardware_concurrency());
}

// A worker rank: asks rank 0 for cases, computes them on its threads and sends each row
// back as it finishes; a row counts as delivered when rank 0 answers with the next case.
void serve_rank(MpiTransport& mpi, const StudyDefinition& s, const std::vector<StudyCase>& cases,
                unsigned threads) {
  std::mutex m;
  std::condition_variable cv, results;  // a case for the threads; a result for the loop
  std::deque<std::size_t> inbox;
  std::deque<std::string> outbox;
  unsigned stops = 0;
  bool stopped = false;
  std::vector<std::jthread> pool;
  allow_thread_heaps(threads + 1);
  for (unsigned t = 0; t < threads; ++t) mpi.send(0, kReady, "");
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (;;) {
        std::size_t i = 0;
        {
          std::unique_lock lock(m);
          cv.wait(lock, [&] { return !inbox.empty() || stopped; });
          if (inbox.empty()) return;
          i = inbox.front();
          inbox.pop_front();
        }
        auto [line, failed] = journal_entry(s, cases, i);
        {
          std::lock_guard lock(m);
          outbox.push_back(fmt::format("{}\n{}", failed ? 1 : 0, line));
        }
        results.notify_one();
      }
    });
  // Every message to rank 0 is answered once; while no answer is due (every thread
  // computing) the loop sleeps until a thread has a result, so that polling does not take
  // the CPU from the cases (OpenMPI binds a rank's threads to one core).
  unsigned due = threads;  // the READYs
  while (stops < threads) {
    std::deque<std::string> send;
    {
      std::unique_lock lock(m);
      if (due == 0) results.wait_for(lock, std::chrono::milliseconds(100), [&] { return !outbox.empty(); });
      send.swap(outbox);
    }
    for (const auto& msg : send) mpi.send(0, kResult, msg);
    due += static_cast<unsigned>(send.size());
    bool got = false;
    while (auto msg = mpi.poll()) {
      got = true;
      std::lock_guard lock(m);
      if (msg->tag == kCase) inbox.push_back(std::stoul(msg->data));
      else if (msg->tag == kStop) ++stops;
      else continue;
      --due;
    }
    if (got) cv.notify_all();
    else if (due > 0 && send.empty()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  {
    std::lock_guard lock(m);
    stopped = true;
  }
  cv.notify_all();
  pool.clear();
}

}  // namespace

void run_study_command(const StudyRequest& request, std::ostream& out, bool show_progress) {
  const auto t_start = Clock::now();
  std::unique_ptr<MpiTransport> mpi;
  if (launched_rank()) mpi = MpiTransport::open();
  const int rank = mpi ? mpi->rank() : 0;
  const int ranks = mpi ? mpi->size() : 1;
  StudyDefinition study;
  std::vector<StudyCase> cases;
  std::vector<std::string> columns;
  std::string study_text;
  unsigned threads = 1;
  // Every rank reads the study; a failure is reported by rank 0 alone.
  std::exception_ptr failure;
  try {
    threads = threads_of(request, mpi != nullptr);
    study_text = read_input_file(request.file, "", "a study file (.toml)");
    study = parse_study(study_text, request.file);
    cases = study_cases(study);
    columns = study_columns(study);
    check_before_running(study, columns);
  } catch (const InputError&) {
    failure = std::current_exception();
  }
  const std::string print =
      failure ? "fail" : std::to_string(fingerprint(study.base_text, fingerprint(study_text)));

  if (rank != 0) {
    // Tell rank 0 what was read, then wait for its answer: the cases to ask for, or the end.
    mpi->send(0, kHello, print);
    for (;;) {
      if (auto msg = mpi->poll()) {
        if (msg->tag == kStop) throw QuietExit{0};
        if (msg->tag == kGo) break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    serve_rank(*mpi, study, cases, threads);
    throw QuietExit{0};
  }

  const auto stop_all = [&] {
    for (int r = 1; r < ranks; ++r) mpi->send(r, kStop, "");
  };
  if (mpi) {
    std::string problem;
    for (int heard = 0; heard < ranks - 1;) {
      auto msg = mpi->poll();
      if (!msg) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (msg->tag != kHello) continue;
      ++heard;
      if (!problem.empty() || failure) continue;
      if (msg->data == "fail")
        problem = fmt::format("rank {} could not read the study or its base", msg->source);
      else if (msg->data != print)
        problem = fmt::format("rank {} read another study file or base than rank 0", msg->source);
    }
    if (failure || !problem.empty()) stop_all();
    if (!problem.empty())
      throw InputError(request.file, 0, "mpirun",
                       problem + ": every rank must see the study file and its base at the same "
                                 "paths, with the same content (a shared folder, or copies)");
  }
  if (failure) std::rethrow_exception(failure);

  const fs::path dir = request.out ? fs::path(*request.out)
                                   : fs::path("kytoon-results") / fs::path(request.file).stem();
  std::map<std::size_t, std::string> done;
  int fd = -1;
  std::vector<std::string> listed = {kJournal, kInputs};
  listed.insert(listed.end(), kFinalFiles.begin(), kFinalFiles.end());
  std::vector<std::string> header = columns;
  header.push_back("seconds");
  try {
    const FolderContent content = inspect_folder(dir);
    const bool unfinished = content.state == FolderContent::State::kytoon &&
                            content.kind == ResultKind::study && fs::exists(dir / kJournal) &&
                            !fs::exists(dir / "study.csv");
    if (request.resume) {
      if (content.state != FolderContent::State::kytoon || content.kind != ResultKind::study)
        throw InputError(dir.string(), 0, "--resume",
                         fmt::format("expected a `kytoon study` result to continue; the folder holds {}",
                                     content.state == FolderContent::State::absent ? "nothing" : content.description));
      // The rows depend on the study file and the base as a whole ([compute], the base's
      // tables), not only on the parameters' values: both must be those the folder ran.
      const nlohmann::json was = read_result_json(dir / kInputs, "--resume", "the inputs of a kytoon study");
      if (was.value("study_text", "") != study_text || was.value("base_text", "") != study.base_text)
        throw InputError(dir.string(), 0, "--resume",
                         fmt::format("the study file or its base changed since this folder was "
                                     "written ({} holds what it ran): start again with --force",
                                     kInputs));
      std::uintmax_t complete = 0;
      done = finished_rows(dir, study, cases, columns, &complete);
      // A row cut short by a kill is dropped from the journal before rows are added to it.
      if (fs::exists(dir / kJournal) && fs::file_size(dir / kJournal) > complete)
        fs::resize_file(dir / kJournal, complete);
    } else {
      check_output_folder(dir, ResultKind::study, request.force);
      if (unfinished && !request.force)
        throw InputError(dir.string(), 0, "--out",
                         "holds an unfinished study: continue it with --resume, or start it again "
                         "with --force");
      // A new study: the folder made with its marker, its inputs and the journal's header, in
      // one step.
      StagedDirectory staged(dir, ResultKind::study, request.force);
      write_text_file(staged.path() / kJournal, csv_line(header));
      write_text_file(staged.path() / kInputs, inputs_json(study, study_text).dump(1) + "\n");
      staged.commit();
    }
    write_result_marker(dir, ResultKind::study, listed);
    if (!fs::exists(dir / kJournal)) {
      // A finished study without its journal: its rows go back into one.
      std::string text = csv_line(header);
      for (const auto& [i, row] : done) text += row.substr(0, row.size() - 1) + ",0\n";
      write_text_file(dir / kJournal, text);
    }
    fd = ::open((dir / kJournal).c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0)
      throw InputError((dir / kJournal).string(), 0, "", fmt::format("cannot write: {}", std::strerror(errno)));
  } catch (...) {
    if (mpi) stop_all();
    throw;
  }
  for (int r = 1; r < ranks; ++r) mpi->send(r, kGo, "");

  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (!done.count(i)) pending.push_back(i);
  const std::size_t to_run = pending.size();
  if (!mpi) threads = static_cast<unsigned>(std::clamp<std::size_t>(to_run, 1, threads));
  out << fmt::format("{}\n  study {}; base {}; {} case{}{}, {} to run on {}{} thread{}\n", study.title,
                     request.file, study.base, cases.size(), cases.size() == 1 ? "" : "s",
                     done.empty() ? "" : fmt::format(" ({} finished earlier)", done.size()), to_run,
                     ranks > 1 ? fmt::format("{} ranks, ", ranks) : "", threads,
                     threads == 1 ? "" : "s")
      << std::flush;
  allow_thread_heaps(threads + (mpi ? 1 : 0));
  Ledger ledger(std::move(pending), fd, cases.size(), done.size(), show_progress);
  ledger.show();
  {
    std::vector<std::jthread> pool;
    // With MPI, rank 0's loop hands out cases; its own threads compute beside it.
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        while (auto i = ledger.next()) {
          auto [line, failed] = journal_entry(study, cases, *i);
          ledger.finish(line, failed);
        }
      });
    if (mpi) try {
      // Each rank asks once per thread at the start and once with every result; it stops
      // when each of its threads has had its stop.
      std::map<int, unsigned> stops;
      int finished_ranks = 0;
      // Polled at 0.25 ms after a message, backing off to 4 ms while none comes (the ranks
      // ask only when a case finishes), so that the loop leaves the CPU to rank 0's own case.
      auto pause = std::chrono::microseconds(250);
      while (finished_ranks < ranks - 1) {
        auto msg = mpi->poll();
        if (!msg) {
          std::this_thread::sleep_for(pause);
          pause = std::min(pause * 2, std::chrono::microseconds(4000));
          continue;
        }
        pause = std::chrono::microseconds(250);
        if (msg->tag == kResult) {
          // "FAILED\nLINE": 1 if the case failed, then its journal line.
          const auto a = msg->data.find('\n');
          ledger.finish(msg->data.substr(a + 1), msg->data.substr(0, a) == "1");
        } else if (msg->tag != kReady) {
          continue;
        }
        if (auto i = ledger.next()) {
          mpi->send(msg->source, kCase, std::to_string(*i));
        } else {
          mpi->send(msg->source, kStop, "");
          if (++stops[msg->source] == threads) ++finished_ranks;
        }
      }
    } catch (const std::exception& e) {
      // The other ranks wait for this one's answers: the failure ends them all.
      std::cerr << "\nkytoon: numerical failure: the study's MPI exchange on rank 0: " << e.what()
                << "\n";
      mpi->abort(1);
    }
  }
  ledger.end_progress();
  ::close(fd);
  if (auto e = ledger.write_error())
    throw InputError((dir / kJournal).string(), 0, "", fmt::format("cannot write: {}", *e));

  // Every case finished: the table in case order, the summary and the plot.
  std::map<std::size_t, std::string> rows = finished_rows(dir, study, cases, columns);
  if (rows.size() != cases.size())
    throw NumericalError(fmt::format("the study's journal holds {} of its {} cases", rows.size(), cases.size()));
  std::string table = csv_line(columns);
  double case_seconds = 0;
  std::size_t failed = 0;
  std::vector<double> times;
  for (const auto& [i, r] : rows) {
    const auto cut = r.rfind('\n');
    table += r.substr(0, cut + 1);
    times.push_back(std::strtod(r.substr(cut + 1).c_str(), nullptr));
    case_seconds += times.back();
  }
  const CsvFile csv = parse_csv(table, dir / "study.csv");
  const std::size_t status = 1 + study.parameters.size();
  for (const auto& r : csv.rows) failed += r[status] == "failed";
  std::sort(times.begin(), times.end());
  StagedDirectory staged(dir, ResultKind::study, true, WriteMode::merge);
  write_text_file(staged.path() / "study.csv", table);
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : study.parameters) {
    nlohmann::json j = {{"name", p.name}, {"key", p.key}, {"line", p.line}};
    if (p.draw) {
      const char* kinds[] = {"uniform", "normal", "truncated-normal"};
      j["draw"] = {{"distribution", kinds[static_cast<int>(p.draw->kind)]}};
      if (p.draw->kind != StudyDraw::Kind::normal) {
        j["draw"]["low"] = p.draw->low;
        j["draw"]["high"] = p.draw->high;
      }
      if (p.draw->kind != StudyDraw::Kind::uniform) {
        j["draw"]["mean"] = p.draw->mean;
        j["draw"]["sd"] = p.draw->sd;
      }
    } else {
      nlohmann::json values = nlohmann::json::array();
      for (const auto& v : p.values) {
        if (const double* x = std::get_if<double>(&v)) values.push_back(*x);
        else values.push_back(std::get<std::string>(v));
      }
      j["values"] = values;
    }
    params.push_back(j);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
  nlohmann::json summary = {
      {"kytoon", {{"version", kVersion}}},
      {"study", {{"file", study.file}, {"title", study.title}, {"base", study.base},
                 {"case", study.base_case + 1}, {"combine", study.zip ? "zip" : "grid"},
                 {"samples", study.samples}, {"seed", study.seed}, {"parameters", params},
                 {"compute", compute_json(study)}}},
      {"columns", columns},
      {"cases", cases.size()},
      {"failed", failed},
      {"timings",
       {{"this_run", {{"wall_seconds", wall}, {"cases_run", to_run}, {"ranks", ranks},
                      {"threads_per_rank", threads}}},
        {"case_seconds", {{"total", case_seconds},
                          {"min", times.empty() ? 0.0 : times.front()},
                          {"median", times.empty() ? 0.0 : times[times.size() / 2]},
                          {"max", times.empty() ? 0.0 : times.back()}}}}}};
  std::string plot_note;
  if (request.plot) plot_note = write_study_plot(study, csv, staged.path() / "study");
  summary["plot"] = plot_note.empty() ? nlohmann::json(nullptr) : nlohmann::json(plot_note);
  write_text_file(staged.path() / "study.json", summary.dump(2) + "\n");
  staged.commit();
  out << fmt::format("  {} case{} ({} failed) in {:.2f} s; results in {}/: study.csv, study.json{}\n",
                     cases.size(), cases.size() == 1 ? "" : "s", failed, wall, dir.string(),
                     fs::exists(dir / "study.png") ? ", study.png, study.svg" : "");
  if (!plot_note.empty() && !fs::exists(dir / "study.png")) out << "  plot: " << plot_note << "\n";
}

}  // namespace kytoon::app
