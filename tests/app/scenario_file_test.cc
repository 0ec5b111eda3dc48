// The scenario reader (TOML): options of the linear module and of the nonlinear model.
#include "app/scenario_file.h"

#include <gtest/gtest.h>

#include "models/errors.h"

namespace kytoon::app {
namespace {

// What the reader says about `text`: "" if it reads, else the InputError's message.
std::string error_of(const std::string& text) {
  try {
    read_scenario(text, "s.toml");
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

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
  const std::string bad = error_of("\n[options]\naero_axes = \"body\"\n");
  EXPECT_NE(bad.find("s.toml:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("options.aero_axes"), std::string::npos) << bad;
  EXPECT_NE(bad.find("\"stability\" or \"wind\""), std::string::npos) << bad;
  // The former drag option is refused with the way to say what it meant.
  const std::string old = error_of("[options]\nlateral_drag = \"listing\"\n");
  EXPECT_NE(old.find("options.lateral_drag"), std::string::npos) << old;
  EXPECT_NE(old.find("aero_axes"), std::string::npos) << old;
}

}  // namespace
}  // namespace kytoon::app
