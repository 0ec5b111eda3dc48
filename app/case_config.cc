#include "app/case_config.h"

#include <cmath>
#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::app {

std::vector<double> case_speeds(const CaseConfig& c) {
  if (c.speed_list) return *c.speed_list;
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(std::max(c.params.NVEL, 0)));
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
  const auto positive = [&](const char* key, double v, const char* why) {
    if (!(v > 0.0) || !std::isfinite(v))
      fail(key, fmt::format("must be positive ({}), got {}", why, v));
  };
  if (!c.speed_list) {
    if (p.NVEL <= 0) fail("NVEL", fmt::format("must be a positive number of speeds, got {}", p.NVEL));
    positive("VMIN", p.VMIN, "wind speeds must be positive");
    if (!std::isfinite(p.DELV)) fail("DELV", "must be a finite speed increment");
    const double last = p.VMIN + (p.NVEL - 1) * p.DELV;
    if (!(last > 0.0))
      fail("DELV", fmt::format("the sweep VMIN={} DELV={} NVEL={} reaches V = {} m/s; wind speeds "
                               "must be positive",
                               p.VMIN, p.DELV, p.NVEL, last));
  } else {
    if (c.speed_list->empty()) fail("speeds.list", "must hold at least one wind speed");
    for (const double v : *c.speed_list)
      if (!(v > 0.0) || !std::isfinite(v))
        fail("speeds.list", fmt::format("wind speeds must be positive, got {}", v));
  }
  positive("WC", p.WC, "cable weight per length; report limitation 5");
  positive("CDC", p.CDC, "cable drag coefficient; report limitation 5");
  positive("CDIAM", p.CDIAM, "cable diameter; report limitation 5");
  positive("CLC", p.CLC, "cable length");
  positive("S", p.S, "reference area");
  positive("CBAR", p.CBAR, "reference length");
  positive("RHO", p.RHO, "air density");
  positive("TMASS", p.TMASS, "balloon mass");
  positive("YYOI", p.YYOI, "pitch inertia");
  positive("XXOI", p.XXOI, "roll inertia");
  positive("ZZOI", p.ZZOI, "yaw inertia");
  if (!(p.RATIOKY >= 0.0)) fail("RATIOKY", fmt::format("must be >= 0, got {}", p.RATIOKY));
  if (c.axes.empty()) fail("axes", "no axis to analyse");
}

}  // namespace kytoon::app
