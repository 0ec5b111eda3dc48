#include "app/case_config.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <string>

#include "models/errors.h"

namespace kytoon::app {

namespace {

// Decimal digits after the point of the shortest text that reads back as v ("0.05": 2,
// "1e-07": 7, "2.5e+20": 0); nullopt for more than 15 (no decimal the user would type).
std::optional<int> decimals(double v) {
  const std::string s = fmt::format("{}", v);
  int digits = 0;
  const auto e = s.find_first_of("eE");
  const std::string mantissa = s.substr(0, e);
  if (const auto dot = mantissa.find('.'); dot != std::string::npos)
    digits = static_cast<int>(mantissa.size() - dot - 1);
  if (e != std::string::npos) digits -= std::stoi(s.substr(e + 1));
  digits = std::max(digits, 0);
  if (digits > 15) return std::nullopt;
  return digits;
}

}  // namespace

// first + i step, i = 0 .. count-1, as the decimals they stand for: with d the decimals of
// first and step (0.5 and 0.05: d = 2), the integers first 10^d and step 10^d are exact, so
// (first 10^d + i step 10^d) / 10^d is one correctly rounded division: the double nearest
// the decimal speed, the same as reading its text (0.85, not 0.8500000000000001 as
// 0.5 + 7 * 0.05 gives in binary). Where the inputs have no short decimal form, or the
// integers would not be exact, first + i step in binary.
std::vector<double> decimal_steps(double first, double step, int count) {
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(std::clamp(count, 0, models::kMaxSpeeds)));
  const auto dv = decimals(first), dd = decimals(step);
  if (dv && dd) {
    const int d = std::max(*dv, *dd);
    const double scale = std::pow(10.0, d);  // exact for d <= 22
    const double a = std::round(first * scale), b = std::round(step * scale);
    constexpr double kExact = 9007199254740992.0;  // 2^53: integers up to it are exact
    const double last = a + std::max(count - 1, 0) * b;
    if (a / scale == first && b / scale == step && std::abs(a) <= kExact &&
        std::abs(b) <= kExact && std::abs(last) <= kExact) {
      for (int i = 0; i < count; ++i) v.push_back((a + i * b) / scale);
      return v;
    }
  }
  for (int i = 0; i < count; ++i) v.push_back(first + i * step);
  return v;
}

std::vector<double> case_speeds(const CaseConfig& c) {
  if (c.speed_list) return *c.speed_list;
  return decimal_steps(c.params.VMIN, c.params.DELV, c.params.NVEL);
}

void validate_case(const CaseConfig& c) {
  const auto line_of = [&](const std::string& key) {
    const auto it = c.set_at.find(key);
    return it == c.set_at.end() ? 0 : it->second;
  };
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(c.source, line_of(key), key, what);
  };
  const auto& p = c.params;
  // Every variable in its range (docs/parameters.md, "Limits"); the sweep's three only when
  // they make the speeds.
  for (const auto& info : models::parameter_table()) {
    const std::string key(info.name);
    if (c.speed_list && (key == "VMIN" || key == "DELV" || key == "NVEL")) continue;
    const std::string what = models::check_parameter_value(info, models::get_parameter(p, info));
    if (!what.empty()) fail(key, what);
  }
  if (!c.speed_list) {
    const double last = p.VMIN + (p.NVEL - 1) * p.DELV;
    if (!(last <= models::kMaxWindSpeed * (1.0 + 1e-12)))  // 0.1 + 9999 * 0.1 is 1000 + 1 ulp
      fail("DELV", fmt::format("the sweep VMIN={} DELV={} NVEL={} reaches V = {} m/s; wind speeds "
                               "must be at most {:g} m/s",
                               p.VMIN, p.DELV, p.NVEL, last, models::kMaxWindSpeed));
  } else {
    if (c.speed_list->empty()) fail("speeds.list", "must hold at least one wind speed");
    if (c.speed_list->size() > static_cast<std::size_t>(models::kMaxSpeeds))
      fail("speeds.list", fmt::format("holds {} wind speeds; at most {} are allowed",
                                      c.speed_list->size(), models::kMaxSpeeds));
    for (const double v : *c.speed_list)
      if (!(v > 0.0) || !(v <= models::kMaxWindSpeed))
        fail("speeds.list", fmt::format("expected wind speeds in (0, {:g}] m/s, got {}",
                                        models::kMaxWindSpeed, v));
  }
  if (c.axes.empty()) fail("axes", "no axis to analyse");
}

}  // namespace kytoon::app
