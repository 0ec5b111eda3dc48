// The scenario reader (TOML): options of the linear module and of the nonlinear model.
#include "app/scenario_file.h"

#include <gtest/gtest.h>

#include "app/input_text.h"
#include "models/errors.h"
#include "support/scenario_error.h"
#include "support/temp_dir.h"

#include <fstream>

namespace kytoon::app {
namespace {

using testing::scenario_error;

TEST(ScenarioFile, AerodynamicAxes) {
  // Default: the report's stability axes, for the linear module and the nonlinear model.
  const auto d = read_scenario("title = \"t\"\n", "s.toml").front();
  EXPECT_EQ(d.options.aero_axes, linear::AeroAxes::stability);
  EXPECT_FALSE(d.simulation.aero_axes.has_value());
  // Wind-axis data for both, and the nonlinear model alone.
  const auto w = read_scenario("[options]\naero_axes = \"wind\"\n", "s.toml").front();
  EXPECT_EQ(w.options.aero_axes, linear::AeroAxes::wind);
  const auto s = read_scenario("[simulation]\naero_axes = \"wind\"\n", "s.toml").front();
  EXPECT_EQ(s.options.aero_axes, linear::AeroAxes::stability);
  ASSERT_TRUE(s.simulation.aero_axes.has_value());
  EXPECT_EQ(*s.simulation.aero_axes, linear::AeroAxes::wind);
  // A wrong value names the file, the line, the key and the choices.
  const std::string bad = scenario_error("\n[options]\naero_axes = \"body\"\n");
  EXPECT_NE(bad.find("s.toml:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("options.aero_axes"), std::string::npos) << bad;
  EXPECT_NE(bad.find("\"stability\" or \"wind\""), std::string::npos) << bad;
  // The former drag option is refused with the way to say what it meant.
  const std::string old = scenario_error("[options]\nlateral_drag = \"listing\"\n");
  EXPECT_NE(old.find("options.lateral_drag"), std::string::npos) << old;
  EXPECT_NE(old.find("aero_axes"), std::string::npos) << old;
}

// Text that is not UTF-8 is refused at its line and column; every valid sequence passes.
TEST(ScenarioFile, HullTable) {
  // Without [hull]: no table (the pictures draw the LRC drawing scaled to CBAR and S).
  EXPECT_TRUE(read_scenario("title = \"t\"\n", "s.toml").front().hull.empty());
  const auto c = read_scenario("title = \"t\"\n\n[hull]\n"
                               "profile = [[0, 0], [0.5, 0.8], [3, 1.5], [9, 0.5], [10, 0]]\n"
                               "reference_station = 6.5\n",
                               "s.toml")
                     .front();
  ASSERT_EQ(c.hull.profile.size(), 5u);
  EXPECT_EQ(c.hull.profile[2][0], 3.0);
  EXPECT_EQ(c.hull.profile[2][1], 1.5);
  EXPECT_EQ(c.hull.reference_station, 6.5);
  EXPECT_EQ(c.hull.line, 4);
  // A [[case]] may give its own.
  const auto cases = read_scenario("[hull]\nprofile = [[0, 0], [1, 1], [2, 1], [3, 0]]\n"
                                   "[[case]]\n[[case]]\n[case.hull]\n"
                                   "profile = [[0, 0], [2, 1], [4, 1], [6, 0]]\n",
                                   "s.toml");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].hull.profile.back()[0], 3.0);
  EXPECT_EQ(cases[1].hull.profile.back()[0], 6.0);

  // Bad tables: the file, the line and the key of the station at fault, and what is expected.
  const auto refused = [](const std::string& profile, const std::string& key,
                          const std::string& expected) {
    const std::string e = scenario_error("title = \"t\"\n[hull]\nprofile = " + profile + "\n");
    EXPECT_NE(e.find("s.toml:3"), std::string::npos) << e;
    EXPECT_NE(e.find(key), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  };
  refused("[[0, 0], [1, 1], [2, 0]]", "hull.profile", "at least 4");
  refused("[[0, 0.3], [1, 1], [2, 1], [3, 0]]", "hull.profile[0]", "expected [0, 0]");
  refused("[[0, 0], [2, 1], [1, 1], [3, 0]]", "hull.profile[2]", "not aft of the station before it");
  refused("[[0, 0], [1, 1], [2, -1], [3, 0]]", "hull.profile[2]", "radius >= 0");
  refused("[[0, 0], [1, 1], [2], [3, 0]]", "hull.profile[2]", "a pair [s, r]");
  refused("[[0, 0], [1, \"a\"], [2, 1], [3, 0]]", "hull.profile[1][1]", "expected a number");
  refused("3", "hull.profile", "array of [s, r] pairs");
  EXPECT_NE(scenario_error("[hull]\nreference_station = 2\n").find("hull.profile"),
            std::string::npos);
  EXPECT_NE(scenario_error("[hull]\nprofile = [[0, 0], [1, 1], [2, 1], [3, 0]]\n"
                           "reference_station = 4\n")
                .find("hull.reference_station"),
            std::string::npos);
  EXPECT_NE(scenario_error("[hull]\nprofil = 1\n").find("did you mean 'profile'"),
            std::string::npos);
}

TEST(InputText, Utf8) {
  EXPECT_NO_THROW(require_utf8("LRC balloon \xC3\xA9t\xC3\xA9 \xE2\x80\x94 \xF0\x9F\x8E\x88\n", "f"));
  const auto where = [](std::string_view text) {
    try {
      require_utf8(text, "f.deck");
      return std::string();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(where("ok\nBALLON \xE9T\xE9\n").find("f.deck:2: byte 0xE9 at column 8"),
            std::string::npos);
  EXPECT_NE(where("\xC0\x80").find("0xC0"), std::string::npos);         // overlong
  EXPECT_NE(where("\xED\xA0\x80").find("0xED"), std::string::npos);     // surrogate
  EXPECT_NE(where("\xF4\x90\x80\x80").find("0xF4"), std::string::npos);  // beyond U+10FFFF
  EXPECT_NE(where("end\xE2\x80").find("column 4"), std::string::npos);   // truncated
}

// An input must be a regular file: a folder named like a scenario is refused, by name.
TEST(InputText, RegularFilesOnly) {
  testing::TempDir tmp;
  const auto dir = tmp.path() / "case.toml";
  std::filesystem::create_directories(dir);
  try {
    read_input_file(dir.string(), "INPUT", "a scenario (.toml) or card deck");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.string());
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_input_file((tmp.path() / "none.toml").string(), "INPUT", "x"), InputError);
  std::ofstream(tmp.path() / "a.deck") << "text";
  EXPECT_EQ(read_input_file((tmp.path() / "a.deck").string(), "INPUT", "x"), "text");
}

}  // namespace
}  // namespace kytoon::app
