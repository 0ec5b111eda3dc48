#include "linear/stability_events.h"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

#include "linear/mode_names.h"
#include "models/errors.h"
#include "models/parallel.h"

namespace kytoon::linear {

std::string_view event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::crossing: return "crossing";
    case EventKind::through_infinity: return "through-infinity";
    case EventKind::merge: return "merge";
    case EventKind::split: return "split";
    case EventKind::unresolved: return "unresolved";
  }
  return "";
}

std::string_view end_kind_name(EndKind kind) {
  switch (kind) {
    case EndKind::sweep_end: return "sweep-end";
    case EndKind::crossing: return "crossing";
    case EndKind::through_infinity: return "through-infinity";
    case EndKind::merge: return "merge";
    case EndKind::split: return "split";
    case EndKind::unresolved: return "unresolved";
  }
  return "";
}

std::string_view invalidating_reason(std::string_view code) {
  if (code == "cable-on-ground") return "the cable lies on the ground (report limitation 1)";
  if (code == "low-speed")
    return "the wind is below the report's minimum of about 0.5 m/s (report limitation 7)";
  if (code == "trim-not-converged")
    return "the trim did not converge: the model is linearized about a point that is not an "
           "equilibrium";
  return "";
}

std::string invalid_reason_at(const std::vector<InvalidRegion>& regions, double V) {
  std::string out;
  std::set<std::string> seen;
  for (const auto& r : regions)
    if (r.lo <= V && V <= r.hi && seen.insert(r.reason).second)
      out += (out.empty() ? "" : "; ") + r.reason;
  return out;
}

namespace {

bool unstable(Complex r) { return r.real() > 0.0; }
// A root that an interval counts: unstable, and not the Im < 0 partner of a pair.
bool counted_unstable(Complex r) { return r.real() > 0.0 && r.imag() >= 0.0; }
bool is_real(Complex r) { return r.imag() == 0.0; }

int index_of(const std::vector<int>& branch_of, int branch) {
  for (std::size_t k = 0; k < branch_of.size(); ++k)
    if (branch_of[k] == branch) return static_cast<int>(k);
  throw std::logic_error("stability events: a branch without a root");
}

double median_magnitude(const ModeSet& m) {
  std::vector<double> mag(static_cast<std::size_t>(m.size()));
  for (int k = 0; k < m.size(); ++k) mag[static_cast<std::size_t>(k)] = std::abs(m.roots(k));
  if (mag.empty()) return 0.0;
  std::nth_element(mag.begin(), mag.begin() + static_cast<std::ptrdiff_t>(mag.size() / 2), mag.end());
  return mag[mag.size() / 2];
}

double largest_magnitude(const ModeSet& m) {
  double x = 0.0;
  for (int k = 0; k < m.size(); ++k) x = std::max(x, std::abs(m.roots(k)));
  return x;
}

// The model solved at speeds inside one step of the sweep, each root given its branch by
// linking it with the nearest solved speeds on both sides (the tracker's pairing, halving
// where ambiguous). A root whose two links disagree is marked uncertain: the branch's
// identity is not established there.
class StepRefiner {
 public:
  struct Entry {
    ModeSet set;
    std::vector<int> branch_of;  // branch of each root
    std::vector<char> certain;   // per root
  };

  StepRefiner(const ModeSet& a, const std::vector<int>& branch_a, const ModeSet& b,
              const std::vector<int>& branch_b, const TrackingProblem& problem, int& solves)
      : problem_(problem), solves_(solves) {
    const std::vector<char> all(branch_a.size(), 1);
    cache_.emplace(a.V, Entry{a, branch_a, all});
    cache_.emplace(b.V, Entry{b, branch_b, all});
    lo_ = std::min(a.V, b.V);
    hi_ = std::max(a.V, b.V);
  }

  // A singular speed of the step: links across it pair the roots directly.
  void add_pole(double V) { poles_.push_back(V); }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  const Entry& end(bool upper) const { return cache_.at(upper ? hi_ : lo_); }

  const Entry& at(double V) {
    V = std::clamp(V, lo_, hi_);
    auto it = cache_.lower_bound(V);
    if (it != cache_.end() && it->first == V) return it->second;
    const auto upper = it;
    const auto lower = std::prev(it);
    Entry e;
    e.set = problem_.solve(V);
    e.set.V = V;
    ++solves_;
    const int n = e.set.size();
    if (n != lower->second.set.size())
      throw NumericalError(fmt::format("{} modes: {} roots at V = {} m/s but {} at V = {} m/s; "
                                       "a tracked model keeps its number of roots",
                                       axis_name(problem_.axis), n, V,
                                       lower->second.set.size(), lower->first));
    bool unresolved = false;
    const std::vector<int> from_lower =
        link_modes(lower->second.set, e.set, problem_, solves_, unresolved, budget(lower->first, V));
    e.branch_of.assign(static_cast<std::size_t>(n), -1);
    e.certain.assign(static_cast<std::size_t>(n), 1);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(from_lower[static_cast<std::size_t>(i)]);
      e.branch_of[k] = lower->second.branch_of[static_cast<std::size_t>(i)];
      e.certain[k] = lower->second.certain[static_cast<std::size_t>(i)];
    }
    const std::vector<int> to_upper =
        link_modes(e.set, upper->second.set, problem_, solves_, unresolved, budget(V, upper->first));
    for (int k = 0; k < n; ++k) {
      const auto j = static_cast<std::size_t>(to_upper[static_cast<std::size_t>(k)]);
      if (upper->second.branch_of[j] != e.branch_of[static_cast<std::size_t>(k)] ||
          !upper->second.certain[j])
        e.certain[static_cast<std::size_t>(k)] = 0;
    }
    return cache_.emplace(V, std::move(e)).first->second;
  }

  int index(const Entry& e, int branch) const { return index_of(e.branch_of, branch); }
  Complex root(double V, int branch) {
    const Entry& e = at(V);
    return e.set.roots(index(e, branch));
  }

 private:
  int budget(double a, double b) const {
    for (const double p : poles_)
      if (std::min(a, b) < p && p < std::max(a, b)) return 0;
    return kMaxRefinementsPerStep;
  }

  const TrackingProblem& problem_;
  int& solves_;
  std::map<double, Entry> cache_;
  std::vector<double> poles_;
  double lo_ = 0.0, hi_ = 0.0;
};

// Work of one axis: the events found so far, with the step each belongs to.
struct Collector {
  const std::vector<ModeSet>& points;
  const ModeTracking& t;
  const TrackingProblem& problem;
  std::vector<StabilityEvent> events;
  std::vector<std::size_t> step_of;  // parallel to events

  const std::string& branch_name(int b) const { return t.names[static_cast<std::size_t>(b)]; }

  EventBranch branch_part(StepRefiner& R, int b, double below, double above) {
    EventBranch eb;
    eb.mode = branch_name(b);
    const StepRefiner::Entry& lo = R.end(false);
    const StepRefiner::Entry& hi = R.end(true);
    eb.at_lo = lo.set.roots(R.index(lo, b));
    eb.at_hi = hi.set.roots(R.index(hi, b));
    const StepRefiner::Entry& eb_lo = R.at(below);
    eb.below = eb_lo.set.roots(R.index(eb_lo, b));
    const StepRefiner::Entry& eb_hi = R.at(above);
    eb.above = eb_hi.set.roots(R.index(eb_hi, b));
    eb.unstable_below = unstable(eb.below);
    eb.unstable_above = unstable(eb.above);
    const auto names_lo = physical_names(problem.axis, eb_lo.set);
    eb.name = names_lo[static_cast<std::size_t>(R.index(eb_lo, b))];
    return eb;
  }

  void add(StabilityEvent e, std::size_t step) {
    events.push_back(std::move(e));
    step_of.push_back(step);
  }
};

// The roots of one side of a singular speed that are at infinity, as branch indices.
std::vector<int> branches_at_infinity(const StepRefiner::Entry& e, double scale) {
  std::vector<int> out;
  for (int k = 0; k < e.set.size(); ++k)
    if (std::abs(e.set.roots(k)) >= kInfinityRatio * scale)
      out.push_back(e.branch_of[static_cast<std::size_t>(k)]);
  return out;
}

// A speed where a singularity's value changes sign, refined to 1e-9 m/s: its value is cheap
// (no eigenproblem) and the roots either side must be evaluated clear of it.
double refine_singular_speed(const Singularity& sing, double lo, double hi, double f_lo,
                             double f_hi) {
  std::uintmax_t iterations = kMaxCrossingIterations;
  const auto bracket = boost::math::tools::toms748_solve(
      sing.value, lo, hi, f_lo, f_hi, [](double a, double b) { return std::abs(b - a) <= 1e-9; },
      iterations);
  return 0.5 * (bracket.first + bracket.second);
}

struct Pole {
  double V = 0.0, offset = 0.0;
  std::vector<int> branches;
};

// A step in which classify_step finds nothing, told from its two ends alone: no
// singularity's value changes sign, no branch's root changes the sign of its Re (a root
// with Im < 0 at both ends aside: its partner reports it), and none changes between real
// and complex. Nothing is then solved inside it.
bool quiet_step(const Collector& c, std::size_t s,
                const std::vector<std::vector<double>>& sing_values) {
  for (const auto& v : sing_values)
    if (v[s] * v[s + 1] < 0.0) return false;
  const ModeSet& A = c.points[s];
  const ModeSet& B = c.points[s + 1];
  for (int b = 0; b < A.size(); ++b) {
    const Complex ra = A.roots(index_of(c.t.branch_of[s], b)),
                  rb = B.roots(index_of(c.t.branch_of[s + 1], b));
    if (unstable(ra) != unstable(rb) && !(ra.imag() < 0.0 && rb.imag() < 0.0)) return false;
    if (is_real(ra) != is_real(rb)) return false;
  }
  return true;
}

void classify_step(Collector& c, std::size_t s, const std::vector<std::vector<double>>& sing_values,
                   int& solves) {
  const ModeSet& A = c.points[s];
  const ModeSet& B = c.points[s + 1];
  if (A.V == B.V) return;
  if (quiet_step(c, s, sing_values)) return;
  StepRefiner R(A, c.t.branch_of[s], B, c.t.branch_of[s + 1], c.problem, solves);
  const double lo = R.lo(), hi = R.hi();
  const bool ascending = A.V < B.V;
  const std::size_t ilo = ascending ? s : s + 1, ihi = ascending ? s + 1 : s;
  const double scale = std::max(largest_magnitude(A), largest_magnitude(B));
  const int n = A.size();
  const std::size_t first_event = c.events.size();

  // 1. Singular speeds the model names: a sign change of a singularity's value.
  std::vector<Pole> poles;
  for (std::size_t q = 0; q < c.problem.singularities.size(); ++q) {
    const double f_lo = sing_values[q][ilo], f_hi = sing_values[q][ihi];
    if (!(f_lo * f_hi < 0.0)) continue;
    const Singularity& sing = c.problem.singularities[q];
    const double V = refine_singular_speed(sing, lo, hi, f_lo, f_hi);
    const double h = std::min(kCrossingTolerance, 0.25 * std::min(V - lo, hi - V));
    if (!(h > 0.0)) continue;
    R.add_pole(V);
    std::vector<int> at_inf = branches_at_infinity(R.at(V - h), scale);
    for (const int b : branches_at_infinity(R.at(V + h), scale))
      if (std::find(at_inf.begin(), at_inf.end(), b) == at_inf.end()) at_inf.push_back(b);
    if (at_inf.empty()) continue;  // the value's zero leaves the roots finite
    std::sort(at_inf.begin(), at_inf.end());
    StabilityEvent e;
    e.kind = EventKind::through_infinity;
    e.V = V;
    e.V_lo = lo;
    e.V_hi = hi;
    e.offset = h;
    e.reason = sing.reason;
    for (const int b : at_inf) e.branches.push_back(c.branch_part(R, b, V - h, V + h));
    if (e.branches.front().name.empty()) {
      const auto& above = R.at(V + h);
      e.branches.front().name =
          physical_names(c.problem.axis, above.set)[static_cast<std::size_t>(R.index(above, at_inf.front()))];
    }
    poles.push_back({V, h, at_inf});
    c.add(std::move(e), s);
  }
  std::sort(poles.begin(), poles.end(), [](const Pole& a, const Pole& b) { return a.V < b.V; });

  // 2. Segments between the poles' sides: [lo, V1 - h1], [V1 - h1, V1 + h1], ..., [.., hi].
  struct Segment {
    double a, b;
    int pole;  // index in poles for a pole's own segment, else -1
  };
  std::vector<Segment> segments;
  double from = lo;
  for (std::size_t k = 0; k < poles.size(); ++k) {
    const double a = poles[k].V - poles[k].offset, b = poles[k].V + poles[k].offset;
    if (a <= from) continue;  // overlapping poles: the first one's sides are used
    segments.push_back({from, a, -1});
    segments.push_back({a, b, static_cast<int>(k)});
    from = b;
  }
  segments.push_back({from, hi, -1});
  const auto at_pole = [&](const Segment& seg, int b) {
    return seg.pole >= 0 && std::count(poles[static_cast<std::size_t>(seg.pole)].branches.begin(),
                                       poles[static_cast<std::size_t>(seg.pole)].branches.end(), b) > 0;
  };

  // 3. Sign changes of Re along each branch, refined (TOMS 748 on Re of the branch's root).
  for (int b = 0; b < n; ++b)
    for (const Segment& seg : segments) {
      if (at_pole(seg, b)) continue;
      const Complex ra = R.root(seg.a, b), rb = R.root(seg.b, b);
      if (ra.imag() < 0.0 && rb.imag() < 0.0) continue;  // its partner with Im > 0 reports it
      if (unstable(ra) == unstable(rb)) continue;
      const auto f = [&](double V) { return R.root(V, b).real(); };
      std::uintmax_t iterations = kMaxCrossingIterations;
      const auto bracket = boost::math::tools::toms748_solve(
          f, seg.a, seg.b, ra.real(), rb.real(),
          [](double x, double y) { return std::abs(y - x) <= kCrossingTolerance; }, iterations);
      const double V = 0.5 * (bracket.first + bracket.second);
      const double width = bracket.second - bracket.first;
      StabilityEvent e;
      e.V = V;
      e.V_lo = lo;
      e.V_hi = hi;
      // The sides: the bracket's ends, or V -+ the tolerance if it closed on a zero.
      const double below = width > 0.0 ? bracket.first : std::max(seg.a, V - kCrossingTolerance);
      const double above = width > 0.0 ? bracket.second : std::min(seg.b, V + kCrossingTolerance);
      e.branches.push_back(c.branch_part(R, b, below, above));
      // Re changes sign between the segment's ends: that is the change, whatever the roots
      // at a bracket that closed on Re = 0 exactly.
      e.branches.front().unstable_below = unstable(ra);
      e.branches.front().unstable_above = unstable(rb);
      const StepRefiner::Entry& mid = R.at(V);
      const int k = R.index(mid, b);
      const Complex r = mid.set.roots(k);
      const bool zero = std::abs(r.real()) <= kZeroBound * (std::abs(r) + median_magnitude(mid.set));
      // Not a zero: the root may grow without bound towards V from both sides (a singular
      // speed the problem does not name); its identity through infinity is the pairing of
      // the roots that stay finite, so it need not be certain.
      bool grows = false;
      if (!zero && width <= kCrossingTolerance) {
        const double far = 100.0 * std::max(width, 1e-12);
        const Complex lo_root = e.branches.front().below, hi_root = e.branches.front().above;
        const Complex far_below = R.root(std::max(seg.a, below - far), b);
        const Complex far_above = R.root(std::min(seg.b, above + far), b);
        grows = std::abs(lo_root) >= kInfinityRatio * scale &&
                std::abs(hi_root) >= kInfinityRatio * scale &&
                std::abs(lo_root) >= kInfinityGrowth * std::abs(far_below) &&
                std::abs(hi_root) >= kInfinityGrowth * std::abs(far_above);
      }
      if (!(width <= kCrossingTolerance)) {
        e.kind = EventKind::unresolved;
        e.reason = fmt::format(
            "Re(lambda) changes sign between V = {} and {} m/s; but the bracket [{}; {}] m/s "
            "did not shrink to {} m/s in {} solves",
            seg.a, seg.b, bracket.first, bracket.second, kCrossingTolerance, iterations);
      } else if (zero && mid.certain[static_cast<std::size_t>(k)]) {
        e.kind = EventKind::crossing;
        e.root = {r.real(), std::abs(r.imag())};
        e.oscillatory = !is_real(r);
        e.branches.front().name = physical_names(c.problem.axis, mid.set)[static_cast<std::size_t>(k)];
      } else if (zero) {
        e.kind = EventKind::unresolved;
        e.reason = fmt::format(
            "Re(lambda) is 0 near V = {:.6f} m/s; but which root continues the branch there is "
            "ambiguous",
            V);
      } else if (grows) {
        // Merge with a pole found already (the other branch of the same pair).
        bool merged = false;
        for (std::size_t i = first_event; i < c.events.size(); ++i) {
          auto& other = c.events[i];
          if (other.kind == EventKind::through_infinity &&
              std::abs(other.V - V) <= 2.0 * kCrossingTolerance) {
            if (std::none_of(other.branches.begin(), other.branches.end(),
                             [&](const EventBranch& x) { return x.mode == c.branch_name(b); }))
              other.branches.push_back(e.branches.front());
            merged = true;
          }
        }
        if (merged) continue;
        e.kind = EventKind::through_infinity;
        e.offset = 0.5 * width;
        e.reason = "the roots grow without bound there (a coefficient of the model is unbounded "
                   "or its leading matrix singular)";
        // The other roots at infinity there (the partner of a pair).
        for (const double side : {below, above}) {
          const auto& entry = R.at(side);
          for (const int other : branches_at_infinity(entry, scale))
            if (other != b &&
                std::none_of(e.branches.begin(), e.branches.end(), [&](const EventBranch& x) {
                  return x.mode == c.branch_name(other);
                }))
              e.branches.push_back(c.branch_part(R, other, below, above));
        }
        R.add_pole(V);
      } else {
        e.kind = EventKind::unresolved;
        e.reason = fmt::format(
            "Re(lambda) changes sign near V = {:.6f} m/s without passing through 0 there "
            "(Re = {:.4g} at |lambda| = {:.4g} 1/s): the branch's root jumps",
            V, r.real(), std::abs(r));
      }
      c.add(std::move(e), s);
    }

  // 4. Merges and splits that matter for a sign of Re.
  std::set<std::pair<int, int>> done;
  for (std::size_t si = 0; si < segments.size(); ++si) {
    const Segment& seg = segments[si];
    for (int b = 0; b < n; ++b) {
      if (at_pole(seg, b)) continue;
      const StepRefiner::Entry& ea = R.at(seg.a);
      const Complex ra = ea.set.roots(R.index(ea, b));
      const StepRefiner::Entry& eb = R.at(seg.b);
      const Complex rb = eb.set.roots(R.index(eb, b));
      if (is_real(ra) == is_real(rb)) continue;
      // The partner: the branch of the conjugate root on the complex side.
      const StepRefiner::Entry& cx = is_real(ra) ? eb : ea;
      const Complex rc = is_real(ra) ? rb : ra;
      int partner = -1;
      for (int k = 0; k < cx.set.size(); ++k)
        if (cx.branch_of[static_cast<std::size_t>(k)] != b &&
            (partner < 0 || std::abs(cx.set.roots(k) - std::conj(rc)) <
                                std::abs(cx.set.roots(R.index(cx, partner)) - std::conj(rc))))
          partner = cx.branch_of[static_cast<std::size_t>(k)];
      if (partner < 0 || !done.insert({static_cast<int>(si), std::min(b, partner) * n + std::max(b, partner)}).second)
        continue;
      const Complex pa = ea.set.roots(R.index(ea, partner)), pb = eb.set.roots(R.index(eb, partner));
      bool matters = unstable(ra) || unstable(rb) || unstable(pa) || unstable(pb);
      for (std::size_t i = first_event; i < c.events.size() && !matters; ++i)
        for (const auto& x : c.events[i].branches)
          if (x.mode == c.branch_name(b) || x.mode == c.branch_name(partner)) matters = true;
      if (!matters) continue;
      // Bisection on whether the branch's root is real.
      double x = seg.a, y = seg.b;
      const bool real_at_a = is_real(ra);
      while (y - x > kCrossingTolerance) {
        const double m = 0.5 * (x + y);
        (is_real(R.root(m, b)) == real_at_a ? x : y) = m;
      }
      StabilityEvent e;
      e.kind = real_at_a ? EventKind::merge : EventKind::split;
      e.V = 0.5 * (x + y);
      e.V_lo = lo;
      e.V_hi = hi;
      const double complex_side = real_at_a ? y : x, real_side = real_at_a ? x : y;
      const bool b_upper = R.root(complex_side, b).imag() > 0.0;
      const int first = b_upper ? b : partner, second = b_upper ? partner : b;
      e.branches.push_back(c.branch_part(R, first, x, y));
      e.branches.push_back(c.branch_part(R, second, x, y));
      e.root = {0.5 * (R.root(real_side, b).real() + R.root(real_side, partner).real()), 0.0};
      const StepRefiner::Entry& ec = R.at(complex_side);
      const auto names = physical_names(c.problem.axis, ec.set);
      for (auto& part : e.branches)
        part.name = names[static_cast<std::size_t>(R.index(ec, part.mode == c.branch_name(first) ? first : second))];
      c.add(std::move(e), s);
    }
  }
}

bool involves(const StabilityEvent& e, const std::string& mode) {
  return std::any_of(e.branches.begin(), e.branches.end(),
                     [&](const EventBranch& b) { return b.mode == mode; });
}

EndKind end_kind(EventKind k) {
  switch (k) {
    case EventKind::crossing: return EndKind::crossing;
    case EventKind::through_infinity: return EndKind::through_infinity;
    case EventKind::merge: return EndKind::merge;
    case EventKind::split: return EndKind::split;
    case EventKind::unresolved: return EndKind::unresolved;
  }
  return EndKind::unresolved;
}

}  // namespace

std::vector<InvalidRegion> invalid_regions(const std::vector<ModeSet>& points,
                                           const TrackingProblem& problem,
                                           const Diagnostics& diagnostics) {
  std::vector<InvalidRegion> out;
  const std::string axis(axis_name(problem.axis));
  const std::size_t N = points.size();
  const auto applies = [&](const Diagnostic& d, const std::string& code) {
    return d.code == code && (d.axis.empty() || d.axis == axis);
  };
  std::vector<std::string> codes;
  for (const auto& d : diagnostics)
    if (!invalidating_reason(d.code).empty() &&
        std::find(codes.begin(), codes.end(), d.code) == codes.end())
      codes.push_back(d.code);
  for (const std::string& code : codes) {
    std::vector<char> flag(N, 0);
    for (std::size_t s = 0; s < N; ++s)
      for (const auto& d : diagnostics)
        if (applies(d, code) && d.speed == points[s].V) flag[s] = 1;
    // The end between a sweep speed without the code (`valid`) and one with it.
    bool refined = true;
    const auto boundary = [&](double valid, double invalid) {
      if (!problem.diagnostics) {
        refined = false;
        return invalid;
      }
      double x = valid, y = invalid;
      try {
        while (std::abs(y - x) > kCrossingTolerance) {
          const double m = 0.5 * (x + y);
          const Diagnostics here = problem.diagnostics(m);
          const bool has = std::any_of(here.begin(), here.end(),
                                       [&](const Diagnostic& d) { return applies(d, code); });
          (has ? y : x) = m;
        }
      } catch (const InputError&) {
        refined = false;
        return invalid;
      } catch (const NumericalError&) {
        refined = false;
        return invalid;
      }
      return 0.5 * (x + y);
    };
    for (std::size_t i = 0; i < N;) {
      if (!flag[i]) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j + 1 < N && flag[j + 1]) ++j;
      refined = true;
      const double start = i == 0 ? points[i].V : boundary(points[i - 1].V, points[i].V);
      const double finish = j + 1 == N ? points[j].V : boundary(points[j + 1].V, points[j].V);
      InvalidRegion r;
      r.code = code;
      r.reason = std::string(invalidating_reason(code));
      const bool start_end = i == 0, finish_end = j + 1 == N;
      if (start <= finish) {
        r.lo = start, r.hi = finish, r.from_lowest = start_end, r.to_highest = finish_end;
      } else {
        r.lo = finish, r.hi = start, r.from_lowest = finish_end, r.to_highest = start_end;
      }
      r.refined = refined && !(start_end && finish_end);
      out.push_back(std::move(r));
      i = j + 1;
    }
  }
  std::sort(out.begin(), out.end(), [](const InvalidRegion& a, const InvalidRegion& b) {
    return a.lo != b.lo ? a.lo < b.lo : a.code < b.code;
  });
  return out;
}

AxisStability classify_stability(const std::vector<ModeSet>& points, const ModeTracking& t,
                                 const TrackingProblem& problem, const Diagnostics& diagnostics) {
  return classify_stability(points, t, problem, diagnostics,
                            physical_names(problem.axis, points));
}

AxisStability classify_stability(const std::vector<ModeSet>& points, const ModeTracking& t,
                                 const TrackingProblem& given, const Diagnostics& diagnostics,
                                 const std::vector<std::vector<std::string>>& names,
                                 unsigned threads) {
  bool names_fit = names.size() == points.size();
  for (std::size_t i = 0; names_fit && i < points.size(); ++i)
    names_fit = names[i].size() == static_cast<std::size_t>(points[i].size());
  if (!names_fit)
    throw std::logic_error("stability events: the physical names are not those of the speeds' roots");
  AxisStability out;
  out.invalid_regions = invalid_regions(points, given, diagnostics);
  // Refinements converge on singular speeds, where a model may not be solvable (an exactly
  // singular mass matrix): such a speed is solved 1e-9 m/s above instead, far below the
  // tolerance of any event.
  TrackingProblem problem = given;
  problem.solve = [solve = given.solve](double V) {
    try {
      return solve(V);
    } catch (const NumericalError&) {
      ModeSet m = solve(V + 1e-9);
      m.V = V;
      return m;
    }
  };
  if (points.empty()) return out;
  const std::size_t N = points.size();

  // The singularities' values at the sweep's speeds.
  std::vector<std::vector<double>> sing_values;
  for (std::size_t q = 0; q < problem.singularities.size(); ++q) {
    std::vector<double> v(N);
    for (std::size_t s = 0; s < N; ++s)
      v[s] = points[s].singular_values.size() == problem.singularities.size()
                 ? points[s].singular_values[q]
                 : problem.singularities[q].value(points[s].V);
    sing_values.push_back(std::move(v));
  }

  // Each step is classified from its own two ends and its own solves: in parallel, each
  // into its own slot, then the events collected in step order.
  struct StepEvents {
    std::vector<StabilityEvent> events;
    int solves = 0;
  };
  std::vector<StepEvents> steps(N - 1);
  models::parallel_for(steps.size(), problem.concurrent ? threads : 1, [&](std::size_t s) {
    Collector local{points, t, problem, {}, {}};
    classify_step(local, s, sing_values, steps[s].solves);
    steps[s].events = std::move(local.events);
  });
  Collector c{points, t, problem, {}, {}};
  for (std::size_t s = 0; s < steps.size(); ++s) {
    for (auto& e : steps[s].events) c.add(std::move(e), s);
    out.solves += steps[s].solves;
  }

  // Instability intervals of each branch: walk the sweep, the state (Re > 0, counted for the
  // root with Im >= 0 of a pair) changing at the branch's events.
  const int n = points.front().size();
  struct Open {
    IntervalEnd start;
    std::size_t first_speed;  // first sweep speed inside, N if none yet
    int event;                // the event that opened it (-1: sweep end)
  };
  const auto end_at = [&](int event) {
    IntervalEnd e;
    const auto& ev = c.events[static_cast<std::size_t>(event)];
    e.V = ev.V;
    e.kind = end_kind(ev.kind);
    e.event = event;
    return e;
  };
  for (int b = 0; b < n; ++b) {
    const std::string& mode = t.names[static_cast<std::size_t>(b)];
    const auto root_at = [&](std::size_t s) {
      return points[s].roots(index_of(t.branch_of[s], b));
    };
    std::optional<Open> open;
    const auto close = [&](IntervalEnd finish) {
      BranchInterval bi;
      bi.mode = mode;
      std::size_t named = open->first_speed;
      if (named < N) {
        const int k = index_of(t.branch_of[named], b);
        bi.name = names[named][static_cast<std::size_t>(k)];
        bi.oscillatory = !is_real(points[named].roots(k));
      } else if (open->event >= 0) {
        const auto& ev = c.events[static_cast<std::size_t>(open->event)];
        for (const auto& part : ev.branches)
          if (part.mode == mode) bi.name = part.name, bi.oscillatory = !is_real(part.above);
      }
      IntervalEnd start = open->start;
      if (start.V > finish.V) std::swap(start, finish);
      bi.lo = start;
      bi.hi = finish;
      if (bi.lo.kind != EndKind::sweep_end) bi.lo.mode = mode;
      if (bi.hi.kind != EndKind::sweep_end) bi.hi.mode = mode;
      out.branch_intervals.push_back(std::move(bi));
      open.reset();
    };
    bool state = counted_unstable(root_at(0));
    if (state) open = Open{{points[0].V, EndKind::sweep_end, -1, "", true, ""}, 0, -1};
    for (std::size_t s = 0; s + 1 < N; ++s) {
      const bool ascending = points[s].V < points[s + 1].V;
      std::vector<int> mine;
      for (std::size_t i = 0; i < c.events.size(); ++i)
        if (c.step_of[i] == s && involves(c.events[i], mode)) mine.push_back(static_cast<int>(i));
      std::sort(mine.begin(), mine.end(), [&](int x, int y) {
        const double vx = c.events[static_cast<std::size_t>(x)].V,
                     vy = c.events[static_cast<std::size_t>(y)].V;
        return ascending ? vx < vy : vx > vy;
      });
      for (const int i : mine) {
        const auto& ev = c.events[static_cast<std::size_t>(i)];
        for (const auto& part : ev.branches) {
          if (part.mode != mode) continue;
          const bool after = ascending ? part.unstable_above && part.above.imag() >= 0.0
                                       : part.unstable_below && part.below.imag() >= 0.0;
          if (after == state) continue;
          if (after) open = Open{end_at(i), N, i};
          else close(end_at(i));
          state = after;
        }
      }
      const bool next = counted_unstable(root_at(s + 1));
      if (next != state) {
        // A change no classified event explains: named as such.
        StabilityEvent e;
        e.kind = EventKind::unresolved;
        e.V = 0.5 * (points[s].V + points[s + 1].V);
        e.V_lo = std::min(points[s].V, points[s + 1].V);
        e.V_hi = std::max(points[s].V, points[s + 1].V);
        EventBranch part;
        part.mode = mode;
        part.at_lo = ascending ? root_at(s) : root_at(s + 1);
        part.at_hi = ascending ? root_at(s + 1) : root_at(s);
        part.below = part.at_lo;
        part.above = part.at_hi;
        part.unstable_below = unstable(part.below);
        part.unstable_above = unstable(part.above);
        e.branches.push_back(part);
        e.reason = fmt::format("the branch's stability changes between V = {} and {} m/s "
                               "without a crossing, a pass through infinity or a merge found",
                               e.V_lo, e.V_hi);
        c.add(std::move(e), s);
        const int i = static_cast<int>(c.events.size() - 1);
        if (next) open = Open{end_at(i), N, i};
        else close(end_at(i));
        state = next;
      }
      if (open && open->first_speed == N) open->first_speed = s + 1;
    }
    if (open) close({points[N - 1].V, EndKind::sweep_end, -1, "", true, ""});
  }

  // Events by speed; the interval ends follow their events.
  std::vector<int> order(c.events.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return c.events[static_cast<std::size_t>(x)].V < c.events[static_cast<std::size_t>(y)].V;
  });
  std::vector<int> new_index(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
    out.events.push_back(std::move(c.events[static_cast<std::size_t>(order[i])]));
  }
  for (auto& bi : out.branch_intervals)
    for (IntervalEnd* e : {&bi.lo, &bi.hi})
      if (e->event >= 0) e->event = new_index[static_cast<std::size_t>(e->event)];

  // Validity.
  for (auto& e : out.events) {
    e.invalid_reason = invalid_reason_at(out.invalid_regions, e.V);
    e.valid = e.invalid_reason.empty();
  }
  for (auto& bi : out.branch_intervals)
    for (IntervalEnd* e : {&bi.lo, &bi.hi}) {
      e->invalid_reason = invalid_reason_at(out.invalid_regions, e->V);
      e->valid = e->invalid_reason.empty();
    }

  // The union per axis.
  std::stable_sort(out.branch_intervals.begin(), out.branch_intervals.end(),
                   [](const BranchInterval& a, const BranchInterval& b) { return a.lo.V < b.lo.V; });
  for (const auto& bi : out.branch_intervals) {
    if (!out.intervals.empty() && bi.lo.V <= out.intervals.back().hi.V) {
      auto& u = out.intervals.back();
      if (bi.hi.V > u.hi.V) u.hi = bi.hi;
      u.branches.push_back(bi);
    } else {
      out.intervals.push_back({bi.lo, bi.hi, {bi}});
    }
  }
  return out;
}

}  // namespace kytoon::linear
