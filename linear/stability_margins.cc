#include "linear/stability_margins.h"

#include <cmath>
#include <numbers>

namespace kytoon::linear {
namespace {

MarginMode margin_mode(const ModeSet& m, const ModeTracking& t, std::size_t s,
                       const std::vector<std::vector<std::string>>& names, int k) {
  MarginMode out;
  out.root = k;
  out.mode = t.names[static_cast<std::size_t>(t.branch_of[s][static_cast<std::size_t>(k)])];
  out.name = s < names.size() ? names[s][static_cast<std::size_t>(k)] : "";
  out.lambda = m.roots(k);
  const double magnitude = std::abs(out.lambda);
  if (magnitude > 0.0) out.damping_ratio = -out.lambda.real() / magnitude;
  return out;
}

}  // namespace

std::vector<SpeedMargin> stability_margins(const std::vector<ModeSet>& points,
                                           const ModeTracking& t,
                                           const std::vector<std::vector<std::string>>& names,
                                           const std::vector<InvalidRegion>& regions) {
  std::vector<SpeedMargin> out;
  out.reserve(points.size());
  for (std::size_t s = 0; s < points.size(); ++s) {
    const ModeSet& m = points[s];
    SpeedMargin row;
    row.V = m.V;
    int least = -1, nearest = -1;
    double nearest_ratio = 0.0;
    for (int k = 0; k < m.size(); ++k) {
      const Complex r = m.roots(k);
      if (r.imag() < 0.0) continue;
      if (least < 0 || r.real() > m.roots(least).real()) least = k;
      if (r.imag() > 0.0) {
        const double ratio = std::abs(r.real()) / std::abs(r);
        if (nearest < 0 || ratio < nearest_ratio) nearest = k, nearest_ratio = ratio;
      }
    }
    if (least >= 0) {
      row.least_stable = margin_mode(m, t, s, names, least);
      const double re = row.least_stable.lambda.real();
      if (re > 0.0) row.time_to_double = std::numbers::ln2 / re;
      if (re < 0.0) row.time_to_half = std::numbers::ln2 / -re;
    }
    if (nearest >= 0) {
      row.nearest_neutral = margin_mode(m, t, s, names, nearest);
      row.near_neutral = nearest_ratio < kNearNeutralDamping;
    }
    row.invalid_reason = invalid_reason_at(regions, m.V);
    row.valid = row.invalid_reason.empty();
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace kytoon::linear
