// Tests the NAMELIST parameter table (models/balloon_parameters.h): access by name, the
// DELCLM alias, case-insensitive lookup, "did you mean" suggestions and the report's defaults.
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "models/balloon_parameters.h"

namespace kytoon::models {
namespace {

// All values of the table as read through it.
std::vector<double> all_values(const BalloonParameters& p) {
  std::vector<double> v;
  for (const auto& info : parameter_table()) v.push_back(get_parameter(p, info));
  return v;
}

TEST(BalloonParameters, EveryEntryIsReadableAndSettableByName) {
  const auto table = parameter_table();
  ASSERT_FALSE(table.empty());
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const ParameterInfo& info = table[i];
    SCOPED_TRACE(std::string(info.name));
    EXPECT_TRUE(names.insert(info.name).second) << "duplicate name";
    EXPECT_FALSE(info.unit.empty());
    EXPECT_FALSE(info.meaning.empty());
    EXPECT_NE(info.groups & kBoth, 0u) << "belongs to no NAMELIST";
    for (char ch : info.name) EXPECT_FALSE(std::islower(static_cast<unsigned char>(ch)));
    ASSERT_EQ(find_parameter(info.name), &info);

    // Setting one entry changes that entry and no other (so no two entries share a member).
    BalloonParameters p;
    const auto before = all_values(p);
    const double value = 1000.0 + static_cast<double>(i);  // integral: exact for NVEL too
    set_parameter(p, *find_parameter(info.name), value);
    EXPECT_EQ(get_parameter(p, info), value);
    const auto after = all_values(p);
    for (std::size_t j = 0; j < table.size(); ++j) {
      if (j != i) {
        EXPECT_EQ(after[j], before[j]) << "also changed " << table[j].name;
      }
    }
  }
  // The integer entry converts: NVEL holds an int.
  BalloonParameters p;
  set_parameter(p, *find_parameter("NVEL"), 51.0);
  EXPECT_EQ(p.NVEL, 51);
  set_parameter(p, *find_parameter("SHR"), 0.36);
  EXPECT_EQ(p.SHR, 0.36);
}

TEST(BalloonParameters, DelclmIsTheLatdataSpellingOfDelcm) {
  const ParameterInfo* alias = find_parameter("DELCLM");
  ASSERT_NE(alias, nullptr);
  EXPECT_EQ(alias, find_parameter("DELCM"));
  EXPECT_EQ(find_parameter("delclm"), alias);
  BalloonParameters p;
  set_parameter(p, *alias, 0.0125);
  EXPECT_EQ(p.DELCM, 0.0125);
  EXPECT_EQ(p.DELCL, 0.0);  // not DELCL
}

TEST(BalloonParameters, LookupIgnoresCase) {
  const ParameterInfo* shr = find_parameter("SHR");
  ASSERT_NE(shr, nullptr);
  EXPECT_EQ(shr->name, "SHR");
  EXPECT_EQ(find_parameter("shr"), shr);
  EXPECT_EQ(find_parameter("Shr"), shr);
  EXPECT_EQ(find_parameter("ratioKy"), find_parameter("RATIOKY"));
  EXPECT_EQ(find_parameter("SHRR"), nullptr);
  EXPECT_EQ(find_parameter(""), nullptr);
  EXPECT_EQ(find_parameter("SH"), nullptr);  // no prefix matching
}

TEST(BalloonParameters, SuggestsTheNearestName) {
  EXPECT_EQ(nearest_parameter_name("SHRR"), "SHR");
  EXPECT_EQ(nearest_parameter_name("cdiam"), "CDIAM");
  EXPECT_EQ(nearest_parameter_name("BUCY"), "BUOY");  // the OCR of the printed NAMELIST
  EXPECT_EQ(edit_distance("SHRR", "shr"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "ABC"), 3u);
  const std::vector<std::string_view> none;
  EXPECT_EQ(nearest_word("X", none), "");
}

TEST(BalloonParameters, DefaultsAreTheReports) {
  const BalloonParameters p;
  EXPECT_EQ(p.SHR, 0.38);  // the printed NAMELIST (the OCR of the DATA card reads .36)
  EXPECT_EQ(p.CLC, 61.0);
  EXPECT_EQ(p.WC, 0.343);
  EXPECT_EQ(p.NVEL, 104);  // the main program's DATA, with VMIN = DELV = 0.5 m/s
  EXPECT_EQ(p.VMIN, 0.5);
  EXPECT_EQ(p.DELV, 0.5);
  EXPECT_EQ(p.RATIOKY, 1.0);
  // Every other value of the sample case's printed $LONGDTA (tape 11; the case itself
  // overrode VMIN, DELV, NVEL). Compared exactly: both are the same decimal literals.
  const std::vector<std::pair<std::string_view, double>> printed = {
      {"CDINS", 0.01},  {"CLAD", 0.089},  {"CLQR", 0.685},  {"CMADR", -0.026},
      {"CMQR", -0.189}, {"DELCD", 0.0},   {"DELCDA", 0.0},  {"DELCL", 0.0},
      {"DELCLA", 0.0},  {"DELCM", 0.0},   {"DELCMA", 0.0},  {"CDU", 0.0},
      {"CLU", 0.0},     {"CMUR", 0.0},    {"S", 7.04},      {"CBAR", 7.64},
      {"YYOI", 171.0},  {"TMASS", 14.2},  {"AXMASS", 5.11}, {"AZMASS", 23.9},
      {"WTS", 108.0},   {"BUOY", 190.0},  {"BHR", 0.0},     {"BLR", 2.15},
      {"SHR", 0.38},    {"SLR", -0.66},   {"CGH", 0.109},   {"CGL", 1.1},
      {"TLR", 3.44},    {"TTR", 3.82},    {"CLC", 61.0},    {"CDIAM", 0.0141},
      {"CDC", 1.17},    {"WC", 0.343},    {"RHO", 1.225},
  };
  for (const auto& [name, value] : printed) {
    const ParameterInfo* info = find_parameter(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_EQ(get_parameter(p, *info), value) << name;
    EXPECT_NE(info->groups & kLongdta, 0u) << name << " is in LONGDTA";
  }
}

}  // namespace
}  // namespace kytoon::models
