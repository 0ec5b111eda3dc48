// Parameters of a tethered balloon as in the 1973 report's NAMELISTs LONGDTA and LATDATA
// (NASA report "Computer programs for calculating and plotting the stability characteristics
// of a balloon tethered in a wind", sections "Input Required for ... Stability Program").
//
// The defaults are the report's DATA statements: the LRC balloon, reference configuration,
// in SI units (the printed NAMELIST, SHR = 0.38). Distances are measured from the aerodynamic
// reference point with the sign conventions of the report's figure 2 (see docs/frames.md).
// Names are kept exactly as the report spells them so that card decks read unchanged.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace kytoon::models {

struct BalloonParameters {
  // Constant increments and dynamic derivatives (longitudinal), about the reference point
  // unless said otherwise. Rate derivatives are per unit of (rate * CBAR / (2 V)).
  double CDINS = 0.010;   // constant increment of C_D (instrument package), -
  double CLAD = 0.089;    // C_L,alphadot, lift alpha-rate derivative, -
  double CLQR = 0.685;    // C_Lq,R, lift pitch-rate derivative about the reference point, -
  double CMADR = -0.026;  // C_m,alphadot,R, moment alpha-rate derivative about ref. point, -
  double CMQR = -0.189;   // C_mq,R, moment pitch-rate derivative about the reference point, -
  double DELCD = 0.0;     // Delta C_D, constant increment about the c.m. (parameter studies), -
  double DELCDA = 0.0;    // Delta C_D,alpha, per rad
  double DELCL = 0.0;     // Delta C_L, -
  double DELCLA = 0.0;    // Delta C_L,alpha, per rad
  double DELCM = 0.0;     // Delta C_m (LATDATA spells it DELCLM), -
  double DELCMA = 0.0;    // Delta C_m,alpha, per rad
  double CDU = 0.0;       // C_D,u = dC_D/d(u/V), -
  double CLU = 0.0;       // C_L,u = dC_L/d(u/V), -
  double CMUR = 0.0;      // C_m,u,R = dC_m,R/d(u/V) about the reference point, -

  // Constant increments of the lateral derivatives about the c.m. (LATDATA only).
  double DELCLB = 0.0;    // Delta C_l,beta, per rad
  double DELCLBD = 0.0;   // Delta C_l,betadot, -
  double DELCLP = 0.0;    // Delta C_lp, -
  double DELCLR = 0.0;    // Delta C_lr, -
  double DELCNB = 0.0;    // Delta C_n,beta, per rad
  double DELCNBD = 0.0;   // Delta C_n,betadot, -
  double DELCNP = 0.0;    // Delta C_np, -
  double DELCNR = 0.0;    // Delta C_nr, -
  double DELCYB = 0.0;    // Delta C_Y,beta, per rad
  double DELCYBD = 0.0;   // Delta C_Y,betadot, -
  double DELCYP = 0.0;    // Delta C_Yp, -
  double DELCYR = 0.0;    // Delta C_Yr, -
  double RATIOKY = 1.0;   // factor on the computed lateral tether spring k_yy, -

  // Reference geometry, masses and inertias.
  double S = 7.04;        // reference area, (volume)^(2/3), m^2
  double CBAR = 7.64;     // reference length (hull length), m
  double YYOI = 171.0;    // I_y, pitch inertia about the c.m. incl. apparent inertia, kg m^2
  double XXOI = 16.1;     // I_xx, roll inertia about the c.m. (body axes, alpha=0), kg m^2
  double ZZOI = 164.0;    // I_zz, yaw inertia about the c.m. (body axes, alpha=0), kg m^2
  double TMASS = 14.2;    // m_T, mass of structure and contained gas, kg
  double AXMASS = 5.11;   // m_x,a, apparent mass along body X (alpha=0), kg
  double AYMASS = 23.9;   // m_y,a, apparent mass along body Y (alpha=0), kg
  double AZMASS = 23.9;   // m_z,a, apparent mass along body Z (alpha=0), kg
  double WTS = 108.0;     // W_s, structural weight, N
  double BUOY = 190.0;    // B, buoyancy force, N

  // Locations relative to the reference point (figure 2), m.
  double BHR = 0.0;       // h_br, to centre of buoyancy, + below
  double BLR = 2.15;      // l_br, to centre of buoyancy, + forward
  double SHR = 0.38;      // h_sr, to structural c.m., + below
  double SLR = -0.66;     // l_sr, to structural c.m., + aft
  double CGH = 0.109;     // h_cg, to the c.m., + below
  double CGL = 1.10;      // l_cg, to the c.m., + forward
  double TLR = 3.44;      // l_tr, to the tether attachment (bridle confluence), + forward
  double TTR = 3.82;      // t_tr, to the tether attachment, + below

  // Tether cable and air.
  double CLC = 61.0;      // l_c, cable length, m
  double CDIAM = 0.0141;  // d_c, cable diameter, m
  double CDC = 1.17;      // C_Dc, cable drag coefficient on diameter, -
  double WC = 0.343;      // w_c, cable weight per unit length, N/m
  double RHO = 1.225;     // rho, air density (balloon and cable), kg/m^3

  // Wind-speed sweep (the main program's DATA: 104 speeds from 0.5 m/s in 0.5 m/s steps).
  double VMIN = 0.5;      // first wind speed, m/s
  double DELV = 0.5;      // wind-speed increment, m/s
  int NVEL = 104;         // number of wind speeds, -
};

// Which NAMELIST group a variable belongs to.
enum NamelistGroup : unsigned { kLongdta = 1u, kLatdata = 2u, kBoth = 3u };

// The values a variable may take (docs/parameters.md, "Limits"): finite, in [min, max], or
// (min, max] when min_open (a length, area, mass ... that must be positive). The bounds are
// wide: they only refuse values that would make the models meaningless or their work
// unbounded (a hull of 1 km^2, a coefficient increment of 1e6).
struct ParameterRange {
  double min = 0.0, max = 0.0;
  bool min_open = false;  // true: min itself is refused
  std::string_view what;  // "a reference area", for messages
};

struct ParameterInfo {
  std::string_view name;     // NAMELIST spelling, upper case
  std::variant<double BalloonParameters::*, int BalloonParameters::*> member;
  std::string_view unit;     // SI unit, "-" for dimensionless
  std::string_view meaning;  // one line, as in the report's tables
  unsigned groups;           // NamelistGroup bits
  ParameterRange range;      // the values it may take
};

// Largest number of wind speeds of a sweep (NVEL, or an explicit list): a sweep's work and
// output grow in proportion to it; a 1000-speed sweep is well inside it.
inline constexpr int kMaxSpeeds = 10000;

// Largest wind speed any input may give, m/s (ten times a hurricane's; the models of a
// tethered balloon mean nothing far below it).
inline constexpr double kMaxWindSpeed = 1000.0;

// Empty if `value` is a valid value of `info`, else what was expected, e.g. "expected a
// reference area in (0, 10000] m^2, got 1e+06" (an integer variable must be integral).
std::string check_parameter_value(const ParameterInfo& info, double value);

// Every variable of both NAMELISTs, in LONGDTA order then the LATDATA-only ones.
std::span<const ParameterInfo> parameter_table();

// Case-insensitive lookup; accepts the LATDATA alias DELCLM for DELCM. nullptr if unknown.
const ParameterInfo* find_parameter(std::string_view name);

// The known name closest to `name` (edit distance), for "did you mean" messages.
std::string nearest_parameter_name(std::string_view name);

// Reads or writes a parameter by its table entry (integers are converted).
double get_parameter(const BalloonParameters& p, const ParameterInfo& info);
void set_parameter(BalloonParameters& p, const ParameterInfo& info, double value);

// Edit distance between two ASCII strings, case-insensitive (used for suggestions).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The nearest of `candidates` to `word` by edit distance (empty if none given).
std::string nearest_word(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace kytoon::models
