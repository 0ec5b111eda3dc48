// Tests the checks on every input number and size: finite values in their ranges where the
// scenario reader reads them (file, line, key and what was expected in the message), the
// same ranges for card decks and --set, bounded aerodynamic tables and [simulation] values,
// input files that must be regular UTF-8 files, and, through the kytoon executable, that
// out-of-range or extreme inputs end with exit code 2 (or finish) and write nothing on failure.
#include <gtest/gtest.h>


#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <string>

#include "app/case_config.h"
#include "app/scenario_file.h"
#include "models/aero_coefficients.h"
#include "models/balloon_parameters.h"
#include "models/errors.h"
#include "support/scenario_error.h"
#include "support/command_run.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios/";

using testing::scenario_error;

// Expects `text` to be refused with a message holding each of `parts`.
void expect_refused(const std::string& text, std::initializer_list<std::string> parts) {
  const std::string msg = scenario_error(text);
  ASSERT_FALSE(msg.empty()) << "accepted:\n" << text;
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
}

TEST(InputChecks, NonFiniteNumbersNameFileLineAndKey) {
  expect_refused("title = \"t\"\n[parameters]\nCLC = inf\n",
                 {"s.toml:3: CLC", "finite"});
  expect_refused("[parameters]\nSHR = nan\n", {"s.toml:2: SHR", "finite"});
  expect_refused("[speeds]\nvmin = -inf\n", {"s.toml:2: VMIN", "finite"});
  expect_refused("[speeds]\nlist = [1.0, inf]\n", {"s.toml:2", "speeds.list[1]", "finite"});
  expect_refused("[simulation]\nduration = nan\n", {"s.toml:2", "simulation.duration", "finite"});
  expect_refused("[simulation]\ndisturbance = { gust = inf }\n",
                 {"simulation.disturbance.gust", "finite"});
  expect_refused("[aero.CD]\nkind = \"sine\"\namplitude = nan\n", {"aero.CD.amplitude", "finite"});
}

TEST(InputChecks, ParametersInTheirRanges) {
  expect_refused("[parameters]\nS = 1e6\n", {"s.toml:2: S:", "reference area", "10000"});
  expect_refused("[parameters]\nCLC = 0\n", {"s.toml:2: CLC", "cable length", "(0,"});
  expect_refused("[parameters]\nRHO = -1.2\n", {"RHO", "air density"});
  expect_refused("[parameters]\nCDINS = 1e6\n", {"CDINS", "[-100, 100]"});
  expect_refused("[parameters]\nDELCL = 2147483647\n", {"s.toml:2: DELCL"});
  expect_refused("[parameters]\nTMASS = 0\n", {"TMASS", "mass"});
  expect_refused("[parameters]\nNVEL = 2.5\n", {"NVEL", "integer"});
  // Values a user of the field gives are accepted.
  EXPECT_EQ(scenario_error("[parameters]\nS = 2500.0\nCLC = 3000.0\nCDINS = -0.2\nDELCL = 0.5\n"), "");
}

TEST(InputChecks, SpeedsBounded) {
  expect_refused("[speeds]\nnvel = 100000000\n", {"s.toml:2: NVEL", "10000"});
  expect_refused("[speeds]\nnvel = 0\n", {"NVEL", "[1, 10000]"});
  expect_refused("[speeds]\ndelv = 0\n", {"s.toml:2: DELV", "(0,"});
  expect_refused("[speeds]\ndelv = -1\n", {"DELV"});
  expect_refused("[speeds]\nlist = [1.0, 0.0]\n", {"speeds.list[1]", "wind speed"});
  std::string many = "[speeds]\nlist = [";
  for (int i = 0; i <= models::kMaxSpeeds; ++i) many += i ? ", 1.0" : "1.0";
  expect_refused(many + "]\n", {"speeds.list", "at most 10000"});
  // A 1000-speed sweep reads and validates.
  auto c = read_scenario("[speeds]\nvmin = 0.05\ndelv = 0.05\nnvel = 1000\n", "s.toml").front();
  EXPECT_NO_THROW(validate_case(c));
  EXPECT_EQ(case_speeds(c).size(), 1000u);
  // A sweep beyond the largest wind speed is refused at validation, naming DELV.
  c = read_scenario("[speeds]\nvmin = 1\ndelv = 1\nnvel = 2000\n", "s.toml").front();
  try {
    validate_case(c);
    ADD_FAILURE() << "a sweep to 2000 m/s was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "DELV");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("2000"), std::string::npos) << e.what();
  }
}

TEST(InputChecks, DeckAndCommandLineValuesInTheirRanges) {
  // A deck's or --set's value reaches validate_case through set_parameter: an integer out of
  // int's range saturates (no undefined conversion) and is refused by its range.
  CaseConfig c;
  c.source = "deck.txt";
  c.axes = {linear::Axis::longitudinal};
  models::set_parameter(c.params, *models::find_parameter("NVEL"), 1e20);
  EXPECT_EQ(c.params.NVEL, std::numeric_limits<int>::max());
  c.set_at["NVEL"] = 2;
  try {
    validate_case(c);
    ADD_FAILURE() << "NVEL = 1e20 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "deck.txt");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "NVEL");
  }
  c.params.NVEL = 51;
  EXPECT_NO_THROW(validate_case(c));
  for (const auto& [name, value] : {std::pair{"S", 1e6}, std::pair{"DELCL", 2147483647.0},
                                    std::pair{"CDINS", 1e6}, std::pair{"CBAR", -1.0},
                                    std::pair{"WC", 0.0}, std::pair{"BLR", 1e5}}) {
    CaseConfig d = c;
    models::set_parameter(d.params, *models::find_parameter(name), value);
    try {
      validate_case(d);
      ADD_FAILURE() << name << " = " << value << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), name);
      EXPECT_NE(e.detail().find("expected"), std::string::npos) << e.what();
    }
  }
  // Every report default is in its range.
  for (const auto& info : models::parameter_table())
    EXPECT_EQ(models::check_parameter_value(info, models::get_parameter(models::BalloonParameters{}, info)), "")
        << info.name;
}

TEST(InputChecks, AerodynamicTables) {
  const std::string head = "[aero.CL]\nkind = \"table\"\nalpha_deg = [0, 2, 4, 6]\n";
  expect_refused(head + "values = [0.0, nan, 0.04, 0.06]\n", {"aero.CL", "finite"});
  expect_refused(head + "values = [0.0, 0.02, inf, 0.06]\n", {"aero.CL", "finite"});
  expect_refused("[aero.CL]\nkind = \"table\"\nalpha_deg = [0, 2, 2, 6]\nvalues = [0, 1, 2, 3]\n",
                 {"aero.CL", "increase strictly"});
  expect_refused("[aero.CL]\nkind = \"table\"\nalpha_deg = [0, 2, 4, 400]\nvalues = [0, 1, 2, 3]\n",
                 {"aero.CL", "pi"});
  std::string big = "[aero.CL]\nkind = \"table\"\nalpha = [";
  std::string vals = "values = [";
  for (std::size_t i = 0; i <= models::kMaxTablePoints; ++i) {
    big += fmt::format("{}{}", i ? ", " : "", -1.0 + 2.0 * static_cast<double>(i) / 20000.0);
    vals += i ? ", 0" : "0";
  }
  expect_refused(big + "]\n" + vals + "]\n", {"aero.CL.alpha", "at most 10000"});
  std::string poly = "[aero.CD]\nkind = \"polynomial\"\ncoefficients = [";
  for (std::size_t i = 0; i <= models::kMaxPolynomialTerms; ++i) poly += i ? ", 0" : "0";
  expect_refused(poly + "]\n", {"aero.CD.coefficients", "at most 32"});
  EXPECT_EQ(scenario_error(head + "values = [0.0, 0.02, 0.04, 0.06]\n"), "");
  // The same limits hold for a program building a table.
  EXPECT_THROW(models::Coefficient::table({0, 1, 2, 3}, {0, 1, std::nan(""), 3},
                                          models::Interpolant::makima),
               std::invalid_argument);
}

TEST(InputChecks, SimulationSettings) {
  expect_refused("[simulation]\nnodes = 100000\n", {"s.toml:2", "simulation.nodes", "200"});
  expect_refused("[simulation]\nnodes = 1\n", {"simulation.nodes", "[2, 200]"});
  expect_refused("[simulation]\nnodes = 2.5\n", {"simulation.nodes", "integer"});
  expect_refused("[simulation]\nduration = 0\n", {"simulation.duration", "(0,"});
  expect_refused("[simulation]\nduration = -5\n", {"simulation.duration"});
  expect_refused("[simulation]\nrtol = 0.5\n", {"simulation.rtol", "(0, 0.1]"});
  expect_refused("[simulation]\natol = 1\n", {"simulation.atol", "(0, 1)"});
  expect_refused("[simulation]\natol = 0\n", {"simulation.atol"});
  expect_refused("[simulation]\nduration = 60\noutput_interval = 1e-9\n",
                 {"s.toml:3", "simulation.output_interval", "samples"});
  expect_refused("[simulation]\nduration = 1e6\n", {"simulation.duration", "samples"});
  expect_refused("[simulation]\nduration = 1e8\n", {"simulation.duration", "(0, 1e+07]"});
  expect_refused("[simulation]\nspeed = 0\n", {"simulation.speed"});
  expect_refused("[simulation]\nea = -1\n", {"simulation.ea"});
  expect_refused("[simulation]\ndisturbance = { pitch_deg = 120 }\n",
                 {"simulation.disturbance.pitch_deg", "[-90, 90]"});
  expect_refused("[simulation]\ndisturbance = { offset = [0, 1e9, 0] }\n",
                 {"simulation.disturbance.offset[1]"});
  EXPECT_EQ(scenario_error("[simulation]\nnodes = 40\nduration = 600\noutput_interval = 0.01\n"
                     "rtol = 1e-8\natol = 1e-10\n"),
            "");
}

TEST(InputChecks, InputMustBeARegularUtf8File) {
  const testing::TempDir dir;
  const fs::path folder = dir.path() / "folder.toml";
  fs::create_directories(folder);
  try {
    load_input(folder.string());
    ADD_FAILURE() << "a folder was read as a scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("folder"), std::string::npos) << e.what();
  }
  const fs::path latin1 = dir.path() / "latin1.toml";
  std::ofstream(latin1, std::ios::binary) << "# scenario\ntitle = \"Ballon capt\xE9\"\n";
  try {
    load_input(latin1.string());
    ADD_FAILURE() << "a non-UTF-8 title was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("UTF-8"), std::string::npos) << e.what();
  }
}

// Runs of the kytoon executable: exit status, and what it wrote.
class InputChecksCommand : public ::testing::Test {
 protected:
  int status(const std::string& args) { return run_.status(args); }
  std::string err() const { return run_.err(); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_.path() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path out() const { return dir_.path() / "res"; }
  std::string out_arg() const { return " --out " + out().string(); }
  testing::TempDir dir_;
  testing::CommandRun run_{KYTOON_EXECUTABLE, dir_.path()};
};

TEST_F(InputChecksCommand, OutOfRangeValuesAreBadInputAndWriteNothing) {
  for (const std::string& args :
       {kScenarios + "lrc-lateral.deck --set S=1e6",
        kScenarios + "lrc-longitudinal.deck --set DELCL=2147483647",
        kScenarios + "lrc-reference.toml --set CDINS=1e6",
        kScenarios + "lrc-reference.toml --set NVEL=100000000",
        kScenarios + "lrc-reference.toml --set NVEL=1e20"}) {
    EXPECT_EQ(status("sweep " + args + out_arg()), 2) << args << "\n" << err();
    EXPECT_NE(err().find("expected"), std::string::npos) << args << "\n" << err();
    EXPECT_EQ(err().find("std::"), std::string::npos) << err();
    EXPECT_FALSE(fs::exists(out())) << args;
  }
}

// A bad value is named by its source: a --set assignment as --set, a [simulation] value by
// the scenario's line and key, never as a command-line option that was not given.
TEST_F(InputChecksCommand, BadValuesNamedByTheirSource) {
  EXPECT_EQ(status("sweep " + kScenarios + "lrc-lateral.deck --set S=1e6" + out_arg()), 2);
  EXPECT_NE(err().find("--set: S: expected"), std::string::npos) << err();
  const std::string pitch = write("pitch.toml",
                                  "title = \"t\"\n[simulation]\nspeed = 20.0\nduration = 1.0\n"
                                  "[simulation.disturbance]\npitch_deg = 120.0\n")
                                .string();
  EXPECT_EQ(status("sweep " + pitch + out_arg()), 2) << err();
  EXPECT_NE(err().find("pitch.toml:6"), std::string::npos) << err();
  EXPECT_NE(err().find("disturbance.pitch_deg"), std::string::npos) << err();
  EXPECT_EQ(err().find("--pitch"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(InputChecksCommand, ScenarioSizesAndFilesAreBadInput) {
  const std::string nodes = write("nodes.toml", "title = \"t\"\n[simulation]\nnodes = 100000\n").string();
  EXPECT_EQ(status("sweep " + nodes + out_arg()), 2) << err();
  EXPECT_NE(err().find("nodes.toml:3"), std::string::npos) << err();
  EXPECT_NE(err().find("simulation.nodes"), std::string::npos) << err();

  const std::string nan_table =
      write("nan.toml",
            "[aero.CL]\nkind = \"table\"\nalpha_deg = [0, 4, 8, 12]\nvalues = [0, nan, 0.1, 0.15]\n")
          .string();
  EXPECT_EQ(status("sweep " + nan_table + out_arg()), 2) << err();
  EXPECT_NE(err().find("aero.CL"), std::string::npos) << err();

  const std::string latin1 = write("latin1.toml", "title = \"Ballon captif \xE9t\xE9\"\n").string();
  EXPECT_EQ(status("sweep " + latin1 + out_arg()), 2) << err();
  EXPECT_NE(err().find("latin1.toml:1"), std::string::npos) << err();
  EXPECT_NE(err().find("UTF-8"), std::string::npos) << err();

  fs::create_directories(dir_.path() / "empty.toml");
  EXPECT_EQ(status("sweep " + (dir_.path() / "empty.toml").string() + out_arg()), 2) << err();
  EXPECT_NE(err().find("folder"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(out()));
}

// The largest values the ranges allow still finish: with results, or with a numerical failure
// that says what failed, and then nothing written.
TEST_F(InputChecksCommand, ExtremeValuesInRangeFinish) {
  for (const std::string& args :
       {kScenarios + "lrc-lateral.deck --set S=1e4",
        kScenarios + "lrc-longitudinal.deck --set DELCL=100",
        kScenarios + "lrc-reference.toml --set CDINS=100",
        kScenarios + "lrc-reference.toml --set VMIN=1 --set DELV=1 --set NVEL=1000"}) {
    fs::remove_all(out());
    const int s = status("sweep " + args + out_arg());
    EXPECT_TRUE(s == 0 || s == 1 || s == 2) << args << ": exit " << s << "\n" << err();
    if (s == 0) {
      EXPECT_TRUE(fs::exists(out())) << args;
    } else {
      EXPECT_FALSE(err().empty()) << args;
      EXPECT_EQ(err().find("std::"), std::string::npos) << err();
      EXPECT_FALSE(fs::exists(out())) << args;
    }
  }
}

}  // namespace
}  // namespace kytoon::app
