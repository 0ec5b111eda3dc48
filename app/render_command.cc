#include "app/render_command.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "app/case_selection.h"
#include "app/output_files.h"
#include "app/sweep_report.h"
#include "models/errors.h"
#include "render/balloon_scene.h"
#include "render/gl_renderer.h"
#include "render/hud.h"
#include "render/png_writer.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

std::string complex_text(std::complex<double> z) {
  return fmt::format("{:.5g} {} {:.5g}i", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

// The frame times: k / fps, k = 0 .. n-1.
std::vector<double> frame_times(int n, double fps) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) t[static_cast<std::size_t>(k)] = k / fps;
  return t;
}

int frames_for(const RenderRequest& r, double natural_duration) {
  const int given = (r.frames ? 1 : 0) + (r.duration ? 1 : 0) + (r.periods ? 1 : 0);
  if (given > 1)
    throw InputError("command line", 0, "--frames", "give one of --frames, --duration, --periods");
  if (r.frames && (*r.frames < 1 || *r.frames > kMaxMovieFrames))
    throw InputError("command line", 0, "--frames",
                     fmt::format("expected 1 to {} frames, got {}", kMaxMovieFrames, *r.frames));
  if (r.duration && (!(*r.duration > 0.0) || !std::isfinite(*r.duration)))
    throw InputError("command line", 0, "--duration",
                     fmt::format("expected a finite duration > 0 s, got {}", *r.duration));
  if (r.periods && (!(*r.periods > 0.0) || !(*r.periods <= kMaxMoviePeriods)))
    throw InputError("command line", 0, "--periods",
                     fmt::format("expected 0 < periods <= {}, got {}", kMaxMoviePeriods,
                                 *r.periods));
  if (r.frames) return *r.frames;
  const double T = r.duration ? *r.duration : natural_duration;
  const double n = std::floor(T * r.movie.fps + 1e-9) + 1;
  if (!(n <= kMaxMovieFrames))
    throw InputError("command line", 0, r.duration ? "--duration" : r.periods ? "--periods" : "--fps",
                     fmt::format("{:.3g} s at {} frames/s is {:.3g} frames, more than {}", T,
                                 r.movie.fps, n, kMaxMovieFrames));
  return static_cast<int>(n);
}

bool ffmpeg_available() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

}  // namespace

void validate(const MovieSettings& s) {
  const auto bad = [](const char* key, const std::string& what) {
    throw InputError("command line", 0, key, what);
  };
  if (s.width < 16 || s.height < 16 || s.width > 8192 || s.height > 8192)
    bad("--width", fmt::format("the frame size must be 16 .. 8192 px each way, got {} x {}",
                               s.width, s.height));
  if (s.mp4 && (s.width % 2 || s.height % 2))
    bad("--width", fmt::format("an MP4 (yuv420p) needs an even frame size, got {} x {}", s.width,
                               s.height));
  if (!(s.fps > 0.0) || !(s.fps <= 1000.0)) bad("--fps", fmt::format("expected 0 < fps <= 1000, got {}", s.fps));
  if (!render::parse_camera(s.camera))
    bad("--camera", fmt::format("unknown camera '{}'; the cameras are {}", s.camera,
                                fmt::join(render::camera_names(), ", ")));
  if (s.antialias < 1 || s.antialias > 4)
    bad("--antialias", fmt::format("expected 1 .. 4, got {}", s.antialias));
  if (!std::isfinite(s.orbit_deg_per_s) || std::abs(s.orbit_deg_per_s) > 360.0)
    bad("--orbit-speed",
        fmt::format("expected a turn rate of -360 .. 360 deg/s, got {}", s.orbit_deg_per_s));
  if (s.framing != "balloon" && s.framing != "system")
    bad("--framing", fmt::format("expected balloon or system, got '{}'", s.framing));
  // The supersampled frame is width x height x antialias^2 pixels of 4 bytes.
  if (static_cast<double>(s.width) * s.height * s.antialias * s.antialias > 64.0 * 1024 * 1024)
    bad("--antialias",
        fmt::format("{} x {} px with antialias {} is {:.0f} M supersampled pixels, more than "
                    "64 M: lower --antialias or the frame size",
                    s.width, s.height, s.antialias,
                    static_cast<double>(s.width) * s.height * s.antialias * s.antialias / 1048576));
}

namespace {

// Where the close-up's wind arrow lies: in a strip added below the box of the balloon's
// motion (arrow_room), at its downwind end, where it is clear of the hull, the fins (which
// fill the box's lower downwind corner on a large or tightly framed balloon), the bridle and
// the tether, which leave the balloon below its nose and run upwind; the heads-up display
// covers the top of the image. None in the front view, where it would point at the camera,
// nor in plan, where every part of the box is under the balloon at some time: there the
// heads-up line says where the wind comes from.
struct ArrowPlace {
  Vector3d at;         // the point passed to add_wind_arrow (its c.m. argument)
  double clearance_m;  // tip this far upwind of `at`
  double length_m;
};
constexpr double kCloseArrowLength = 3.0;  // m: about 40 % of the LRC hull's length
constexpr double kCloseArrowInset = 0.4;   // m from the box's downwind face to the tip

// The height of the strip below the balloon's box that holds the close-up's arrow, m: an
// eighth of the box's height, at least 0.8 m (twice the arrow head's radius and room).
double arrow_room(const render::Bounds& b) { return std::max(0.125 * b.size().z(), 0.8); }

bool has_close_up_arrow(render::CameraKind camera) {
  return camera != render::CameraKind::front && camera != render::CameraKind::plan;
}

std::optional<ArrowPlace> close_up_arrow(render::CameraKind camera, const render::Bounds& b) {
  if (!has_close_up_arrow(camera)) return std::nullopt;
  const double length = std::min(kCloseArrowLength, 0.4 * b.size().x());
  const Vector3d tip(b.hi.x() - kCloseArrowInset, b.centre().y(), b.hi.z() + 0.5 * arrow_room(b));
  return ArrowPlace{tip, 0.0, length};
}

// The pixel size (m) at the distance of p from the camera's eye, for a frame `height` px high.
double pixel_size(const render::Camera& c, const Vector3d& p, int height) {
  const double d = (p - c.eye.cast<double>()).norm();
  return 2.0 * std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0) * d / height;
}

constexpr double kTetherPixels = 2.5;  // least drawn tether width, px: a line that reads
constexpr double kHudRoom = 0.12;      // share of the close-up's box height added above it

}  // namespace

MovieScene::MovieScene(const models::BalloonParameters& p, const Motion& solid_motion,
                       const Motion* ghost_motion, const MovieSettings& s)
    : solid(solid_motion), ghost(ghost_motion), settings(s) {
  validate(s);
  if (solid.frames.empty()) throw std::invalid_argument("write_movie: no frames");
  if (ghost && ghost->frames.size() != solid.frames.size())
    throw std::invalid_argument("write_movie: the ghost has another number of frames");
  camera = *render::parse_camera(s.camera);
  close_up = s.framing == "balloon";
  geometry = solid.drawing ? render::BalloonGeometry::from(p, *solid.drawing)
                           : render::BalloonGeometry::from(p);
  tether_diameter = p.CDIAM;
  // The ghost 2 % larger about the c.m. and drawn with a depth bias toward the camera
  // (render::Mesh::depth_bias), so that where it coincides with the balloon it shows as a
  // thin shell over it instead of interleaving with the surface in the depth test.
  ghost_geometry = geometry;
  for (render::Mesh* m : {&ghost_geometry.hull, &ghost_geometry.fins, &ghost_geometry.load_band}) {
    for (auto& v : m->positions) v *= 1.02f;
    m->depth_bias = 2.0f;
  }
  for (auto& l : ghost_geometry.bridle)
    for (auto& v : l.points) v *= 1.02f;

  for (const PoseFrame& f : solid.frames)
    render::extend_by_balloon(balloon_bounds, geometry, f.cm_E, f.attitude);
  if (ghost)
    for (const PoseFrame& f : ghost->frames)
      render::extend_by_balloon(balloon_bounds, geometry, f.cm_E, f.attitude);
  system_bounds = balloon_bounds;
  for (const PoseFrame& f : solid.frames) system_bounds.extend(f.tether);
  if (ghost)
    for (const PoseFrame& f : ghost->frames) system_bounds.extend(f.tether);
  system_bounds.extend(Vector3d::Zero());  // the winch
  // The chase camera always follows the balloon close up.
  framed = close_up || camera == render::CameraKind::chase ? balloon_bounds : system_bounds;
  // The strip below the balloon's box that holds the close-up's wind arrow.
  if (close_up && has_close_up_arrow(camera)) framed.hi.z() += arrow_room(balloon_bounds);
  // Room for the heads-up display, whose lines cover the top 12-15 % of the frame: the
  // close-up's box grown upward on the image by kHudRoom of its height, so that the balloon
  // sits below the text (the chase camera keeps the c.m. on the image centre instead).
  if (close_up && camera != render::CameraKind::chase) {
    if (camera == render::CameraKind::plan) framed.hi.y() += kHudRoom * framed.size().y();
    else framed.lo.z() -= kHudRoom * framed.size().z();
  }
  if (close_up && s.inset) {
    inset = render::inset_viewport(s.width, s.height);
    inset_label = fmt::format("whole system, {} view",
                              render::camera_name(render::inset_camera_kind(camera)));
  }
}

render::Frame3d MovieScene::frame(std::size_t k) const {
  const PoseFrame& f = solid.frames.at(k);
  render::Frame3d out;
  out.camera =
      render::frame_camera(camera, framed, settings.width, settings.height, f.t,
                           settings.orbit_deg_per_s, f.cm_E);
  render::add_ground_grid(out, system_bounds);
  render::add_winch(out);
  render::add_tether(out, f.tether, tether_diameter,
                     kTetherPixels * pixel_size(out.camera, f.cm_E, settings.height));
  render::add_balloon(out, geometry, f.cm_E, f.attitude);
  if (ghost) {
    const PoseFrame& g = ghost->frames[k];
    render::add_balloon(out, ghost_geometry, g.cm_E, g.attitude, 0.35f,
                        render::Rgb{0.2f, 0.45f, 0.95f});
  }
  if (close_up) {
    if (const auto arrow = close_up_arrow(camera, balloon_bounds))
      render::add_wind_arrow(out, arrow->at, arrow->length_m, arrow->clearance_m);
  } else if (camera != render::CameraKind::front) {
    // The arrow's tip at least 2 m ahead of the nose (the default 6 m clears the LRC
    // drawing's nose, 3.6 m ahead of the c.m.; a larger hull reaches further).
    render::add_wind_arrow(out, f.cm_E, 5.0, std::max(6.0, geometry.nose_B.x() + 2.0));
  }
  if (settings.axes) render::add_body_axes(out, f.cm_E, f.attitude);
  if (settings.trace) {
    std::vector<Vector3d> track;
    for (std::size_t i = 0; i <= k; ++i) track.push_back(solid.frames[i].cm_E);
    render::add_trace(out, track);
  }
  if (inset) {
    // The whole system small: ground, winch, the tether as a line, the balloon (and ghost).
    render::Inset view;
    view.viewport = *inset;
    render::Frame3d& in = view.frame;
    in.background = out.background;
    in.light = out.light;
    in.camera = render::frame_camera(render::inset_camera_kind(camera), system_bounds,
                                     inset->width, inset->height, f.t, settings.orbit_deg_per_s,
                                     f.cm_E);
    render::add_ground_grid(in, system_bounds);
    render::add_winch(in);
    render::Polyline tether;
    for (const Vector3d& n : f.tether) tether.points.push_back(n.cast<float>());
    tether.colour = {0.25f, 0.22f, 0.20f};
    tether.width_px = 1.5f;
    in.lines.push_back(std::move(tether));
    render::add_balloon(in, geometry, f.cm_E, f.attitude);
    if (ghost) {
      const PoseFrame& g = ghost->frames[k];
      render::add_balloon(in, ghost_geometry, g.cm_E, g.attitude, 0.35f,
                          render::Rgb{0.2f, 0.45f, 0.95f});
    }
    out.insets.push_back(std::move(view));
  }
  return out;
}

std::string MovieScene::view_line() const {
  std::string view;
  switch (camera) {
    case render::CameraKind::side: view = "side view from starboard: nose right, wind from the right"; break;
    case render::CameraKind::front: view = "front view from upwind: starboard on the left"; break;
    case render::CameraKind::plan: view = "plan from above: nose right, starboard down, wind from the right"; break;
    case render::CameraKind::chase: view = "chase from behind, above and starboard"; break;
    case render::CameraKind::orbit:
      view = fmt::format("orbit at {:g} deg/s from starboard", settings.orbit_deg_per_s);
      break;
  }
  const bool chase = camera == render::CameraKind::chase;
  return view + (close_up || chase ? inset ? "; close-up, inset: whole system" : "; close-up"
                                   : "; whole system");
}

std::string write_movie(const fs::path& dir, const models::BalloonParameters& p,
                        const Motion& solid, const Motion* ghost, const MovieSettings& s,
                        const std::vector<std::string>& hud_extra, bool show_progress) {
  const MovieScene scene(p, solid, ghost, s);
  const std::size_t n = solid.frames.size();

  render::OffscreenRenderer renderer(s.width, s.height, s.antialias);
  render::FrameWriter writer;
  nlohmann::json frames = nlohmann::json::array();
  std::vector<std::string> reading;  // the heads-up lines after the time, as on frame 0
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < n; ++k) {
    const PoseFrame& f = solid.frames[k];
    const render::Frame3d frame = scene.frame(k);
    std::vector<std::string> hud = {
        fmt::format("t = {:7.3f} s    V = {:g} m/s    {} camera", f.t, solid.V, s.camera)};
    const auto describe = [](const Motion& m) {
      return fmt::format("{}{}{}", m.source, m.mode.empty() ? "" : " " + m.mode,
                         m.lambda ? fmt::format("    {} = {} 1/s", m.lambda_label, complex_text(*m.lambda))
                                  : std::string());
    };
    hud.push_back(describe(solid));
    if (ghost) hud.push_back("ghost: " + describe(*ghost));
    hud.insert(hud.end(), hud_extra.begin(), hud_extra.end());
    hud.push_back(scene.view_line());
    if (k == 0) reading.assign(hud.begin() + 1, hud.end());
    render::Image image = renderer.render(frame);
    render::draw_hud(image, hud);
    if (scene.inset) render::draw_inset_frame(image, *scene.inset, scene.inset_label);
    const std::string file = fmt::format("frame_{:05d}.png", k);
    writer.submit(dir / file, std::move(image));
    nlohmann::json row = {{"frame", k}, {"file", file}, {"t", f.t}, {"camera", s.camera},
                          {"source", solid.source}};
    if (solid.lambda) row["lambda"] = complex_json(*solid.lambda);
    if (ghost) row["ghost"] = ghost->source;
    frames.push_back(row);
    if (show_progress && (k % 10 == 0 || k + 1 == n))
      std::cerr << fmt::format("\r  rendered {} / {} frames", k + 1, n) << std::flush;
  }
  writer.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (show_progress) std::cerr << "\n";

  std::string mp4 = "not asked (--mp4)";
  if (s.mp4) {
    if (!ffmpeg_available()) {
      mp4 = "ffmpeg was not found on PATH: no movie.mp4 (the PNG frames are written; install "
            "ffmpeg, or encode them with any tool)";
    } else {
      const std::string cmd = fmt::format(
          "ffmpeg -y -loglevel error -framerate {} -i '{}' -c:v libx264 -pix_fmt yuv420p '{}'",
          s.fps, (dir / "frame_%05d.png").string(), (dir / "movie.mp4").string());
      if (std::system(cmd.c_str()) != 0)
        throw NumericalError(fmt::format("ffmpeg failed to encode the frames: {}", cmd));
      mp4 = "movie.mp4 (libx264, yuv420p)";
    }
  }
  std::vector<std::string> notes = solid.notes;
  if (ghost) notes.insert(notes.end(), ghost->notes.begin(), ghost->notes.end());
  notes.insert(notes.end(), scene.geometry.notes.begin(), scene.geometry.notes.end());
  const nlohmann::json manifest = {{"width", s.width},
                                   {"height", s.height},
                                   {"fps", s.fps},
                                   {"camera", s.camera},
                                   {"framing", s.framing},
                                   {"orbit_deg_per_s", s.orbit_deg_per_s},
                                   {"inset", scene.inset ? nlohmann::json{{"x", scene.inset->x},
                                                                          {"y", scene.inset->y},
                                                                          {"width", scene.inset->width},
                                                                          {"height", scene.inset->height},
                                                                          {"label", scene.inset_label}}
                                                         : nlohmann::json(nullptr)},
                                   {"antialias", s.antialias},
                                   {"renderer", renderer.renderer_info()},
                                   {"source", solid.source},
                                   {"mode", solid.mode},
                                   {"V", solid.V},
                                   {"mp4", mp4},
                                   {"hud", reading},
                                   {"notes", notes},
                                   {"frames", frames}};
  write_text_file(dir / "manifest.json", manifest.dump(2) + "\n");
  return fmt::format("{} frames of {} x {} ({:.1f} frames/s rendered and encoded); MP4: {}", n,
                     s.width, s.height, static_cast<double>(n) / std::max(seconds, 1e-9), mp4);
}

namespace {

// One movie to write: the case it shows, the balloon and the motion.
struct RenderJob {
  std::size_t number = 1;  // of the case in its result
  CaseLabel label;
  models::BalloonParameters p;
  Motion motion;
  std::string stem;  // of the default result folder
  std::vector<std::string> hud;  // lines of the heads-up display a user needs to read the movie
};

// A linear mode of the case folder `case_dir` of a sweep result.
RenderJob linear_job(const RenderRequest& r, const fs::path& case_dir) {
  RenderJob job;
  const std::string name = *r.mode == "least-stable" ? least_stable_mode(case_dir, *r.speed) : *r.mode;
  const LinearModeInput m = read_case_mode(case_dir, name, *r.speed, job.p);
  const double w = std::abs(m.root.imag()), sigma = m.root.real();
  if (r.periods && !(*r.periods > 0.0))
    throw InputError("command line", 0, "--periods", fmt::format("must be positive, got {}", *r.periods));
  double natural = 10.0;  // s, for a real root: up to 3 time constants, at most 20 s
  if (w > 1e-9) natural = (r.periods ? *r.periods : 2.0) * 2.0 * std::numbers::pi / w;
  else if (sigma != 0.0) natural = std::min(20.0, 3.0 / std::abs(sigma));
  if (r.periods && w <= 1e-9)
    throw InputError("command line", 0, "--periods",
                     fmt::format("mode {} at {} m/s is not oscillatory (lambda = {}): give "
                                 "--duration or --frames", name, *r.speed, complex_text(m.root)));
  const auto times = frame_times(frames_for(r, natural), r.movie.fps);  // natural has --periods
  // Amplitude: 5 deg by default, reduced so that a growing mode stays under 20 deg.
  double amplitude = r.amplitude_deg.value_or(5.0);
  if (!(amplitude > 0.0) || !(amplitude <= 45.0))
    throw InputError("command line", 0, "--amplitude",
                     fmt::format("expected 0 < amplitude <= 45 deg, got {}", amplitude));
  const double growth = r.steady ? 1.0 : std::exp(std::max(0.0, sigma) * times.back());
  std::vector<std::string> extra;
  if (!r.amplitude_deg && amplitude * growth > 20.0) {
    amplitude = 20.0 / growth;
    extra.push_back(fmt::format("amplitude reduced to {:.3g} deg so that the growing mode stays "
                                "under 20 deg", amplitude));
  }
  // The size is a choice: a linear mode has none of its own.
  job.hud.push_back(fmt::format(
      "amplitude {} = {:.3g} deg at t = 0 (--amplitude; a linear mode has no size of its own){}",
      m.longitudinal ? "theta" : "psi", amplitude,
      r.steady ? "; growth removed (--steady)" : ""));
  job.motion = linear_mode_motion(job.p, m, name, amplitude, r.steady, times);
  job.motion.notes.insert(job.motion.notes.end(), extra.begin(), extra.end());
  job.stem = fmt::format("render-{}-V{}", name, m.V);
  return job;
}

// The trajectory of the `kytoon simulate` result (or case folder of one) `dir`; `shown` names
// the result in the default folder's name.
RenderJob trajectory_job(const RenderRequest& r, const fs::path& dir, const fs::path& shown) {
  RenderJob job;
  const double T = trajectory_duration(dir);
  if (r.periods)
    throw InputError("command line", 0, "--periods",
                     "a trajectory has no period: give --duration or --frames");
  job.motion = trajectory_motion(dir, frame_times(frames_for(r, T), r.movie.fps), job.p);
  job.hud.push_back("motion at true scale (nonlinear simulation)");
  job.stem = "render-" + shown.lexically_normal().filename().string();
  if (job.stem == "render-") job.stem += shown.lexically_normal().parent_path().filename().string();
  return job;
}

}  // namespace

void run_render_command(const RenderRequest& r, std::ostream& out, bool show_progress) {
  validate(r.movie);
  const int sources = (r.case_dir ? 1 : 0) + (r.sweep_dir ? 1 : 0) + (r.trajectory ? 1 : 0);
  if (sources != 1)
    throw InputError("command line", 0, "render",
                     "give one of --sweep DIR [--case N|TITLE|all] --mode NAME --speed V (a linear "
                     "mode of a `kytoon sweep` result), --case DIR --mode NAME --speed V (one "
                     "case folder of it) or --trajectory DIR [--case N|TITLE|all] (a `kytoon "
                     "simulate` result)");
  const bool linear = !r.trajectory;
  if (linear) {
    if (!r.mode || !r.speed)
      throw InputError("command line", 0, r.sweep_dir ? "--sweep" : "--case",
                       "needs --mode NAME and --speed V as well");
    if (!std::isfinite(*r.speed) || !(*r.speed > 0.0))
      throw InputError("command line", 0, "--speed",
                       fmt::format("expected a finite wind speed > 0 m/s, got {}", *r.speed));
  }
  // The result and its cases: one, or several in case folders listed by its summary.json.
  const fs::path root(r.trajectory ? *r.trajectory : r.sweep_dir ? *r.sweep_dir : *r.case_dir);
  const std::vector<CaseLabel> labels = result_cases(root);
  if (r.case_dir && labels.size() > 1)
    throw InputError(root.string(), 0, "--case",
                     fmt::format("holds {} cases, each in its own folder: choose one with "
                                 "--sweep {} --case N|TITLE|all (the cases, number, slug and "
                                 "title:{})",
                                 labels.size(), root.string(), case_listing(labels)));
  const CaseChoice choice = choose_cases(labels, r.case_choice, root.string());
  if (!choice.note.empty()) out << choice.note << "\n";
  std::vector<RenderJob> jobs;
  for (const std::size_t i : choice.indices) {
    const fs::path folder = root / labels[i].folder;
    RenderJob job = linear ? linear_job(r, folder) : trajectory_job(r, folder, root);
    job.number = i + 1;
    job.label = labels[i];
    jobs.push_back(std::move(job));
  }
  const fs::path dir = r.out ? fs::path(*r.out) : fs::path("kytoon-results") / jobs.front().stem;
  StagedDirectory staged(dir, ResultKind::render, r.force);
  std::string printed;
  nlohmann::json index = nlohmann::json::array();
  for (const RenderJob& job : jobs) {
    const std::string rel =
        !choice.all ? std::string()
        : job.label.folder.empty() ? case_folder_name(job.number, job.label.title)
                                   : job.label.folder;
    fs::create_directories(staged.path() / rel);
    const std::string what =
        write_movie(staged.path() / rel, job.p, job.motion, nullptr, r.movie, job.hud,
                    show_progress);
    const Motion& motion = job.motion;
    if (labels.size() > 1)
      printed += fmt::format("case {} '{}' of {}\n", job.number, job.label.title, root.string());
    printed += fmt::format("{}{}{}\n  {}; results in {}/\n", motion.source,
                           motion.mode.empty() ? "" : " " + motion.mode,
                           motion.lambda ? fmt::format(" at V = {:g} m/s, lambda = {} 1/s", motion.V,
                                                       complex_text(*motion.lambda))
                                         : std::string(),
                           what, (rel.empty() ? dir : dir / rel).string());
    for (const auto& n : motion.notes) printed += "  " + n + "\n";
    index.push_back(case_index_entry(rel, job.label));
  }
  if (choice.all) write_case_index(staged.path(), index);
  staged.commit();
  out << printed;
}

}  // namespace kytoon::app
