// Mode-shape plots as the report's programs CALBALM (longitudinal) and CALBLM2 (lateral)
// draw them: the outline of the tethered balloon and its centre of mass, displaced by one
// mode of the linear model at a sequence of time samples.
//
// The motion of the perturbation coordinates at time t is (the report's q_i = q̄_i e^{λt})
//     q(t) = Re( A q̄ e^{λ t} ),   t = n dt, n = 0 .. frames-1,  dt = 0.0625 TIME,
// with q̄ the modal ratios normalised by the angle in degrees (card 2, tape 8) and A the
// amplitude of that angle at t = 0 in degrees (card 3, AMPL). "This is not a transient
// response problem in the usual sense": it shows the character of a single mode.
//
// Views (plot coordinates in metres, origin at the equilibrium c.m., x to the right):
//  - longitudinal (CALBALM): side view from starboard, nose right (into the wind, which
//    comes from the right), plot x = stability x (forward), plot y = -z (up). The outline
//    pitches about the c.m. by trim + theta(t) and translates by (x, -z).
//  - lateral (CALBLM2): view from below (z toward the reader), nose right, plot y = +y
//    (starboard up). The outline is pitched by the trim angle about the c.m. and projected
//    on the stability x-y plane, rolled by phi(t) as a linearized displacement
//    (y -> y - z phi, which keeps the width of the hull's silhouette), yawed by psi(t)
//    about the c.m. and translated by y(t). The part of the upper fin hidden behind the
//    hull is left out as the listing does (render/balloon_outline.h, kHullTail).
// Where the listings differ from this (read from the printed text, which has OCR damage):
// CALBALM's printed rotation has the sign of its cross term reversed (not a rotation) and
// translates the outline by -x while it plots the c.m. at +x; here both use a proper
// rotation and +x (forward, to the right), consistent with the c.m. points.
//
// Frames are either superposed (ISHIFT != 0: outline drawn at frames n >= INIMOD with
// (n - INIMOD) divisible by MODBAL, c.m. at every frame) or shifted (ISHIFT = 0: frame n
// drawn with its origin shifted n * XSHIFT to the right, every outline drawn). The listings
// draw the axes of the equilibrium position, +-10 ft through the equilibrium c.m., with each
// outline.
#pragma once

#include <array>
#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/balloon_outline.h"

namespace kytoon::render {

enum class ModeAxis { longitudinal, lateral };

// Length on the report's plot: (XMAX - XMIN)/AXESL = 110 ft / 10 in, m per inch. XSHIFT
// (card 3) is given in inches of that plot.
inline constexpr double kReportPlotMetresPerInch = 11.0 * 0.3048;
// Half length of the equilibrium axes the listings draw (XAXE, YAXE: +-10 ft), m.
inline constexpr double kEquilibriumAxesHalfLength = 10.0 * 0.3048;
// DT = 0.0625 * TIME (card 3): seconds between frames per unit of the time scale factor.
inline constexpr double kSecondsPerTimeScale = 0.0625;

// One mode of the report's linear model, as card 2 of CALBALM / CALBLM2 gives it.
struct ModeVector {
  ModeAxis axis = ModeAxis::longitudinal;
  std::complex<double> root;  // lambda, 1/s (the root with Im >= 0 of a complex pair)
  // Modal ratios in the order of the report's coordinates, normalised by the angle in deg:
  //   longitudinal: x/theta m/deg, z/theta m/deg, theta/theta (normally 1)
  //   lateral:      y/psi m/deg, phi/psi deg/deg (= rad/rad), psi/psi (normally 1)
  std::array<std::complex<double>, 3> ratios{std::complex<double>{},
                                             std::complex<double>{},
                                             std::complex<double>{1.0, 0.0}};
};

// What to draw: cards 3 and 4 of CALBALM / CALBLM2 (XSHIFT converted to metres).
struct ModeFrameOptions {
  double amplitude_deg = 1.0;  // AMPL: theta (longitudinal) or psi (lateral) at t = 0, deg
  double trim_deg = 0.0;       // TRIMA: trim angle of attack, deg (|trim| < 90)
  double time_scale = 16.0;    // TIME: frames are dt = 0.0625 TIME s apart (> 0)
  int frames = 10;             // NFRM: number of time samples (>= 1)
  bool shift = false;          // ISHIFT = 0: shift each frame's origin, draw every outline
  double shift_m = 0.0;        // XSHIFT: distance between frame origins, m (full scale)
  int outline_every = 1;       // MODBAL: outline at every MODBAL-th frame (>= 1), unshifted
  int first_outline = 0;       // INIMOD: first frame with an outline (0 = the first frame)
};

// dt = 0.0625 TIME, s.
inline double frame_interval(const ModeFrameOptions& o) { return kSecondsPerTimeScale * o.time_scale; }

// Whether frame n (0-based) shows the outline.
bool outline_drawn(const ModeFrameOptions& o, int n);

// The perturbation coordinates Re(A q̄ e^{λt}) at time t: longitudinal (x m, z m, theta
// rad), lateral (y m, phi rad, psi rad).
std::array<double, 3> mode_coordinates(const ModeVector& mode, double amplitude_deg, double t);

// A point of the plot, m: x to the right (forward), y up (-z in the side view, +y in the
// view from below).
struct PlotPoint {
  double x = 0.0;
  double y = 0.0;
};

enum class OutlinePart { hull, fin, load_band, bridle };

struct OutlinePolyline {
  OutlinePart part = OutlinePart::hull;
  bool closed = false;             // last point joins the first
  std::vector<PlotPoint> points;   // m
};

// The outline of `drawing` (render/balloon_outline.h: the listings' LRC balloon by default,
// or a scaled one or the user's hull) in the axis's view at trim angle `trim_rad`, displaced
// by the perturbation `coordinates` (as mode_coordinates returns them), with the
// equilibrium c.m. at the plot origin. The displaced c.m. is at (x, -z) (longitudinal) or
// (0, y) (lateral).
std::vector<OutlinePolyline> balloon_outline_at(ModeAxis axis, double trim_rad,
                                                const std::array<double, 3>& coordinates,
                                                const BalloonDrawing& drawing = reference_drawing());

struct ModeFrame {
  int index = 0;                     // n, 0-based
  double t = 0.0;                    // n dt, s
  std::array<double, 3> coordinates{};  // as mode_coordinates
  PlotPoint origin;                  // equilibrium c.m. of this frame on the plot, m
  PlotPoint cm;                      // displaced c.m. on the plot, m
  bool outline_drawn = false;
  std::vector<OutlinePolyline> outline;  // on the plot (origin added); empty if not drawn
};

// Everything one mode plot shows, in metres; no drawing.
struct ModeScene {
  ModeVector mode;
  ModeFrameOptions options;
  double dt = 0.0;                   // s between frames
  std::vector<ModeFrame> frames;
  PlotPoint min, max;                // bounding box of outlines, c.m. points and axes, m
};

// Builds the scene. Throws std::invalid_argument if the options break their stated ranges
// (the card readers check them first and name the card).
ModeScene build_mode_scene(const ModeVector& mode, const ModeFrameOptions& options,
                           const BalloonDrawing& drawing = reference_drawing());

// Text around the plot.
struct ModePlotText {
  std::string title;               // identification card
  std::vector<std::string> notes;  // extra lines under the description (source, remarks)
};

// Draws the scene with cairo to `file`: PNG if its extension is .png, SVG if .svg (written
// to a temporary name and renamed when complete). Throws std::runtime_error naming the cairo
// function that failed, std::invalid_argument for another extension.
void write_mode_plot(const ModeScene& scene, const ModePlotText& text,
                     const std::filesystem::path& file);

// Size of a PNG file as cairo decodes it; nullopt if cairo cannot read it.
struct ImageSize {
  int width = 0;
  int height = 0;
};
std::optional<ImageSize> decode_png_size(const std::filesystem::path& file);

}  // namespace kytoon::render
