#include "app/case_config.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::app {

std::vector<double> case_speeds(const CaseConfig& c) {
  if (c.speed_list) return *c.speed_list;
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(std::clamp(c.params.NVEL, 0, models::kMaxSpeeds)));
  for (int i = 0; i < c.params.NVEL; ++i) v.push_back(c.params.VMIN + i * c.params.DELV);
  return v;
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
