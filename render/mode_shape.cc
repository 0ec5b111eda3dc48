#include "render/mode_shape.h"
#include "render/drawing_error.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <system_error>

#include "render/balloon_outline.h"

namespace kytoon::render {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------
// Scene building.

void check_options(const ModeFrameOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("mode plot: " + what); };
  if (!std::isfinite(o.amplitude_deg)) bad("the amplitude must be finite");
  if (!(std::abs(o.trim_deg) < 90.0)) bad(fmt::format("trim {} deg is not in (-90, 90)", o.trim_deg));
  if (!(o.time_scale > 0.0) || !std::isfinite(o.time_scale))
    bad(fmt::format("time scale {} must be positive", o.time_scale));
  if (o.frames < 1) bad(fmt::format("{} frames: at least 1 is needed", o.frames));
  if (!std::isfinite(o.shift_m)) bad("the frame shift must be finite");
  if (!o.shift && o.outline_every < 1)
    bad(fmt::format("outline every {} frames: must be at least 1", o.outline_every));
  if (o.first_outline < 0) bad(fmt::format("first outline frame {} is negative", o.first_outline));
}

// Side view (CALBALM): pitch by `pitch` (nose up) about the c.m., then translate.
PlotPoint side_point(const SidePoint& p, const SidePoint& cg, double pitch, PlotPoint shift) {
  const double a = -(p.s - cg.s);  // forward of the c.m.
  const double b = p.h - cg.h;     // above the c.m.
  const double c = std::cos(pitch), s = std::sin(pitch);
  return {a * c - b * s + shift.x, a * s + b * c + shift.y};
}

// Stability-axis coordinates of a CALBLM2 point after the trim pitch: forward, lateral, down.
struct Trimmed {
  double x = 0.0, y = 0.0, z = 0.0;
};

Trimmed trimmed(const BodyPoint& p, const BodyPoint& cg, double trim) {
  const double a = -(p.s - cg.s), c = p.z - cg.z;
  const double ct = std::cos(trim), st = std::sin(trim);
  return {a * ct + c * st, p.y - cg.y, -a * st + c * ct};
}

// View from below: linearized roll, yaw about the c.m., lateral translation.
PlotPoint plan_point(const Trimmed& p, double phi, double psi, double y_shift) {
  const double y = p.y - p.z * phi;
  const double c = std::cos(psi), s = std::sin(psi);
  return {p.x * c - y * s, p.x * s + y * c + y_shift};
}

std::vector<OutlinePolyline> side_outline(const BalloonDrawing& d, double trim,
                                          const std::array<double, 3>& q) {
  const SideOutline& o = d.side;
  const double pitch = trim + q[2];
  const PlotPoint shift{q[0], -q[1]};
  auto line = [&](OutlinePart part, bool closed, const std::vector<SidePoint>& pts) {
    OutlinePolyline l{part, closed, {}};
    for (const auto& p : pts) l.points.push_back(side_point(p, o.centre_of_mass, pitch, shift));
    return l;
  };
  return {line(OutlinePart::hull, true, o.hull), line(OutlinePart::fin, false, o.fins),
          line(OutlinePart::load_band, false, o.load_band),
          line(OutlinePart::bridle, false, o.bridle)};
}

std::vector<OutlinePolyline> plan_outline(const BalloonDrawing& d, double trim,
                                          const std::array<double, 3>& q) {
  const PlanOutline& o = d.plan;
  const BodyPoint& cg = o.centre_of_mass;
  auto trim_all = [&](const std::vector<BodyPoint>& pts) {
    std::vector<Trimmed> v;
    for (const auto& p : pts) v.push_back(trimmed(p, cg, trim));
    return v;
  };
  auto line = [&](OutlinePart part, bool closed, const std::vector<Trimmed>& pts) {
    OutlinePolyline l{part, closed, {}};
    for (const auto& p : pts) l.points.push_back(plan_point(p, q[1], q[2], q[0]));
    return l;
  };
  std::vector<OutlinePolyline> lines;
  lines.push_back(line(OutlinePart::hull, true, trim_all(o.hull)));
  for (std::size_t f = 0; f < o.fins.size(); ++f) {
    std::vector<Trimmed> fin = trim_all(o.fins[f]);
    if (f == 0) {
      // The upper fin shows only aft of the hull's tail: its root leading edge (first and
      // last point) moves along the leading edge to the tail's x, as CALBLM2 does.
      const double x_tail = trimmed(o.hull[d.tail], cg, trim).x;
      const Trimmed a = fin[0], b = fin[1];
      const double u = b.x == a.x ? 0.0 : std::clamp((x_tail - a.x) / (b.x - a.x), 0.0, 1.0);
      const Trimmed cut{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
      fin.front() = cut;
      fin.back() = cut;
    }
    lines.push_back(line(OutlinePart::fin, true, fin));
  }
  lines.push_back(line(OutlinePart::load_band, true, trim_all(o.load_band)));
  for (const auto& v : o.bridle) lines.push_back(line(OutlinePart::bridle, false, trim_all(v)));
  return lines;
}

void include(ModeScene& s, PlotPoint p) {
  s.min.x = std::min(s.min.x, p.x);
  s.min.y = std::min(s.min.y, p.y);
  s.max.x = std::max(s.max.x, p.x);
  s.max.y = std::max(s.max.y, p.y);
}

}  // namespace

bool outline_drawn(const ModeFrameOptions& o, int n) {
  if (o.shift) return true;
  if (o.outline_every < 1) return false;
  return n >= o.first_outline && (n - o.first_outline) % o.outline_every == 0;
}

std::array<double, 3> mode_coordinates(const ModeVector& mode, double amplitude_deg, double t) {
  const std::complex<double> e = amplitude_deg * std::exp(mode.root * t);
  std::array<double, 3> q{};
  for (std::size_t i = 0; i < 3; ++i) q[i] = std::real(mode.ratios[i] * e);
  // Translations are m/deg times deg; angles deg/deg times deg, here in radians.
  if (mode.axis == ModeAxis::longitudinal) {
    q[2] *= kDeg;
  } else {
    q[1] *= kDeg;
    q[2] *= kDeg;
  }
  return q;
}

std::vector<OutlinePolyline> balloon_outline_at(ModeAxis axis, double trim_rad,
                                                const std::array<double, 3>& coordinates,
                                                const BalloonDrawing& drawing) {
  return axis == ModeAxis::longitudinal ? side_outline(drawing, trim_rad, coordinates)
                                        : plan_outline(drawing, trim_rad, coordinates);
}

ModeScene build_mode_scene(const ModeVector& mode, const ModeFrameOptions& options,
                           const BalloonDrawing& drawing) {
  check_options(options);
  if (!std::isfinite(mode.root.real()) || !std::isfinite(mode.root.imag()))
    throw std::invalid_argument("mode plot: the root is not finite");
  ModeScene s;
  s.mode = mode;
  s.options = options;
  s.dt = frame_interval(options);
  const double inf = std::numeric_limits<double>::infinity();
  s.min = {inf, inf};
  s.max = {-inf, -inf};
  const double trim = options.trim_deg * kDeg;
  const bool longitudinal = mode.axis == ModeAxis::longitudinal;
  for (int n = 0; n < options.frames; ++n) {
    ModeFrame f;
    f.index = n;
    f.t = n * s.dt;
    f.coordinates = mode_coordinates(mode, options.amplitude_deg, f.t);
    for (double c : f.coordinates)
      if (!std::isfinite(c))
        throw std::invalid_argument(
            fmt::format("mode plot: the motion is not finite at t = {} s (frame {})", f.t, n));
    f.origin = {options.shift ? n * options.shift_m : 0.0, 0.0};
    f.cm = longitudinal ? PlotPoint{f.origin.x + f.coordinates[0], -f.coordinates[1]}
                        : PlotPoint{f.origin.x, f.coordinates[0]};
    f.outline_drawn = outline_drawn(options, n);
    if (f.outline_drawn) {
      f.outline = balloon_outline_at(mode.axis, trim, f.coordinates, drawing);
      for (auto& l : f.outline)
        for (auto& p : l.points) {
          p.x += f.origin.x;
          p.y += f.origin.y;
          include(s, p);
        }
    }
    include(s, f.cm);
    const double h = kEquilibriumAxesHalfLength;
    include(s, {f.origin.x - h, f.origin.y - h});
    include(s, {f.origin.x + h, f.origin.y + h});
    s.frames.push_back(std::move(f));
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// Drawing.

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check(cairo_status_t status, const char* /*function*/, const std::filesystem::path& file) {
  check_drawing(status, "the mode plot", file);
}

struct Rgb {
  double r, g, b;
};

// Colour of the time samples, dark violet (t = 0) through teal to amber (last frame).
Rgb time_colour(double u) {
  static constexpr std::array<Rgb, 5> stops = {Rgb{0.33, 0.05, 0.45}, Rgb{0.20, 0.30, 0.62},
                                               Rgb{0.05, 0.52, 0.55}, Rgb{0.30, 0.62, 0.20},
                                               Rgb{0.85, 0.50, 0.00}};
  u = std::clamp(u, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), stops.size() - 2);
  const double w = u - static_cast<double>(i);
  const Rgb a = stops[i], b = stops[i + 1];
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)};
}

// 1, 2 or 5 times a power of ten, so that `span` holds about `count` steps.
double nice_step(double span, double count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string number(double x, int digits = 4) {
  if (x == 0.0) return "0";
  return fmt::format("{:.{}g}", x, digits);
}

std::string complex_text(std::complex<double> z, int digits = 5) {
  if (z.imag() == 0.0) return number(z.real(), digits);
  return fmt::format("{} {} {}i", number(z.real(), digits), z.imag() < 0 ? "\u2212" : "+",
                     number(std::abs(z.imag()), digits));
}

std::string seconds(double t) { return fmt::format("{} s", number(t, 3)); }

class Painter {
 public:
  explicit Painter(cairo_t* cr) : cr_(cr) {}
  void font(double size, bool bold = false) {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
  }
  double width(const std::string& s) {
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  // Text with its left (align 0), centre (0.5) or right (1) end at x, baseline at y.
  void text(const std::string& s, double x, double y, double align = 0.0) {
    cairo_move_to(cr_, x - align * width(s), y);
    cairo_show_text(cr_, s.c_str());
  }
  void colour(Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  cairo_t* get() { return cr_; }

 private:
  cairo_t* cr_;
};

struct Layout {
  double width = 0, height = 0;         // canvas, px
  double left = 0, top = 0;             // plot area corner, px
  double plot_w = 0, plot_h = 0;        // plot area, px
  double scale = 1;                     // px per m
  PlotPoint lo, hi;                     // world rectangle shown, m
  std::vector<std::string> note_lines;  // the notes wrapped to the canvas width
  double px(double x) const { return left + (x - lo.x) * scale; }
  double py(double y) const { return top + (hi.y - y) * scale; }
};

constexpr double kMarginLeft = 70, kMarginRight = 28, kHeader = 96, kFooter = 104;
constexpr double kMaxPlotW = 1240, kMaxPlotH = 640, kMinCanvasW = 980;
// Room inside the plot area around the scene, px: the wind arrow and labels at the top,
// the time labels of shifted frames at the bottom.
constexpr double kInnerTop = 40, kInnerBottom = 30, kInnerSide = 24;

// Width of a character of the notes' 11.5 px DejaVu Sans, px: a little above the average
// of their text and numbers (about 6.1 px), so that a wrapped line stays inside the canvas.
constexpr double kNoteCharWidth = 6.4;

// The notes broken at spaces into lines of at most width_px (continuations indented).
std::vector<std::string> wrap_notes(const std::vector<std::string>& notes, double width_px) {
  const auto max_chars = static_cast<std::size_t>(std::max(20.0, width_px / kNoteCharWidth));
  std::vector<std::string> lines;
  for (const std::string& note : notes) {
    std::string rest = note;
    bool first = true;
    while (!rest.empty()) {
      const std::string indent = first ? "" : "    ";
      const std::size_t room = max_chars - indent.size();
      if (rest.size() <= room) {
        lines.push_back(indent + rest);
        break;
      }
      std::size_t cut = rest.rfind(' ', room);
      if (cut == std::string::npos || cut == 0) cut = room;
      lines.push_back(indent + rest.substr(0, cut));
      rest = rest.substr(cut);
      rest.erase(0, rest.find_first_not_of(' '));
      first = false;
    }
  }
  return lines;
}

Layout layout(const ModeScene& s, const std::vector<std::string>& notes) {
  Layout l;
  const double w = std::max(s.max.x - s.min.x, 1.0), h = std::max(s.max.y - s.min.y, 1.0);
  l.scale = std::min((kMaxPlotW - 2 * kInnerSide) / w, (kMaxPlotH - kInnerTop - kInnerBottom) / h);
  const double cx = 0.5 * (s.min.x + s.max.x), cy = 0.5 * (s.min.y + s.max.y);
  l.lo = {cx - 0.5 * w - kInnerSide / l.scale, cy - 0.5 * h - kInnerBottom / l.scale};
  l.hi = {cx + 0.5 * w + kInnerSide / l.scale, cy + 0.5 * h + kInnerTop / l.scale};
  l.plot_w = (l.hi.x - l.lo.x) * l.scale;
  l.plot_h = (l.hi.y - l.lo.y) * l.scale;
  l.width = std::ceil(std::max(l.plot_w + kMarginLeft + kMarginRight, kMinCanvasW));
  l.left = kMarginLeft + 0.5 * (l.width - kMarginLeft - kMarginRight - l.plot_w);
  l.note_lines = wrap_notes(notes, l.width - 32.0);
  l.top = kHeader + 16.0 * static_cast<double>(l.note_lines.size());
  l.height = std::ceil(l.top + l.plot_h + kFooter);
  return l;
}

void path(cairo_t* cr, const Layout& l, const OutlinePolyline& line) {
  if (line.points.empty()) return;
  cairo_move_to(cr, l.px(line.points[0].x), l.py(line.points[0].y));
  for (std::size_t i = 1; i < line.points.size(); ++i)
    cairo_line_to(cr, l.px(line.points[i].x), l.py(line.points[i].y));
  if (line.closed) cairo_close_path(cr);
}

struct Description {
  std::string kind, view, x_label, y_label, ratios;
};

Description describe(const ModeScene& s) {
  const ModeVector& m = s.mode;
  const ModeFrameOptions& o = s.options;
  Description d;
  auto ratio = [](const char* name, std::complex<double> r, const char* unit) {
    return fmt::format("{} = {} {}", name, complex_text(r), unit);
  };
  if (m.axis == ModeAxis::longitudinal) {
    d.kind = "Longitudinal mode (CALBALM)";
    d.view = "Side view from starboard: nose right, into the wind (from the right); balloon "
             "pitched by trim + \u03b8(t) about the c.m.";
    d.x_label = "x, m (forward; origin: equilibrium c.m.)";
    d.y_label = "\u2212z, m (up)";
    d.ratios = fmt::format("{},  {},  \u03b8 = {};  \u03b8(0) = {}\u00b0,  trim {}\u00b0",
                           ratio("x/\u03b8", m.ratios[0], "m/deg"),
                           ratio("z/\u03b8", m.ratios[1], "m/deg"), complex_text(m.ratios[2]),
                           number(o.amplitude_deg), number(o.trim_deg));
  } else {
    d.kind = "Lateral mode (CALBLM2)";
    d.view = "View from below: nose right, into the wind (from the right), starboard up; "
             "pitched by trim, rolled by \u03c6(t) (linearized), yawed by \u03c8(t)";
    d.x_label = "x, m (forward; origin: equilibrium c.m.)";
    d.y_label = "y, m (starboard)";
    d.ratios = fmt::format("{},  {},  \u03c8 = {};  \u03c8(0) = {}\u00b0,  trim {}\u00b0",
                           ratio("y/\u03c8", m.ratios[0], "m/deg"),
                           ratio("\u03c6/\u03c8", m.ratios[1], "deg/deg"),
                           complex_text(m.ratios[2]), number(o.amplitude_deg),
                           number(o.trim_deg));
  }
  if (o.shift && o.frames > 1)
    d.x_label += fmt::format(";  frame n drawn n \u00d7 {} m to the right", number(o.shift_m, 3));
  return d;
}

std::string root_text(std::complex<double> root) {
  std::string s = fmt::format("\u03bb = {} 1/s", complex_text(root));
  const double re = root.real(), im = root.imag();
  if (im > 0.0) s += fmt::format(",  period {}", seconds(2.0 * std::numbers::pi / im));
  if (re < 0.0) s += fmt::format(",  time to half amplitude {}", seconds(std::log(2.0) / -re));
  if (re > 0.0) s += fmt::format(",  time to double amplitude {}", seconds(std::log(2.0) / re));
  return s;
}

void draw_axes(Painter& p, const Layout& l, const Description& d) {
  cairo_t* cr = p.get();
  // The smallest 1-2-5 step at least 55 px apart; on a short y axis a smaller one (down
  // to 24 px) so that it has 3 or more ticks.
  const double step_x = nice_step(55.0 / l.scale, 1.0);
  const double step_y = std::min(step_x, std::max(nice_step((l.hi.y - l.lo.y) / 4.0, 1.0),
                                                  nice_step(24.0 / l.scale, 1.0)));
  cairo_set_line_width(cr, 1.0);
  p.font(11);
  for (double x = std::ceil(l.lo.x / step_x) * step_x; x <= l.hi.x; x += step_x) {
    p.colour({0.90, 0.90, 0.90});
    cairo_move_to(cr, l.px(x), l.top);
    cairo_line_to(cr, l.px(x), l.top + l.plot_h);
    cairo_stroke(cr);
    p.colour({0.25, 0.25, 0.25});
    p.text(number(std::abs(x) < 1e-9 * step_x ? 0.0 : x, 6), l.px(x), l.top + l.plot_h + 15, 0.5);
  }
  for (double y = std::ceil(l.lo.y / step_y) * step_y; y <= l.hi.y; y += step_y) {
    p.colour({0.90, 0.90, 0.90});
    cairo_move_to(cr, l.left, l.py(y));
    cairo_line_to(cr, l.left + l.plot_w, l.py(y));
    cairo_stroke(cr);
    p.colour({0.25, 0.25, 0.25});
    p.text(number(std::abs(y) < 1e-9 * step_y ? 0.0 : y, 6), l.left - 6, l.py(y) + 4, 1.0);
  }
  p.colour({0.4, 0.4, 0.4});
  cairo_rectangle(cr, l.left, l.top, l.plot_w, l.plot_h);
  cairo_stroke(cr);
  p.font(12);
  p.colour({0.1, 0.1, 0.1});
  p.text(d.x_label, l.left + 0.5 * l.plot_w, l.top + l.plot_h + 33, 0.5);
  cairo_save(cr);
  cairo_translate(cr, l.left - 48, l.top + 0.5 * l.plot_h);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  p.text(d.y_label, 0, 0, 0.5);
  cairo_restore(cr);
}

void draw_wind(Painter& p, const Layout& l) {
  cairo_t* cr = p.get();
  const double x1 = l.left + l.plot_w - 14, x0 = x1 - 56, y = l.top + 18;
  p.colour({0.2, 0.35, 0.7});
  cairo_set_line_width(cr, 1.6);
  cairo_move_to(cr, x1, y);
  cairo_line_to(cr, x0, y);
  cairo_stroke(cr);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x0 + 9, y - 5);
  cairo_line_to(cr, x0 + 9, y + 5);
  cairo_close_path(cr);
  cairo_fill(cr);
  p.font(11);
  p.text("wind", x0 - 6, y + 4, 1.0);
}

void draw_scene(cairo_t* cr, const ModeScene& s, const ModePlotText& text) {
  Painter p(cr);
  const Layout l = layout(s, text.notes);
  const Description d = describe(s);
  const ModeFrameOptions& o = s.options;
  const int n_frames = static_cast<int>(s.frames.size());
  auto frame_colour = [&](int n) {
    return time_colour(n_frames > 1 ? static_cast<double>(n) / (n_frames - 1) : 0.0);
  };

  p.colour({1, 1, 1});
  cairo_paint(cr);

  // Header: identification card, the mode, its ratios and amplitude, notes.
  p.colour({0.05, 0.05, 0.05});
  p.font(15, true);
  const std::string title = text.title.empty() ? d.kind : text.title;
  p.text(title, 16, 24);
  p.font(12.5);
  p.text(fmt::format("{}:  {}", d.kind, root_text(s.mode.root)), 16, 46);
  p.text(d.ratios, 16, 65);
  std::vector<int> outlined;
  for (const auto& f : s.frames)
    if (f.outline_drawn) outlined.push_back(f.index);
  std::string frames_text = fmt::format(
      "{} time samples \u0394t = {} s apart (TIME {}), {}", n_frames, number(s.dt, 5),
      number(o.time_scale), o.shift ? "frames shifted" : "frames superposed");
  p.text(frames_text, 16, 84);
  p.font(11.5);
  p.colour({0.3, 0.3, 0.3});
  for (std::size_t i = 0; i < l.note_lines.size(); ++i)
    p.text(l.note_lines[i], 16, 84 + 16.0 * static_cast<double>(i + 1));

  draw_axes(p, l, d);
  cairo_save(cr);
  cairo_rectangle(cr, l.left, l.top, l.plot_w, l.plot_h);
  cairo_clip(cr);

  // Axes of the equilibrium position (+-10 ft through the equilibrium c.m.), per origin.
  cairo_set_line_width(cr, 1.0);
  const double dash[] = {4.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  p.colour({0.45, 0.45, 0.45});
  double last_origin = std::numeric_limits<double>::quiet_NaN();
  for (const auto& f : s.frames) {
    if (f.origin.x == last_origin) continue;
    last_origin = f.origin.x;
    const double h = kEquilibriumAxesHalfLength;
    cairo_move_to(cr, l.px(f.origin.x - h), l.py(f.origin.y));
    cairo_line_to(cr, l.px(f.origin.x + h), l.py(f.origin.y));
    cairo_move_to(cr, l.px(f.origin.x), l.py(f.origin.y - h));
    cairo_line_to(cr, l.px(f.origin.x), l.py(f.origin.y + h));
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);

  // Outlines, earliest first, so that the later ones lie on top.
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& f : s.frames) {
    if (!f.outline_drawn) continue;
    const Rgb c = frame_colour(f.index);
    for (const auto& line : f.outline) {
      path(cr, l, line);
      if (line.part == OutlinePart::hull) {
        p.colour(c, 0.07);
        cairo_fill_preserve(cr);
      }
      p.colour(c, line.part == OutlinePart::bridle ? 0.75 : 1.0);
      cairo_set_line_width(cr, line.part == OutlinePart::hull ? 1.6 : 1.1);
      cairo_stroke(cr);
    }
  }

  // The c.m. track: a faint line through the points, then a point for every time sample.
  if (n_frames > 1) {
    p.colour({0.55, 0.55, 0.55}, 0.8);
    cairo_set_line_width(cr, 0.8);
    const double dots[] = {1.5, 2.5};
    cairo_set_dash(cr, dots, 2, 0.0);
    cairo_move_to(cr, l.px(s.frames[0].cm.x), l.py(s.frames[0].cm.y));
    for (const auto& f : s.frames) cairo_line_to(cr, l.px(f.cm.x), l.py(f.cm.y));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  for (const auto& f : s.frames) {
    cairo_arc(cr, l.px(f.cm.x), l.py(f.cm.y), 3.6, 0, 2 * std::numbers::pi);
    p.colour(frame_colour(f.index));
    cairo_fill_preserve(cr);
    p.colour({1, 1, 1});
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  }

  // Time labels: under each shifted frame; beside the outlines when superposed.
  p.font(11);
  if (o.shift) {
    double last_right = -1e300;
    for (const auto& f : s.frames) {
      const std::string label = f.index == 0 ? "t = 0" : seconds(f.t);
      const double x = l.px(f.origin.x), w = p.width(label);
      if (x - 0.5 * w < last_right + 8) continue;
      last_right = x + 0.5 * w;
      p.colour(frame_colour(f.index));
      p.text(label, x, l.top + l.plot_h - 8, 0.5);
    }
  } else {
    struct Placed {
      double x0, x1, y;  // px: left, right, baseline
    };
    std::vector<Placed> placed;
    for (const auto& f : s.frames) {
      if (!f.outline_drawn) continue;
      // Above the highest point of the outline (hull, fins), raised above any label placed
      // before it that it would overlap (superposed outlines have nearby tops).
      PlotPoint top{0.0, -1e300};
      for (const auto& line : f.outline)
        if (line.part == OutlinePart::hull || line.part == OutlinePart::fin)
          for (const auto& pt : line.points)
            if (pt.y > top.y) top = pt;
      double hull_x = 0.0;
      for (const auto& pt : f.outline.front().points) hull_x += pt.x;
      hull_x /= static_cast<double>(f.outline.front().points.size());
      const std::string label = f.index == 0 ? "t = 0" : "t = " + seconds(f.t);
      const double w = p.width(label), x = l.px(hull_x);
      double y = l.py(top.y) - 7;
      for (bool moved = true; moved;) {
        moved = false;
        for (const Placed& q : placed)
          if (x - 0.5 * w < q.x1 + 6 && x + 0.5 * w > q.x0 - 6 && std::abs(y - q.y) < 14) {
            y = q.y - 14;
            moved = true;
          }
      }
      placed.push_back({x - 0.5 * w, x + 0.5 * w, y});
      p.colour(frame_colour(f.index));
      p.text(label, x, y, 0.5);
    }
  }
  draw_wind(p, l);
  cairo_restore(cr);

  // Footer: legend and view.
  const double y0 = l.top + l.plot_h + 56;
  double x = 16;
  p.font(11.5);
  p.colour({0.1, 0.1, 0.1});
  p.text("time:", x, y0);
  x += p.width("time:") + 8;
  p.text("0", x, y0);
  x += p.width("0") + 6;
  for (int i = 0; i < 60; ++i) {
    p.colour(time_colour(i / 59.0));
    cairo_rectangle(cr, x + i * 1.5, y0 - 9, 1.6, 10);
    cairo_fill(cr);
  }
  x += 96;
  p.colour({0.1, 0.1, 0.1});
  const std::string t_end = seconds(s.frames.back().t);
  p.text(t_end, x, y0);
  x += p.width(t_end) + 22;
  cairo_arc(cr, x + 4, y0 - 4, 3.6, 0, 2 * std::numbers::pi);
  p.colour(time_colour(0.5));
  cairo_fill(cr);
  p.colour({0.1, 0.1, 0.1});
  std::string outline_text;
  if (outlined.size() == s.frames.size()) {
    outline_text = "outline at every time sample";
  } else if (outlined.empty()) {
    outline_text = "no outline (INIMOD beyond the last frame)";
  } else {
    outline_text = "outline at t =";
    for (std::size_t i = 0; i < outlined.size(); ++i) {
      if (i == 6) {
        outline_text += fmt::format(" ... ({} outlines)", outlined.size());
        break;
      }
      outline_text += (i ? ", " : " ") + number(s.frames[outlined[i]].t, 3);
    }
    outline_text += " s";
  }
  const std::string legend =
      fmt::format("c.m. at every time sample;  {};  dashed: axes of the equilibrium position "
                  "(\u00b1{} m)",
                  outline_text, number(kEquilibriumAxesHalfLength, 3));
  p.text(legend, x + 14, y0);
  p.colour({0.3, 0.3, 0.3});
  p.text(d.view, 16, y0 + 20);
  p.text("Motion Re(A q\u0304 e^{\u03bbt}) of one mode of the linear model (Bennett, "
         "Bland & Redd, NASA 1973); drawn to scale.",
         16, y0 + 38);
}

std::filesystem::path partial_name(const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += fmt::format(".partial-{}", ::getpid());
  return tmp;
}

void finish(const std::filesystem::path& tmp, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string(), 0, "",
                     fmt::format("cannot write the finished plot: {}", ec.message()));
  }
}

}  // namespace

void write_mode_plot(const ModeScene& scene, const ModePlotText& text,
                     const std::filesystem::path& file) {
  if (scene.frames.empty()) throw std::invalid_argument("mode plot: the scene has no frames");
  const std::string ext = file.extension().string();
  if (ext != ".png" && ext != ".svg")
    throw std::invalid_argument(
        fmt::format("{}: a mode plot is written as .png or .svg", file.string()));
  const Layout l = layout(scene, text.notes);
  const std::filesystem::path tmp = partial_name(file);
  try {
    if (ext == ".png") {
      Surface surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(l.width),
                                                 static_cast<int>(l.height)));
      check(cairo_surface_status(surface.get()), "cairo_image_surface_create", file);
      Context cr(cairo_create(surface.get()));
      draw_scene(cr.get(), scene, text);
      check(cairo_status(cr.get()), "drawing (cairo_status)", file);
      check(cairo_surface_write_to_png(surface.get(), tmp.c_str()), "cairo_surface_write_to_png",
            file);
    } else {
      Surface surface(cairo_svg_surface_create(tmp.c_str(), l.width, l.height));
      check(cairo_surface_status(surface.get()), "cairo_svg_surface_create", file);
      {
        Context cr(cairo_create(surface.get()));
        draw_scene(cr.get(), scene, text);
        check(cairo_status(cr.get()), "drawing (cairo_status)", file);
      }
      cairo_surface_finish(surface.get());
      check(cairo_surface_status(surface.get()), "cairo_surface_finish", file);
    }
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  finish(tmp, file);
}

std::optional<ImageSize> decode_png_size(const std::filesystem::path& file) {
  Surface surface(cairo_image_surface_create_from_png(file.c_str()));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) return std::nullopt;
  return ImageSize{cairo_image_surface_get_width(surface.get()),
                   cairo_image_surface_get_height(surface.get())};
}

}  // namespace kytoon::render
