#include "models/balloon_parameters.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <type_traits>
#include <string>

namespace kytoon::models {
namespace {

using P = BalloonParameters;

// Ranges (docs/parameters.md, "Limits").
constexpr ParameterRange kCoefficient{-100.0, 100.0, false, "an aerodynamic coefficient or increment"};
constexpr ParameterRange kSpringFactor{0.0, 100.0, false, "a factor"};
constexpr ParameterRange kArea{0.0, 1e4, true, "a reference area"};
constexpr ParameterRange kHullLength{0.0, 1000.0, true, "a reference length"};
constexpr ParameterRange kInertia{0.0, 1e10, true, "a moment of inertia"};
constexpr ParameterRange kMass{0.0, 1e6, true, "a mass"};
constexpr ParameterRange kApparentMass{0.0, 1e6, false, "an apparent mass"};
constexpr ParameterRange kForce{0.0, 1e8, false, "a force"};
constexpr ParameterRange kPosition{-1000.0, 1000.0, false, "a distance from the reference point"};
constexpr ParameterRange kCableLength{0.0, 1e5, true, "a cable length"};
constexpr ParameterRange kCableDiameter{0.0, 1.0, true, "a cable diameter"};
constexpr ParameterRange kCableDrag{0.0, 10.0, true, "a cable drag coefficient"};
constexpr ParameterRange kCableWeight{0.0, 1e5, true, "a cable weight per length"};
constexpr ParameterRange kDensity{0.0, 10.0, true, "an air density"};
constexpr ParameterRange kSpeed{0.0, kMaxWindSpeed, true, "a wind speed"};
constexpr ParameterRange kSpeedStep{0.0, kMaxWindSpeed, true, "a wind-speed increment"};
constexpr ParameterRange kSpeedCount{1.0, kMaxSpeeds, false, "an integer number of wind speeds"};

constexpr std::array kTable = {
    ParameterInfo{"CDINS", &P::CDINS, "-", "constant increment of C_D (instrument package)", kBoth, kCoefficient},
    ParameterInfo{"CLAD", &P::CLAD, "-", "lift alpha-rate derivative C_L,alphadot", kLongdta, kCoefficient},
    ParameterInfo{"CLQR", &P::CLQR, "-", "lift pitch-rate derivative about the reference point", kLongdta, kCoefficient},
    ParameterInfo{"CMADR", &P::CMADR, "-", "moment alpha-rate derivative about the reference point", kLongdta, kCoefficient},
    ParameterInfo{"CMQR", &P::CMQR, "-", "moment pitch-rate derivative about the reference point", kLongdta, kCoefficient},
    ParameterInfo{"DELCD", &P::DELCD, "-", "constant increment of C_D about the c.m.", kBoth, kCoefficient},
    ParameterInfo{"DELCDA", &P::DELCDA, "1/rad", "constant increment of C_D,alpha", kLongdta, kCoefficient},
    ParameterInfo{"DELCL", &P::DELCL, "-", "constant increment of C_L", kBoth, kCoefficient},
    ParameterInfo{"DELCLA", &P::DELCLA, "1/rad", "constant increment of C_L,alpha", kLongdta, kCoefficient},
    ParameterInfo{"DELCM", &P::DELCM, "-", "constant increment of C_m about the c.m. (LATDATA: DELCLM)", kBoth, kCoefficient},
    ParameterInfo{"DELCMA", &P::DELCMA, "1/rad", "constant increment of C_m,alpha", kLongdta, kCoefficient},
    ParameterInfo{"CDU", &P::CDU, "-", "C_D,u = dC_D/d(u/V)", kLongdta, kCoefficient},
    ParameterInfo{"CLU", &P::CLU, "-", "C_L,u = dC_L/d(u/V)", kLongdta, kCoefficient},
    ParameterInfo{"CMUR", &P::CMUR, "-", "C_m,u about the reference point", kLongdta, kCoefficient},
    ParameterInfo{"DELCLB", &P::DELCLB, "1/rad", "constant increment of C_l,beta", kLatdata, kCoefficient},
    ParameterInfo{"DELCLBD", &P::DELCLBD, "-", "constant increment of C_l,betadot", kLatdata, kCoefficient},
    ParameterInfo{"DELCLP", &P::DELCLP, "-", "constant increment of C_lp", kLatdata, kCoefficient},
    ParameterInfo{"DELCLR", &P::DELCLR, "-", "constant increment of C_lr", kLatdata, kCoefficient},
    ParameterInfo{"DELCNB", &P::DELCNB, "1/rad", "constant increment of C_n,beta", kLatdata, kCoefficient},
    ParameterInfo{"DELCNBD", &P::DELCNBD, "-", "constant increment of C_n,betadot", kLatdata, kCoefficient},
    ParameterInfo{"DELCNP", &P::DELCNP, "-", "constant increment of C_np", kLatdata, kCoefficient},
    ParameterInfo{"DELCNR", &P::DELCNR, "-", "constant increment of C_nr", kLatdata, kCoefficient},
    ParameterInfo{"DELCYB", &P::DELCYB, "1/rad", "constant increment of C_Y,beta", kLatdata, kCoefficient},
    ParameterInfo{"DELCYBD", &P::DELCYBD, "-", "constant increment of C_Y,betadot", kLatdata, kCoefficient},
    ParameterInfo{"DELCYP", &P::DELCYP, "-", "constant increment of C_Yp", kLatdata, kCoefficient},
    ParameterInfo{"DELCYR", &P::DELCYR, "-", "constant increment of C_Yr", kLatdata, kCoefficient},
    ParameterInfo{"RATIOKY", &P::RATIOKY, "-", "factor on the computed lateral tether spring k_yy", kLatdata, kSpringFactor},
    ParameterInfo{"S", &P::S, "m^2", "reference area, (volume)^(2/3)", kBoth, kArea},
    ParameterInfo{"CBAR", &P::CBAR, "m", "reference length (hull length)", kBoth, kHullLength},
    ParameterInfo{"YYOI", &P::YYOI, "kg m^2", "pitch inertia about the c.m. incl. apparent inertia", kLongdta, kInertia},
    ParameterInfo{"XXOI", &P::XXOI, "kg m^2", "roll inertia about the c.m., body axes at alpha = 0", kLatdata, kInertia},
    ParameterInfo{"ZZOI", &P::ZZOI, "kg m^2", "yaw inertia about the c.m., body axes at alpha = 0", kLatdata, kInertia},
    ParameterInfo{"TMASS", &P::TMASS, "kg", "mass of balloon structure and contained gas", kBoth, kMass},
    ParameterInfo{"AXMASS", &P::AXMASS, "kg", "apparent mass along body X, alpha = 0", kLongdta, kApparentMass},
    ParameterInfo{"AYMASS", &P::AYMASS, "kg", "apparent mass along body Y, alpha = 0", kLatdata, kApparentMass},
    ParameterInfo{"AZMASS", &P::AZMASS, "kg", "apparent mass along body Z, alpha = 0", kLongdta, kApparentMass},
    ParameterInfo{"WTS", &P::WTS, "N", "structural weight of balloon", kBoth, kForce},
    ParameterInfo{"BUOY", &P::BUOY, "N", "buoyancy force", kBoth, kForce},
    ParameterInfo{"BHR", &P::BHR, "m", "reference point to centre of buoyancy, + below", kBoth, kPosition},
    ParameterInfo{"BLR", &P::BLR, "m", "reference point to centre of buoyancy, + forward", kBoth, kPosition},
    ParameterInfo{"SHR", &P::SHR, "m", "reference point to structural c.m., + below", kBoth, kPosition},
    ParameterInfo{"SLR", &P::SLR, "m", "reference point to structural c.m., + aft", kBoth, kPosition},
    ParameterInfo{"CGH", &P::CGH, "m", "reference point to the c.m., + below", kBoth, kPosition},
    ParameterInfo{"CGL", &P::CGL, "m", "reference point to the c.m., + forward", kBoth, kPosition},
    ParameterInfo{"TLR", &P::TLR, "m", "reference point to tether attachment, + forward", kBoth, kPosition},
    ParameterInfo{"TTR", &P::TTR, "m", "reference point to tether attachment, + below", kBoth, kPosition},
    ParameterInfo{"CLC", &P::CLC, "m", "length of tether cable", kBoth, kCableLength},
    ParameterInfo{"CDIAM", &P::CDIAM, "m", "diameter of tether cable", kBoth, kCableDiameter},
    ParameterInfo{"CDC", &P::CDC, "-", "cable drag coefficient on diameter", kBoth, kCableDrag},
    ParameterInfo{"WC", &P::WC, "N/m", "cable weight per unit length", kBoth, kCableWeight},
    ParameterInfo{"RHO", &P::RHO, "kg/m^3", "air density", kBoth, kDensity},
    ParameterInfo{"VMIN", &P::VMIN, "m/s", "first wind speed", kBoth, kSpeed},
    ParameterInfo{"DELV", &P::DELV, "m/s", "wind-speed increment", kBoth, kSpeedStep},
    ParameterInfo{"NVEL", &P::NVEL, "-", "number of wind speeds", kBoth, kSpeedCount},
};

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) ==
                  std::toupper(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::span<const ParameterInfo> parameter_table() { return kTable; }

const ParameterInfo* find_parameter(std::string_view name) {
  if (iequal(name, "DELCLM")) name = "DELCM";
  for (const auto& info : kTable)
    if (iequal(info.name, name)) return &info;
  return nullptr;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::toupper(static_cast<unsigned char>(a[i - 1])) ==
                        std::toupper(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest_word(std::string_view word, std::span<const std::string_view> candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (auto c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = std::string(c);
    }
  }
  return best;
}

std::string nearest_parameter_name(std::string_view name) {
  std::vector<std::string_view> names;
  for (const auto& info : kTable) names.push_back(info.name);
  names.push_back("DELCLM");
  return nearest_word(name, names);
}

std::string check_parameter_value(const ParameterInfo& info, double value) {
  const ParameterRange& r = info.range;
  const bool integer = std::holds_alternative<int BalloonParameters::*>(info.member);
  const std::string unit = info.unit == "-" ? "" : fmt::format(" {}", info.unit);
  const std::string expected =
      fmt::format("expected {} in {}{}, {}]{}", r.what, r.min_open ? "(" : "[",
                  fmt::format("{:g}", r.min), fmt::format("{:g}", r.max), unit);
  if (!std::isfinite(value)) return fmt::format("{}, got {}", expected, value);
  if (integer && value != std::floor(value)) return fmt::format("{}, got {:g}", expected, value);
  if (value < r.min || (r.min_open && value == r.min) || value > r.max) {
    const bool cable = info.name == "WC" || info.name == "CDC" || info.name == "CDIAM";
    return fmt::format("{}, got {:g}{}", expected, value,
                       cable && value <= 0.0 ? " (report limitation 5)" : "");
  }
  return {};
}

double get_parameter(const BalloonParameters& p, const ParameterInfo& info) {
  return std::visit(
      [&](auto member) -> double { return static_cast<double>(p.*member); }, info.member);
}

void set_parameter(BalloonParameters& p, const ParameterInfo& info, double value) {
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(p.*member)>;
        if constexpr (std::is_integral_v<T>) {
          // Out of the integer's range (or NaN): the nearest bound, which the range check
          // of the case then refuses; a plain conversion would be undefined.
          constexpr double lo = static_cast<double>(std::numeric_limits<T>::min());
          constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
          p.*member = std::isnan(value) ? std::numeric_limits<T>::min()
                      : value <= lo     ? std::numeric_limits<T>::min()
                      : value >= hi     ? std::numeric_limits<T>::max()
                                        : static_cast<T>(value);
        } else {
          p.*member = static_cast<T>(value);
        }
      },
      info.member);
}

}  // namespace kytoon::models
