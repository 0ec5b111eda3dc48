// `kytoon render` and `kytoon crosscheck --render` end to end, at small frame sizes: the
// files, the manifest, the motion sources, determinism and bad options.
#include "app/render_command.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/crosscheck_command.h"
#include "app/simulate_command.h"
#include "app/sweep_command.h"
#include "models/errors.h"
#include "render/png_writer.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

const std::string kScenario = std::string(KYTOON_SOURCE_DIR) + "/scenarios/lrc-reference.toml";

// One sweep result shared by the tests (the sweep takes ~20 ms).
class RenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    SweepRequest s;
    s.input = kScenario;
    s.out = (dir_->path() / "sweep").string();
    std::ostringstream out;
    run_sweep_command(s, out);
  }
  static void TearDownTestSuite() { delete dir_; }

  RenderRequest linear(const std::string& out) const {
    RenderRequest r;
    r.case_dir = (dir_->path() / "sweep").string();
    r.mode = "long-1";
    r.speed = 30.0;
    r.frames = 4;
    r.movie.width = 160;
    r.movie.height = 96;
    r.out = (dir_->path() / out).string();
    return r;
  }
  static nlohmann::json manifest(const std::filesystem::path& d) {
    std::ifstream in(d / "manifest.json");
    return nlohmann::json::parse(in);
  }
  static testing::TempDir* dir_;
};
testing::TempDir* RenderCommand::dir_ = nullptr;

TEST_F(RenderCommand, LinearModeWritesFramesAndManifest) {
  const RenderRequest r = linear("movie");
  std::ostringstream out;
  run_render_command(r, out, false);
  const auto m = manifest(*r.out);
  ASSERT_EQ(m["frames"].size(), 4u);
  EXPECT_EQ(m["mode"], "long-1");
  EXPECT_EQ(m["source"], "linear mode");
  EXPECT_DOUBLE_EQ(m["frames"][1]["t"].get<double>(), 1.0 / 30.0);  // k / fps
  EXPECT_GT(m["frames"][0]["lambda"]["re"].get<double>(), 0.0);     // long-1 grows at 30 m/s
  const render::Image img = render::read_png(std::filesystem::path(*r.out) / "frame_00003.png");
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 96);
  EXPECT_NE(out.str().find("4 frames"), std::string::npos) << out.str();
}

// Identical runs give identical frames, byte for byte.
TEST_F(RenderCommand, IdenticalRunsGiveIdenticalFrames) {
  std::ostringstream out;
  const RenderRequest a = linear("a"), b = linear("b");
  run_render_command(a, out, false);
  run_render_command(b, out, false);
  for (const char* f : {"frame_00000.png", "frame_00003.png"}) {
    std::ifstream fa(std::filesystem::path(*a.out) / f, std::ios::binary),
        fb(std::filesystem::path(*b.out) / f, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {}),
        sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb) << f;
  }
}

TEST_F(RenderCommand, BadOptionsAreInputErrorsAndWriteNothing) {
  std::ostringstream out;
  RenderRequest r = linear("bad");
  r.movie.width = 0;
  EXPECT_THROW(run_render_command(r, out, false), InputError);
  r = linear("bad");
  r.movie.camera = "drone";
  try {
    run_render_command(r, out, false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("orbit"), std::string::npos) << e.what();
  }
  r = linear("bad");
  r.mode = "long-2c";
  r.speed = 5.0;  // long-2 splits at 13.2 m/s: no long-2c at 5
  try {
    run_render_command(r, out, false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("long-2c"), std::string::npos) << e.what();
  }
  r = linear("bad");
  r.movie.mp4 = true;
  r.movie.width = 161;  // odd: no yuv420p
  EXPECT_THROW(run_render_command(r, out, false), InputError);
  r = linear("bad");
  r.periods = 1.0;  // with --frames
  EXPECT_THROW(run_render_command(r, out, false), InputError);
  r = linear("bad");
  r.trajectory = "somewhere";  // both sources
  EXPECT_THROW(run_render_command(r, out, false), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "bad"));
}

TEST_F(RenderCommand, TrajectoryOfASimulation) {
  SimulateRequest s;
  s.input = kScenario;
  s.config.wind_speed = 20.0;
  s.config.duration = 1.0;
  s.config.disturbance.pitch_deg = 3.0;
  s.given = {"--speed", "--duration", "--pitch"};
  s.out = (dir_->path() / "sim").string();
  std::ostringstream out;
  run_simulate_command(s, out, false);
  RenderRequest r;
  r.trajectory = *s.out;
  r.duration = 0.5;
  r.movie.fps = 10;
  r.movie.width = 128;
  r.movie.height = 96;
  r.movie.camera = "chase";
  r.out = (dir_->path() / "traj").string();
  run_render_command(r, out, false);
  const auto m = manifest(*r.out);
  EXPECT_EQ(m["frames"].size(), 6u);  // 0, 0.1, ..., 0.5 s
  EXPECT_EQ(m["source"], "nonlinear trajectory");
  // Beyond the trajectory: an input error.
  r.duration = 5.0;
  r.out = (dir_->path() / "traj2").string();
  EXPECT_THROW(run_render_command(r, out, false), InputError);
}

TEST_F(RenderCommand, CrosscheckOverlay) {
  CrosscheckRequest r;
  r.input = kScenario;
  r.speeds = {30.0};
  r.mode = "long-3";
  r.render = true;
  r.movie.width = 128;
  r.movie.height = 96;
  r.out = (dir_->path() / "cc").string();
  std::ostringstream out;
  run_crosscheck_command(r, out, false);
  const auto m = manifest(std::filesystem::path(*r.out) / "movie-long-3-V30");
  EXPECT_EQ(m["source"], "nonlinear response");
  EXPECT_GT(m["frames"].size(), 30u);
  EXPECT_EQ(m["frames"][0]["ghost"], "linear prediction");
}

}  // namespace
}  // namespace kytoon::app
