#include "linear/mode_names.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

namespace kytoon::linear {

const std::array<std::string_view, 3>& shape_components(Axis axis) {
  static const std::array<std::string_view, 3> longitudinal{"swing", "heave", "pitch"},
      lateral{"sway", "roll", "yaw"};
  return axis == Axis::longitudinal ? longitudinal : lateral;
}

ModeShares mode_shares(Axis axis, const ModeSet& m, int k) {
  const auto v = m.vectors.col(k);
  ModeShares s;
  double total = v.squaredNorm();
  if (!(total > 0.0)) return s;
  if (axis == Axis::longitudinal) {
    // The tether leaves the balloon towards the winch, forward (into the wind) and down
    // (+z) at gamma above the horizontal: along it (cos g, sin g), across it (sin g, -cos g).
    const double c = std::cos(m.tether_elevation), sn = std::sin(m.tether_elevation);
    s.balloon[0] = std::norm(v(0) * sn - v(1) * c);  // swing: across the tether
    s.balloon[1] = std::norm(v(0) * c + v(1) * sn);  // heave: along the tether
    s.balloon[2] = std::norm(v(2));                  // pitch
  } else {
    for (int i = 0; i < 3; ++i) s.balloon[static_cast<std::size_t>(i)] = std::norm(v(i));
  }
  s.tether = v.size() > 3 ? v.tail(v.size() - 3).squaredNorm() : 0.0;
  for (double& b : s.balloon) b /= total;
  s.tether /= total;
  return s;
}

std::vector<std::string> physical_names(Axis axis, const ModeSet& m) {
  const int n = m.size();
  std::vector<std::string> names(static_cast<std::size_t>(n));
  // One entry per mode: a root with Im >= 0 (its conjugate is named after it below). Its
  // base name as a number: 2 c + aperiodic, c the balloon component (0..2) or 3 for tether.
  struct Entry {
    int k;
    int base;
  };
  constexpr int kTether = 3;
  std::vector<Entry> entries;
  entries.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    if (m.roots[k].imag() < 0.0) continue;
    const ModeShares s = mode_shares(axis, m, k);
    // A vector without motion (zero or not finite) says no shape: no name.
    const double total = s.balloon[0] + s.balloon[1] + s.balloon[2] + s.tether;
    if (!(total > 0.5)) continue;
    const bool tether = s.tether > 0.5;
    const auto top = std::max_element(s.balloon.begin(), s.balloon.end()) - s.balloon.begin();
    const int component = tether ? kTether : static_cast<int>(top);
    entries.push_back({k, 2 * component + (m.roots[k].imag() == 0.0 ? 1 : 0)});
  }
  // Ascending |lambda| (then frequency): the order in which equal names are numbered. A
  // stable insertion sort: a few entries, and no buffer to allocate.
  const auto before = [&](const Entry& a, const Entry& b) {
    const double ma = std::abs(m.roots[a.k]), mb = std::abs(m.roots[b.k]);
    return ma != mb ? ma < mb : m.roots[a.k].imag() < m.roots[b.k].imag();
  };
  for (std::size_t i = 1; i < entries.size(); ++i)
    for (std::size_t j = i; j > 0 && before(entries[j], entries[j - 1]); --j)
      std::swap(entries[j], entries[j - 1]);
  std::array<int, 2 * (kTether + 1)> seen{};
  for (const Entry& e : entries) {
    const int count = ++seen[static_cast<std::size_t>(e.base)];
    const int component = e.base / 2;
    std::string& name = names[static_cast<std::size_t>(e.k)];
    name = component == kTether ? std::string_view("tether")
                                : shape_components(axis)[static_cast<std::size_t>(component)];
    if (e.base % 2 == 1) name += "-aperiodic";
    if (component == kTether || count > 1) {
      name += '-';
      name += std::to_string(count);
    }
  }
  // A root with Im < 0: its partner's name (the root with Im > 0 nearest its conjugate).
  for (int k = 0; k < n; ++k) {
    if (m.roots[k].imag() >= 0.0) continue;
    int partner = -1;
    for (int j = 0; j < n; ++j)
      if (m.roots[j].imag() > 0.0 &&
          (partner < 0 || std::abs(m.roots[j] - std::conj(m.roots[k])) <
                              std::abs(m.roots[partner] - std::conj(m.roots[k]))))
        partner = j;
    if (partner >= 0) names[static_cast<std::size_t>(k)] = names[static_cast<std::size_t>(partner)];
  }
  return names;
}

std::vector<std::vector<std::string>> physical_names(Axis axis,
                                                     const std::vector<ModeSet>& points) {
  std::vector<std::vector<std::string>> out;
  out.reserve(points.size());
  for (const auto& m : points) out.push_back(physical_names(axis, m));
  return out;
}

std::string describe_mode(const std::string& name, const std::string& branch) {
  return name.empty() || name == branch ? branch : fmt::format("{} ({})", name, branch);
}

}  // namespace kytoon::linear
