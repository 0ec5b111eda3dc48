// Small 2-D charts on cairo. A Figure is plain data (panels with axes, polylines, symbols,
// labels, shaded areas, rules); write_figure() lays it out and draws it, with the same
// drawing code, onto a PNG image and an SVG document. Scene description (this header's
// structs, testable without cairo) is kept apart from the cairo backend (chart.cc), as
// STYLE.md item 11 asks.
//
// Conventions: data coordinates everywhere in the Figure; sizes (line widths, marker and
// font sizes) in pixels of a 1400 x 1000 figure, scaled by sqrt(width/1400 * height/1000). A NaN in a
// polyline breaks the line. Everything inside a panel is clipped to the panel; points of a
// polyline outside the panel's ranges are counted (FigureReport), as the report's plotting
// programs count and print the points "off scale". On a logarithmic axis (Axis::log) values
// <= 0 break a polyline like NaN and count as off scale.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace kytoon::render {

struct Colour {
  double r = 0, g = 0, b = 0;  // 0..1
};

// The colour cycle for data lines: Okabe & Ito's colour-blind-safe palette (2008) without
// its yellow, which is unreadable on white: blue, vermillion, bluish green, reddish purple,
// orange, sky blue, black. i wraps around.
Colour series_colour(std::size_t i);
inline constexpr Colour kBlack{0, 0, 0};
inline constexpr Colour kDarkGrey{0.25, 0.25, 0.25};
inline constexpr Colour kGrey{0.55, 0.55, 0.55};
inline constexpr Colour kUnstableTint{0.835, 0.369, 0.0};  // Okabe-Ito vermillion

// Plot symbols. circle ... house are the NASA standard symbol sequence the report's
// programs cycle through at every tenth speed (subroutine PNTPLT, figure A1); plus is the
// report's symbol for all other points; dot, cross and star are extras.
enum class Marker {
  none, plus, dot, cross, star,
  circle, square, diamond, triangle, right_triangle, quadrant, dog_house, fan, long_diamond,
  house
};
// The k-th symbol of the NASA sequence, k = 1 circle, 2 square, 3 diamond, 4 triangle,
// 5 right triangle, 6 quadrant, 7 dog house, 8 fan, 9 long diamond, 10 house; k wraps
// modulo 10 (11 is a circle again), as IK2 = 1 + MOD(IK1 - 1, 10) in the listings.
Marker nasa_symbol(int k);
// The symbol's name as the report prints it on the listings (CIRCLE, SQUARE, ..., RT TRNGL,
// LNG DMND), in lower case; "" for none.
std::string marker_name(Marker m);

struct Range {
  double lo = 0, hi = 1;
};

// "Nice" axis steps: the smallest step of the form {1, 2, 5} x 10^k that divides `span`
// into at most `target` intervals (target >= 1; span > 0, else 1 is returned).
double nice_step(double span, int target);
// The multiples of nice_step(r.hi - r.lo, target) inside r (inclusive, to 1e-9 of a step).
std::vector<double> nice_ticks(Range r, int target);
// r widened outward to the enclosing multiples of its nice step. A zero-width range is first
// widened to +-1 (or +-10 % of |value|); non-finite input gives [0, 1].
Range nice_range(Range r, int target);
// nice_range, then widened by 2 % of the span at an end where the data lies within 1 % of
// the nice limit (so symbols at the data's extremes are not cut in half by the frame).
Range padded_nice_range(Range data, int target);
// A tick's text: as many decimals as the step needs, a true minus sign, never "-0".
std::string tick_label(double value, double step);

// Logarithmic axes (Axis::log). The decades enclosing the positive data lo..hi:
// [10^floor(log10 lo), 10^ceil(log10 hi)], a decade either side of data that is one power of
// ten; exponents kept within -323..308 (the positive doubles). No positive data (hi <= 0 or
// not finite): [1, 10].
Range decade_range(Range positive_data);
// A power of ten as text: 10 with a superscript exponent, 10⁻² 10⁰ 10³ (the superscript
// minus U+207B, the raised form of the true minus sign of tick_label).
std::string power_of_ten_label(int exponent);
struct LogTicks {
  std::vector<double> major;        // labelled ticks, ascending
  std::vector<std::string> labels;  // one per major tick
  std::vector<double> minor;        // unlabelled ticks (2..9 times a decade)
};
// Ticks of a logarithmic axis over r (0 < lo < hi, else none). With at least two powers of
// ten inside r: those whose exponent is a multiple of k, k the smallest of 1, 2, 5, 10, 20, ...
// giving at most `target` intervals between them, labelled by power_of_ten_label; with k = 1
// also minor ticks at 2..9 times each decade, unless major and minor ticks together would
// exceed the 64-tick limit. With fewer (a range of about a decade or less): 1, 2, 5 (or 1 ... 9)
// times the powers of ten, else the positive nice_ticks(r, target), labelled as numbers. At most
// 64 ticks in all (target is clamped to 1..63, as in nice_step).
LogTicks log_ticks(Range r, int target);

struct Point {
  double x = 0, y = 0;
};

// A polyline and/or symbols at its points.
struct Series {
  std::string name;               // legend entry; empty: not in the legend
  std::vector<double> x, y;       // data coordinates, same length; NaN breaks the line
  Colour colour;
  double line_width = 2.0;        // px; 0 draws no line
  std::vector<double> dash;       // px on/off lengths; empty: solid
  Marker marker = Marker::none;   // drawn at every finite point
  double marker_size = 6;         // px, full height
  bool count_off_scale = true;    // count finite points outside the panel (FigureReport)
  double marker_spacing = 0;      // px (scaled as sizes are): a marker only where it lies at
                                  // least this far from the last one drawn, so a densely
                                  // sampled line keeps a readable row of symbols; 0: a marker
                                  // at every point
};

// One symbol at a data point (not counted off scale). Open symbols get a white inside so
// they read on top of lines.
struct Mark {
  Point at;
  Marker marker = Marker::circle;
  Colour colour;
  double size = 13;               // px, full height
  bool filled = false;
};

// A straight line in data coordinates (clipped to the panel). A rule spans the panel:
// vertical at x = at, or horizontal at y = at.
struct Segment {
  Point from, to;
  Colour colour = kGrey;
  double width = 1.0;             // px
  std::vector<double> dash;       // px on/off lengths; empty: solid
};
struct Rule {
  bool vertical = true;
  double at = 0;                  // data coordinate of the rule
  Colour colour = kDarkGrey;
  double width = 1.2;             // px
  std::vector<double> dash;
};

// A lightly tinted rectangle in data coordinates (clipped), e.g. the unstable half-plane.
struct Shade {
  Range x, y;
  Colour colour = kUnstableTint;
  double alpha = 0.07;
};

// Text at a data point. Candidate anchors are tried in order; with `around`, the text is put
// at 8 places around each anchor (right, above right, above, ...) `gap` px away; with
// `centred`, centred on it. A place is taken if the text lies inside the panel and overlaps
// no label placed before it nor the legend; among those, the one covering the fewest data
// points, line pieces and rules is chosen. An optional label with no free place is skipped
// (FigureReport::labels_skipped); a required one goes to its first place regardless.
// Labels are placed in order of decreasing priority, then in the order given.
struct Label {
  std::string text;
  std::vector<Point> at;          // candidate anchors, data coordinates
  bool around = true;             // false: centred on the anchor
  double gap = 7;                 // px between anchor and text (around)
  Colour colour = kBlack;
  double size = 15;               // px font size
  bool halo = true;               // white backing behind the text
  bool optional = true;
  int priority = 0;
  std::optional<std::pair<Point, Point>> within;  // data-coordinate box (two corners) the
                                                  // text must lie in, besides the panel
};

struct Axis {
  std::string label;              // with unit, e.g. "wind speed V (m/s)"
  std::optional<Range> range;     // given: used as is; otherwise padded_nice_range of the data
  int target_ticks = 7;           // at most this many intervals between labelled ticks
  bool include_zero = false;      // automatic range: always include 0 (linear axes only)
  // Logarithmic: data stays in natural units and is drawn at log10 of its value; ticks and
  // the automatic range as log_ticks and decade_range (of the positive data) give them; a
  // given range must have lo > 0. Values <= 0 cannot be drawn: they break a line as NaN does
  // and are counted off scale. Minor ticks are drawn where a decade is at least 36 px long.
  bool log = false;
  double step = 0;                // > 0, linear axes: labelled ticks at the multiples of this
                                  // step (at most 64 in the range, else nice ticks), e.g. 90
                                  // for a phase in degrees; 0: nice ticks
};

// Words for the note "N <what> off scale" written above the panel's top right corner when
// N > 0: `one` for N = 1, `many` otherwise ("frequency", "frequencies"). Empty: no note.
struct OffScaleNote {
  std::string one, many;
  bool include_x = true;          // N counts points off the x range too (PanelReport::off_x)
};

struct Panel {
  Axis x, y;
  double weight = 1;              // share of the figure's height for stacked panels
  std::vector<Shade> shades;
  std::vector<Rule> rules;
  std::vector<Segment> segments;
  std::vector<Series> series;
  std::vector<Mark> marks;
  std::vector<Label> labels;
  OffScaleNote off_scale;
  std::string caption;            // written above the panel's top left corner (e.g. what a
                                  // zoom panel shows); empty: none
};

struct LegendEntry {
  std::string text;
  Colour colour;
  double line_width = 2.0;        // 0: symbol only
  std::vector<double> dash;
  Marker marker = Marker::none;
  double marker_size = 11;
  bool filled = false;
};

enum class LegendPlace {
  automatic,       // first corner (or top/bottom centre) of a panel free of data points,
                   // lines and rules, else outside_right
  outside_right,   // right of the panels
  none
};

struct Figure {
  int width = 1400, height = 1000;  // px of the PNG (and of the SVG's viewBox)
  std::string title;                // bold, top left; both set smaller (to half size at most)
  std::string subtitle;             // under the title; where wider than the figure
  std::vector<Panel> panels;        // stacked top to bottom
  bool share_x = true;              // one x range (the first panel's axis), x ticks labelled
                                    // and the x label written on the bottom panel only
  std::vector<LegendEntry> legend;  // empty: from the named series of all panels (one entry
                                    // per distinct name, first occurrence)
  LegendPlace legend_place = LegendPlace::automatic;
  int legend_panel = -1;            // automatic: search only this panel's corners (index into
                                    // panels); -1: every panel, top to bottom
  bool side_by_side = false;        // panels in a row, left to right, each with its own axes
                                    // (share_x is then ignored); weight: share of the width
};

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px, y down
};

struct PanelReport {
  Range x, y;                     // the ranges drawn
  Box area;                       // the plot area, px
  int off_x = 0;                  // series points with x outside the x range
  int off_y = 0;                  // series points with x inside and y outside the y range
  int off_any() const { return off_x + off_y; }
  std::vector<int> markers;       // symbols drawn for each series (after marker_spacing)
};

struct FigureReport {
  std::vector<PanelReport> panels;
  std::vector<std::string> texts;  // every string drawn, in drawing order (the SVG holds
                                   // text as glyph outlines, so tests read this)
  std::vector<Box> label_boxes;    // where the labels went, px
  std::vector<Box> text_boxes;     // every text of the figure (title, subtitle, tick and axis
                                   // labels, captions, off-scale notes, labels, legend), px
  int labels_skipped = 0;
  std::optional<Box> legend_box;   // px
  int legend_covered = 0;          // data points and line pieces under the legend
};

// Building blocks of the frequency-domain charts (render/frf_plot.h, render/gust_plots.h):
// a panel with logarithmic frequency (Hz) and y axes, whose off-scale note counts points;
// a plain line series; and a phase curve in degrees with a break (NaN) where neighbours are
// more than 180 deg apart, so that a wrap from +180 to -180 does not draw a vertical stroke.
Panel log_frequency_panel(const std::string& ylabel, double weight);
// A phase panel: logarithmic frequency, -180 ... 180 deg with ticks every 90.
Panel phase_panel(double weight);
Series line_series(std::string name, const std::vector<double>& x, const std::vector<double>& y,
                   Colour colour, std::vector<double> dash = {}, double width = 2.2);
std::pair<std::vector<double>, std::vector<double>> phase_with_breaks(
    const std::vector<double>& hz, const std::vector<double>& deg);

// Lays out and draws the figure, writing stem + ".png" and stem + ".svg" (each under a
// temporary name, renamed when complete). Throws std::runtime_error naming the file when
// cairo fails or a file cannot be written.
FigureReport write_figure(const Figure& figure, const std::filesystem::path& stem);

// Decodes a PNG file with cairo. Throws std::runtime_error if it cannot be read or decoded.
struct PngInfo {
  int width = 0, height = 0;
  std::size_t non_white = 0;      // pixels that are not pure white
};
PngInfo read_png_info(const std::filesystem::path& file);

}  // namespace kytoon::render
