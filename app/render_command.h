// `kytoon render`: movies of the motion, off screen (OSMesa): a linear mode of a sweep result
// (--sweep DIR [--case N|TITLE|all] --mode NAME --speed V, or --case DIR of one case folder),
// a nonlinear trajectory of `kytoon simulate` (--trajectory DIR [--case N|TITLE|all]), or,
// through `kytoon crosscheck --render`, the nonlinear response with
// the linear prediction as a translucent ghost. Composition only: render/balloon_scene.h
// builds the scene, render/gl_renderer.h draws it, render/png_writer.h writes the frames on
// worker threads, ffmpeg (when present) encodes the MP4.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/render_motion.h"
#include "render/balloon_scene.h"

namespace kytoon::app {

struct MovieSettings {
  int width = 1280, height = 720;  // px (> 0; even with --mp4)
  double fps = 30.0;               // frames per second of the movie
  std::string camera = "side";     // side, front, plan, chase, orbit
  int antialias = 2;               // supersampling factor 1..4
  bool axes = false;               // body axes at the c.m.
  bool trace = true;               // the c.m.'s track so far
  bool mp4 = false;                // also movie.mp4 (ffmpeg, libx264, yuv420p)
  double orbit_deg_per_s = render::kDefaultOrbitDegPerS;  // orbit camera's turn rate, |.| <= 360
  // balloon: the camera frames the balloon's own motion (a close-up) and an inset shows the
  // whole system; system: the camera frames everything that moves and the winch, no inset.
  std::string framing = "balloon";
  bool inset = true;               // with framing balloon: the inset of the whole system
};

struct RenderRequest {
  std::optional<std::string> sweep_dir;   // a `kytoon sweep` result (one case or several) ...
  std::optional<std::string> case_dir;    // or one case folder of it ...
  std::optional<std::string> mode;        // ... its mode name (or least-stable) ...
  std::optional<double> speed;            // ... at this speed, m/s
  std::optional<std::string> trajectory;  // or a `kytoon simulate` result folder
  std::optional<int> frames;              // number of frames, or
  std::optional<double> duration;         // seconds of motion, or
  std::optional<double> periods;          // periods of the mode (linear; default 2)
  std::optional<double> amplitude_deg;    // of theta or psi at t = 0 (linear; default 5)
  bool steady = false;                    // remove the mode's growth or decay
  std::optional<std::string> out;         // default kytoon-results/render-<mode or trajectory>
  MovieSettings movie;
  bool force = false;                     // may replace a kytoon result of another kind in `out`
  // With sweep_dir or trajectory: the case of a result with several (case-N-<slug>/
  // folders), N|TITLE|all (app/case_selection.h); default case 1, with a note. `all`: a
  // movie per case, each in its case folder under `out`, and an index summary.json.
  std::optional<std::string> case_choice;
};

// Bounds of a movie: frames, periods.
inline constexpr int kMaxMovieFrames = 100000;
inline constexpr double kMaxMoviePeriods = 1000.0;

// Writes frame_00000.png ... and manifest.json (frame -> time, camera, source, lambda), and
// movie.mp4 with `mp4` when ffmpeg is found (else it says so on `out` and writes the frames).
// Throws InputError (exit 2) for bad options, NumericalError or std::runtime_error (exit 1).
void run_render_command(const RenderRequest& request, std::ostream& out, bool show_progress);

// The movie of `solid` (and `ghost`, drawn translucent, when given: same frame times) into
// the folder `dir` (existing, normally a StagedDirectory's path). `hud_extra` adds lines to
// each frame's heads-up display. Returns a line for the terminal saying what was written.
std::string write_movie(const std::filesystem::path& dir, const models::BalloonParameters& p,
                        const Motion& solid, const Motion* ghost, const MovieSettings& settings,
                        const std::vector<std::string>& hud_extra, bool show_progress);

// The scene of each frame of a movie, set up once for the whole movie: what the camera
// frames (the balloon's own motion or the whole system), the inset, the ghost's geometry.
struct MovieScene {
  MovieScene(const models::BalloonParameters& p, const Motion& solid, const Motion* ghost,
             const MovieSettings& settings);
  // Frame k of the movie (k < solid.frames.size()): the 3-D scene, its camera and inset;
  // the heads-up text is the caller's.
  render::Frame3d frame(std::size_t k) const;
  // A line for the heads-up display saying how the picture looks ("side view from
  // starboard: nose right, wind from the right; close-up, inset: whole system").
  std::string view_line() const;

  const Motion& solid;
  const Motion* ghost;
  MovieSettings settings;
  render::CameraKind camera = render::CameraKind::side;
  bool close_up = true;  // framing balloon
  render::BalloonGeometry geometry, ghost_geometry;
  double tether_diameter = 0.0;   // m, the parameters' CDIAM
  render::Bounds balloon_bounds;  // every pose of the balloon (and the ghost's), m
  render::Bounds system_bounds;   // and the tethers and the winch, m
  render::Bounds framed;          // what the camera frames
  std::optional<render::Viewport> inset;  // the whole system's view, when drawn
  std::string inset_label;
};

// InputError (exit 2) for sizes, fps, camera or antialiasing out of range.
void validate(const MovieSettings& s);

}  // namespace kytoon::app
