#include "app/modeplot_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "app/case_selection.h"
#include "app/csv_file.h"
#include "app/hull_input.h"
#include "app/input_text.h"
#include "app/namelist_deck.h"
#include "app/output_files.h"
#include "app/sweep_report.h"
#include "app/version.h"
#include "models/errors.h"
#include "render/balloon_outline.h"

namespace kytoon::app {

namespace fs = std::filesystem;
using render::ModeAxis;

namespace {

constexpr int kMaxFrames = 2000;        // a plot of more samples is unreadable
constexpr double kSpeedTolerance = 1e-6;  // m/s, matching a requested speed to a row

constexpr const char* kSweepCaseFolder = "the folder of one case of a `kytoon sweep` result";

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(' ');
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_lines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string l(text.substr(start, end - start));
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(std::move(l));
    start = end + 1;
  }
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
  return lines;
}

std::string_view axis_word(ModeAxis a) {
  return a == ModeAxis::longitudinal ? "longitudinal" : "lateral";
}

// ---------------------------------------------------------------------------------------
// Card decks.

struct FieldSpec {
  const char* name;
  const char* meaning;
};

constexpr std::array<FieldSpec, 8> kCard2Longitudinal = {
    FieldSpec{"ROOTR", "Re(lambda), 1/s"}, {"ROOTI", "Im(lambda), 1/s"},
    {"XREAL", "Re(x/theta), m/deg"},      {"XIMAG", "Im(x/theta), m/deg"},
    {"ZREAL", "Re(z/theta), m/deg"},      {"ZIMAG", "Im(z/theta), m/deg"},
    {"TREAL", "Re(theta), normally 1"},   {"TIMAG", "Im(theta), normally 0"}};
constexpr std::array<FieldSpec, 8> kCard2Lateral = {
    FieldSpec{"ROOTR", "Re(lambda), 1/s"}, {"ROOTI", "Im(lambda), 1/s"},
    {"YREAL", "Re(y/psi), m/deg"},        {"YIMAG", "Im(y/psi), m/deg"},
    {"PREAL", "Re(phi/psi)"},             {"PIMAG", "Im(phi/psi)"},
    {"SREAL", "Re(psi), normally 1"},     {"SIMAG", "Im(psi), normally 0"}};
constexpr std::array<FieldSpec, 4> kCard3 = {FieldSpec{"AMPL", "initial amplitude, deg"},
                                             {"TRIMA", "trim angle of attack, deg"},
                                             {"TIME", "time scale factor, dt = 0.0625*TIME s"},
                                             {"XSHIFT", "frame shift, inches of plot"}};
constexpr std::array<FieldSpec, 4> kCard4 = {FieldSpec{"NFRM", "number of time increments"},
                                             {"ISHIFT", "0: shift the frames"},
                                             {"MODBAL", "outline every MODBAL frames"},
                                             {"INIMOD", "first frame with an outline"}};

class CardReader {
 public:
  CardReader(std::string_view text, std::string file, ModeAxis axis, CardPhiUnit phi)
      : lines_(split_lines(text)), file_(std::move(file)), axis_(axis), phi_(phi) {}

  std::vector<ModeplotCase> read() {
    std::vector<ModeplotCase> cases;
    if (lines_.empty())
      throw InputError(file_, 0, "card 1",
                       "the deck is empty; expected 4 cards per case (identification, "
                       "8F10.0 root and modal ratios, 8F10.0 AMPL TRIMA TIME XSHIFT, 20I4 "
                       "NFRM ISHIFT MODBAL INIMOD)");
    for (std::size_t i = 0; i < lines_.size(); ++i) check_line(i);
    for (std::size_t first = 0; first < lines_.size(); first += 4) {
      const std::size_t have = std::min<std::size_t>(4, lines_.size() - first);
      if (have < 4)
        throw InputError(file_, static_cast<int>(first + 1), fmt::format("card {}", have + 1),
                         fmt::format("case {} (cards from line {}) ends after {} of its 4 "
                                     "cards; expected {}",
                                     cases.size() + 1, first + 1, have, expected_card(have + 1)));
      cases.push_back(read_case(first));
    }
    return cases;
  }

 private:
  static std::string expected_card(std::size_t card) {
    switch (card) {
      case 2: return "card 2 (8F10.0): ROOTR ROOTI and the modal ratios";
      case 3: return "card 3 (8F10.0): AMPL TRIMA TIME XSHIFT";
      default: return "card 4 (20I4): NFRM ISHIFT MODBAL INIMOD";
    }
  }

  void check_line(std::size_t i) const {
    const std::string& l = lines_[i];
    const int line = static_cast<int>(i + 1);
    const int card = static_cast<int>(i % 4) + 1;
    if (const auto tab = l.find('\t'); tab != std::string::npos)
      throw InputError(file_, line, fmt::format("card {}", card),
                       fmt::format("a tab at column {}: cards have fixed columns; write "
                                   "spaces",
                                   tab + 1));
    const std::size_t used = l.find_last_not_of(' ') + 1;
    if (used > 80)
      throw InputError(file_, line, fmt::format("card {}", card),
                       fmt::format("{} columns; a card has 80", used));
  }

  ModeplotCase read_case(std::size_t first) {
    ModeplotCase c;
    c.source = file_;
    c.line = static_cast<int>(first + 1);
    c.title = trim(lines_[first]);
    const auto& card2 = axis_ == ModeAxis::longitudinal ? kCard2Longitudinal : kCard2Lateral;
    std::array<double, 8> v2{};
    for (std::size_t k = 0; k < 8; ++k) v2[k] = real_field(first + 1, 2, k, card2[k]);
    std::array<double, 4> v3{};
    for (std::size_t k = 0; k < 4; ++k) v3[k] = real_field(first + 2, 3, k, kCard3[k]);
    std::array<int, 4> v4{};
    for (std::size_t k = 0; k < 4; ++k) v4[k] = int_field(first + 3, k, kCard4[k]);

    c.mode.axis = axis_;
    c.mode.root = {v2[0], v2[1]};
    c.mode.ratios = {std::complex<double>{v2[2], v2[3]}, {v2[4], v2[5]}, {v2[6], v2[7]}};
    if (axis_ == ModeAxis::lateral) {
      if (phi_ == CardPhiUnit::rad_per_deg) {
        c.mode.ratios[1] *= 180.0 / std::numbers::pi;
        c.notes.push_back(
            "card 2 PREAL, PIMAG read as tape 8's phi/psi in rad/deg (converted to deg/deg)");
      } else {
        c.notes.push_back(
            "card 2 PREAL, PIMAG read as phi/psi in deg/deg, as CALBLM2 reads them; tape 8's "
            "numbers (rad/deg, as on the report's sample card) draw the roll 57.3 times too "
            "small: read those with --card-phi rad/deg");
      }
    }
    auto& o = c.options;
    o.amplitude_deg = v3[0];
    o.trim_deg = v3[1];
    o.time_scale = v3[2];
    o.shift_m = v3[3] * render::kReportPlotMetresPerInch;
    o.frames = v4[0];
    o.shift = v4[1] == 0;
    o.outline_every = v4[2];
    o.first_outline = v4[3];

    const int l3 = static_cast<int>(first + 3), l4 = static_cast<int>(first + 4);
    if (!(std::abs(o.trim_deg) < 90.0))
      throw InputError(file_, l3, key(3, 1, kCard3[1]),
                       fmt::format("{} deg; the trim angle must lie in (-90, 90)", o.trim_deg));
    if (!(o.time_scale > 0.0))
      throw InputError(file_, l3, key(3, 2, kCard3[2]),
                       fmt::format("{}; the time scale must be positive (dt = 0.0625*TIME s "
                                   "between frames)",
                                   o.time_scale));
    if (o.frames < 1 || o.frames > kMaxFrames)
      throw InputError(file_, l4, key(4, 0, kCard4[0]),
                       fmt::format("{}; expected 1 to {} time increments", o.frames, kMaxFrames));
    if (!o.shift && o.outline_every < 1)
      throw InputError(file_, l4, key(4, 2, kCard4[2]),
                       fmt::format("{}; with ISHIFT = {} (frames superposed) the outline is "
                                   "drawn every MODBAL frames: expected MODBAL >= 1",
                                   o.outline_every, v4[1]));
    if (o.first_outline < 0)
      throw InputError(file_, l4, key(4, 3, kCard4[3]),
                       fmt::format("{}; expected the first outline frame, 0 or more",
                                   o.first_outline));
    return c;
  }

  static std::string key(int card, std::size_t k, const FieldSpec& f) {
    const std::size_t width = card == 4 ? 4 : 10;
    return fmt::format("card {} field {} {} (columns {}-{})", card, k + 1, f.name,
                       k * width + 1, (k + 1) * width);
  }

  std::string field_text(std::size_t li, std::size_t k, std::size_t width) const {
    const std::string& l = lines_[li];
    const std::size_t b = k * width;
    return b >= l.size() ? std::string() : l.substr(b, width);
  }

  double real_field(std::size_t li, int card, std::size_t k, const FieldSpec& f) const {
    const std::string raw = field_text(li, k, 10), text = trim(raw);
    const int line = static_cast<int>(li + 1);
    if (text.empty()) return 0.0;
    if (text.find(' ') != std::string::npos)
      throw InputError(file_, line, key(card, k, f),
                       fmt::format("\"{}\" is more than one number: card {} is 8F10.0, eight "
                                   "fields of 10 columns, one number each ({})",
                                   raw, card, f.meaning));
    double value = 0.0;
    if (!parse_fortran_real(text, value) || !std::isfinite(value))
      throw InputError(file_, line, key(card, k, f),
                       fmt::format("\"{}\" is not a number; expected {} as an F10.0 field, "
                                   "e.g. -.76353, 7., 15 or .1E+01",
                                   text, f.meaning));
    return value;
  }

  int int_field(std::size_t li, std::size_t k, const FieldSpec& f) const {
    const std::string raw = field_text(li, k, 4), text = trim(raw);
    const int line = static_cast<int>(li + 1);
    if (text.empty()) return 0;
    int value = 0;
    const char* b = text.data() + (text[0] == '+' ? 1 : 0);
    const char* e = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(b, e, value);
    if (ec != std::errc() || ptr != e)
      throw InputError(file_, line, key(4, k, f),
                       fmt::format("\"{}\" is not an integer; card 4 is 20I4, integers "
                                   "right-justified in fields of 4 columns ({})",
                                   raw, f.meaning));
    return value;
  }

  std::vector<std::string> lines_;
  std::string file_;
  ModeAxis axis_;
  CardPhiUnit phi_;
};

// ---------------------------------------------------------------------------------------
// Sweep results.

std::string speed_list(const std::vector<double>& speeds) {
  if (speeds.empty()) return "none";
  if (speeds.size() <= 8) {
    std::string s;
    for (std::size_t i = 0; i < speeds.size(); ++i) s += (i ? ", " : "") + fmt::format("{}", speeds[i]);
    return s + " m/s";
  }
  return fmt::format("{} speeds from {} to {} m/s", speeds.size(), speeds.front(), speeds.back());
}

std::string case_title(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "summary.json", ec)) {
    const auto j = read_result_json(dir / "summary.json", "--case",
                                    "the summary.json of a `kytoon sweep` result");
    if (j.is_object() && j.contains("case") && j["case"].is_object() &&
        j["case"].contains("title") && j["case"]["title"].is_string())
      return j["case"]["title"].get<std::string>();
  }
  return fs::absolute(dir).lexically_normal().filename().string();
}

// The case's balloon: summary.json's parameters and hull table (the axis folder's, else the
// case's); the listings' drawing where neither summary.json has parameters.
render::BalloonDrawing sweep_drawing(const fs::path& case_dir, const fs::path& axis_folder) {
  std::error_code ec;
  for (const fs::path& f : {axis_folder / "summary.json", case_dir / "summary.json"}) {
    if (!fs::exists(f, ec)) continue;
    const auto j = read_result_json(f, "--case", "the summary.json of a `kytoon sweep` result");
    models::BalloonParameters p;
    if (!j.is_object() || !j.contains("inputs") ||
        !read_parameters_json(j["inputs"].value("parameters", nlohmann::json()), p))
      continue;
    return result_drawing(j, p, f.string());
  }
  return render::reference_drawing();
}

// ---------------------------------------------------------------------------------------
// Output.

struct Target {
  fs::path folder;
  std::string stem;
};

std::string safe_stem(std::string s) {
  for (auto& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

std::string finite(double x, const std::string& where) {
  if (!std::isfinite(x)) throw NumericalError(fmt::format("{}: the value {} is not finite", where, x));
  return fmt::format("{}", x);
}

std::string frames_csv(const render::ModeScene& s, const fs::path& file) {
  const bool lon = s.mode.axis == ModeAxis::longitudinal;
  std::string out = lon ? "frame,t,outline,shift,x,z,theta_deg\n"
                        : "frame,t,outline,shift,y,phi_deg,psi_deg\n";
  const double deg = 180.0 / std::numbers::pi;
  for (const auto& f : s.frames) {
    const std::string where = fmt::format("{} frame {}", file.string(), f.index);
    out += fmt::format("{},{},{},{},{},{},{}\n", f.index, finite(f.t, where),
                       f.outline_drawn ? 1 : 0, finite(f.origin.x, where),
                       finite(f.coordinates[0], where),
                       finite(lon ? f.coordinates[1] : f.coordinates[1] * deg, where),
                       finite(f.coordinates[2] * deg, where));
  }
  return out;
}

std::string summary_json(const ModeplotCase& c, const render::ModeScene& s,
                         const std::vector<std::string>& files) {
  const bool lon = c.mode.axis == ModeAxis::longitudinal;
  nlohmann::json j;
  j["kytoon"] = {{"version", kVersion}, {"command", "modeplot"}};
  j["case"] = {{"title", c.title}, {"source", c.source}, {"line", c.line}};
  j["axis"] = std::string(axis_word(c.mode.axis));
  j["program"] = lon ? "CALBALM" : "CALBLM2";
  j["root"] = complex_json(c.mode.root);
  if (lon) {
    j["ratios"] = {{"x_per_theta_m_per_deg", complex_json(c.mode.ratios[0])},
                   {"z_per_theta_m_per_deg", complex_json(c.mode.ratios[1])},
                   {"theta", complex_json(c.mode.ratios[2])}};
  } else {
    j["ratios"] = {{"y_per_psi_m_per_deg", complex_json(c.mode.ratios[0])},
                   {"phi_per_psi_deg_per_deg", complex_json(c.mode.ratios[1])},
                   {"psi", complex_json(c.mode.ratios[2])}};
  }
  const auto& o = c.options;
  j["options"] = {{"amplitude_deg", o.amplitude_deg}, {"trim_deg", o.trim_deg},
                  {"time_scale", o.time_scale},       {"dt", s.dt},
                  {"frames", o.frames},               {"shift_frames", o.shift},
                  {"shift_m", o.shift_m},             {"outline_every", o.outline_every},
                  {"first_outline", o.first_outline}};
  const auto& d = c.drawing;
  j["hull"] = {{"drawing", d.source == render::HullSource::reference ? "the LRC drawing"
                           : d.source == render::HullSource::scaled  ? "the LRC drawing scaled"
                                                                     : "the scenario's hull table"},
               {"length_m", d.length_m},
               {"max_diameter_m", 2.0 * d.max_radius_m},
               {"volume_m3", d.volume_m3},
               {"axial_scale", d.axial},
               {"radial_scale", d.radial}};
  if (c.solved)
    j["solved_at_speed"] = {{"V", c.solved->V},
                            {"between", {c.solved->below.V, c.solved->above.V}},
                            {"tracked_from", c.solved->branch}};
  j["notes"] = c.notes;
  j["files"] = files;
  return j.dump(2) + "\n";
}

Target output_target(const ModeplotRequest& r, const fs::path& default_folder,
                     const std::string& default_stem) {
  if (!r.out) return {default_folder, default_stem};
  const std::string out = *r.out;
  std::error_code ec;
  if (out.empty()) throw InputError("--out", 0, "--out", "expected a folder or a file stem");
  if (out.back() == '/' || fs::is_directory(out, ec)) return {fs::path(out), default_stem};
  if (fs::exists(out, ec) && !fs::is_regular_file(out, ec))
    throw InputError(out, 0, "--out", "exists and is neither a folder nor a file");
  fs::path p(out);
  const std::string ext = lower(p.extension().string());
  if (ext == ".png" || ext == ".svg") p.replace_extension();
  return {p.has_parent_path() ? p.parent_path() : fs::path("."), p.filename().string()};
}

void apply_overrides(const ModeplotRequest& r, ModeplotCase& c) {
  if (r.amplitude_deg) {
    if (!std::isfinite(*r.amplitude_deg) || !(*r.amplitude_deg > 0.0) || *r.amplitude_deg > 90.0)
      throw InputError("command line", 0, "--amplitude",
                       fmt::format("expected an angle 0 < amplitude <= 90 deg, got {}",
                                   *r.amplitude_deg));
    c.options.amplitude_deg = *r.amplitude_deg;
  }
  if (r.time_scale) {
    if (!(*r.time_scale > 0.0) || !(*r.time_scale <= 1e6))
      throw InputError("command line", 0, "--time-scale",
                       fmt::format("{}; expected a factor 0 < TIME <= 1e6 (dt = 0.0625*TIME s)",
                                   *r.time_scale));
    c.options.time_scale = *r.time_scale;
  }
  if (r.frames) {
    if (*r.frames < 1 || *r.frames > kMaxFrames)
      throw InputError("command line", 0, "--frames",
                       fmt::format("{}; expected 1 to {} frames", *r.frames, kMaxFrames));
    c.options.frames = *r.frames;
  }
}

ModeAxis parse_axis(const std::string& s) {
  const std::string l = lower(s);
  if (l == "longitudinal" || l == "long") return ModeAxis::longitudinal;
  if (l == "lateral" || l == "lat") return ModeAxis::lateral;
  throw InputError("--axis", 0, "--axis",
                   fmt::format("expected longitudinal or lateral, got '{}'", s));
}

std::string read_text(const fs::path& file) {
  std::string text = read_input_file(file.string(), "CARDS",
                                     "a card deck in the CALBALM / CALBLM2 input format");
  require_utf8(text, file.string(), "CARDS");
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------

std::vector<ModeplotCase> read_mode_cards(std::string_view text, const std::string& file,
                                          ModeAxis axis, CardPhiUnit phi_unit) {
  return CardReader(text, file, axis, phi_unit).read();
}

render::ModeFrameOptions default_frame_options(const render::ModeVector& mode, double trim_deg,
                                               std::optional<int> frames, double hull_length_m) {
  render::ModeFrameOptions o;
  o.trim_deg = trim_deg;
  const bool lon = mode.axis == ModeAxis::longitudinal;
  const double re = mode.root.real(), im = mode.root.imag();
  const double mag = std::abs(mode.root);
  const bool oscillatory = im > 1e-6 * mag && im > 0.0;
  double span = 0.0;  // s, first to last frame
  if (oscillatory) {
    o.frames = frames.value_or(9);
    span = 2.0 * std::numbers::pi / im;
    o.shift = true;
    o.shift_m = 1.1 * hull_length_m;  // the lateral sample: XSHIFT 2.5 in = 1.1 hull lengths
  } else {
    o.frames = frames.value_or(10);
    span = std::abs(re) > 1e-9 ? (re < 0.0 ? 3.0 : 2.0) / std::abs(re) : 10.0;
    o.shift = false;
    o.outline_every = std::max(1, o.frames - 1);
    o.first_outline = 0;
  }
  const double dt = o.frames > 1 ? span / (o.frames - 1) : span;
  o.time_scale = dt / render::kSecondsPerTimeScale;

  // Amplitude: the report's, unless an angle would exceed 15 deg or a translation 12 m at
  // the largest envelope over the frames.
  const double growth = std::exp(std::max(0.0, re) * (o.frames - 1) * dt);
  double amplitude = lon ? 7.0 : 12.0;
  const double angle = lon ? std::abs(mode.ratios[2])
                           : std::max(std::abs(mode.ratios[1]), std::abs(mode.ratios[2]));
  const double translation = lon ? std::max(std::abs(mode.ratios[0]), std::abs(mode.ratios[1]))
                                 : std::abs(mode.ratios[0]);
  if (angle > 0.0) amplitude = std::min(amplitude, 15.0 / angle);
  if (translation > 0.0) amplitude = std::min(amplitude, 12.0 / translation);
  o.amplitude_deg = amplitude / growth;
  // Longitudinal frames also move along x; neighbours (1/8 period apart) differ by up to
  // 2 sin(pi/8) = 0.77 times the x amplitude: keep their outlines apart.
  if (o.shift && lon) o.shift_m += 0.8 * amplitude * std::abs(mode.ratios[0]);
  return o;
}

ModeplotCase read_sweep_mode(const fs::path& case_dir, const std::string& mode, double speed,
                             std::optional<ModeAxis> axis) {
  const std::string name = lower(mode);
  if (!axis) {
    // A tracked alias (long-1, lat-2c) or a physical name (swing, pitch-aperiodic, sway-2;
    // docs/modes.md) says its axis; a tether mode does not.
    const std::string base = name.substr(0, name.find('-'));
    const auto names_axis = [&](linear::Axis a) {
      const auto& parts = linear::shape_components(a);
      return std::find(parts.begin(), parts.end(), base) != parts.end();
    };
    if (name.rfind("long-", 0) == 0 || names_axis(linear::Axis::longitudinal))
      axis = ModeAxis::longitudinal;
    else if (name.rfind("lat-", 0) == 0 || names_axis(linear::Axis::lateral))
      axis = ModeAxis::lateral;
    else
      throw InputError("--mode", 0, "--mode",
                       fmt::format("'{}' is neither a tracked mode (long-k, lat-k) nor a "
                                   "physical name (swing, heave, pitch; sway, roll, yaw): pass "
                                   "--axis longitudinal or lateral",
                                   mode));
  }
  const fs::path folder = case_dir / std::string(axis_word(*axis));
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    std::string hint;
    try {
      if (const auto cases = result_cases(case_dir); !cases.front().folder.empty())
        hint = fmt::format("; {} holds several cases: pass {}", case_dir.string(),
                           (case_dir / cases.front().folder).string());
    } catch (const InputError&) {
      // Not a sweep result's index: no hint.
    }
    throw InputError(case_dir.string(), 0, "--case",
                     fmt::format("has no {} folder{}; expected a case folder of a `kytoon "
                                 "sweep` result",
                                 axis_word(*axis), hint));
  }
  const CsvFile modes = read_csv(folder / "modes.csv", "--case", kSweepCaseFolder);
  const bool lon = *axis == ModeAxis::longitudinal;
  const std::vector<std::string> need =
      lon ? std::vector<std::string>{"V", "re", "im", "x_re", "x_im", "z_re", "z_im"}
          : std::vector<std::string>{"V", "re", "im", "y_re", "y_im", "phi_re", "phi_im"};
  std::vector<std::size_t> cols;
  for (const auto& n : need) cols.push_back(require_column(modes, n, ""));
  const std::size_t mode_col = require_column(
      modes, "mode", " (mode names); it is written by newer `kytoon sweep` runs: sweep again");
  // The physical names (docs/modes.md), in results that have them.
  const bool has_names = modes.has("name");
  const std::size_t name_col = modes.column("name");

  std::vector<std::string> names;
  std::vector<double> speeds;
  std::optional<std::size_t> row;
  for (std::size_t i = 0; i < modes.rows.size(); ++i) {
    const std::string& n = modes.rows[i][mode_col];
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    const bool named_so = has_names && lower(modes.rows[i][name_col]) == name;
    if (has_names && std::find(names.begin(), names.end(), modes.rows[i][name_col]) == names.end())
      names.push_back(modes.rows[i][name_col]);
    if (lower(n) != name && !named_so) continue;
    const double v = csv_number(modes, i, cols[0]);
    speeds.push_back(v);
    if (std::abs(v - speed) <= kSpeedTolerance && !row) row = i;
  }
  if (speeds.empty()) {
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
    throw InputError(modes.path.string(), 0, "--mode",
                     fmt::format("no mode '{}'; the modes are: {}", mode, list));
  }
  ModeplotCase c;
  c.drawing = sweep_drawing(case_dir, folder);
  if (!row) {
    std::sort(speeds.begin(), speeds.end());
    if (speed < speeds.front() || speed > speeds.back())
      throw InputError(modes.path.string(), 0, "--speed",
                       fmt::format("V = {} m/s is outside the sweep's range: mode {} is "
                                   "tabulated at {}; give a speed from {} to {} m/s (one "
                                   "between two rows is solved there)",
                                   speed, mode, speed_list(speeds), speeds.front(),
                                   speeds.back()));
    // The mode's rows just below and just above V.
    std::optional<std::size_t> lo, hi;
    for (std::size_t i = 0; i < modes.rows.size(); ++i) {
      const std::string& n = modes.rows[i][mode_col];
      if (lower(n) != name && !(has_names && lower(modes.rows[i][name_col]) == name)) continue;
      const double v = csv_number(modes, i, cols[0]);
      if (v < speed && (!lo || v > csv_number(modes, *lo, cols[0]))) lo = i;
      if (v > speed && (!hi || v < csv_number(modes, *hi, cols[0]))) hi = i;
    }
    const auto mode_row = [&](std::size_t i) {
      return ModeRow{csv_number(modes, i, cols[0]),
                     {csv_number(modes, i, cols[1]), csv_number(modes, i, cols[2])},
                     modes.rows[i][mode_col]};
    };
    std::optional<ModeAtSpeed> solved;
    try {
      solved = solve_mode_between_rows(case_dir,
                                       *axis == ModeAxis::longitudinal ? linear::Axis::longitudinal
                                                                       : linear::Axis::lateral,
                                       mode_row(*lo), mode_row(*hi), speed);
    } catch (const InputError& e) {
      throw InputError(modes.path.string(), 0, "--speed",
                       fmt::format("mode {} has no row at V = {} m/s (it is tabulated at {}) "
                                   "and cannot be solved there: {}",
                                   mode, speed, speed_list(speeds), e.what()));
    }
    const ModeAtSpeed& m = *solved;
    c.source = modes.path.string();
    c.line = static_cast<int>(*lo + 2);
    c.mode.axis = *axis;
    c.mode.root = m.root;
    c.mode.ratios = m.ratios;
    c.title = fmt::format("{} - {} mode {} at V = {} m/s", case_title(case_dir), axis_word(*axis),
                          linear::describe_mode(m.name, m.branch), speed);
    c.options = default_frame_options(c.mode, m.alpha_deg, std::nullopt, c.drawing.length_m);
    c.notes.push_back(m.note);
    c.notes.push_back(fmt::format("trim {} deg from the equilibrium solved at {} m/s",
                                  fmt::format("{:.4g}", m.alpha_deg), speed));
    if (!c.drawing.description.empty()) c.notes.push_back(c.drawing.description);
    c.solved = m;
    return c;
  }

  c.source = modes.path.string();
  c.line = static_cast<int>(*row + 2);
  c.mode.axis = *axis;
  const auto num = [&](std::size_t k) { return csv_number(modes, *row, cols[k]); };
  c.mode.root = {num(1), num(2)};
  c.mode.ratios = {std::complex<double>{num(3), num(4)}, {num(5), num(6)}, {1.0, 0.0}};
  const std::string mode_name =
      has_names ? linear::describe_mode(modes.rows[*row][name_col], modes.rows[*row][mode_col])
               : modes.rows[*row][mode_col];
  const double V = num(0);

  const CsvFile aero = read_csv(folder / "aero.csv", "--case", kSweepCaseFolder);
  const std::size_t av = require_column(aero, "V", ""), aa = require_column(aero, "alpha_deg", "");
  std::optional<double> alpha;
  for (std::size_t i = 0; i < aero.rows.size() && !alpha; ++i)
    if (std::abs(csv_number(aero, i, av) - V) <= kSpeedTolerance) alpha = csv_number(aero, i, aa);
  if (!alpha)
    throw InputError(aero.path.string(), 0, "V",
                     fmt::format("no row at V = {} m/s (modes.csv has one)", V));

  c.title = fmt::format("{} - {} mode {} at V = {} m/s", case_title(case_dir),
                        axis_word(*axis), mode_name, V);
  c.options = default_frame_options(c.mode, *alpha, std::nullopt, c.drawing.length_m);
  c.notes.push_back(fmt::format("from {} line {}; trim {} deg from aero.csv", c.source, c.line,
                                fmt::format("{:.4g}", *alpha)));
  if (!c.drawing.description.empty()) c.notes.push_back(c.drawing.description);
  return c;
}

void run_modeplot_command(const ModeplotRequest& r, std::ostream& out) {
  const bool from_cards = r.cards.has_value();
  const bool from_case = r.case_dir.has_value() || r.mode.has_value() || r.speed.has_value();
  if (from_cards == from_case)
    throw InputError("modeplot", 0, from_cards ? "--case" : "--cards",
                     "expected either a card deck (CALBALM / CALBLM2 input) or --case DIR "
                     "--mode NAME --speed V");
  std::optional<ModeAxis> axis;
  if (r.axis) axis = parse_axis(*r.axis);

  std::vector<ModeplotCase> cases;
  fs::path default_folder;
  std::string default_stem;
  if (from_cards) {
    const fs::path deck(*r.cards);
    if (!axis) {
      const std::string n = lower(deck.filename().string());
      if (n.find("calbalm") != std::string::npos) axis = ModeAxis::longitudinal;
      else if (n.find("calblm2") != std::string::npos) axis = ModeAxis::lateral;
      else
        throw InputError(deck.string(), 0, "--axis",
                         "a CALBALM / CALBLM2 deck does not say which program reads it: pass "
                         "--axis longitudinal (CALBALM) or lateral (CALBLM2), or name the "
                         "file *calbalm* or *calblm2*");
    }
    CardPhiUnit phi = CardPhiUnit::deg_per_deg;
    if (r.card_phi_unit) {
      if (*r.card_phi_unit == "rad/deg") phi = CardPhiUnit::rad_per_deg;
      else if (*r.card_phi_unit != "deg/deg")
        throw InputError("--card-phi", 0, "--card-phi",
                         fmt::format("expected deg/deg (as CALBLM2 reads card 2) or rad/deg "
                                     "(tape 8's number), got '{}'",
                                     *r.card_phi_unit));
    }
    cases = read_mode_cards(read_text(deck), deck.string(), *axis, phi);
    default_stem = safe_stem(deck.stem().string());
    default_folder = fs::path("kytoon-results") / default_stem;
  } else {
    if (!r.case_dir || !r.mode || !r.speed)
      throw InputError("modeplot", 0, !r.case_dir ? "--case" : !r.mode ? "--mode" : "--speed",
                       "a mode of a sweep needs --case DIR, --mode NAME and --speed V");
    if (r.card_phi_unit)
      throw InputError("--card-phi", 0, "--card-phi",
                       "applies to card decks only (modes.csv gives phi/psi in deg/deg)");
    if (!std::isfinite(*r.speed) || !(*r.speed > 0.0))
      throw InputError("command line", 0, "--speed",
                       fmt::format("expected a finite wind speed > 0 m/s, got {}", *r.speed));
    cases.push_back(read_sweep_mode(*r.case_dir, *r.mode, *r.speed, axis));
    // The defaults that depend on the frame count (span, outline frames) follow --frames.
    if (r.frames) {
      auto& c = cases.back();
      c.options = default_frame_options(c.mode, c.options.trim_deg, r.frames, c.drawing.length_m);
    }
    const std::string speed_text = fmt::format("{}", *r.speed);
    // Beside the sweep, not inside it: <sweep>-modeplots/, the case folder in the name.
    fs::path case_dir = fs::path(*r.case_dir).lexically_normal();
    if (case_dir.filename().empty()) case_dir = case_dir.parent_path();
    std::string case_part;
    std::error_code ec;
    const fs::path parent = fs::absolute(case_dir, ec).lexically_normal().parent_path();
    fs::path sweep = case_dir;
    if (result_kind(parent) == ResultKind::sweep) {
      case_part = case_dir.filename().string() + "-";
      sweep = case_dir.has_parent_path() ? case_dir.parent_path() : parent;
    }
    default_stem =
        safe_stem(fmt::format("modeplot-{}{}-V{}", case_part, lower(*r.mode), speed_text));
    default_folder = fs::path(sweep.string() + "-modeplots");
  }
  for (auto& c : cases) apply_overrides(r, c);

  const Target target = output_target(r, default_folder, default_stem);
  check_output_folder(target.folder, ResultKind::modeplot, r.force);

  // Build every scene before writing anything: bad input writes nothing.
  std::vector<render::ModeScene> scenes;
  for (const auto& c : cases) {
    try {
      scenes.push_back(render::build_mode_scene(c.mode, c.options, c.drawing));
    } catch (const std::invalid_argument& e) {
      throw InputError(c.source, c.line, "mode", e.what());
    }
  }
  StagedDirectory staged(target.folder, ResultKind::modeplot, r.force, WriteMode::merge);
  std::ostringstream lines;  // printed once the plots are in place
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const ModeplotCase& c = cases[i];
    const std::string stem =
        cases.size() == 1 ? target.stem : fmt::format("{}-case-{}", target.stem, i + 1);
    const fs::path base = target.folder / stem, staged_base = staged.path() / stem;
    const auto file = [](const fs::path& b, const char* suffix) {
      fs::path f = b;
      f += suffix;
      return f;
    };
    render::ModePlotText text{c.title, c.notes};
    std::vector<std::string> files;
    for (const char* ext : {".png", ".svg"}) {
      render::write_mode_plot(scenes[i], text, file(staged_base, ext));
      files.push_back(file(base, ext).string());
    }
    write_text_file(file(staged_base, "-frames.csv"),
                    frames_csv(scenes[i], file(base, "-frames.csv")));
    files.push_back(file(base, "-frames.csv").string());
    files.push_back(file(base, ".json").string());
    write_text_file(file(staged_base, ".json"), summary_json(c, scenes[i], files));

    const auto& o = c.options;
    lines << fmt::format("{} mode plot{}: {}\n", c.mode.axis == ModeAxis::longitudinal
                                                    ? "longitudinal (CALBALM)"
                                                    : "lateral (CALBLM2)",
                       cases.size() > 1 ? fmt::format(" {} of {}", i + 1, cases.size()) : "",
                       c.title);
    lines << fmt::format("  root {:.6g} {} {:.6g}i 1/s, amplitude {:.6g} deg, trim {:.6g} deg, "
                       "{} frames dt = {:.6g} s{}\n",
                       c.mode.root.real(), c.mode.root.imag() < 0 ? '-' : '+',
                       std::abs(c.mode.root.imag()), o.amplitude_deg, o.trim_deg, o.frames,
                       scenes[i].dt, o.shift ? fmt::format(", shifted {:.4g} m", o.shift_m) : "");
    for (const auto& n : c.notes) lines << "  note: " << n << "\n";
    for (const auto& f : files) lines << "  wrote " << f << "\n";
  }
  staged.commit();
  out << lines.str();
}

}  // namespace kytoon::app
