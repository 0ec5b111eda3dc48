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
