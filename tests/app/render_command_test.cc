// `kytoon render` and `kytoon crosscheck --render` end to end, at small frame sizes: the
// files, the manifest, the motion sources, determinism and bad options.
#include "app/render_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <tuple>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/crosscheck_command.h"
#include "app/simulate_command.h"
#include "app/sweep_command.h"
#include "models/errors.h"
#include "render/gl_renderer.h"
#include "render/png_writer.h"
#include "support/temp_dir.h"

namespace kytoon::app {
namespace {

using Eigen::Vector3d;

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

// ---------------------------------------------------------------------------------------
// What a frame shows (MovieScene, rendered by the OSMesa backend where pixels matter).

// The reference balloon's long-1 at 30 m/s, 5 deg, over `seconds` at 30 frames/s.
struct ReferenceMode {
  models::BalloonParameters p;
  Motion motion;
  ReferenceMode(const std::filesystem::path& case_dir, const std::string& mode, double seconds) {
    const LinearModeInput m = read_case_mode(case_dir, mode, 30.0, p);
    std::vector<double> times;
    for (int k = 0; k / 30.0 <= seconds + 1e-9; ++k) times.push_back(k / 30.0);
    motion = linear_mode_motion(p, m, mode, 5.0, false, times);
  }
};

// The image box (pixels) of world points seen by `c` on a w x h image.
struct PixelBox {
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  void add(const render::Projected& q) {
    x0 = std::min(x0, double(q.x)), x1 = std::max(x1, double(q.x));
    y0 = std::min(y0, double(q.y)), y1 = std::max(y1, double(q.y));
  }
};

// The default camera frames the balloon close up. Over every 20th frame of the reference
// long-1 (30 m/s, 5 deg, 4 s: growing, so its box spans some 12 m of the balloon's motion),
// the hull's projection, all of it inside the frame, spans in the side view at least 30 % of
// the frame's width (36 % measured; the whole-system view gives 9 %, the 120 px a user saw
// before), and in every camera at least 3 times its share in the whole-system framing
// (`--framing system`; 3.7 to 5.5 times measured): the width for side, plan and orbit, the
// height for front, which looks at the nose.
TEST_F(RenderCommand, TheDefaultCameraFramesTheBalloonCloseUp) {
  const ReferenceMode ref(dir_->path() / "sweep", "long-1", 4.0);
  const auto least_share = [&](const std::string& camera, const std::string& framing) {
    MovieSettings s;
    s.camera = camera;
    s.framing = framing;
    const MovieScene scene(ref.p, ref.motion, nullptr, s);
    double least = 1e30;
    for (std::size_t k = 0; k < ref.motion.frames.size(); k += 20) {
      const render::Frame3d f = scene.frame(k);
      const PoseFrame& pose = ref.motion.frames[k];
      PixelBox box;
      for (const auto& v : scene.geometry.hull.positions)
        box.add(render::project(f.camera, s.width, s.height,
                                (pose.cm_E + pose.attitude * v.cast<double>()).cast<float>()));
      EXPECT_GE(box.x0, 0.0) << camera << " " << framing;
      EXPECT_LE(box.x1, s.width) << camera << " " << framing;
      EXPECT_GE(box.y0, 0.0) << camera << " " << framing;
      EXPECT_LE(box.y1, s.height) << camera << " " << framing;
      least = std::min(least, camera == "front" ? (box.y1 - box.y0) / s.height
                                                : (box.x1 - box.x0) / s.width);
    }
    return least;
  };
  EXPECT_GE(least_share("side", "balloon"), 0.3);
  for (const char* camera : {"side", "front", "plan", "orbit"}) {
    const double close = least_share(camera, "balloon"), whole = least_share(camera, "system");
    EXPECT_GE(close, 3.0 * whole) << camera << ": " << close << " against " << whole;
  }
  // --framing system: the whole-system view, no inset.
  MovieSettings s;
  s.framing = "system";
  const MovieScene whole(ref.p, ref.motion, nullptr, s);
  EXPECT_FALSE(whole.inset.has_value());
  EXPECT_NE(whole.view_line().find("whole system"), std::string::npos);
}

// The inset shows the whole tether: every node of every frame projects inside the inset's
// rectangle less its margin (frame_camera's kFrameMargin, so a pixel to spare), for the
// cameras whose inset is the side view and for front and plan.
TEST_F(RenderCommand, TheInsetShowsTheWholeTether) {
  const ReferenceMode ref(dir_->path() / "sweep", "long-1", 4.0);
  for (const char* camera : {"side", "chase", "orbit", "front", "plan"}) {
    MovieSettings s;
    s.camera = camera;
    const MovieScene scene(ref.p, ref.motion, nullptr, s);
    ASSERT_TRUE(scene.inset.has_value()) << camera;
    EXPECT_NE(scene.inset_label.find("whole system"), std::string::npos);
    const render::Viewport v = *scene.inset;
    for (std::size_t k = 0; k < ref.motion.frames.size(); k += 15) {
      const render::Frame3d f = scene.frame(k);
      ASSERT_EQ(f.insets.size(), 1u);
      const render::Camera& c = f.insets[0].frame.camera;
      PixelBox box;
      for (const Vector3d& n : ref.motion.frames[k].tether)
        box.add(render::project(c, v.width, v.height, n.cast<float>()));
      EXPECT_GE(box.x0, 1.0) << camera << " frame " << k;
      EXPECT_LE(box.x1, v.width - 1.0) << camera << " frame " << k;
      EXPECT_GE(box.y0, 1.0) << camera << " frame " << k;
      EXPECT_LE(box.y1, v.height - 1.0) << camera << " frame " << k;
      // And the tether is more than a speck there: a quarter of the inset at least, the
      // 61 m tether of a box some 60 m across (plan: 8 m wide seen from above, still
      // 60 m long).
      EXPECT_GE(std::max((box.x1 - box.x0) / v.width, (box.y1 - box.y0) / v.height), 0.25)
          << camera;
    }
  }
  MovieSettings s;
  s.inset = false;
  EXPECT_FALSE(MovieScene(ref.p, ref.motion, nullptr, s).inset.has_value());
}

// Below the horizon every pixel is ground (or something standing on it), never the sky's
// clear colour, in every camera: the ground has no edge in view. Rendered at 320 x 180,
// 1x (no antialiasing, so the clear colour is exact), frames 0 and 60 of the reference
// long-1; the horizon's row is where a point 1000 km ahead at the eye's height projects,
// and rows from two pixels below it are checked (the plane's edge is under a tenth of a
// pixel below the horizon; two pixels leave room for the horizon row's own blend).
TEST_F(RenderCommand, GroundCoversTheFrameBelowTheHorizonInEveryCamera) {
  const ReferenceMode ref(dir_->path() / "sweep", "long-1", 2.0);
  render::OffscreenRenderer renderer(320, 180, 1);
  for (std::string_view camera : render::camera_names()) {
    MovieSettings s;
    s.camera = std::string(camera);
    s.width = 320;
    s.height = 180;
    s.inset = false;  // its own clear colour is the sky's too; checked below
    const MovieScene scene(ref.p, ref.motion, nullptr, s);
    for (std::size_t k : {std::size_t{0}, std::size_t{60}}) {
      const render::Frame3d f = scene.frame(k);
      const render::Image img = renderer.render(f);
      Vector3d ahead = (f.camera.target - f.camera.eye).cast<double>();
      ahead.z() = 0.0;
      int first_row = 0;  // plan: no horizon, all ground
      if (ahead.norm() > 1e-6) {
        const Vector3d far = f.camera.eye.cast<double>() + 1e6 * ahead.normalized();
        first_row = static_cast<int>(std::ceil(render::project(f.camera, 320, 180, far.cast<float>()).y)) + 2;
      }
      const auto sky = [&](const std::uint8_t* px) {
        return px[0] == std::lround(f.background.r * 255) &&
               px[1] == std::lround(f.background.g * 255) &&
               px[2] == std::lround(f.background.b * 255);
      };
      int gaps = 0, checked = 0;
      for (int y = std::max(0, first_row); y < 180; ++y)
        for (int x = 0; x < 320; ++x, ++checked) gaps += sky(img.pixel(x, y));
      EXPECT_EQ(gaps, 0) << camera << " frame " << k << ": sky below the horizon (from row "
                         << first_row << ")";
      if (camera == "side") {
        EXPECT_GT(checked, 320 * 40) << "the side view shows ground";
      }
    }
  }
}

// The orbit camera turns at --orbit-speed whatever the movie's length: the same frame time
// gives the same camera in a movie of 2 s and of 8 s, and consecutive frames turn by
// speed / fps.
TEST_F(RenderCommand, OrbitSpeedIsIndependentOfTheMovieLength) {
  const ReferenceMode short_movie(dir_->path() / "sweep", "long-1", 2.0);
  const ReferenceMode long_movie(dir_->path() / "sweep", "long-1", 8.0);
  MovieSettings s;
  s.camera = "orbit";
  s.orbit_deg_per_s = 15.0;
  s.framing = "system";  // the same framed box for both lengths (the balloon box grows)
  const auto azimuth = [](const render::Camera& c) {
    const Eigen::Vector3f off = c.eye - c.target;
    return std::atan2(double(off.x()), -double(off.y())) * 180.0 / std::numbers::pi;
  };
  const MovieScene a(short_movie.p, short_movie.motion, nullptr, s);
  const MovieScene b(long_movie.p, long_movie.motion, nullptr, s);
  for (std::size_t k = 0; k + 1 < short_movie.motion.frames.size(); k += 7) {
    const double step = std::remainder(azimuth(a.frame(k + 1).camera) - azimuth(a.frame(k).camera), 360.0);
    // Float eye and target at ~100 m: 1e-3 deg is far above their rounding, far below a
    // frame's 0.5 deg.
    EXPECT_NEAR(step, 15.0 / 30.0, 1e-3) << k;
    EXPECT_NEAR(azimuth(a.frame(k).camera), azimuth(b.frame(k).camera), 1e-3) << k;
  }
  MovieSettings bad = s;
  bad.orbit_deg_per_s = 1000.0;
  EXPECT_THROW(validate(bad), InputError);
  bad.orbit_deg_per_s = NAN;
  EXPECT_THROW(validate(bad), InputError);
  bad = s;
  bad.framing = "tether";
  EXPECT_THROW(validate(bad), InputError);
}

// The heads-up display says what a user needs to read the movie: the chosen amplitude of a
// linear mode, how the view looks, and the close-up with its inset.
TEST_F(RenderCommand, TheHeadsUpDisplaySaysTheAmplitudeAndTheView) {
  RenderRequest r = linear("hud");
  r.amplitude_deg = 7.5;
  r.steady = true;
  std::ostringstream out;
  run_render_command(r, out, false);
  const auto m = manifest(*r.out);
  std::string hud;
  for (const auto& l : m["hud"]) hud += l.get<std::string>() + "\n";
  EXPECT_NE(hud.find("amplitude theta = 7.5 deg"), std::string::npos) << hud;
  EXPECT_NE(hud.find("--steady"), std::string::npos) << hud;
  EXPECT_NE(hud.find("nose right, wind from the right"), std::string::npos) << hud;
  EXPECT_NE(hud.find("inset: whole system"), std::string::npos) << hud;
  EXPECT_EQ(m["framing"], "balloon");
  EXPECT_EQ(m["inset"]["label"], "whole system, side view");
}

}  // namespace
}  // namespace kytoon::app
