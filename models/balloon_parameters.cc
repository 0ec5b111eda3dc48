#include "models/balloon_parameters.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>

namespace kytoon::models {
namespace {

using P = BalloonParameters;

constexpr std::array kTable = {
    ParameterInfo{"CDINS", &P::CDINS, "-", "constant increment of C_D (instrument package)", kBoth},
    ParameterInfo{"CLAD", &P::CLAD, "-", "lift alpha-rate derivative C_L,alphadot", kLongdta},
    ParameterInfo{"CLQR", &P::CLQR, "-", "lift pitch-rate derivative about the reference point", kLongdta},
    ParameterInfo{"CMADR", &P::CMADR, "-", "moment alpha-rate derivative about the reference point", kLongdta},
    ParameterInfo{"CMQR", &P::CMQR, "-", "moment pitch-rate derivative about the reference point", kLongdta},
    ParameterInfo{"DELCD", &P::DELCD, "-", "constant increment of C_D about the c.m.", kBoth},
    ParameterInfo{"DELCDA", &P::DELCDA, "1/rad", "constant increment of C_D,alpha", kLongdta},
    ParameterInfo{"DELCL", &P::DELCL, "-", "constant increment of C_L", kBoth},
    ParameterInfo{"DELCLA", &P::DELCLA, "1/rad", "constant increment of C_L,alpha", kLongdta},
    ParameterInfo{"DELCM", &P::DELCM, "-", "constant increment of C_m about the c.m. (LATDATA: DELCLM)", kBoth},
    ParameterInfo{"DELCMA", &P::DELCMA, "1/rad", "constant increment of C_m,alpha", kLongdta},
    ParameterInfo{"CDU", &P::CDU, "-", "C_D,u = dC_D/d(u/V)", kLongdta},
    ParameterInfo{"CLU", &P::CLU, "-", "C_L,u = dC_L/d(u/V)", kLongdta},
    ParameterInfo{"CMUR", &P::CMUR, "-", "C_m,u about the reference point", kLongdta},
    ParameterInfo{"DELCLB", &P::DELCLB, "1/rad", "constant increment of C_l,beta", kLatdata},
    ParameterInfo{"DELCLBD", &P::DELCLBD, "-", "constant increment of C_l,betadot", kLatdata},
    ParameterInfo{"DELCLP", &P::DELCLP, "-", "constant increment of C_lp", kLatdata},
    ParameterInfo{"DELCLR", &P::DELCLR, "-", "constant increment of C_lr", kLatdata},
    ParameterInfo{"DELCNB", &P::DELCNB, "1/rad", "constant increment of C_n,beta", kLatdata},
    ParameterInfo{"DELCNBD", &P::DELCNBD, "-", "constant increment of C_n,betadot", kLatdata},
    ParameterInfo{"DELCNP", &P::DELCNP, "-", "constant increment of C_np", kLatdata},
    ParameterInfo{"DELCNR", &P::DELCNR, "-", "constant increment of C_nr", kLatdata},
    ParameterInfo{"DELCYB", &P::DELCYB, "1/rad", "constant increment of C_Y,beta", kLatdata},
    ParameterInfo{"DELCYBD", &P::DELCYBD, "-", "constant increment of C_Y,betadot", kLatdata},
    ParameterInfo{"DELCYP", &P::DELCYP, "-", "constant increment of C_Yp", kLatdata},
    ParameterInfo{"DELCYR", &P::DELCYR, "-", "constant increment of C_Yr", kLatdata},
    ParameterInfo{"RATIOKY", &P::RATIOKY, "-", "factor on the computed lateral tether spring k_yy", kLatdata},
    ParameterInfo{"S", &P::S, "m^2", "reference area, (volume)^(2/3)", kBoth},
    ParameterInfo{"CBAR", &P::CBAR, "m", "reference length (hull length)", kBoth},
    ParameterInfo{"YYOI", &P::YYOI, "kg m^2", "pitch inertia about the c.m. incl. apparent inertia", kLongdta},
    ParameterInfo{"XXOI", &P::XXOI, "kg m^2", "roll inertia about the c.m., body axes at alpha = 0", kLatdata},
    ParameterInfo{"ZZOI", &P::ZZOI, "kg m^2", "yaw inertia about the c.m., body axes at alpha = 0", kLatdata},
    ParameterInfo{"TMASS", &P::TMASS, "kg", "mass of balloon structure and contained gas", kBoth},
    ParameterInfo{"AXMASS", &P::AXMASS, "kg", "apparent mass along body X, alpha = 0", kLongdta},
    ParameterInfo{"AYMASS", &P::AYMASS, "kg", "apparent mass along body Y, alpha = 0", kLatdata},
    ParameterInfo{"AZMASS", &P::AZMASS, "kg", "apparent mass along body Z, alpha = 0", kLongdta},
    ParameterInfo{"WTS", &P::WTS, "N", "structural weight of balloon", kBoth},
    ParameterInfo{"BUOY", &P::BUOY, "N", "buoyancy force", kBoth},
    ParameterInfo{"BHR", &P::BHR, "m", "reference point to centre of buoyancy, + below", kBoth},
    ParameterInfo{"BLR", &P::BLR, "m", "reference point to centre of buoyancy, + forward", kBoth},
    ParameterInfo{"SHR", &P::SHR, "m", "reference point to structural c.m., + below", kBoth},
    ParameterInfo{"SLR", &P::SLR, "m", "reference point to structural c.m., + aft", kBoth},
    ParameterInfo{"CGH", &P::CGH, "m", "reference point to the c.m., + below", kBoth},
    ParameterInfo{"CGL", &P::CGL, "m", "reference point to the c.m., + forward", kBoth},
    ParameterInfo{"TLR", &P::TLR, "m", "reference point to tether attachment, + forward", kBoth},
    ParameterInfo{"TTR", &P::TTR, "m", "reference point to tether attachment, + below", kBoth},
    ParameterInfo{"CLC", &P::CLC, "m", "length of tether cable", kBoth},
    ParameterInfo{"CDIAM", &P::CDIAM, "m", "diameter of tether cable", kBoth},
    ParameterInfo{"CDC", &P::CDC, "-", "cable drag coefficient on diameter", kBoth},
    ParameterInfo{"WC", &P::WC, "N/m", "cable weight per unit length", kBoth},
    ParameterInfo{"RHO", &P::RHO, "kg/m^3", "air density", kBoth},
    ParameterInfo{"VMIN", &P::VMIN, "m/s", "first wind speed", kBoth},
    ParameterInfo{"DELV", &P::DELV, "m/s", "wind-speed increment", kBoth},
    ParameterInfo{"NVEL", &P::NVEL, "-", "number of wind speeds", kBoth},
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

double get_parameter(const BalloonParameters& p, const ParameterInfo& info) {
  return std::visit(
      [&](auto member) -> double { return static_cast<double>(p.*member); }, info.member);
}

void set_parameter(BalloonParameters& p, const ParameterInfo& info, double value) {
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(p.*member)>;
        p.*member = static_cast<T>(value);
      },
      info.member);
}

}  // namespace kytoon::models
