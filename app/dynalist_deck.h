// DYNALIST II decks, read as the manual (Section IV) writes them: a title card, then pairs of
// NAMELIST groups, each pair a $START group and the group its NTYPE calls for ($COMPO for
// NTYPE=1, $EDITT for 2, $SYN for 3, $SHAKE for 4), until $START NTYPE=5; several such cases
// may be stacked in one file. A group is `$NAME` followed by items and closed by `$END` or
// `$` (also `&NAME ... &END` or `/`).
//
// Items: `X=v`, `X(i)=a,b,...` and `X(i,j)=a,b,...`; a list fills consecutive elements from
// the named one (a matrix column by column: down the column, then on at the top of the next
// one); an empty item (`PHASE(1)=,.17,...`) leaves its element as it was; FORTRAN literals
// (1, 1., .5, 0.1E+01, 1.D0). Every group starts from the defaults below (IFOUT keeps its
// last value, as the manual says). ISYMM / ISYMC / ISYMK = 1 mirror the given upper triangle
// of AMASS / DAMP / STIFF.
//
// The reader is strict: an unknown name ("did you mean" the nearest known one), an integer
// variable given a real, an index outside the variable's size, a list running past its end,
// a count that does not match, a group out of place: InputError naming file, line and
// variable, before anything is computed.
//
// Names are the manual's (Section IV): NCON, AMW, PSD (its directory misprints NCONS, MW,
// PDS). Names assigned in any order are resolved at the group's end, when the counts are
// known: AMASS, DAMP and STIFF are n x n with n = NCON + NRIGS + NFREE, PHI NU x n; in
// $EDITT, column i of MODES holds the NMODE2(i) modes kept of component i (a list may not run
// past NMODE2(i)); in $SYN, G has NROWG rows. INTEGER variables (NTYPE IFOUT NEWTAP IRESP IGEN
// NU NCON NRIGS NFREE ISYMM ISYMC ISYMK NMODE2 MODES NCOMP NROWG KDEP MORE NAXLE LAXLE NLOOK
// LOOK NSTEP KIND NPSD ISIN IPLOT NPLOT) take integer literals only. Each group is checked
// on its own: the counts that every use needs (IGEN = 0: NU >= 1 and n >= 1; $SHAKE: NAXLE,
// NLOOK, OMIN < OMAX, NSTEP; ...), every element of LAXLE, LOOK, KDEP, PRENAM, PSD, CYCLS and
// of the MODES lists given, flags in their ranges, CYCLS ascending and bounding OMIN..OMAX,
// no PSD and sinusoidal input in one call.
//
// Left to the runner, because they need the component data file or the assembled system:
// NMODE2's length against the components on file, NMODE2(i) and MODES(k,i) against the modes
// of component i, PRENAM against the names on file, G's columns and KDEP against the
// system's uncoupled coordinates, LAXLE and LOOK against its u-coordinates, MORE and the
// $SHAKE MODES against the number of system modes, and the rail vehicle data of IGEN != 0
// (models::generate_car / generate_truck check them).
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "models/rail_vehicle.h"

namespace kytoon::app::dynalist {

// Bounds of the reader, checked before anything is allocated. They keep an input from asking
// for absurd amounts of memory or time; the 1973 program's limits (25 component coordinates,
// NROWG 25, NAXLE 100, ...) do not apply.
inline constexpr int kMaxCoordinates = 2000;          // NU; NCON + NRIGS + NFREE of a component
inline constexpr int kMaxSystemCoordinates = 20000;   // NROWG, NAXLE, NLOOK; G's columns; the
                                                      // values of KDEP, LAXLE and LOOK
inline constexpr int kMaxModes = 2 * kMaxSystemCoordinates;  // MORE and the mode numbers
inline constexpr int kMaxComponents = 1000;           // NCOMP; the length of NMODE2
inline constexpr long kMaxMatrixElements = 4'000'000; // G's NROWG x columns (dense, 32 MB)
inline constexpr int kMaxPsdPoints = 10000;           // NPSD
inline constexpr int kMaxFrequencySteps = 100000;     // NSTEP
inline constexpr double kMaxPlotSize = 100;           // SIZE (inches)

// $COMPO: one component (Segment 1).
struct Compo {
  int line = 0;               // line of the group's first card
  double comnam = 0;          // COMNAM: the component's name (F6.2 number)
  int igen = 0;               // IGEN: 0 matrices given; 1 generate a car; 2 a truck
  int nu = 0;                 // NU: physical u-coordinates (rows of PHI)
  int ncon = 0;               // NCON: constraint p-coordinates (first)
  int nrigs = 0;              // NRIGS: rigid-body p-coordinates (next)
  int nfree = 0;              // NFREE: free p-coordinates (last)
  // With IGEN = 0: n x n with n = NCON + NRIGS + NFREE (mirrored when ISYMx = 1), and PHI
  // NU x n. With IGEN != 0: empty (the generator makes them; NU = NFREE = 14 or 6).
  Eigen::MatrixXd amass, damp, stiff, phi;
  models::RailVehicleParameters rail;  // VELO ... ASYMM (used when IGEN != 0)
};

// $EDITT: truncation of the component data file's components (Segment 2).
struct Editt {
  int line = 0;
  std::vector<int> nmode2;              // NMODE2(i): modes kept of the i-th component on file
  std::vector<std::vector<int>> modes;  // MODES(1..NMODE2(i), i), 1-based mode numbers
  std::vector<int> nmode2_lines;        // line of each NMODE2 element (for messages)
};

// $SYN: synthesis (Segment 3).
struct Syn {
  int line = 0;
  int ncomp = 0;                 // NCOMP
  std::vector<double> prenam;    // PRENAM(1..NCOMP): component names, in assembly order
  int nrowg = 0;                 // NROWG
  // G: NROWG rows; as many columns as the highest column given (the runner checks it
  // against the system's uncoupled u-coordinates and pads with zeros).
  Eigen::MatrixXd g;
  std::vector<int> kdep;         // KDEP(1..NROWG): dependent p-coordinates, 1-based
};

// $SHAKE: frequency response (Segment 4).
struct Shake {
  int line = 0;
  int more = 0;                  // MORE: system modes kept (0: all)
  std::vector<int> modes;        // MODES(1..MORE), 1-based
  int naxle = 0;                 // NAXLE
  std::vector<int> laxle;        // LAXLE(1..NAXLE): forced u-coordinates, 1-based
  int nlook = 0;                 // NLOOK
  std::vector<int> look;         // LOOK(1..NLOOK): observed u-coordinates, 1-based
  int igen = 0;                  // IGEN: forces from the generated rail components
  std::vector<double> forc0, forc1, forc2, phase;  // NAXLE each (zeros where not given)
  double omin = 0, omax = 0;     // OMIN, OMAX (Hz)
  int nstep = 0;                 // NSTEP: divisions of the log-frequency range
  int kind = 2;                  // KIND: 0 displacement, 1 velocity, 2 acceleration
  int npsd = 0;                  // NPSD
  std::vector<double> psd, cycls;  // PSD, CYCLS (Hz): NPSD each
  int isin = 0;                  // ISIN
  double hite = 0, hertz = 0;    // HITE, HERTZ (Hz)
  int iplot = 0;                 // IPLOT
  std::vector<int> nplot;        // NPLOT(1..NLOOK) (zeros where not given)
  double size = 11;              // SIZE (inches)
};

// One $START group and the group it calls (nothing for NTYPE = 5).
struct Step {
  int line = 0;      // line of $START
  int ntype = 0;     // NTYPE: 1..5
  int ifout = 0;     // IFOUT (kept from the previous $START when not given)
  int newtap = 0;    // NEWTAP (0 when not given)
  int iresp = 0;     // IRESP (0 when not given)
  std::variant<std::monostate, Compo, Editt, Syn, Shake> group;
};

struct Case {
  int line = 0;              // line of the title card
  std::string title;         // columns 1-80 of the title card, trimmed
  std::vector<Step> steps;   // the last one has NTYPE = 5
};

// Parses a deck. `file` names the source in messages. The text must be UTF-8 (titles reach
// JSON summaries and plot labels). Throws InputError (file, line, variable, what was
// expected).
std::vector<Case> read_deck(std::string_view text, const std::string& file);

}  // namespace kytoon::app::dynalist
