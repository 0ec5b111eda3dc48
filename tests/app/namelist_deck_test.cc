// Tests the card-deck reader: the report's two sample decks, the NAMELIST forms ($...$,
// $END, &... /), persistence between stacked cases, FORTRAN real literals and the errors.
#include "app/namelist_deck.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/input_error.h"

namespace kytoon::app {
namespace {

constexpr const char* kFile = "test.deck";

constexpr const char* kLongitudinalSample =
    "LONGITUDINAL STABILITY OF TETHERED BALLOON - LRC BALLOON-REFERENCE CONFIGURATION\n"
    " $LONGDTA VMIN=1., NVEL=51, DELV=1.$\n";
constexpr const char* kLateralSample =
    "LATERAL STABILITY OF TETHERED BALLOON - LRC BALLOON - REFERENCE CONFIGURATION\n"
    " $LATDATA VMIN=1., NVEL=51, DELV=1.$\n";

std::vector<CaseConfig> read(const std::string& text) { return read_card_deck(text, kFile); }

CaseConfig read_one(const std::string& text) {
  const auto cases = read(text);
  EXPECT_EQ(cases.size(), 1u);
  return cases.empty() ? CaseConfig{} : cases.front();
}

// Every parameter not in `changed` keeps its default.
void expect_defaults_except(const CaseConfig& c, const std::vector<std::string>& changed) {
  const models::BalloonParameters defaults;
  for (const auto& info : models::parameter_table()) {
    if (std::find(changed.begin(), changed.end(), info.name) != changed.end()) continue;
    EXPECT_EQ(models::get_parameter(c.params, info), models::get_parameter(defaults, info))
        << info.name;
  }
}

void expect_report_sample(const CaseConfig& c, const std::string& source, const char* title,
                          linear::Axis axis) {
  EXPECT_EQ(c.title, title);
  EXPECT_EQ(c.source, source);
  EXPECT_EQ(c.line, 1);
  EXPECT_EQ(c.axes, std::vector<linear::Axis>{axis});
  EXPECT_EQ(c.params.VMIN, 1.0);
  EXPECT_EQ(c.params.NVEL, 51);
  EXPECT_EQ(c.params.DELV, 1.0);
  EXPECT_EQ(c.params.SHR, 0.38);
  expect_defaults_except(c, {"VMIN", "NVEL", "DELV"});
  EXPECT_EQ(c.set_at, (std::map<std::string, int>{{"DELV", 2}, {"NVEL", 2}, {"VMIN", 2}}));
  EXPECT_FALSE(c.speed_list.has_value());
  EXPECT_TRUE(c.aero_overrides.empty());
}

TEST(NamelistDeck, ReportLongitudinalSample) {
  expect_report_sample(
      read_one(kLongitudinalSample), kFile,
      "LONGITUDINAL STABILITY OF TETHERED BALLOON - LRC BALLOON-REFERENCE CONFIGURATION",
      linear::Axis::longitudinal);
}

TEST(NamelistDeck, ReportLateralSample) {
  expect_report_sample(
      read_one(kLateralSample), kFile,
      "LATERAL STABILITY OF TETHERED BALLOON - LRC BALLOON - REFERENCE CONFIGURATION",
      linear::Axis::lateral);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(NamelistDeck, ScenarioFilesAreTheReportSamples) {
  const std::string lon = KYTOON_SOURCE_DIR "/scenarios/lrc-longitudinal.deck";
  const std::string lat = KYTOON_SOURCE_DIR "/scenarios/lrc-lateral.deck";
  EXPECT_EQ(slurp(lon), kLongitudinalSample);
  EXPECT_EQ(slurp(lat), kLateralSample);
  const auto lon_cases = read_card_deck(slurp(lon), lon);
  const auto lat_cases = read_card_deck(slurp(lat), lat);
  ASSERT_EQ(lon_cases.size(), 1u);
  ASSERT_EQ(lat_cases.size(), 1u);
  expect_report_sample(
      lon_cases[0], lon,
      "LONGITUDINAL STABILITY OF TETHERED BALLOON - LRC BALLOON-REFERENCE CONFIGURATION",
      linear::Axis::longitudinal);
  expect_report_sample(
      lat_cases[0], lat,
      "LATERAL STABILITY OF TETHERED BALLOON - LRC BALLOON - REFERENCE CONFIGURATION",
      linear::Axis::lateral);
}

TEST(NamelistDeck, GroupForms) {
  struct Form {
    const char* deck;
    linear::Axis axis;
  };
  const Form forms[] = {
      {"T\n&LONGDTA CLC=100. /\n", linear::Axis::longitudinal},
      {"T\n &LONGDTA CLC=100./\n", linear::Axis::longitudinal},
      {"T\n $LONGDTA CLC=100. $END\n", linear::Axis::longitudinal},
      {"T\n $LONGDTA CLC=100.$end\n", linear::Axis::longitudinal},
      {"T\n &LATDATA CLC=100. &END\n", linear::Axis::lateral},
      {"T\n$latdata clc = 100.0 , $\n", linear::Axis::lateral},
      {"T\n\t$LatData\tCLC\t=\t1.E2,\t$  \n", linear::Axis::lateral},
      {"T\r\n $LONGDTA CLC=100.$\r\n", linear::Axis::longitudinal},
      {"T\n $LONGDTA CLC=100.,$", linear::Axis::longitudinal},  // no final newline
  };
  for (const auto& f : forms) {
    SCOPED_TRACE(f.deck);
    const CaseConfig c = read_one(f.deck);
    EXPECT_EQ(c.title, "T");
    EXPECT_EQ(c.axes, std::vector<linear::Axis>{f.axis});
    EXPECT_EQ(c.params.CLC, 100.0);
    EXPECT_EQ(c.set_at, (std::map<std::string, int>{{"CLC", 2}}));
    expect_defaults_except(c, {"CLC"});
  }
}

TEST(NamelistDeck, EmptyGroupKeepsDefaults) {
  const CaseConfig c = read_one("T\n $LONGDTA $\n");
  expect_defaults_except(c, {});
  EXPECT_TRUE(c.set_at.empty());
}

TEST(NamelistDeck, MultiLineGroup) {
  const CaseConfig c = read_one(
      "MULTI-LINE CASE\n"
      " $LONGDTA VMIN=2., DELV=.25,\n"
      "\n"
      "  CLC=30.5 WC=.2\n"
      "  TMASS=15., NVEL=10,\n"
      " $\n");
  EXPECT_EQ(c.params.VMIN, 2.0);
  EXPECT_EQ(c.params.DELV, 0.25);
  EXPECT_EQ(c.params.CLC, 30.5);
  EXPECT_EQ(c.params.WC, 0.2);
  EXPECT_EQ(c.params.TMASS, 15.0);
  EXPECT_EQ(c.params.NVEL, 10);
  EXPECT_EQ(c.set_at, (std::map<std::string, int>{{"VMIN", 2},
                                                  {"DELV", 2},
                                                  {"CLC", 4},
                                                  {"WC", 4},
                                                  {"TMASS", 5},
                                                  {"NVEL", 5}}));
  expect_defaults_except(c, {"VMIN", "DELV", "CLC", "WC", "TMASS", "NVEL"});
}

TEST(NamelistDeck, LaterAssignmentWins) {
  const CaseConfig c = read_one("T\n $LONGDTA CLC=10.,\n CLC=20.$\n");
  EXPECT_EQ(c.params.CLC, 20.0);
  EXPECT_EQ(c.set_at.at("CLC"), 3);
}

TEST(NamelistDeck, StackedCasesPersistPerGroup) {
  const auto cases = read(
      "\n"
      "CASE 1\n"                        // 2
      " $LONGDTA CLC=100., VMIN=2.$\n"  // 3
      "\n"
      "CASE 2\n"                        // 5
      " $LATDATA XXOI=20., DELCLM=.1$\n"
      "CASE 3\n"                        // 7
      " $LONGDTA VMIN=3., CDC=1.2$\n"   // 8
      "CASE 4\n"                        // 9
      " $LATDATA $\n"
      "CASE 5\n"                        // 11
      " $LONGDTA CLC=50.$\n");          // 12
  ASSERT_EQ(cases.size(), 5u);
  const std::vector<int> lines = {2, 5, 7, 9, 11};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(cases[i].title, "CASE " + std::to_string(i + 1));
    EXPECT_EQ(cases[i].line, lines[i]);
    EXPECT_EQ(cases[i].source, kFile);
  }

  EXPECT_EQ(cases[0].params.CLC, 100.0);
  EXPECT_EQ(cases[0].params.VMIN, 2.0);
  expect_defaults_except(cases[0], {"CLC", "VMIN"});

  // The lateral group has its own running values, starting at the defaults.
  EXPECT_EQ(cases[1].axes, std::vector<linear::Axis>{linear::Axis::lateral});
  EXPECT_EQ(cases[1].params.XXOI, 20.0);
  EXPECT_EQ(cases[1].params.DELCM, 0.1);
  expect_defaults_except(cases[1], {"XXOI", "DELCM"});
  EXPECT_EQ(cases[1].set_at, (std::map<std::string, int>{{"XXOI", 6}, {"DELCM", 6}}));

  // A later LONGDTA case starts from the previous LONGDTA case's values.
  EXPECT_EQ(cases[2].axes, std::vector<linear::Axis>{linear::Axis::longitudinal});
  EXPECT_EQ(cases[2].params.CLC, 100.0);
  EXPECT_EQ(cases[2].params.VMIN, 3.0);
  EXPECT_EQ(cases[2].params.CDC, 1.2);
  EXPECT_EQ(cases[2].params.XXOI, models::BalloonParameters{}.XXOI);
  expect_defaults_except(cases[2], {"CLC", "VMIN", "CDC"});
  EXPECT_EQ(cases[2].set_at,
            (std::map<std::string, int>{{"CLC", 3}, {"VMIN", 8}, {"CDC", 8}}));

  EXPECT_EQ(cases[3].params.XXOI, 20.0);
  EXPECT_EQ(cases[3].params.DELCM, 0.1);
  EXPECT_EQ(cases[3].set_at, cases[1].set_at);

  EXPECT_EQ(cases[4].params.CLC, 50.0);
  EXPECT_EQ(cases[4].params.VMIN, 3.0);
  EXPECT_EQ(cases[4].params.CDC, 1.2);
  EXPECT_EQ(cases[4].set_at.at("CLC"), 12);
}

TEST(NamelistDeck, TitleIsColumnsOneToEighty) {
  const std::string eighty(80, 'X');
  EXPECT_EQ(read_one(eighty + "SEQ00010\n $LONGDTA $\n").title, eighty);
  EXPECT_EQ(read_one("  INDENTED TITLE   \t \n $LONGDTA $\n").title, "  INDENTED TITLE");
  EXPECT_EQ(read_one(std::string(70, 'A') + "          B\n $LONGDTA $\n").title,
            std::string(70, 'A'));
}

TEST(NamelistDeck, AliasDelclmSetsDelcm) {
  const CaseConfig lat = read_one("T\n $LATDATA DELCLM=-.05$\n");
  EXPECT_EQ(lat.params.DELCM, -0.05);
  EXPECT_EQ(lat.set_at, (std::map<std::string, int>{{"DELCM", 2}}));
  EXPECT_EQ(read_one("T\n $LONGDTA DELCM=.05$\n").params.DELCM, 0.05);
}

TEST(NamelistDeck, ParseFortranRealAccepts) {
  const std::pair<const char*, double> good[] = {
      {"1.", 1.0},       {".5", 0.5},         {"-.026", -0.026}, {"+2.", 2.0},
      {"0.1E+01", 1.0},  {"1.D0", 1.0},       {"1.E-3", 1e-3},   {"1E3", 1e3},
      {"51", 51.0},      {"0.343", 0.343},    {"1.d-2", 0.01},   {"2.5e1", 25.0},
      {"-0", 0.0},       {"12.34D+2", 1234.0}, {"007", 7.0},     {"1.5E03", 1500.0},
  };
  for (const auto& [text, expected] : good) {
    double v = -999.0;
    EXPECT_TRUE(parse_fortran_real(text, v)) << text;
    EXPECT_DOUBLE_EQ(v, expected) << text;
  }
}

TEST(NamelistDeck, ParseFortranRealRejects) {
  const char* bad[] = {"1..2", "E5", ".", "1.0.", "1,5", "", "abc", "1.5x", "1E", "1E+",
                       "+", "-", "--1", "1 ", " 1", "1.E5.", "1E5E5", "0x10", "inf", "nan",
                       "1e400", ".E5", "+-1", "1.5$", "1/"};
  for (const char* text : bad) {
    double v = 42.0;
    EXPECT_FALSE(parse_fortran_real(text, v)) << '"' << text << '"';
    EXPECT_EQ(v, 42.0) << text;
  }
}

TEST(NamelistDeck, LiteralFormsInADeck) {
  const CaseConfig c = read_one(
      "LITERALS\n"
      " $LONGDTA VMIN=1., DELV=.5, CMADR=-.026, CLC=+2., CDC=0.1E+01,\n"
      " WC=1.D0, CDIAM=1.E-3, BUOY=1E3, NVEL=51 $\n");
  EXPECT_EQ(c.params.VMIN, 1.0);
  EXPECT_EQ(c.params.DELV, 0.5);
  EXPECT_EQ(c.params.CMADR, -0.026);
  EXPECT_EQ(c.params.CLC, 2.0);
  EXPECT_EQ(c.params.CDC, 1.0);
  EXPECT_EQ(c.params.WC, 1.0);
  EXPECT_EQ(c.params.CDIAM, 1e-3);
  EXPECT_EQ(c.params.BUOY, 1e3);
  EXPECT_EQ(c.params.NVEL, 51);
}

TEST(NamelistDeck, NvelTakesIntegralValues) {
  EXPECT_EQ(read_one("T\n $LONGDTA NVEL=51$\n").params.NVEL, 51);
  EXPECT_EQ(read_one("T\n $LONGDTA NVEL=51.$\n").params.NVEL, 51);
  EXPECT_EQ(read_one("T\n $LONGDTA NVEL=0.2E+02$\n").params.NVEL, 20);
  // Physical ranges are checked elsewhere (validate_case).
  EXPECT_EQ(read_one("T\n $LONGDTA NVEL=-3$\n").params.NVEL, -3);
}

// Reading `deck` throws an InputError at `line` with `key`, whose message names the file,
// the line and the key and contains `text`.
void expect_error(const std::string& deck, int line, const std::string& key,
                  const std::string& text) {
  SCOPED_TRACE(deck);
  testing::expect_input_error([&] { read(deck); }, kFile, line, key, {text});
}

TEST(NamelistDeck, UnknownVariableSuggestsNearestOfTheGroup) {
  expect_error("T\n $LONGDTA VMN=1.$\n", 2, "VMN",
               "unknown variable of $LONGDTA; did you mean VMIN?");
  expect_error("T\n $LONGDTA VMIN=1.,\n  CLCC=3.$\n", 3, "CLCC",
               "unknown variable of $LONGDTA; did you mean CLC?");
  expect_error("T\n $LATDATA XXO=1.$\n", 2, "XXO", "did you mean XXOI?");
  // AYMAS is nearest to AYMASS, a LATDATA name: LONGDTA suggests among its own names.
  expect_error("T\n $LONGDTA AYMAS=1.$\n", 2, "AYMAS", "did you mean AXMASS?");
  expect_error("T\n $LATDATA DELCLN=1.$\n", 2, "DELCLN", "unknown variable of $LATDATA");
}

TEST(NamelistDeck, VariableOfTheOtherGroup) {
  expect_error("T\n $LONGDTA XXOI=20.$\n", 2, "XXOI", "XXOI belongs to $LATDATA");
  expect_error("T\n $LATDATA VMIN=1., CLAD=.1$\n", 2, "CLAD", "CLAD belongs to $LONGDTA");
  expect_error("T\n $LONGDTA ratioky=2.$\n", 2, "RATIOKY", "belongs to $LATDATA");
}

TEST(NamelistDeck, MalformedNumbers) {
  const char* bad[] = {"1..2", "E5", ".", "1.0.", "abc", "1.5x", "1E", "--1", "0x10"};
  for (const char* text : bad) {
    expect_error(fmt::format("T\n $LONGDTA VMIN={}, NVEL=51 $\n", text), 2, "VMIN",
                 fmt::format("\"{}\" is not a number; expected a FORTRAN real such as 1., "
                             ".5, 0.1E+01 or 1.D0",
                             text));
  }
  expect_error("T\n $LONGDTA VMIN=1.,\n CLC=1E999$\n", 3, "CLC", "out of the range");
  // "1,5": the 5 is not an assignment.
  expect_error("T\n $LONGDTA VMIN=1,5 $\n", 2, "$LONGDTA",
               "expected a variable name, found \"5\"");
}

TEST(NamelistDeck, NvelMustBeAnInteger) {
  expect_error("T\n $LONGDTA NVEL=5.5$\n", 2, "NVEL", "\"5.5\" is not an integer");
  expect_error("T\n $LATDATA\n NVEL=1E10 $\n", 3, "NVEL", "is not an integer");
}

TEST(NamelistDeck, MissingEquals) {
  expect_error("T\n $LONGDTA VMIN 1.$\n", 2, "VMIN", "expected '=' after VMIN");
  expect_error("T\n $LONGDTA VMIN, NVEL=51$\n", 2, "VMIN", "expected '=' after VMIN");
  expect_error("T\n $LONGDTA vmin$\n", 2, "VMIN", "expected '=' after vmin");
}

TEST(NamelistDeck, MissingValue) {
  expect_error("T\n $LONGDTA VMIN=$\n", 2, "VMIN", "missing value after 'VMIN='");
  expect_error("T\n $LONGDTA VMIN=, NVEL=51$\n", 2, "VMIN", "missing value");
  expect_error("T\n $LONGDTA VMIN= NVEL=51$\n", 2, "VMIN", "missing value");
  expect_error("T\n $LONGDTA DELV=1.,\n VMIN=", 3, "VMIN", "missing value");
}

TEST(NamelistDeck, UnterminatedGroup) {
  expect_error("T\n $LONGDTA VMIN=1., NVEL=51\n", 2, "$LONGDTA",
               "not terminated by $, $END, &END or / before the end of the deck");
  expect_error("T\n &LATDATA VMIN=1.\n", 2, "$LATDATA", "not terminated");
  // The next case's group shows where the terminator was forgotten.
  expect_error("T\n $LONGDTA VMIN=1.\n $LATDATA VMIN=2.$\n", 2, "$LONGDTA",
               "not terminated by $, $END, &END or / before $LATDATA at line 3");
  // ... and so does the next identification card (as an unknown name).
  expect_error("T\n $LONGDTA VMIN=1.\nCASE2\n $LONGDTA VMIN=2.$\n", 3, "CASE2",
               "lacks its terminator");
}

TEST(NamelistDeck, UnknownGroup) {
  expect_error("T\n $FOO VMIN=1.$\n", 2, "$FOO", "unknown NAMELIST group");
  expect_error("T\n &LONGDATA VMIN=1. /\n", 2, "&LONGDATA", "expected $LONGDTA or $LATDATA");
  expect_error("T\n $END\n", 2, "$END", "unknown NAMELIST group");
}

TEST(NamelistDeck, IdentificationCardWithoutGroup) {
  expect_error("TITLE\n VMIN=1.$\n", 2, "",
               "expected a NAMELIST group $LONGDTA or $LATDATA after the identification "
               "card at line 1, found \"VMIN=1.$\"");
  expect_error(std::string(kLongitudinalSample) + "\nSECOND CASE\n\n", 4, "",
               "expected a NAMELIST group $LONGDTA or $LATDATA after the identification "
               "card at line 4, found the end of the deck");
  expect_error("T1\nT2\n $LONGDTA $\n", 2, "", "after the identification card at line 1");
}

TEST(NamelistDeck, GroupWithoutIdentificationCard) {
  expect_error(" $LONGDTA VMIN=1.$\n", 1, "$LONGDTA", "where an identification card was");
  expect_error(std::string(kLongitudinalSample) + " $LATDATA VMIN=1.$\n", 3, "$LATDATA",
               "where an identification card was expected");
}

TEST(NamelistDeck, TextAfterTheTerminator) {
  expect_error("T\n $LONGDTA VMIN=1.$ NVEL=51\n", 2, "$LONGDTA",
               "unexpected \"NVEL=51\" after the end of the group");
  expect_error("T\n $LONGDTA VMIN=1.$LATDATA\n", 2, "$LONGDTA", "before $LATDATA at line 2");
  expect_error("T\n $LONGDTA VMIN=1. &\n", 2, "&", "unexpected inside $LONGDTA");
}

TEST(NamelistDeck, EmptyDeck) {
  expect_error("", 1, "", "the deck holds no case");
  expect_error("\n   \n\t\n", 3, "", "the deck holds no case");
}

}  // namespace
}  // namespace kytoon::app
