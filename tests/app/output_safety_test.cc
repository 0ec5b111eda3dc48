// Tests the result-folder rules of the `kytoon` executable end to end: a command writes only
// into a new folder or one holding its own earlier result (--force for kytoon's results of
// another kind, never other files), nothing is written when a command fails or is killed,
// no library text reaches the user, and command-line numbers are checked where they are read
// with the message naming their source.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "app/output_files.h"
#include "models/errors.h"

namespace {

namespace fs = std::filesystem;

// The kytoon executable of this build: app/kytoon beside the tests' folder.
std::string kytoon_executable() {
#ifdef KYTOON_EXECUTABLE
  return KYTOON_EXECUTABLE;
#else
  return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "app/kytoon").string();
#endif
}
const std::string kExe = kytoon_executable();
const std::string kScenarios = std::string(KYTOON_SOURCE_DIR) + "/scenarios/";
const std::string kReference = kScenarios + "lrc-reference.toml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Every file and folder under `dir` with its content: a folder is unchanged byte for byte
// when this is.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    s[e.path().lexically_relative(dir).string()] = e.is_directory() ? "<dir>" : slurp(e.path());
  return s;
}

struct Outcome {
  int status = -1;  // exit code, or -signal
  std::string out, err;
};

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("kytoon-safety-{}-{}",
                       ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs kytoon with `args` (in dir_ as working directory); waits for it.
  Outcome kytoon(const std::vector<std::string>& args) {
    const pid_t pid = start(args);
    int st = 0;
    ::waitpid(pid, &st, 0);
    return finish(st);
  }
  pid_t start(const std::vector<std::string>& args) {
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      std::vector<char*> argv = {const_cast<char*>(kExe.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(kExe.c_str(), argv.data());
      ::_exit(127);
    }
    return pid;
  }
  Outcome finish(int st) {
    Outcome r;
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? -WTERMSIG(st) : -1000;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    fs::remove(dir_ / "stdout.txt");
    fs::remove(dir_ / "stderr.txt");
    return r;
  }
  // A small sweep result (2 speeds) at dir_/name.
  fs::path sweep(const std::string& name = "res") {
    const Outcome r = kytoon({"sweep", kReference, "--set", "NVEL=2", "--out", (dir_ / name).string()});
    EXPECT_EQ(r.status, 0) << r.err;
    return dir_ / name;
  }
  // No staging folder (.NAME.partial-PID, .NAME.old-PID) anywhere under dir_.
  void expect_no_staging() {
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(n.find(".partial") == std::string::npos && n.find(".old-") == std::string::npos)
          << "left behind: " << e.path();
    }
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

// No library's own text: kytoon's messages only.
void expect_kytoon_words(const std::string& err) {
  for (const char* raw : {"basic_filebuf", "underflow", "CAIRO", "cairo", "filesystem error",
                          "json.exception", "std::", "what()"})
    EXPECT_EQ(err.find(raw), std::string::npos) << raw << " in: " << err;
}

// ---------------------------------------------------------------------------------------
// A command never replaces what is not its own.

TEST_F(OutputSafety, LinearizeAndRenderRefuseASweepFolder) {
  const fs::path res = sweep();
  const auto before = snapshot(res);
  Outcome r = kytoon({"linearize", kReference, "--speed", "20", "--out", res.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(res.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kytoon sweep"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  r = kytoon({"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--frames",
              "2", "--width", "64", "--height", "64", "--out", res.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("kytoon sweep"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(res), before);
  expect_no_staging();
}

TEST_F(OutputSafety, RenderReplacesItsOwnEarlierResult) {
  const fs::path res = sweep();
  const std::vector<std::string> args = {"render", "--case", res.string(), "--mode", "long-1",
                                         "--speed", "2", "--frames", "2", "--width", "64",
                                         "--height", "64", "--out", (dir_ / "movie").string()};
  Outcome r = kytoon(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "movie/manifest.json"));
  EXPECT_TRUE(fs::exists(dir_ / "movie/.kytoon-result"));
  r = kytoon(args);
  EXPECT_EQ(r.status, 0) << r.err;
  expect_no_staging();
}

TEST_F(OutputSafety, ForceReplacesKytoonResultsButNeverForeignFiles) {
  const fs::path mine = dir_ / "mine";
  fs::create_directories(mine / "sub");
  std::ofstream(mine / "notes.txt") << "my notes\n";
  std::ofstream(mine / "sub/data.csv") << "a,b\n1,2\n";
  const auto before = snapshot(mine);
  Outcome r = kytoon({"sweep", kReference, "--set", "NVEL=2", "--out", mine.string(), "--force"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(mine.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(mine), before);

  // A file the user added to a kytoon result is not deleted either.
  const fs::path res = sweep();
  std::ofstream(res / "longitudinal/my-remarks.txt") << "keep\n";
  const auto with_remarks = snapshot(res);
  r = kytoon({"sweep", kReference, "--set", "NVEL=2", "--out", res.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("my-remarks.txt"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(res), with_remarks);

  // --force replaces kytoon's result of another kind.
  fs::remove(res / "longitudinal/my-remarks.txt");
  r = kytoon({"simulate", kReference, "--speed", "20", "--duration", "0.2", "--out", res.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  r = kytoon({"simulate", kReference, "--speed", "20", "--duration", "0.2", "--out", res.string(),
              "--force"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(res / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(res / "longitudinal"));
  expect_no_staging();
}

TEST_F(OutputSafety, NothingIsWrittenInsideAnotherResult) {
  const fs::path res = sweep();
  const auto before = snapshot(res);
  const Outcome r = kytoon({"simulate", kReference, "--speed", "20", "--duration", "0.2", "--out",
                        (res / "longitudinal/sim").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("lies inside"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(res), before);
}

TEST_F(OutputSafety, PlotsAndModePlotsGoBesideTheSweep) {
  const fs::path res = sweep();
  const auto before = snapshot(res);
  Outcome r = kytoon({"plot", res.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "res-plots/longitudinal/speed_plot.png"));
  EXPECT_TRUE(fs::exists(dir_ / "res-plots/lateral/root_locus.svg"));
  EXPECT_NE(r.out.find("res-plots"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(".partial"), std::string::npos) << r.out;
  // One axis folder: its plots in the same place.
  r = kytoon({"plot", (res / "lateral").string(), "--symbols"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "res-plots/longitudinal/speed_plot.png"));
  r = kytoon({"modeplot", "--case", res.string(), "--mode", "long-1", "--speed", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = kytoon({"modeplot", "--case", res.string(), "--mode", "lat-1", "--speed", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "res-modeplots/modeplot-long-1-V2.png"));
  EXPECT_TRUE(fs::exists(dir_ / "res-modeplots/modeplot-lat-1-V2.png"));
  EXPECT_EQ(snapshot(res), before);
  // A folder given as DIR/ gathers mode plots the same way.
  r = kytoon({"modeplot", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--out",
              (dir_ / "mp/").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  r = kytoon({"modeplot", kScenarios + "calbalm-sample.cards", "--out", (dir_ / "mp/").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "mp/modeplot-long-1-V2.png"));
  EXPECT_TRUE(fs::exists(dir_ / "mp/calbalm-sample.png"));
  // The next sweep replaces its folder and leaves the plots alone.
  const auto plots = snapshot(dir_ / "res-plots");
  sweep();
  EXPECT_EQ(snapshot(dir_ / "res-plots"), plots);
  EXPECT_TRUE(fs::exists(dir_ / "res-modeplots/modeplot-long-1-V2.png"));
  expect_no_staging();
}

// ---------------------------------------------------------------------------------------
// Nothing is written when a command fails.

TEST_F(OutputSafety, PlotThatFailsOnTheLateralTableWritesNothing) {
  const fs::path res = sweep();
  std::ofstream(res / "lateral/roots.csv", std::ios::trunc) << "V,re,im,mode\n1,x,0,lat-1\n";
  const Outcome r = kytoon({"plot", res.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((res / "lateral/roots.csv").string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "res-plots"));
  EXPECT_FALSE(fs::exists(res / "longitudinal/speed_plot.png"));
  expect_no_staging();
}

TEST_F(OutputSafety, ModeplotThatFailsLeavesNoFolder) {
  const fs::path res = sweep();
  const Outcome r = kytoon({"modeplot", "--case", res.string(), "--mode", "long-7", "--speed", "2",
                        "--out", (dir_ / "mp/").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("modes.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "mp"));
  expect_no_staging();
}

TEST_F(OutputSafety, AnOutputFolderThatCannotBeCreatedIsBadInput) {
  write("afile", "x\n");
  const Outcome r = kytoon({"simulate", kReference, "--speed", "20", "--duration", "0.2", "--out",
                        (dir_ / "afile/sub/sim").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((dir_ / "afile").string()), std::string::npos) << r.err;
  expect_kytoon_words(r.err);
}

// ---------------------------------------------------------------------------------------
// A killed run leaves no staging folder.

// Starts `args`, waits until its staging folder `.NAME.partial-PID` exists, sends SIGTERM
// and checks that the process ended by that signal and left nothing.
void kill_while_running(OutputSafety& t, const fs::path& dir, const std::vector<std::string>& args,
                        const std::string& name,
                        const std::function<pid_t(const std::vector<std::string>&)>& start,
                        const std::function<Outcome(int)>& finish) {
  const pid_t pid = start(args);
  const fs::path staging = dir / fmt::format(".{}.partial-{}", name, pid);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(staging) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(fs::exists(staging)) << "no staging folder " << staging;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  const Outcome r = finish(st);
  EXPECT_EQ(r.status, -SIGTERM) << "the run was not killed: " << r.status << " " << r.err;
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(dir / name));
  (void)t;
}

TEST_F(OutputSafety, KilledSimulationLeavesNoStagingFolder) {
  kill_while_running(
      *this, dir_,
      {"simulate", kReference, "--speed", "20", "--duration", "100000", "--output-interval", "1",
       "--out", (dir_ / "long").string()},
      "long", [&](const std::vector<std::string>& a) { return start(a); },
      [&](int st) { return finish(st); });
  expect_no_staging();
}

TEST_F(OutputSafety, KilledSweepLeavesNoStagingFolder) {
  // The largest sweep (10 000 speeds) with listings and plots: seconds of work, so that the
  // signal comes while it is still writing.
  kill_while_running(
      *this, dir_,
      {"sweep", kReference, "--set", "NVEL=10000", "--set", "DELV=0.005", "--classic", "--plots",
       "--out", (dir_ / "big").string()},
      "big", [&](const std::vector<std::string>& a) { return start(a); },
      [&](int st) { return finish(st); });
  expect_no_staging();
}

// ---------------------------------------------------------------------------------------
// No raw library text.

TEST_F(OutputSafety, AFolderWhereASummaryShouldBe) {
  const fs::path res = sweep();
  fs::remove(res / "lateral/summary.json");
  fs::remove(res / "summary.json");
  fs::create_directories(res / "lateral/summary.json");
  Outcome r = kytoon({"plot", (res / "lateral").string(), "--out", (dir_ / "p").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((res / "lateral/summary.json").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << r.err;
  expect_kytoon_words(r.err);
  EXPECT_FALSE(fs::exists(dir_ / "p"));
  r = kytoon({"render", "--case", res.string(), "--mode", "lat-1", "--speed", "2", "--frames",
              "2", "--width", "64", "--height", "64", "--out", (dir_ / "m").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  expect_kytoon_words(r.err);
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST_F(OutputSafety, Latin1TitleOnACalblm2Card) {
  std::string deck = slurp(kScenarios + "calblm2-sample.cards");
  ASSERT_FALSE(deck.empty());
  deck[3] = '\xE9';  // Latin-1 e acute in the identification card
  const fs::path cards = write("latin1-calblm2.cards", deck);
  const Outcome r = kytoon({"modeplot", cards.string(), "--out", (dir_ / "mp/").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(cards.string() + ":1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("UTF-8"), std::string::npos) << r.err;
  expect_kytoon_words(r.err);
  EXPECT_FALSE(fs::exists(dir_ / "mp"));
}

// ---------------------------------------------------------------------------------------
// Command-line numbers: checked where they are read, named by their source.

TEST_F(OutputSafety, PlotRangesAreFiniteAndBounded) {
  const fs::path res = sweep();
  const auto t0 = std::chrono::steady_clock::now();
  Outcome r = kytoon({"plot", res.string(), "--re-range", "-1e308", "1e308"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--re-range"), std::string::npos) << r.err;
  r = kytoon({"plot", res.string(), "--v-range", "1", "nan"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--v-range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "res-plots"));
  // The widest range allowed: a bounded number of ticks, drawn at once.
  r = kytoon({"plot", res.string(), "--re-range", "-1e6", "1e6", "--im-range", "-1e-300", "1e-300"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
}

TEST_F(OutputSafety, SimulateNumbersNamedByTheirSource) {
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const std::vector<Case> cases = {
      {{"--speed", "20", "--duration", "inf"}, "--duration"},
      {{"--speed", "nan", "--duration", "1"}, "--speed"},
      {{"--speed", "-3", "--duration", "1"}, "--speed"},
      {{"--speed", "20", "--duration", "1", "--nodes", "1"}, "--nodes"},
      {{"--speed", "20", "--duration", "1", "--nodes", "100000"}, "--nodes"},
      {{"--speed", "20", "--duration", "100", "--output-interval", "1e-9"}, "--output-interval"},
      {{"--speed", "20", "--duration", "1", "--rtol", "0"}, "--rtol"},
      {{"--speed", "20", "--duration", "1", "--pitch", "inf"}, "--pitch"},
      {{"--speed", "20", "--duration", "1", "--gust", "-30"}, "--gust"},
      {{"--speed", "20", "--duration", "1", "--offset", "0", "nan", "0"}, "--offset"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"simulate", kReference, "--out", (dir_ / "sim").string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Outcome r = kytoon(args);
    EXPECT_EQ(r.status, 2) << c.option << ": " << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("gust"), c.option == "--gust" ? r.err.find("gust") : std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "sim"));
  }
  // A value of the scenario's [simulation] table: its file, line and key, no option.
  const fs::path sc = write("sim.toml", "[simulation]\nspeed = 20.0\nduration = inf\n");
  Outcome r = kytoon({"simulate", sc.string(), "--out", (dir_ / "sim").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(sc.string() + ":3: simulation.duration"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--duration"), std::string::npos) << r.err;
  const fs::path sc2 = write("sim2.toml", "[simulation]\nspeed = 20.0\nduration = 1.0\nnodes = 1\n");
  r = kytoon({"simulate", sc2.string(), "--out", (dir_ / "sim").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(sc2.string() + ":4: simulation.nodes"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--nodes"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("input:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "sim"));
}

TEST_F(OutputSafety, OtherCommandsNumbersNamedByTheirOption) {
  const fs::path res = sweep();
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const std::string out = (dir_ / "o").string();
  const std::vector<Case> cases = {
      {{"crosscheck", kReference, "--speed", "inf", "--no-fit", "--out", out}, "--speed"},
      {{"crosscheck", kReference, "--speed", "20", "--nodes", "1", "--no-fit", "--out", out},
       "--nodes"},
      {{"crosscheck", kReference, "--speed-range", "1", "1e9", "0.001", "--out", out},
       "--speed-range"},
      {{"crosscheck", kReference, "--speed", "20", "--amplitude", "nan", "--out", out},
       "--amplitude"},
      {{"linearize", kReference, "--speed", "nan", "--out", out}, "--speed"},
      {{"linearize", kReference, "--speed", "20", "--nodes", "1", "--out", out}, "--nodes"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--fps", "nan",
        "--out", out},
       "--fps"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--frames", "0",
        "--out", out},
       "--frames"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--duration",
        "inf", "--out", out},
       "--duration"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "inf", "--out", out},
       "--speed"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--antialias", "9",
        "--out", out},
       "--antialias"},
      {{"render", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--width", "100000",
        "--out", out},
       "--width"},
      {{"modeplot", "--case", res.string(), "--mode", "long-1", "--speed", "2", "--amplitude",
        "inf", "--out", out + "/"},
       "--amplitude"},
      {{"modeplot", "--case", res.string(), "--mode", "long-1", "--speed", "nan", "--out",
        out + "/"},
       "--speed"},
  };
  for (const auto& c : cases) {
    const Outcome r = kytoon(c.args);
    EXPECT_EQ(r.status, 2) << c.args[0] << " " << c.option << ": " << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("input:"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args[0] << " " << c.option;
  }
  expect_no_staging();
}

}  // namespace

// A table larger than CsvTable's buffer goes to its file in pieces: the file holds every row
// once, in order; a table whose write() is never reached (an error ended the command) leaves
// no part of its file behind.
TEST_F(OutputSafety, LargeTableIsWrittenWholeOrNotAtAll) {
  const fs::path file = dir_ / "big.csv";
  std::string expected = "V,x,name\n";
  {
    kytoon::app::CsvTable t(file, {"V", "x", "name"});
    for (int i = 0; i < 40000; ++i) {
      const double x = 0.1 * i + 1e-7;
      t.number(i).number(x).text("row");
      t.end_row();
      expected += fmt::format("{},{},row\n", i, x);
    }
    ASSERT_GT(expected.size(), 2 * kytoon::app::CsvTable::kFlushBytes);  // several pieces
    t.write();
  }
  EXPECT_EQ(slurp(file), expected);

  const fs::path broken = dir_ / "broken.csv";
  try {
    kytoon::app::CsvTable t(broken, {"V", "x"});
    for (int i = 0; i < 40000; ++i) t.number(i).number(i == 39999 ? NAN : 1.0).end_row();
    FAIL() << "a NaN was written";
  } catch (const kytoon::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("V = 39999"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(broken));
}
