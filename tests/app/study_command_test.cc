// Parameter studies: the study file, its cases (grids, ranges, zips, seeded draws), what each
// case computes (against the commands that compute the same thing alone), failed cases, the
// result folder and its rules, and bad study files (exit 2 naming the key).
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "app/csv_file.h"
#include "app/study_command.h"
#include "app/study_file.h"
#include "models/errors.h"
#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;
using kytoon::testing::CommandRun;
using kytoon::testing::TempDir;

const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios";

fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// A study of the reference scenario with the given tables after its base line.
fs::path study_file(const TempDir& d, const std::string& body, const std::string& name = "s.toml") {
  return write_file(d.path() / name, "base = \"" + kScenarios + "/lrc-reference.toml\"\n" + body);
}

double number(const StudyValue& v) { return std::get<double>(v); }

TEST(StudyFile, GridRunsTheFirstParameterSlowest) {
  TempDir d;
  const auto s = read_study(study_file(d, R"(
[[parameter]]
name = "CLC"
range = { from = 30.0, to = 90.0, count = 3 }
[[parameter]]
name = "shr"
values = [0.2, 0.4]
)").string());
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[1].name, "SHR");  // the NAMELIST spelling, as decks and --set
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 6u);
  const double clc[] = {30, 30, 60, 60, 90, 90}, shr[] = {0.2, 0.4, 0.2, 0.4, 0.2, 0.4};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(number(cases[i].values[0]), clc[i]);
    EXPECT_EQ(number(cases[i].values[1]), shr[i]);
  }
}

TEST(StudyFile, StepRangesHitTheirDecimalsAndZipTakesListsTogether) {
  TempDir d;
  const auto s = read_study(study_file(d, R"(
combine = "zip"
[[parameter]]
name = "SHR"
range = { from = 0.1, to = 0.5, step = 0.1 }
[[parameter]]
name = "CLC"
values = [10, 20, 30, 40, 50]
)").string());
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 5u);
  // The decimal values themselves (0.3, not 0.30000000000000004), the end included.
  const double shr[] = {0.1, 0.2, 0.3, 0.4, 0.5};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(number(cases[i].values[0]), shr[i]);
    EXPECT_EQ(number(cases[i].values[1]), 10.0 * static_cast<double>(i + 1));
  }
}

TEST(StudyFile, DrawsAreSeededAndFollowTheirDistributions) {
  TempDir d;
  const std::string body = R"(
samples = 20000
[[parameter]]
name = "DELCMA"
draw = { distribution = "normal", mean = 0.01, sd = 0.02 }
[[parameter]]
name = "DELCLA"
draw = { distribution = "truncated-normal", mean = 0.0, sd = 0.1, low = -0.05, high = 0.2 }
[[parameter]]
name = "DELCDA"
draw = { distribution = "uniform", low = -1, high = 3 }
)";
  const auto a = study_cases(read_study(study_file(d, "seed = 5\n" + body, "a.toml").string()));
  const auto b = study_cases(read_study(study_file(d, "seed = 5\n" + body, "b.toml").string()));
  const auto c = study_cases(read_study(study_file(d, "seed = 6\n" + body, "c.toml").string()));
  ASSERT_EQ(a.size(), 20000u);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(number(a[i].values[j]), number(b[i].values[j]));
  EXPECT_NE(number(a[0].values[0]), number(c[0].values[0]));
  // The values are the documented ones: u from the top 53 bits of the standard's 64-bit
  // Mersenne Twister, the normal's inverse distribution function.
  std::mt19937_64 rng(5);
  const double u = (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53;
  EXPECT_EQ(number(a[0].values[0]),
            0.01 + 0.02 * boost::math::quantile(boost::math::normal_distribution<double>(), u));
  double sum = 0, squares = 0;
  for (const auto& k : a) {
    const double x = number(k.values[0]);
    sum += x;
    squares += x * x;
    EXPECT_GE(number(k.values[1]), -0.05);
    EXPECT_LE(number(k.values[1]), 0.2);
    EXPECT_GT(number(k.values[2]), -1.0);
    EXPECT_LT(number(k.values[2]), 3.0);
  }
  const double n = static_cast<double>(a.size());
  const double mean = sum / n, sd = std::sqrt(squares / n - mean * mean);
  // Sampling error of 20000 draws: the mean's standard error is sd / sqrt(n) = 1.4e-4 and the
  // sd's about sd / sqrt(2 n) = 1.0e-4; 5 of each (a false failure once in 1.7 million).
  EXPECT_NEAR(mean, 0.01, 5 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.02, 5 * 0.02 / std::sqrt(2 * n));
}

TEST(StudyFile, CasesSetScenarioKeysThroughTheScenarioReader) {
  TempDir d;
  const fs::path base = write_file(d.path() / "base.toml", R"(
title = "with a polynomial drag"
[aero.CD]
kind = "polynomial"
coefficients = [0.0487, 0, 0, 0, 0, 0, 186.2]
)");
  const auto s = read_study(write_file(d.path() / "s.toml", R"(
base = "base.toml"
[[parameter]]
name = "aero.CD.coefficients[0]"
values = [0.05, 0.06]
[[parameter]]
name = "options.aero_axes"
values = ["stability", "wind"]
[[parameter]]
name = "CLC"
values = [70]
)").string());
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 4u);
  const CaseConfig c = study_case_config(s, cases[3]);
  EXPECT_EQ(c.options.aero_axes, linear::AeroAxes::wind);
  EXPECT_EQ(c.params.CLC, 70.0);
  // C_D at alpha0 = 0 is its constant coefficient.
  EXPECT_EQ((*c.aero.find("CD"))(0.0).value, 0.06);
}

TEST(StudyFile, TheSpeedsOfAScenarioAreItsSweepsOwn) {
  // The reference scenario gives its speeds in [speeds] (1 .. 51 m/s): VMIN, DELV and NVEL of
  // a study set them there, as --set does.
  TempDir d;
  const auto s = read_study(study_file(d, "[[parameter]]\nname = \"NVEL\"\nvalues = [3]\n"
                                          "[[parameter]]\nname = \"DELV\"\nvalues = [0.5]\n").string());
  const CaseConfig c = study_case_config(s, study_cases(s).front());
  EXPECT_EQ(case_speeds(c), (std::vector<double>{1.0, 1.5, 2.0}));
}

TEST(StudyFile, BadStudiesNameTheirKey) {
  TempDir d;
  const auto error = [&](const std::string& body) -> InputError {
    try {
      read_study(study_file(d, body).string());
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for:\n" << body;
    return InputError("", 0, "", "");
  };
  EXPECT_EQ(error("[[parameter]]\nname = \"CLX\"\nvalues = [1]\n").key(), "parameter[1].name");
  EXPECT_EQ(error("sample = 3\n[[parameter]]\nname = \"CLC\"\nvalues = [1]\n").key(), "sample");
  EXPECT_EQ(error("[[parameter]]\nname = \"CLC\"\nrange = { from = 1, to = 2 }\n").key(),
            "parameter[1].range");
  EXPECT_EQ(error("[[parameter]]\nname = \"DELCMA\"\ndraw = { distribution = \"normal\", mean = 0 }\n").key(),
            "parameter[1].draw.sd");
  EXPECT_EQ(error("[[parameter]]\nname = \"DELCMA\"\ndraw = { distribution = \"normal\", mean = 0, sd = 1 }\n").key(),
            "samples");
  EXPECT_EQ(error("[[parameter]]\nname = \"CLC\"\nvalues = [1]\n[compute]\nkind = \"sweep\"\n").key(),
            "compute.kind");
  EXPECT_EQ(error("[[parameter]]\nname = \"CLC\"\nvalues = [1]\n[compute]\nkind = \"crosscheck\"\n").key(),
            "compute.speeds");
  const InputError twice = error("[[parameter]]\nname = \"CLC\"\nvalues = [1]\n"
                                 "[[parameter]]\nname = \"parameters.CLC\"\nvalues = [2]\n");
  EXPECT_EQ(twice.line(), 5);
  EXPECT_EQ(twice.key(), "parameter[2].name");
  // An interval of a truncated normal far out in the upper tail still draws (by its mirror
  // image), and one beyond any double's reach is refused.
  EXPECT_EQ(error("samples = 2\n[[parameter]]\nname = \"DELCMA\"\ndraw = { distribution = "
                  "\"truncated-normal\", mean = 0, sd = 0.001, low = 0.05, high = 0.06 }\n")
                .key(),
            "parameter[1].draw");
  EXPECT_EQ(error("[[parameter]]\nname = \"CLC\"\nvalues = [1]\n[compute]\nkind = \"simulation\"\n"
                  "duration = -2\n")
                .key(),
            "compute.duration");
  // More cases than the limit, counted before any is made.
  EXPECT_EQ(error("[[parameter]]\nname = \"CLC\"\nrange = { from = 1, to = 2, count = 1000 }\n"
                  "[[parameter]]\nname = \"SHR\"\nrange = { from = 0, to = 1, count = 1001 }\n")
                .key(),
            "parameter");
}

TEST(StudyFile, FarTruncatedNormalsDrawInsideTheirBounds) {
  TempDir d;
  // 7 to 1000 standard deviations above the mean: probability 1.3e-12, which Phi(7) - 1 in
  // double precision could not resolve.
  const auto s = read_study(study_file(d, "samples = 1000\n[[parameter]]\nname = \"DELCMA\"\n"
                                          "draw = { distribution = \"truncated-normal\", mean = 0, "
                                          "sd = 0.001, low = 0.007, high = 1 }\n").string());
  double lo = 1, hi = 0;
  for (const auto& c : study_cases(s)) {
    lo = std::min(lo, number(c.values[0]));
    hi = std::max(hi, number(c.values[0]));
  }
  EXPECT_GE(lo, 0.007);
  // The tail's scale is sd / 7: nearly all of 1000 draws within 0.007 + 1.5 sd, and not all at
  // one value.
  EXPECT_LT(hi, 0.0085);
  EXPECT_GT(hi, lo);
}

TEST(StudyFile, AnAeroNumberNeedsTheCoefficientsTable) {
  TempDir d;
  const auto s = read_study(study_file(d, "[[parameter]]\nname = \"aero.CD.coefficients[0]\"\nvalues = [0.05]\n").string());
  try {
    study_case_config(s, study_cases(s).front());
    FAIL() << "the reference scenario has no [aero.CD] table";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "parameter[1]");  // the study's table, whose line the message names
    EXPECT_NE(std::string(e.what()).find("aero.CD.coefficients[0] = 0.05"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DELC"), std::string::npos) << e.what();
  }
}

// The study's critical speeds are those of `kytoon sweep` of the same balloon, to the bit:
// one implementation.
TEST(StudyCommand, CriticalSpeedsAreTheSweepsOwn) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [40, 61]\n");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + (d.path() / "st").string()), 0)
      << run.err();
  ASSERT_EQ(run.status("sweep " + kScenarios + "/lrc-reference.toml --set CLC=40 --out " +
                       (d.path() / "sw").string()),
            0)
      << run.err();
  const CsvFile study = read_csv(d.path() / "st" / "study.csv", "", "");
  const CsvFile crit = read_csv(d.path() / "sw" / "longitudinal" / "critical.csv", "", "");
  ASSERT_EQ(study.rows.size(), 2u);
  ASSERT_GE(crit.rows.size(), 1u);
  EXPECT_EQ(study.rows[0][study.column("status")], "ok");
  EXPECT_EQ(study.rows[0][study.column("longitudinal.critical_speed")], crit.rows[0][crit.column("V")]);
  EXPECT_EQ(study.rows[0][study.column("longitudinal.critical_mode")], crit.rows[0][crit.column("mode")]);
  EXPECT_EQ(study.rows[0][study.column("longitudinal.critical_im")], crit.rows[0][crit.column("im")]);
  // The reference configuration (CLC = 61): the swing mode at 22.361694 m/s, as `kytoon sweep`
  // prints it.
  EXPECT_EQ(study.rows[1][study.column("longitudinal.critical_name")], "swing");
  EXPECT_NEAR(std::stod(study.rows[1][study.column("longitudinal.critical_speed")]), 22.361694,
              5e-7);  // the printed 8 digits
}

// The linearized model's critical speed is `kytoon sweep --model linearized`'s, to the bit.
TEST(StudyCommand, LinearizedCriticalSpeedsAreTheSweepsOwn) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [61]\n[compute]\n"
                                   "axes = \"longitudinal\"\nmodel = \"linearized\"\nnodes = 20\n");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + (d.path() / "st").string()), 0) << run.err();
  ASSERT_EQ(run.status("sweep " + kScenarios + "/lrc-reference.toml --axis longitudinal --model "
                       "linearized --nodes 20 --out " + (d.path() / "sw").string()),
            0)
      << run.err();
  const CsvFile study = read_csv(d.path() / "st" / "study.csv", "", "");
  const CsvFile crit = read_csv(d.path() / "sw" / "longitudinal" / "critical.csv", "", "");
  ASSERT_EQ(study.rows.size(), 1u);
  ASSERT_GE(crit.rows.size(), 1u);
  EXPECT_EQ(study.rows[0][study.column("longitudinal.critical_speed")], crit.rows[0][crit.column("V")]);
  EXPECT_EQ(study.rows[0][study.column("longitudinal.critical_mode")], crit.rows[0][crit.column("mode")]);
  // The report's model has no tether segments to set.
  const fs::path bad = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [61]\n[compute]\n"
                                     "nodes = 20\n", "bad.toml");
  EXPECT_EQ(run.status("study " + bad.string() + " --out " + (d.path() / "bad").string()), 2);
  EXPECT_NE(run.err().find("compute.nodes"), std::string::npos) << run.err();
}

TEST(StudyCommand, SameRowsOnAnyNumberOfThreads) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "samples = 12\nseed = 3\n[[parameter]]\nname = \"DELCMA\"\n"
                                   "draw = { distribution = \"normal\", mean = 0, sd = 0.02 }\n");
  std::string first;
  for (const std::string threads : {"1", "2", "3"}) {
    const fs::path out = d.path() / ("t" + threads);
    ASSERT_EQ(run.status("study " + s.string() + " --threads " + threads + " --no-plot --out " +
                         out.string()),
              0)
        << run.err();
    std::ifstream in(out / "study.csv");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (first.empty()) first = text;
    EXPECT_EQ(text, first) << threads << " threads";
  }
}

TEST(StudyCommand, AFailedCaseIsRecordedAndTheStudyGoesOn) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  // A structure of 400 kg cannot be lifted: the sweep refuses the case (report limitation 3);
  // the other cases run.
  const fs::path s = study_file(d, "[[parameter]]\nname = \"WTS\"\nvalues = [140, 4000, 150]\n");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + (d.path() / "o").string()), 0) << run.err();
  const CsvFile t = read_csv(d.path() / "o" / "study.csv", "", "");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][t.column("status")], "ok");
  EXPECT_EQ(t.rows[1][t.column("status")], "failed");
  EXPECT_NE(t.rows[1][t.column("error")].find("WTS"), std::string::npos) << t.rows[1][t.column("error")];
  EXPECT_EQ(t.rows[1][t.column("longitudinal.critical_speed")], "");
  EXPECT_EQ(t.rows[2][t.column("status")], "ok");
  EXPECT_NE(run.out().find("1 failed"), std::string::npos) << run.out();
}

TEST(StudyCommand, BadStudyFilesExitWithCode2AndWriteNothing) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const struct {
    std::string body, expect;
  } bad[] = {
      {"[[parameter]]\nname = \"CLC\"\nvalues = [-5]\n", "s.toml:2: parameter[1]: CLC = -5"},
      {"[[parameter]]\nname = \"CLC\"\nvalue = [5]\n", "parameter[1].value: unknown key"},
      {"[[parameter]]\nname = \"CLC\"\nvalues = [5]\n[plot]\nx = \"SHR\"\n", "plot.x"},
      {"[[parameter]]\nname = \"options.aero_axes\"\nvalues = [\"body\"]\n", "options.aero_axes"},
      // Every listed value is checked before any case runs, not only the first.
      {"[[parameter]]\nname = \"options.aero_axes\"\nvalues = [\"wind\", \"bogus\"]\n",
       "options.aero_axes = bogus"},
      {"[[parameter]]\nname = \"CLC\"\nvalues = [5]\n[plot]\nresults = [\"longitudinal.critical\"]\n",
       "plot.results: 'longitudinal.critical' is not a column"},
  };
  for (const auto& b : bad) {
    const fs::path s = study_file(d, b.body);
    const fs::path out = d.path() / "out";
    EXPECT_EQ(run.status("study " + s.string() + " --out " + out.string()), 2) << b.body;
    EXPECT_NE(run.err().find(b.expect), std::string::npos) << run.err();
    EXPECT_EQ(run.err().find("what()"), std::string::npos);
    EXPECT_FALSE(fs::exists(out)) << b.body;
  }
  // A base that does not exist: named with the study's line.
  write_file(d.path() / "nob.toml", "base = \"nowhere.toml\"\n[[parameter]]\nname = \"CLC\"\nvalues = [5]\n");
  EXPECT_EQ(run.status("study " + (d.path() / "nob.toml").string()), 2);
  EXPECT_NE(run.err().find("nob.toml:1: base"), std::string::npos) << run.err();
}

TEST(StudyCommand, TheFolderRulesHold) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [40, 61]\n");
  const fs::path out = d.path() / "o";
  // Files of the user's: refused, --force or not.
  fs::create_directories(out);
  write_file(out / "notes.txt", "mine");
  EXPECT_EQ(run.status("study " + s.string() + " --force --out " + out.string()), 2);
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  fs::remove(out / "notes.txt");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + out.string()), 0) << run.err();
  // Its own earlier result is replaced; a sweep folder is not a study to continue.
  ASSERT_EQ(run.status("study " + s.string() + " --out " + out.string()), 0) << run.err();
  ASSERT_EQ(run.status("sweep " + kScenarios + "/lrc-reference.toml --out " + (d.path() / "sw").string()), 0);
  EXPECT_EQ(run.status("study " + s.string() + " --resume --out " + (d.path() / "sw").string()), 2);
  EXPECT_NE(run.err().find("expected a `kytoon study` result"), std::string::npos) << run.err();
  // An unfinished study (its journal without study.csv, as a killed run leaves it, the last
  // row cut short) is continued, not replaced.
  ASSERT_TRUE(fs::exists(out / "journal.csv"));  // kept, with each case's seconds
  std::ifstream in(out / "journal.csv");
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  in.close();
  std::string journal = header;
  journal += "\n";
  journal += row1;
  journal += "\n";
  journal += row2.substr(0, row2.size() / 2);  // case 2 cut short
  write_file(out / "journal.csv", journal);
  fs::remove(out / "study.csv");
  EXPECT_EQ(run.status("study " + s.string() + " --out " + out.string()), 2);
  EXPECT_NE(run.err().find("--resume"), std::string::npos) << run.err();
  ASSERT_EQ(run.status("study " + s.string() + " --resume --out " + out.string()), 0) << run.err();
  // The finished case is kept; the one cut short runs again.
  EXPECT_NE(run.out().find("2 cases (1 finished earlier), 1 to run"), std::string::npos) << run.out();
  const CsvFile t = read_csv(out / "study.csv", "", "");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][t.column("status")], "ok");
  // A study file that changed since: its cases are not those of the folder.
  const fs::path changed = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [41, 61]\n", "s2.toml");
  EXPECT_EQ(run.status("study " + changed.string() + " --resume --out " + out.string()), 2);
  EXPECT_NE(run.err().find("changed since this folder was written"), std::string::npos) << run.err();
  // So does one whose [compute] changed: the rows depend on it, though no value did.
  const fs::path computed = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [40, 61]\n"
                                          "[compute]\naxes = \"longitudinal\"\n", "s3.toml");
  EXPECT_EQ(run.status("study " + computed.string() + " --resume --out " + out.string()), 2);
}

TEST(StudyCommand, SimulationStatisticsAreSimulatesOwn) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "[[parameter]]\nname = \"CLC\"\nvalues = [61]\n"
                                   "[compute]\nkind = \"simulation\"\nspeed = 20\nduration = 4\npitch_deg = 1\n");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + (d.path() / "st").string()), 0) << run.err();
  ASSERT_EQ(run.status("simulate " + kScenarios + "/lrc-reference.toml --speed 20 --duration 4 "
                       "--pitch 1 --out " + (d.path() / "sim").string()),
            0)
      << run.err();
  const CsvFile t = read_csv(d.path() / "st" / "study.csv", "", "");
  std::ifstream in(d.path() / "sim" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(t.rows.size(), 1u);
  for (const char* q : {"pitch_deg", "tension_winch"})
    for (const char* st : {"mean", "peak", "rms"})
      EXPECT_EQ(std::stod(t.rows[0][t.column(std::string(q) + "." + st)]),
                j["response"][q][st].get<double>())
          << q << "." << st;
}

TEST(StudyCommand, CrosscheckRootsAreCrosschecksOwn) {
  TempDir d;
  CommandRun run(KYTOON_EXECUTABLE, d.path());
  const fs::path s = study_file(d, "[[parameter]]\nname = \"SHR\"\nvalues = [0.38]\n"
                                   "[compute]\nkind = \"crosscheck\"\naxes = \"longitudinal\"\n"
                                   "speeds = [30]\n");
  ASSERT_EQ(run.status("study " + s.string() + " --out " + (d.path() / "st").string()), 0) << run.err();
  ASSERT_EQ(run.status("crosscheck " + kScenarios + "/lrc-reference.toml --axis longitudinal "
                       "--speed 30 --mode least-stable --out " + (d.path() / "cc").string()),
            0)
      << run.err();
  const CsvFile t = read_csv(d.path() / "st" / "study.csv", "", "");
  std::ifstream in(d.path() / "cc" / "crosscheck.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(j["modes"].size(), 1u);
  const auto& m = j["modes"][0];
  EXPECT_EQ(t.rows[0][t.column("longitudinal.V30.mode")], m["mode"].get<std::string>());
  for (const char* root : {"report", "linearized", "fitted"})
    for (const char* part : {"re", "im"})
      EXPECT_EQ(std::stod(t.rows[0][t.column(std::string("longitudinal.V30.") + root + "_" + part)]),
                m[root][part].get<double>())
          << root << " " << part;
  EXPECT_EQ(t.rows[0][t.column("longitudinal.V30.level2")], m["level2"].get<std::string>());
}

}  // namespace
}  // namespace kytoon::app
