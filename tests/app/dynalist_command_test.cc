// Tests `kytoon dynalist`: the four sample problems of the DYNALIST II manual end to end
// (sample 2 against every printed number of its Appendix A), the data files between runs,
// and bad decks (exit 2, nothing written).
#include "app/dynalist_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/dynalist_deck.h"
#include "app/input_text.h"
#include "linear/component_synthesis.h"
#include "models/errors.h"
#include "support/reference_table.h"
#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;
using Complex = std::complex<double>;

fs::path deck(const std::string& name) { return fs::path(KYTOON_SOURCE_DIR) / "scenarios" / name; }

// Runs a deck into `out`; returns what it printed.
std::string run(const fs::path& d, const fs::path& out, std::optional<std::string> modal = {}) {
  DynalistRequest r;
  r.deck = d.string();
  r.out = out.string();
  r.modal_data = std::move(modal);
  std::ostringstream text;
  run_dynalist_command(r, text);
  return text.str();
}

testing::ReferenceTable table(const fs::path& csv) { return testing::read_reference_table(csv.string()); }

// Half a unit of the last digit of a value printed with `digits` significant digits.
double half_unit(double printed, int digits) {
  if (printed == 0) return 0;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(printed))) - (digits - 1));
}

// Every printed root has a computed one within half a unit of its 7th digit (the print's
// precision, 1 % margin for our rounding), each computed root used once.
void expect_roots(const fs::path& roots_csv, const std::string& reference) {
  const auto ours = table(roots_csv);
  const auto ref = table(fs::path(testing::reference_dir()) / "dynalist" / reference);
  ASSERT_EQ(ours.rows.size(), ref.rows.size()) << roots_csv;
  std::vector<bool> used(ours.rows.size(), false);
  for (const auto& row : ref.rows) {
    const Complex p(row[0], row[1]);
    std::size_t best = ours.rows.size();
    for (std::size_t i = 0; i < ours.rows.size(); ++i) {
      const Complex c(ours.rows[i][1], ours.rows[i][2]);
      if (!used[i] && (best == ours.rows.size() ||
                       std::abs(c - p) < std::abs(Complex(ours.rows[best][1], ours.rows[best][2]) - p)))
        best = i;
    }
    used[best] = true;
    EXPECT_NEAR(ours.rows[best][1], p.real(), 1.01 * half_unit(p.real(), 7)) << p;
    EXPECT_NEAR(ours.rows[best][2], p.imag(), 1.01 * half_unit(p.imag(), 7)) << p;
  }
}

class DynalistSample2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("s2");
    printed_ = run(deck("dynalist-sample-2.deck"), dir_->path() / "out");
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path out() { return dir_->path() / "out"; }
  static testing::TempDir* dir_;
  static std::string printed_;
};
testing::TempDir* DynalistSample2::dir_ = nullptr;
std::string DynalistSample2::printed_;

TEST_F(DynalistSample2, ComponentAndSystemRootsToThePrintedSevenDigits) {
  expect_roots(out() / "component-1.00" / "roots.csv", "dynalist_s2_component_roots.csv");
  expect_roots(out() / "system" / "roots.csv", "dynalist_s2_system_roots.csv");
  EXPECT_FALSE(fs::exists(out() / "component-2.00")) << "the rigid car has no free coordinates";
}

// The 553 printed rows of the frequency response (acceleration, KIND = 2) to 4 digits.
// Three printed cells disagree with the rest of their own row and are listed: at u15,
// log10 f = -1.34 and -1.32 the printed amplitudes 8.248E-02 and 9.044E-02 contradict the
// printed response PSDs 6.125E-05 and 7.364E-05 of the same rows (PSD = amplitude^2 x 9E-03
// needs 8.250E-02 and 9.046E-02, which kytoon gives); at u11, log10 f = 1.00 the printed
// phase 1.489E+02 is 148.77 deg in kytoon, whose amplitude and PSD there match the print.
TEST_F(DynalistSample2, FrequencyResponseToThePrintedFourDigits) {
  const auto ours = table(out() / "response" / "frf.csv");
  const auto ref = table(fs::path(testing::reference_dir()) / "dynalist" / "dynalist_s2_frf.csv");
  const std::set<std::tuple<int, int, std::string>> slips = {
      {15, -134, "amplitude"}, {15, -132, "amplitude"}, {11, 100, "phase_deg"}};
  std::map<std::pair<int, int>, std::size_t> at;  // (coord, 100 log10 f) -> row
  const int c_coord = ours.column("coord"), c_log = ours.column("log10_hz");
  for (std::size_t i = 0; i < ours.rows.size(); ++i)
    at[{static_cast<int>(ours.rows[i][c_coord]),
        static_cast<int>(std::lround(100 * ours.rows[i][c_log]))}] = i;
  EXPECT_EQ(ours.rows.size(), 3u * 201u);
  int compared = 0, listed = 0;
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"amplitude", "amplitude"}, {"phase_deg", "phase_deg"},
      {"psd_response", "psd_response"}, {"psd_input", "psd_driving"}};
  for (const auto& row : ref.rows) {
    const int coord = static_cast<int>(row[0]), lf = static_cast<int>(std::lround(100 * row[1]));
    ASSERT_TRUE(at.count({coord, lf})) << coord << " " << row[1];
    const auto& mine = ours.rows[at[{coord, lf}]];
    for (const auto& [ours_col, ref_col] : columns) {
      const double printed = row[static_cast<std::size_t>(ref.column(ref_col))];
      double value = mine[static_cast<std::size_t>(ours.column(ours_col))];
      if (ours_col == "phase_deg") value = printed + std::remainder(value - printed, 360.0);
      const bool off = std::abs(value - printed) > 1.01 * half_unit(printed, 4);
      if (slips.count({coord, lf, ours_col})) {
        EXPECT_TRUE(off) << "listed slip now agrees: u" << coord << " " << row[1] << " " << ours_col;
        ++listed;
        continue;
      }
      EXPECT_FALSE(off) << "u" << coord << " log10 f " << row[1] << " " << ours_col << ": kytoon "
                        << value << ", printed " << printed;
      ++compared;
    }
  }
  EXPECT_EQ(listed, 3);
  EXPECT_EQ(compared, 553 * 4 - 3);
}

// Mean squares by the power-law rule, to the printed 4 digits; the input's ("the integral of
// the driver") is exact.
TEST_F(DynalistSample2, MeanSquaresToThePrintedDigits) {
  const auto ours = table(out() / "response" / "mean_square.csv");
  const auto ref = table(fs::path(testing::reference_dir()) / "dynalist" / "dynalist_s2_mean_square.csv");
  ASSERT_EQ(ours.rows.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ours.rows[i][0], ref.rows[i][0]);
    EXPECT_NEAR(ours.rows[i][1], ref.rows[i][1], 1.01 * half_unit(ref.rows[i][1], 4)) << ref.rows[i][0];
  }
  EXPECT_EQ(ours.text[3][0], "input");
  EXPECT_NEAR(ours.rows[3][1], 1.709e-3, half_unit(1.709e-3, 4));
  // Exact integral of the broken line: 9E-3 x 0.09 + 9E-5 (1/0.1 - 1/100), to rounding.
  EXPECT_NEAR(ours.rows[3][1], 9e-3 * 0.09 + 9e-5 * (10 - 0.01), 1e-15);
}

TEST_F(DynalistSample2, PlotsSummaryAndDataFiles) {
  for (const char* c : {"u11", "u15", "u17"}) {
    EXPECT_TRUE(fs::exists(out() / "response" / (std::string(c) + ".png"))) << c;
    EXPECT_TRUE(fs::exists(out() / "response" / (std::string(c) + ".svg"))) << c;
  }
  std::ifstream in(out() / "summary.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& steps = j["cases"][0]["steps"];
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[2]["roots"], 28);
  // The least-damped system root is the printed -0.8534915 +- 4.405891i.
  EXPECT_NEAR(steps[2]["least_damped"]["re"].get<double>(), -0.8534915, 1e-7);
  EXPECT_NEAR(std::abs(steps[2]["least_damped"]["im"].get<double>()), 4.405891, 1e-6);
  EXPECT_TRUE(fs::exists(out() / "component-data.json"));
  EXPECT_FALSE(fs::exists(out() / "modal-data.json")) << "IRESP = 1 keeps the data in core";
  EXPECT_NE(printed_.find("mean squares u11 0.6403, u15 26.09, u17 16.11"), std::string::npos) << printed_;
}

// Sample 1 has no truncation: its synthesized roots equal those of the directly assembled
// three-car train (the deck's own components and constraints).
TEST(DynalistSample1, WithoutTruncationEqualsTheDirectlyAssembledSystem) {
  testing::TempDir dir("s1");
  run(deck("dynalist-sample-1.deck"), dir.path() / "out");
  const std::string path = deck("dynalist-sample-1.deck").string();
  const auto cases = dynalist::read_deck(read_input_file(path, "DECK", "a deck"), path);
  std::vector<linear::Component> comps;
  linear::Assembly a;
  for (const auto& step : cases.at(0).steps) {
    if (const auto* g = std::get_if<dynalist::Compo>(&step.group))
      comps.push_back(linear::make_component(g->comnam, g->ncon, g->nrigs, g->nfree, g->amass,
                                             g->damp, g->stiff, g->phi));
    if (const auto* g = std::get_if<dynalist::Syn>(&step.group)) {
      for (double name : g->prenam)
        for (const auto& c : comps)
          if (std::lround(c.name * 100) == std::lround(name * 100)) a.parts.push_back(&c);
      a.g = g->g;
      for (int k : g->kdep) a.kdep.push_back(k - 1);
    }
  }
  const linear::AssembledSystem direct = linear::assemble_directly(a);
  const linear::ComplexModes exact = linear::complex_modes(direct.m, direct.c, direct.k, "train");
  const auto ours = table(dir.path() / "out" / "system" / "roots.csv");
  ASSERT_EQ(static_cast<Eigen::Index>(ours.rows.size()), exact.lambda.size());
  const double scale = exact.lambda.cwiseAbs().maxCoeff();
  for (const auto& row : ours.rows) {
    double best = 1e300;
    for (Eigen::Index s = 0; s < exact.lambda.size(); ++s)
      best = std::min(best, std::abs(Complex(row[1], row[2]) - exact.lambda[s]));
    // 1e-9 of the largest root: both are backward stable QR runs on similar matrices.
    EXPECT_LT(best, 1e-9 * scale) << row[1] << " " << row[2];
  }
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "response" / "frf.csv"));
}

// Sample 3 writes the modal data file; sample 4 reads it. Sample 4's hand-entered forces are
// sample 3's generated ones (2.8125E5 at each wheelset yaw, the same PHASE), so its
// acceleration response is sample 3's displacement response times (2 pi f)^2.
TEST(DynalistSamples3And4, TheModalDataFileCarriesTheSystemToTheNextRun) {
  testing::TempDir dir("s34");
  const std::string s3 = run(deck("dynalist-sample-3.deck"), dir.path() / "s3");
  ASSERT_TRUE(fs::exists(dir.path() / "s3" / "modal-data.json")) << s3;
  run(deck("dynalist-sample-4.deck"), dir.path() / "s4",
      (dir.path() / "s3" / "modal-data.json").string());
  const auto r3 = table(dir.path() / "s3" / "response" / "frf.csv");
  const auto r4 = table(dir.path() / "s4" / "response" / "frf.csv");
  ASSERT_EQ(r3.rows.size(), r4.rows.size());
  ASSERT_EQ(r3.rows.size(), 4u * 201u);
  for (std::size_t i = 0; i < r3.rows.size(); ++i) {
    const double w = 2 * std::numbers::pi * r3.rows[i][1];
    // 1e-6: the generated force 2 f a lambda / r0 with RAD = 1.333333 differs from the
    // hand-entered 2.8125E5 by 2.5e-7.
    EXPECT_NEAR(r4.rows[i][3], r3.rows[i][3] * w * w, 1e-6 * r4.rows[i][3]) << i;
  }
  // Truncation: the car keeps 12 of its 28 modes, the train has 3 x 12 = 36 roots.
  EXPECT_EQ(table(dir.path() / "s3" / "system" / "roots.csv").rows.size(), 36u);
  EXPECT_TRUE(fs::exists(dir.path() / "s4" / "response" / "u15.png"));
  EXPECT_FALSE(fs::exists(dir.path() / "s4" / "response" / "u45.png")) << "NPLOT(4) = 0";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Sample 2 split in two: the components (Segment 1) and the rest, which finds them on the
// component data file of the case before, or of an earlier run given by --component-data.
struct SplitSample2 {
  std::string components, rest;
  SplitSample2() {
    const std::string text = read_text(deck("dynalist-sample-2.deck"));
    const auto cut = text.find(" $START NTYPE=3");
    components = text.substr(0, cut) + " $START NTYPE=5,$\n";
    rest = "SYNTHESIS AND RESPONSE FROM THE COMPONENT DATA FILE\n" + text.substr(cut);
  }
};

TEST(DynalistStackedCases, ACaseUsesTheComponentDataFileOfTheCaseBefore) {
  testing::TempDir dir("stacked");
  const SplitSample2 parts;
  const fs::path d = dir.path() / "two.deck";
  std::ofstream(d) << parts.components << parts.rest;
  const std::string printed = run(d, dir.path() / "out");
  expect_roots(dir.path() / "out" / "case-1" / "component-1.00" / "roots.csv",
               "dynalist_s2_component_roots.csv");
  expect_roots(dir.path() / "out" / "case-2" / "system" / "roots.csv", "dynalist_s2_system_roots.csv");
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "component-data.json"));
  EXPECT_NE(printed.find("case-2"), std::string::npos) << printed;
}

// Segment 2 keeping mode 11 of the truck without its conjugate, mode 12: the run says so,
// and the synthesized system has 2 (2 + 2 + 2 - 4) + 11 + 11 = 26 roots.
TEST(DynalistTruncation, ASplitConjugatePairIsReported) {
  testing::TempDir dir("split");
  std::string text = read_text(deck("dynalist-sample-2.deck"));
  text.insert(text.find(" $START NTYPE=3"),
              " $START NTYPE=2,\n $END\n $EDITT\n NMODE2(1)=11,0,\n"
              " MODES(1,1)=1,2,3,4,5,6,7,8,9,10,11,\n $END\n");
  const fs::path d = dir.path() / "split.deck";
  std::ofstream(d) << text;
  const std::string printed = run(d, dir.path() / "out");
  EXPECT_NE(printed.find("warning: component 1.00: mode 11 is kept without its complex conjugate"),
            std::string::npos) << printed;
  EXPECT_NE(printed.find("truncation: 1.00 keeps 11 of 12, 2.00 keeps 0 of 0"), std::string::npos)
      << printed;
  EXPECT_EQ(table(dir.path() / "out" / "system" / "roots.csv").rows.size(), 26u);
  std::ifstream in(dir.path() / "out" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["cases"][0]["steps"][2]["components"][0]["split_pairs"], nlohmann::json::array({11}));
}

// MORE / MODES: the response from a chosen set of system modes (the modal sum with V^-1).
// With all 28 modes it is the full response to 1e-6 of the largest amplitude of each
// coordinate: the modal sum loses digits in proportion to the conditioning of V, which the
// two identical trucks make ~1e5 (the full response uses no eigenvectors). Keeping the 20
// lowest modes changes the response by more than 10 % somewhere: the dropped wheelset
// modes carry the quasi-static path from the rail to the car, which a modal sum without
// residual terms loses.
TEST(DynalistResponse, ModalTruncationOfTheSystem) {
  testing::TempDir dir("more");
  const std::string text = read_text(deck("dynalist-sample-2.deck"));
  auto with_modes = [&](int more, int first) {
    std::string list;
    for (int m = first; m < first + more; ++m) list += std::to_string(m) + ",";
    std::string t = text;
    t.insert(t.find(" NAXLE=4"), " MORE=" + std::to_string(more) + ",MODES(1)=" + list + "\n");
    t.replace(t.find("IPLOT=1"), 7, "IPLOT=0");
    const fs::path d = dir.path() / ("more" + std::to_string(more) + ".deck");
    std::ofstream(d) << t;
    return d;
  };
  run(deck("dynalist-sample-2.deck"), dir.path() / "full");
  run(with_modes(28, 1), dir.path() / "all");
  const std::string printed = run(with_modes(20, 9), dir.path() / "low");
  EXPECT_NE(printed.find("20 of 28 modes"), std::string::npos) << printed;
  const auto full = table(dir.path() / "full" / "response" / "frf.csv");
  const auto all = table(dir.path() / "all" / "response" / "frf.csv");
  const auto low = table(dir.path() / "low" / "response" / "frf.csv");
  ASSERT_EQ(full.rows.size(), all.rows.size());
  std::map<int, double> largest;
  for (const auto& r : full.rows) largest[static_cast<int>(r[0])] = std::max(largest[static_cast<int>(r[0])], r[3]);
  double changed = 0;
  for (std::size_t i = 0; i < full.rows.size(); ++i) {
    EXPECT_NEAR(all.rows[i][3], full.rows[i][3], 1e-6 * largest[static_cast<int>(full.rows[i][0])]) << i;
    changed = std::max(changed, std::abs(low.rows[i][3] - full.rows[i][3]) / full.rows[i][3]);
  }
  EXPECT_GT(changed, 0.1) << "20 of 28 modes is a truncation";
}

// NEWTAP = 0 starts a new component data file; NEWTAP != 0 adds, or replaces a component of
// the same name in place.
TEST(DynalistDataFiles, NewtapStartsAddsAndReplaces) {
  testing::TempDir dir("newtap");
  const std::string car = " $COMPO\n COMNAM=2,NU=2,NCON=0,NRIGS=2,NFREE=0,\n"
                          " AMASS(1,1)=1700,AMASS(2,2)=1.85E6,PHI(1,1)=1,PHI(2,2)=1,\n $END\n";
  const std::string heavy = " $COMPO\n COMNAM=2,NU=2,NCON=0,NRIGS=2,NFREE=0,\n"
                            " AMASS(1,1)=3400,AMASS(2,2)=1.85E6,PHI(1,1)=1,PHI(2,2)=1,\n $END\n";
  const std::string other = " $COMPO\n COMNAM=3,NU=1,NCON=0,NRIGS=1,NFREE=0,\n"
                            " AMASS(1,1)=1,PHI(1,1)=1,\n $END\n";
  const fs::path d = dir.path() / "newtap.deck";
  std::ofstream(d) << " COMPONENTS\n"
                   << " $START NTYPE=1,NEWTAP=0,\n $END\n" << other
                   << " $START NTYPE=1,NEWTAP=0,\n $END\n" << car      // drops 3.00
                   << " $START NTYPE=1,NEWTAP=1,\n $END\n" << other    // adds 3.00
                   << " $START NTYPE=1,NEWTAP=1,\n $END\n" << heavy    // replaces 2.00
                   << " $START NTYPE=5,\n $END\n";
  run(d, dir.path() / "out");
  std::ifstream in(dir.path() / "out" / "component-data.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["components"].size(), 2u);
  EXPECT_EQ(j["components"][0]["name"], 2.0);
  EXPECT_EQ(j["components"][0]["mass"]["data"][0], 3400.0);
  EXPECT_EQ(j["components"][1]["name"], 3.0);
}

TEST(DynalistDataFiles, ARunStartsFromTheComponentDataFileOfAnEarlierRun) {
  testing::TempDir dir("cdf");
  const SplitSample2 parts;
  const fs::path a = dir.path() / "a.deck", b = dir.path() / "b.deck";
  std::ofstream(a) << parts.components;
  std::ofstream(b) << parts.rest;
  run(a, dir.path() / "a");
  DynalistRequest r;
  r.deck = b.string();
  r.out = (dir.path() / "b").string();
  r.component_data = (dir.path() / "a" / "component-data.json").string();
  std::ostringstream text;
  run_dynalist_command(r, text);
  // The file holds every number in full: the system is the one of a single run, exactly.
  testing::TempDir whole("whole");
  run(deck("dynalist-sample-2.deck"), whole.path() / "out");
  EXPECT_EQ(read_text(dir.path() / "b" / "system" / "roots.csv"),
            read_text(whole.path() / "out" / "system" / "roots.csv"));
  EXPECT_EQ(read_text(dir.path() / "b" / "response" / "frf.csv"),
            read_text(whole.path() / "out" / "response" / "frf.csv"));
  // A damaged file is bad input naming the file and the entry.
  std::string cdf = read_text(dir.path() / "a" / "component-data.json");
  cdf.replace(cdf.find("\"nfree\":6"), 9, "\"nfree\":7");
  std::ofstream(dir.path() / "bad.json") << cdf;
  r.out = (dir.path() / "c").string();
  r.component_data = (dir.path() / "bad.json").string();
  try {
    run_dynalist_command(r, text);
    ADD_FAILURE() << "a damaged component data file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("components[0]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "c"));
}

// Runs of the executable on bad decks: exit 2, a message naming file, line and variable,
// and nothing written.
class DynalistBadDeck : public ::testing::Test {
 protected:
  int status(const std::string& args) { return run_.status("dynalist " + args); }
  std::string err() const { return run_.err(); }
  // The sample 2 deck with `from` replaced by `to`.
  fs::path variant(const std::string& from, const std::string& to) {
    std::string text = read_text(deck("dynalist-sample-2.deck"));
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path p = dir_.path() / "bad.deck";
    std::ofstream(p) << text;
    return p;
  }
  void expect_refused(const fs::path& d, const std::string& key) {
    const fs::path out = dir_.path() / "out";
    EXPECT_EQ(status(d.string() + " --out " + out.string()), 2) << err();
    EXPECT_NE(err().find(key), std::string::npos) << err();
    EXPECT_NE(err().find("bad.deck:"), std::string::npos) << err();
    EXPECT_FALSE(fs::exists(out)) << "nothing is written";
  }
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
};

TEST_F(DynalistBadDeck, UnknownComponentInPrenam) {
  expect_refused(variant("PRENAM(1)=1,2,1", "PRENAM(1)=1,3,1"), "PRENAM(2)");
}
TEST_F(DynalistBadDeck, ForcedCoordinateOutsideTheSystem) {
  expect_refused(variant("LAXLE(1)=4,8,14,18", "LAXLE(1)=4,8,14,19"), "LAXLE(4)");
}
TEST_F(DynalistBadDeck, PsdThatDoesNotCoverTheRange) {
  expect_refused(variant("CYCLS(1)=.01,.1,100", "CYCLS(1)=.01,.1,10"), "CYCLS");
}
TEST_F(DynalistBadDeck, ResponseWithoutResponseData) {
  expect_refused(variant("$START NTYPE=3,IRESP=1", "$START NTYPE=3"), "IRESP");
}
TEST_F(DynalistBadDeck, DependentFreeCoordinate) {
  expect_refused(variant("KDEP(1)=1,2,11,12", "KDEP(1)=1,2,11,13"), "KDEP");
}
TEST_F(DynalistBadDeck, UnknownVariableWithAHint) {
  expect_refused(variant("NROWG=4", "NROWS=4"), "NROWG");
}

}  // namespace
}  // namespace kytoon::app
