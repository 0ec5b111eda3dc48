// `kytoon modeplot`: mode-shape plots as the report's programs CALBALM (longitudinal) and
// CALBLM2 (lateral) draw them, from a card deck in their input format or from one mode of a
// `kytoon sweep` result. Composition only: render/mode_shape.h builds and draws the scene.
//
// Card decks (the report's "Description of Input Data"): four 80-column cards per case,
// several cases stacked:
//   card 1 (8A10)   identification, columns 1-80
//   card 2 (8F10.0) ROOTR ROOTI, then XREAL XIMAG ZREAL ZIMAG TREAL TIMAG (CALBALM: x/theta,
//                   z/theta in m/deg, theta normally 1, 0) or YREAL YIMAG PREAL PIMAG SREAL
//                   SIMAG (CALBLM2: y/psi in m/deg, phi/psi, psi normally 1, 0)
//   card 3 (8F10.0) AMPL (theta or psi at t = 0, deg), TRIMA (deg), TIME (dt = 0.0625*TIME s),
//                   XSHIFT (inches of the report's 11 ft/in plot); fields 5-8 are not read
//   card 4 (20I4)   NFRM, ISHIFT (0: shift frames), MODBAL, INIMOD; fields 5-20 not read
// A field of blanks is 0; blanks around a number are ignored (BN); a number split by blanks,
// a character outside the field's format or a line longer than 80 columns is an error that
// names the card, the field, its columns and the variable.
//
// phi/psi on card 2 of CALBLM2: the card description says "nondimensional", and the listing
// multiplies PREAL, PIMAG by psi in radians (PM = AMPL*DEGRAD*|P|...), so the card expects
// phi/psi in rad/rad = deg/deg. Tape 8 of STBLTY2 prints phi/psi in rad/deg (under a DEG/DEG
// heading), and the report's sample card carries that number (.003732 -.015992 =
// 0.2138 - 0.9162i deg/deg times pi/180): read as CALBLM2 reads it, the sample's roll is
// drawn 57.3 times too small. `card_phi_unit = "rad/deg"` reads tape-8 numbers correctly.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "app/mode_at_speed.h"
#include "render/balloon_outline.h"
#include "render/mode_shape.h"

namespace kytoon::app {

struct ModeplotRequest {
  std::optional<std::string> cards;     // a card deck in the CALBALM / CALBLM2 input format
  std::optional<std::string> case_dir;  // or a sweep result folder, with mode and speed
  std::optional<std::string> mode;      // mode name of modes.csv, e.g. long-1, lat-2
  std::optional<double> speed;          // wind speed of the row, m/s
  // longitudinal|lateral. With case_dir default from the mode name prefix long-/lat-; with
  // cards default from the file name (calbalm: longitudinal, calblm2: lateral).
  std::optional<std::string> axis;
  std::optional<std::string> out;       // output folder (existing, or ending in /) or file stem
  std::optional<double> amplitude_deg;  // overrides AMPL, deg
  std::optional<double> time_scale;     // overrides TIME (dt = 0.0625*TIME s)
  std::optional<int> frames;            // overrides NFRM
  // Unit of phi/psi on card 2 of a lateral deck: "deg/deg" (default: as CALBLM2 reads it)
  // or "rad/deg" (the number tape 8 prints).
  std::optional<std::string> card_phi_unit;
  bool force = false;  // may replace a kytoon result of another kind in the output folder
};

// One plot to draw.
struct ModeplotCase {
  std::string title;   // identification card, trailing blanks removed
  std::string source;  // file of the card deck or of modes.csv
  int line = 0;        // line of card 1 or of the modes.csv row
  render::ModeVector mode;
  render::ModeFrameOptions options;
  std::vector<std::string> notes;  // remarks printed under the plot's header
  // The balloon drawn: the listings' for a card deck; for a sweep's mode the case's
  // (its hull table, or the LRC drawing scaled to its CBAR and S).
  render::BalloonDrawing drawing = render::reference_drawing();
  // A sweep's mode at a speed between its rows: the solution there (app/mode_at_speed.h).
  std::optional<ModeAtSpeed> solved;
};

enum class CardPhiUnit { deg_per_deg, rad_per_deg };

// Reads a CALBALM (longitudinal) or CALBLM2 (lateral) deck. `file` names the source in
// messages. Throws InputError(file, line, "card N field K NAME (columns a-b)", expected).
std::vector<ModeplotCase> read_mode_cards(std::string_view text, const std::string& file,
                                          render::ModeAxis axis,
                                          CardPhiUnit phi_unit = CardPhiUnit::deg_per_deg);

// One mode of a sweep result: DIR/<axis>/modes.csv (the row of `mode` at `speed`) and the
// trim angle of DIR/<axis>/aero.csv, with frame options chosen by default_frame_options.
// A speed between two rows of the mode is solved there (solve_mode_between_rows, noted in
// `notes` and `solved`); a speed outside the mode's rows is refused. The drawing is the
// case's (summary.json: its parameters and hull table). Throws InputError naming the file
// and the modes or speeds available.
ModeplotCase read_sweep_mode(const std::filesystem::path& case_dir, const std::string& mode,
                             double speed, std::optional<render::ModeAxis> axis);

// Defaults for a mode without cards 3 and 4: the report's amplitudes (7 deg of theta,
// 12 deg of psi), reduced so that no angle exceeds 15 deg and no translation 12 m over the
// frames; oscillatory modes: 9 frames spanning one period, shifted by 1.1 hull lengths (as
// the lateral sample); real roots: 10 frames spanning 3 time constants when decaying (2
// when growing), superposed, outline at the first and the last.
render::ModeFrameOptions default_frame_options(const render::ModeVector& mode, double trim_deg,
                                               std::optional<int> frames = std::nullopt,
                                               double hull_length_m = 25.0 * render::kMetresPerFoot);

// Runs the request: one PNG, SVG, frame table (-frames.csv) and summary (.json) per case,
// staged and moved into the output folder only when every plot was drawn; prints what it
// wrote to `out`. The output folder is `--out` (a folder, or a file stem in its folder),
// by default kytoon-results/<deck name>/ for a deck and <sweep folder>-modeplots/ beside a
// sweep for --case (never inside the sweep, whose next run replaces it whole); it must be
// new, empty or hold earlier mode plots (docs/outputs.md), which are kept unless a plot of
// the same name replaces them. Throws InputError (exit 2) or NumericalError (exit 1).
void run_modeplot_command(const ModeplotRequest& r, std::ostream& out);

}  // namespace kytoon::app
