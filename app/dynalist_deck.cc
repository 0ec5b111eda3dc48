// Reader of DYNALIST II decks; see dynalist_deck.h.
//
// Two passes per group: the items are collected as written (name, subscripts, the list of
// values with the line of each), then resolved at the group's end, when the counts that give
// the arrays their sizes are known.
#include "app/dynalist_deck.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <set>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "app/fortran_text.h"
#include "app/input_text.h"
#include "models/balloon_parameters.h"  // nearest_word
#include "models/errors.h"

namespace kytoon::app::dynalist {
namespace {

using fortran::iequal;
using fortran::is_alpha;
using fortran::is_blank;
using fortran::NumberStatus;

constexpr std::string_view kTerminators = "$END, $, &END or /";

enum class Type { integer, real };
enum class Shape { scalar, vector, matrix };

struct Var {
  std::string_view name;
  Type type;
  Shape shape;
};

constexpr Type I = Type::integer;
constexpr Type R = Type::real;
constexpr Shape S = Shape::scalar;
constexpr Shape V = Shape::vector;
constexpr Shape M = Shape::matrix;

// The namelist directory (manual, Section IV-1), in its order (which decides ties of the
// "did you mean" suggestion).
constexpr Var kStartVars[] = {{"NTYPE", I, S}, {"IFOUT", I, S}, {"NEWTAP", I, S},
                              {"IRESP", I, S}};
constexpr Var kCompoVars[] = {
    {"COMNAM", R, S}, {"IGEN", I, S},  {"NU", I, S},    {"NCON", I, S},   {"NRIGS", I, S},
    {"NFREE", I, S},  {"ISYMM", I, S}, {"ISYMC", I, S}, {"ISYMK", I, S},  {"AMASS", R, M},
    {"DAMP", R, M},   {"STIFF", R, M}, {"PHI", R, M},   {"VELO", R, S},   {"CREEP", R, S},
    {"RAD", R, S},    {"CONE", R, S},  {"GAGE", R, S},  {"TWB", R, S},    {"CWB", R, S},
    {"AMW", R, S},    {"AIW", R, S},   {"AMT", R, S},   {"AIT", R, S},    {"AMC", R, S},
    {"AIC", R, S},    {"DLW", R, S},   {"DYW", R, S},   {"DLT", R, S},    {"DYT", R, S},
    {"SLW", R, S},    {"SYW", R, S},   {"SLT", R, S},   {"SYT", R, S},    {"ASYMM", R, S}};
constexpr Var kEdittVars[] = {{"NMODE2", I, V}, {"MODES", I, M}};
constexpr Var kSynVars[] = {{"NCOMP", I, S}, {"PRENAM", R, V}, {"G", R, M}, {"NROWG", I, S},
                            {"KDEP", I, V}};
constexpr Var kShakeVars[] = {
    {"MORE", I, S},  {"MODES", I, V}, {"NAXLE", I, S}, {"LAXLE", I, V}, {"NLOOK", I, S},
    {"LOOK", I, V},  {"IGEN", I, S},  {"FORC0", R, V}, {"FORC1", R, V}, {"FORC2", R, V},
    {"PHASE", R, V}, {"OMIN", R, S},  {"OMAX", R, S},  {"NSTEP", I, S}, {"KIND", I, S},
    {"NPSD", I, S},  {"PSD", R, V},   {"CYCLS", R, V}, {"ISIN", I, S},  {"HITE", R, S},
    {"HERTZ", R, S}, {"IPLOT", I, S}, {"NPLOT", I, V}, {"SIZE", R, S}};

struct GroupInfo {
  std::string_view name;   // upper case, without the leading $ or &
  std::span<const Var> vars;
  int ntype;               // the NTYPE that calls the group (0: $START)
};

constexpr std::array<GroupInfo, 5> kGroups = {{{"START", kStartVars, 0},
                                               {"COMPO", kCompoVars, 1},
                                               {"EDITT", kEdittVars, 2},
                                               {"SYN", kSynVars, 3},
                                               {"SHAKE", kShakeVars, 4}}};

const GroupInfo& start_group() { return kGroups[0]; }

const GroupInfo* find_group(std::string_view name) {
  for (const auto& g : kGroups)
    if (iequal(g.name, name)) return &g;
  return nullptr;
}

const Var* find_var(const GroupInfo& g, std::string_view name) {
  for (const auto& v : g.vars)
    if (iequal(v.name, name)) return &v;
  return nullptr;
}

struct RailMember {
  std::string_view name;
  double models::RailVehicleParameters::*member;
};

constexpr RailMember kRailMembers[] = {
    {"VELO", &models::RailVehicleParameters::velo}, {"CREEP", &models::RailVehicleParameters::creep},
    {"RAD", &models::RailVehicleParameters::rad},   {"CONE", &models::RailVehicleParameters::cone},
    {"GAGE", &models::RailVehicleParameters::gage}, {"TWB", &models::RailVehicleParameters::twb},
    {"CWB", &models::RailVehicleParameters::cwb},   {"AMW", &models::RailVehicleParameters::amw},
    {"AIW", &models::RailVehicleParameters::aiw},   {"AMT", &models::RailVehicleParameters::amt},
    {"AIT", &models::RailVehicleParameters::ait},   {"AMC", &models::RailVehicleParameters::amc},
    {"AIC", &models::RailVehicleParameters::aic},   {"DLW", &models::RailVehicleParameters::dlw},
    {"DYW", &models::RailVehicleParameters::dyw},   {"DLT", &models::RailVehicleParameters::dlt},
    {"DYT", &models::RailVehicleParameters::dyt},   {"SLW", &models::RailVehicleParameters::slw},
    {"SYW", &models::RailVehicleParameters::syw},   {"SLT", &models::RailVehicleParameters::slt},
    {"SYT", &models::RailVehicleParameters::syt},   {"ASYMM", &models::RailVehicleParameters::asymm}};

// One value of an item's list; an empty item (`X=,`) is not given and leaves its element.
struct Value {
  int line = 0;
  bool given = false;
  double v = 0;  // INTEGER variables hold an int
};

// One item as written: X=..., X(i)=... or X(i,j)=...
struct Item {
  const Var* var = nullptr;
  int line = 0;
  int nsub = 0;                   // 0, 1 or 2 subscripts
  std::array<long long, 2> sub{};  // 1-based, >= 1
  std::vector<Value> values;      // at least one
};

struct GroupText {
  const GroupInfo* info = nullptr;
  int line = 0;
  std::vector<Item> items;
};

std::string element_name(std::string_view name, long long i) { return fmt::format("{}({})", name, i); }
std::string element_name(std::string_view name, long long i, long long j) {
  return fmt::format("{}({},{})", name, i, j);
}

// ---------------------------------------------------------------------------------------
// Resolution of one group's items.

class Resolver {
 public:
  Resolver(const GroupText& g, const std::string& file) : g_(g), file_(file) {}

  [[noreturn]] void fail(int line, std::string_view key, const std::string& what) const {
    throw InputError(file_, line, std::string(key), what);
  }

  std::string group() const { return fmt::format("${}", g_.info->name); }
  int group_line() const { return g_.line; }

  std::vector<const Item*> items(std::string_view name) const {
    std::vector<const Item*> out;
    for (const auto& it : g_.items)
      if (it.var->name == name) out.push_back(&it);
    return out;
  }

  // True if any item of `name` gives a value.
  bool given(std::string_view name) const {
    for (const Item* it : items(name))
      for (const auto& v : it->values)
        if (v.given) return true;
    return false;
  }

  // The first item of `name` that gives a value, or nullptr.
  const Item* first_given(std::string_view name) const {
    for (const Item* it : items(name))
      for (const auto& v : it->values)
        if (v.given) return it;
    return nullptr;
  }

  // A single value: the last one given, else `def`. `line` (if not null) receives the line
  // of that value, or the group's line when none was given.
  double scalar(std::string_view name, double def, int* line = nullptr) const {
    double v = def;
    int at = g_.line;
    for (const Item* it : items(name)) {
      if (it->values.size() != 1)
        fail(it->values[1].line, name,
             fmt::format("{} is a single value; the item gives a list of {}", name,
                         it->values.size()));
      if (it->values[0].given) {
        v = it->values[0].v;
        at = it->values[0].line;
      }
    }
    if (line != nullptr) *line = at;
    return v;
  }

  int integer(std::string_view name, int def, int* line = nullptr) const {
    return static_cast<int>(scalar(name, def, line));
  }

  // An integer in [lo, hi]; `what` says what it is for the message.
  int integer_in(std::string_view name, int def, int lo, int hi, std::string_view what) const {
    int line = 0;
    const int v = integer(name, def, &line);
    if (v < lo || v > hi)
      fail(line, name, fmt::format("{}={} is out of range; expected {}", name, v, what));
    return v;
  }

  // A count in [lo, hi] (a size that arrays take).
  int count(std::string_view name, int lo, int hi, std::string_view why = {}) const {
    int line = 0;
    const int v = integer(name, 0, &line);
    if (lo >= 1 && !given(name))
      fail(line, name,
           fmt::format("{} is not given; expected {} to {}{}", name, lo, hi,
                       why.empty() ? std::string() : fmt::format(" ({})", why)));
    const std::string about = why.empty() ? std::string() : fmt::format(" ({})", why);
    if (v < lo)
      fail(line, name, fmt::format("{}={} is out of range; expected {} to {}{}", name, v, lo, hi,
                                   about));
    if (v > hi)
      fail(line, name, fmt::format("{}={} is more than the {} kytoon allows{}", name, v, hi,
                                   about));
    return v;
  }

  // Visits every given value of the vector `name` with its 1-based index. The vector has
  // `size` elements; `size_text` says where that size comes from ("NAXLE = 12").
  template <class F>
  void each_vector(std::string_view name, long long size, const std::string& size_text,
                   F&& f) const {
    for (const Item* it : items(name)) {
      const long long start = it->nsub == 1 ? it->sub[0] : 1;
      if (start > size)
        fail(it->line, name,
             fmt::format("{} is outside {}, which has {}", element_name(name, start), name,
                         size_text));
      for (std::size_t k = 0; k < it->values.size(); ++k) {
        const long long i = start + static_cast<long long>(k);
        if (i > size)
          fail(it->values[k].line, name,
               fmt::format("the list that starts at {} runs past the end of {}, which has {}: "
                           "its value {} would be {}",
                           element_name(name, start), name, size_text, k + 1,
                           element_name(name, i)));
        if (it->values[k].given) f(i, it->values[k]);
      }
    }
  }

  // Visits every given value of the matrix `name` (rows x cols, filled column by column)
  // with its 1-based row and column.
  template <class F>
  void each_matrix(std::string_view name, long long rows, long long cols,
                   const std::string& size_text, F&& f) const {
    for (const Item* it : items(name)) {
      const long long i0 = it->nsub == 2 ? it->sub[0] : 1;
      const long long j0 = it->nsub == 2 ? it->sub[1] : 1;
      if (i0 > rows || j0 > cols)
        fail(it->line, name,
             fmt::format("{} is outside {}, which is {}", element_name(name, i0, j0), name,
                         size_text));
      const long long first = (j0 - 1) * rows + (i0 - 1);
      for (std::size_t k = 0; k < it->values.size(); ++k) {
        const long long pos = first + static_cast<long long>(k);
        if (pos >= rows * cols)
          fail(it->values[k].line, name,
               fmt::format("the list that starts at {} runs past the end of {}, which is {}: "
                           "its value {} has no element left",
                           element_name(name, i0, j0), name, size_text, k + 1));
        if (it->values[k].given) f(pos % rows + 1, pos / rows + 1, it->values[k]);
      }
    }
  }

  // A vector of `size` elements, zeros where not given.
  std::vector<double> real_vector(std::string_view name, int size,
                                  const std::string& size_text) const {
    std::vector<double> out(static_cast<std::size_t>(size), 0.0);
    each_vector(name, size, size_text,
                [&](long long i, const Value& v) { out[static_cast<std::size_t>(i - 1)] = v.v; });
    return out;
  }

  // A vector of `size` elements each of which must be given, in [lo, hi]; `what` describes
  // the values, `why` says why all are needed.
  std::vector<int> full_int_vector(std::string_view name, int size, const std::string& size_text,
                                   int lo, int hi, std::string_view what) const {
    std::vector<int> out(static_cast<std::size_t>(size), 0);
    std::vector<char> set(static_cast<std::size_t>(size), 0);
    each_vector(name, size, size_text, [&](long long i, const Value& v) {
      const int x = static_cast<int>(v.v);
      if (x < lo || x > hi)
        fail(v.line, name,
             fmt::format("{}={} is out of range; expected {}", element_name(name, i), x, what));
      out[static_cast<std::size_t>(i - 1)] = x;
      set[static_cast<std::size_t>(i - 1)] = 1;
    });
    require_all(name, set, size_text);
    return out;
  }

  std::vector<double> full_real_vector(std::string_view name, int size,
                                       const std::string& size_text) const {
    std::vector<double> out(static_cast<std::size_t>(size), 0.0);
    std::vector<char> set(static_cast<std::size_t>(size), 0);
    each_vector(name, size, size_text, [&](long long i, const Value& v) {
      out[static_cast<std::size_t>(i - 1)] = v.v;
      set[static_cast<std::size_t>(i - 1)] = 1;
    });
    require_all(name, set, size_text);
    return out;
  }

  void require_all(std::string_view name, const std::vector<char>& set,
                   const std::string& size_text) const {
    for (std::size_t k = 0; k < set.size(); ++k)
      if (set[k] == 0) {
        const Item* it = first_given(name);
        fail(it != nullptr ? it->line : g_.line, name,
             fmt::format("{} is not given; {} needs all {} of its elements", 
                         element_name(name, static_cast<long long>(k) + 1), name, size_text));
      }
  }

  // Items of `name` are an error (their variable does not apply): `why` says so.
  void forbid(std::string_view name, const std::string& why) const {
    if (const Item* it = first_given(name); it != nullptr) fail(it->line, name, why);
  }

 private:
  const GroupText& g_;
  const std::string& file_;
};

std::string plural(long long n, std::string_view what) {
  return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
}

// $START: NTYPE, IFOUT (kept), NEWTAP and IRESP (0 when not given).
Step resolve_start(const Resolver& r, int& ifout) {
  Step s;
  s.line = r.group_line();
  int line = 0;
  s.ntype = r.integer("NTYPE", 0, &line);
  if (!r.given("NTYPE"))
    r.fail(s.line, "NTYPE",
           "NTYPE is not given; each $START says what follows: NTYPE=1 ($COMPO), 2 ($EDITT), "
           "3 ($SYN), 4 ($SHAKE) or 5 (the end of the case)");
  if (s.ntype < 1 || s.ntype > 5)
    r.fail(line, "NTYPE",
           fmt::format("NTYPE={} is out of range; expected 1 ($COMPO), 2 ($EDITT), 3 ($SYN), "
                       "4 ($SHAKE) or 5 (the end of the case)",
                       s.ntype));
  s.ifout = r.integer("IFOUT", ifout);
  ifout = s.ifout;
  s.newtap = r.integer("NEWTAP", 0);
  s.iresp = r.integer_in("IRESP", 0, 0, 2,
                         "0 (no response data), 1 (response data in memory) or 2 (also a "
                         "modal data file)");
  return s;
}

// $COMPO.
Compo resolve_compo(const Resolver& r) {
  Compo c;
  c.line = r.group_line();
  c.comnam = r.scalar("COMNAM", 0);
  c.igen = r.integer_in("IGEN", 0, 0, 2, "0 (matrices given), 1 (generate a car) or 2 (a truck)");
  const int isymm = r.integer_in("ISYMM", 0, 0, 1, "0 or 1 (symmetric: upper triangle given)");
  const int isymc = r.integer_in("ISYMC", 0, 0, 1, "0 or 1 (symmetric: upper triangle given)");
  const int isymk = r.integer_in("ISYMK", 0, 0, 1, "0 or 1 (symmetric: upper triangle given)");
  for (const auto& m : kRailMembers) c.rail.*m.member = r.scalar(m.name, c.rail.*m.member);

  if (c.igen != 0) {
    const int n = c.igen == 1 ? 14 : 6;
    const std::string_view model = c.igen == 1 ? "car" : "truck";
    for (std::string_view name : {"AMASS", "DAMP", "STIFF", "PHI"})
      r.forbid(name, fmt::format("{} is given with IGEN={}: the {} model generates the "
                                 "matrices; give them with IGEN=0, or leave them out",
                                 name, c.igen, model));
    const std::pair<std::string_view, int> counts[] = {
        {"NU", n}, {"NCON", 0}, {"NRIGS", 0}, {"NFREE", n}};
    for (const auto& [name, value] : counts) {
      int line = 0;
      const int v = r.integer(name, value, &line);
      if (v != value)
        r.fail(line, name,
               fmt::format("{}={} with IGEN={}: the generated {} has NU = NFREE = {}, NCON = "
                           "NRIGS = 0; leave {} out",
                           name, v, c.igen, model, n, name));
    }
    c.nu = n;
    c.nfree = n;
    return c;
  }

  c.nu = r.count("NU", 1, kMaxCoordinates, "IGEN=0: the rows of PHI");
  c.ncon = r.count("NCON", 0, kMaxCoordinates);
  c.nrigs = r.count("NRIGS", 0, kMaxCoordinates);
  c.nfree = r.count("NFREE", 0, kMaxCoordinates);
  const int n = c.ncon + c.nrigs + c.nfree;  // each <= kMaxCoordinates: no overflow
  if (n < 1 || n > kMaxCoordinates) {
    int line = 0;
    r.integer("NFREE", 0, &line);
    r.fail(line, "NFREE",
           fmt::format("NCON + NRIGS + NFREE = {} + {} + {} = {}: the order of AMASS, DAMP and "
                       "STIFF must be 1 to {}",
                       c.ncon, c.nrigs, c.nfree, n, kMaxCoordinates));
  }
  const std::string order = fmt::format("{} x {} (n = NCON + NRIGS + NFREE = {})", n, n, n);
  const auto fill = [&](std::string_view name, int isym, std::string_view flag,
                        Eigen::MatrixXd& a) {
    a = Eigen::MatrixXd::Zero(n, n);
    r.each_matrix(name, n, n, order, [&](long long i, long long j, const Value& v) {
      if (isym == 1 && i > j)
        r.fail(v.line, name,
               fmt::format("{} is below the diagonal, but {}=1 (symmetric) takes the upper "
                           "triangle only: give {} instead, or set {}=0",
                           element_name(name, i, j), flag, element_name(name, j, i), flag));
      a(i - 1, j - 1) = v.v;
    });
    if (isym == 1) {
      const Eigen::MatrixXd upper = a.transpose();
      a.triangularView<Eigen::StrictlyLower>() = upper;
    }
  };
  fill("AMASS", isymm, "ISYMM", c.amass);
  fill("DAMP", isymc, "ISYMC", c.damp);
  fill("STIFF", isymk, "ISYMK", c.stiff);
  c.phi = Eigen::MatrixXd::Zero(c.nu, n);
  r.each_matrix("PHI", c.nu, n, fmt::format("{} x {} (NU x n, n = NCON + NRIGS + NFREE)", c.nu, n),
                [&](long long i, long long j, const Value& v) { c.phi(i - 1, j - 1) = v.v; });
  return c;
}

// $EDITT.
Editt resolve_editt(const Resolver& r) {
  Editt e;
  e.line = r.group_line();
  if (!r.given("NMODE2"))
    r.fail(e.line, "NMODE2",
           "NMODE2 is not given; $EDITT needs NMODE2(i), the modes kept of each component on "
           "the component data file (0 for none)");
  // Its length is that of the highest element given.
  long long length = 0;
  r.each_vector("NMODE2", kMaxComponents,
                fmt::format("at most {} elements (kytoon's bound on the components)",
                            kMaxComponents),
                [&](long long i, const Value&) { length = std::max(length, i); });
  e.nmode2.assign(static_cast<std::size_t>(length), 0);
  e.nmode2_lines.assign(static_cast<std::size_t>(length), e.line);
  std::vector<char> set(static_cast<std::size_t>(length), 0);
  r.each_vector("NMODE2", length, "", [&](long long i, const Value& v) {
    const int x = static_cast<int>(v.v);
    if (x < 0 || x > 2 * kMaxCoordinates)
      r.fail(v.line, "NMODE2",
             fmt::format("{}={} is out of range; expected 0 to {} (two modes per free "
                         "coordinate)",
                         element_name("NMODE2", i), x, 2 * kMaxCoordinates));
    e.nmode2[static_cast<std::size_t>(i - 1)] = x;
    e.nmode2_lines[static_cast<std::size_t>(i - 1)] = v.line;
    set[static_cast<std::size_t>(i - 1)] = 1;
  });
  r.require_all("NMODE2", set,
                fmt::format("{} (one for each component up to the last given)",
                            plural(length, "element")));

  e.modes.resize(e.nmode2.size());
  std::vector<std::vector<char>> given(e.nmode2.size());
  for (std::size_t i = 0; i < e.nmode2.size(); ++i) {
    e.modes[i].assign(static_cast<std::size_t>(e.nmode2[i]), 0);
    given[i].assign(static_cast<std::size_t>(e.nmode2[i]), 0);
  }
  for (const Item* it : r.items("MODES")) {
    const long long k0 = it->nsub == 2 ? it->sub[0] : 1;
    const long long col = it->nsub == 2 ? it->sub[1] : 1;
    if (col > static_cast<long long>(e.nmode2.size()))
      r.fail(it->line, "MODES",
             fmt::format("{}: column {} holds the modes of component {}, but NMODE2 has {}",
                         element_name("MODES", k0, col), col, col,
                         plural(static_cast<long long>(e.nmode2.size()), "element")));
    const auto c = static_cast<std::size_t>(col - 1);
    for (std::size_t k = 0; k < it->values.size(); ++k) {
      const long long row = k0 + static_cast<long long>(k);
      if (row > e.nmode2[c])
        r.fail(k == 0 ? it->line : it->values[k].line, "MODES",
               fmt::format("{} is beyond the {} of component {} (NMODE2({}) = {})",
                           element_name("MODES", row, col),
                           plural(e.nmode2[c], "mode") + " kept", col, col, e.nmode2[c]));
      const Value& v = it->values[k];
      if (!v.given) continue;
      const int x = static_cast<int>(v.v);
      if (x < 1 || x > 2 * kMaxCoordinates)
        r.fail(v.line, "MODES",
               fmt::format("{}={} is out of range; mode numbers start at 1",
                           element_name("MODES", row, col), x));
      e.modes[c][static_cast<std::size_t>(row - 1)] = x;
      given[c][static_cast<std::size_t>(row - 1)] = 1;
    }
  }
  for (std::size_t c = 0; c < e.modes.size(); ++c) {
    for (std::size_t k = 0; k < e.modes[c].size(); ++k)
      if (given[c][k] == 0)
        r.fail(e.nmode2_lines[c], "MODES",
               fmt::format("{} is not given; NMODE2({}) = {} asks for {} of component {}",
                           element_name("MODES", static_cast<long long>(k) + 1,
                                        static_cast<long long>(c) + 1),
                           c + 1, e.nmode2[c], plural(e.nmode2[c], "mode"), c + 1));
    std::set<int> seen;
    for (std::size_t k = 0; k < e.modes[c].size(); ++k)
      if (!seen.insert(e.modes[c][k]).second)
        r.fail(e.nmode2_lines[c], "MODES",
               fmt::format("mode {} of component {} is listed twice in MODES(1..{},{})",
                           e.modes[c][k], c + 1, e.modes[c].size(), c + 1));
  }
  return e;
}

// $SYN.
Syn resolve_syn(const Resolver& r) {
  Syn s;
  s.line = r.group_line();
  s.ncomp = r.count("NCOMP", 1, kMaxComponents, "the components assembled");
  s.prenam = r.full_real_vector("PRENAM", s.ncomp, fmt::format("NCOMP = {}", s.ncomp));
  s.nrowg = r.count("NROWG", 0, kMaxSystemCoordinates, "the constraints");
  // Columns: as many as the highest column given (bounded before anything is allocated).
  const std::string rows_text =
      fmt::format("{} x {} at most (NROWG = {}; kytoon's bound on the columns)", s.nrowg,
                  kMaxSystemCoordinates, s.nrowg);
  long long cols = 0;
  r.each_matrix("G", s.nrowg, kMaxSystemCoordinates, rows_text,
                [&](long long, long long j, const Value&) { cols = std::max(cols, j); });
  if (static_cast<long long>(s.nrowg) * cols > kMaxMatrixElements) {
    const Item* it = r.first_given("G");
    r.fail(it->line, "G",
           fmt::format("G would be {} x {} = {} elements, more than the {} kytoon allows",
                       s.nrowg, cols, static_cast<long long>(s.nrowg) * cols,
                       kMaxMatrixElements));
  }
  s.g = Eigen::MatrixXd::Zero(s.nrowg, cols);
  r.each_matrix("G", s.nrowg, kMaxSystemCoordinates, rows_text,
                [&](long long i, long long j, const Value& v) { s.g(i - 1, j - 1) = v.v; });
  s.kdep = r.full_int_vector("KDEP", s.nrowg,
                             fmt::format("NROWG = {} (one dependent coordinate per constraint)",
                                         s.nrowg),
                             1, kMaxSystemCoordinates,
                             fmt::format("a p-coordinate of the system, 1 to {}",
                                         kMaxSystemCoordinates));
  std::set<int> seen;
  for (std::size_t k = 0; k < s.kdep.size(); ++k)
    if (!seen.insert(s.kdep[k]).second)
      r.fail(r.first_given("KDEP")->line, "KDEP",
             fmt::format("coordinate {} is listed twice in KDEP: each constraint makes a "
                         "different coordinate dependent",
                         s.kdep[k]));
  return s;
}

// $SHAKE.
Shake resolve_shake(const Resolver& r) {
  Shake s;
  s.line = r.group_line();
  s.more = r.count("MORE", 0, kMaxModes, "the system modes kept; 0: all");
  s.modes = r.full_int_vector("MODES", s.more, fmt::format("MORE = {}", s.more), 1, kMaxModes,
                              "a system mode number, from 1");
  s.naxle = r.count("NAXLE", 1, kMaxSystemCoordinates, "the forced coordinates");
  const std::string axle_text = fmt::format("NAXLE = {}", s.naxle);
  s.laxle = r.full_int_vector("LAXLE", s.naxle, axle_text, 1, kMaxSystemCoordinates,
                              "a u-coordinate of the system, from 1");
  s.nlook = r.count("NLOOK", 1, kMaxSystemCoordinates, "the observed coordinates");
  const std::string look_text = fmt::format("NLOOK = {}", s.nlook);
  s.look = r.full_int_vector("LOOK", s.nlook, look_text, 1, kMaxSystemCoordinates,
                             "a u-coordinate of the system, from 1");
  s.igen = r.integer_in("IGEN", 0, 0, 1,
                        "0 (forces FORC0, FORC1, FORC2 given) or 1 (forces of the generated "
                        "rail components)");
  for (std::string_view name : {"FORC0", "FORC1", "FORC2"}) {
    if (s.igen != 0)
      r.forbid(name, fmt::format("{} is given with IGEN=1, which takes the forces from the "
                                 "generated rail components; leave it out, or set IGEN=0",
                                 name));
  }
  s.forc0 = r.real_vector("FORC0", s.naxle, axle_text);
  s.forc1 = r.real_vector("FORC1", s.naxle, axle_text);
  s.forc2 = r.real_vector("FORC2", s.naxle, axle_text);
  s.phase = r.real_vector("PHASE", s.naxle, axle_text);

  int line = 0;
  s.omin = r.scalar("OMIN", 0, &line);
  if (!(s.omin > 0))
    r.fail(line, "OMIN",
           fmt::format("OMIN={:g}: expected the lowest frequency in Hz, > 0 (the frequency "
                       "axis is logarithmic)",
                       s.omin));
  s.omax = r.scalar("OMAX", 0, &line);
  if (!(s.omax > s.omin))
    r.fail(line, "OMAX",
           fmt::format("OMAX={:g}: expected the highest frequency in Hz, above OMIN={:g}",
                       s.omax, s.omin));
  s.nstep = r.count("NSTEP", 1, kMaxFrequencySteps, "divisions of the frequency range");
  s.kind = r.integer_in("KIND", 2, 0, 2,
                        "0 (displacement), 1 (velocity) or 2 (acceleration response)");

  s.npsd = r.integer("NPSD", 0, &line);
  if (s.npsd == 1 || s.npsd < 0 || s.npsd > kMaxPsdPoints)
    r.fail(line, "NPSD",
           fmt::format("NPSD={} is out of range; expected 0 (no random input) or 2 to {} "
                       "points of the input PSD",
                       s.npsd, kMaxPsdPoints));
  const std::string psd_text = fmt::format("NPSD = {}", s.npsd);
  s.psd = r.full_real_vector("PSD", s.npsd, psd_text);
  s.cycls = r.full_real_vector("CYCLS", s.npsd, psd_text);
  if (s.npsd >= 2) {
    const int at = r.first_given("CYCLS")->line;
    for (int k = 0; k < s.npsd; ++k) {
      if (!(s.psd[static_cast<std::size_t>(k)] > 0))
        r.fail(r.first_given("PSD")->line, "PSD",
               fmt::format("PSD({})={:g}: expected > 0 (the PSD is interpolated on log-log "
                           "axes)",
                           k + 1, s.psd[static_cast<std::size_t>(k)]));
      if (!(s.cycls[static_cast<std::size_t>(k)] > 0) ||
          (k > 0 && !(s.cycls[static_cast<std::size_t>(k)] >
                      s.cycls[static_cast<std::size_t>(k) - 1])))
        r.fail(at, "CYCLS",
               fmt::format("CYCLS({})={:g}: expected frequencies in Hz, > 0 and ascending",
                           k + 1, s.cycls[static_cast<std::size_t>(k)]));
    }
    if (s.cycls.front() > s.omin || s.cycls.back() < s.omax)
      r.fail(at, "CYCLS",
             fmt::format("CYCLS = {:g} ... {:g} Hz does not bound the frequency range OMIN={:g} "
                         "to OMAX={:g}: expected CYCLS(1) <= OMIN and CYCLS(NPSD) >= OMAX",
                         s.cycls.front(), s.cycls.back(), s.omin, s.omax));
  }

  s.isin = r.integer_in("ISIN", 0, 0, 1, "0 or 1 (response to a sinusoidal input)");
  s.hite = r.scalar("HITE", 0);
  s.hertz = r.scalar("HERTZ", 0, &line);
  if (s.isin == 1) {
    if (s.npsd >= 2)
      r.fail(r.first_given("ISIN")->line, "ISIN",
             "ISIN=1 with NPSD >= 2: a $SHAKE group computes the response to a random input "
             "or to a sinusoidal one, not both");
    if (!(s.hertz > 0))
      r.fail(r.given("HERTZ") ? line : r.first_given("ISIN")->line, "HERTZ",
             fmt::format("HERTZ={:g} with ISIN=1: expected the frequency in Hz of the "
                         "sinusoidal input, > 0",
                         s.hertz));
  }
  s.iplot = r.integer_in("IPLOT", 0, 0, 1, "0 or 1 (frequency-response plots)");
  s.nplot.assign(static_cast<std::size_t>(s.nlook), 0);
  r.each_vector("NPLOT", s.nlook, look_text, [&](long long i, const Value& v) {
    s.nplot[static_cast<std::size_t>(i - 1)] = static_cast<int>(v.v);
  });
  s.size = r.scalar("SIZE", s.size, &line);
  if (!(s.size > 0 && s.size <= kMaxPlotSize))
    r.fail(line, "SIZE",
           fmt::format("SIZE={:g}: expected the height of the plots in inches, > 0 and at "
                       "most {:g}",
                       s.size, kMaxPlotSize));
  return s;
}

// ---------------------------------------------------------------------------------------
// The text of the deck.

class DeckReader {
 public:
  DeckReader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::vector<Case> read() {
    std::vector<Case> cases;
    int ifout = 0;  // IFOUT keeps its value from one $START to the next
    for (;;) {
      text_.skip_blank_lines();
      if (text_.at_end()) break;
      reject_group_as_title();
      Case c;
      c.line = text_.line();
      c.title = std::string(fortran::trim(fortran::card_title(text_.card())));
      text_.next_line();
      for (;;) {
        const int start_line = read_group_head(start_group(), c, nullptr);
        const GroupText start = read_group_body(start_group(), start_line);
        Step step = resolve_start(Resolver(start, file_), ifout);
        if (step.ntype == 5) {
          c.steps.push_back(std::move(step));
          break;
        }
        const GroupInfo& called = kGroups[static_cast<std::size_t>(step.ntype)];
        const int group_line = read_group_head(called, c, &step);
        const GroupText body = read_group_body(called, group_line);
        const Resolver r(body, file_);
        switch (step.ntype) {
          case 1: step.group = resolve_compo(r); break;
          case 2: step.group = resolve_editt(r); break;
          case 3: step.group = resolve_syn(r); break;
          default: step.group = resolve_shake(r); break;
        }
        c.steps.push_back(std::move(step));
      }
      cases.push_back(std::move(c));
    }
    if (cases.empty())
      throw InputError(file_, text_.last_line(), "",
                       "the deck holds no case: expected a title card, then pairs of NAMELIST "
                       "groups ($START and the group its NTYPE calls for) up to $START NTYPE=5");
    return cases;
  }

 private:
  [[noreturn]] void fail(int line, std::string_view key, const std::string& what) const {
    throw InputError(file_, line, std::string(key), what);
  }

  // A group or a terminator is not a title: a case whose title card is missing would
  // otherwise take its first group line as the title.
  void reject_group_as_title() const {
    const auto mark = text_.group_mark();
    if (!mark) return;
    if (find_group(mark->name) != nullptr)
      fail(text_.line(), fmt::format("{}{}", mark->lead, fortran::upper(mark->name)),
           "a NAMELIST group where the title card of a case was expected: each case begins "
           "with a title card (up to 80 characters), then its $START group");
    if (fortran::is_terminator(mark->lead, mark->name))
      fail(text_.line(), std::string(mark->text),
           "a group terminator where the title card of a case was expected (a terminator too "
           "many, or a case that ends without its groups)");
  }

  // Reads the `$NAME` that opens the group `want`; returns its line. `c` is the case read;
  // `step`, when not null, is the $START that calls for the group.
  int read_group_head(const GroupInfo& want, const Case& c, const Step* step) {
    const auto expected = [&] {
      return step == nullptr
                 ? std::string("$START (each step of a case is a $START group and the group "
                               "its NTYPE calls for, up to $START NTYPE=5)")
                 : fmt::format("${}, which $START NTYPE={} at line {} calls for", want.name,
                               step->ntype, step->line);
    };
    text_.skip_blank_lines();
    if (text_.at_end()) {
      if (step == nullptr)
        fail(text_.last_line(), "$START",
             fmt::format("the deck ends inside the case that begins at line {}: expected "
                         "{}; a case ends with $START NTYPE=5",
                         c.line, expected()));
      fail(text_.last_line(), fmt::format("${}", want.name),
           fmt::format("the deck ends before {}", expected()));
    }
    text_.skip_blanks();
    const char lead = text_.cur();
    if (lead != '$' && lead != '&')
      fail(text_.line(), "",
           fmt::format("expected {}, found \"{}\"", expected(), fortran::excerpt(text_.card())));
    text_.advance();
    const std::string_view name = text_.read_name();
    const GroupInfo* g = find_group(name);
    const std::string key = fmt::format("{}{}", lead, fortran::upper(name));
    if (g == nullptr) {
      std::vector<std::string_view> names;
      for (const auto& k : kGroups) names.push_back(k.name);
      fail(text_.line(), key,
           fmt::format("unknown NAMELIST group; expected {} (did you mean ${}?)", expected(),
                       models::nearest_word(name, names)));
    }
    if (g != &want) fail(text_.line(), key, fmt::format("expected {}, found {}", expected(), key));
    return text_.line();
  }

  [[noreturn]] void unterminated(const GroupInfo& g, int group_line,
                                 const std::string& before) const {
    fail(group_line, fmt::format("${}", g.name),
         fmt::format("the group ${} that begins at line {} is not closed by {} before {}",
                     g.name, group_line, kTerminators, before));
  }

  // Reads the items of a group up to and including its terminator.
  GroupText read_group_body(const GroupInfo& g, int group_line) {
    GroupText out;
    out.info = &g;
    out.line = group_line;
    for (;;) {
      if (!text_.skip_separators(true)) unterminated(g, group_line, "the end of the deck");
      const char c = text_.cur();
      if (c == '/') {
        text_.advance();
        end_of_group(g);
        return out;
      }
      if (c == '$' || c == '&') {
        const int at = text_.line();
        text_.advance();
        const std::string_view word = text_.read_name();
        if (fortran::is_terminator(c, word)) {
          end_of_group(g);
          return out;
        }
        const std::string key = fmt::format("{}{}", c, fortran::upper(word));
        if (find_group(word) != nullptr)
          unterminated(g, group_line, fmt::format("{} at line {}", key, at));
        fail(at, key, fmt::format("unexpected inside ${}; a group ends with {}", g.name,
                                  kTerminators));
      }
      if (!is_alpha(c))
        fail(text_.line(), fmt::format("${}", g.name),
             fmt::format("expected a variable name of ${}, found \"{}\"", g.name,
                         text_.peek_token(",")));
      out.items.push_back(read_item(g));
    }
  }

  // After a terminator: the rest of the card is blank.
  void end_of_group(const GroupInfo& g) {
    const std::string_view after = text_.rest();
    if (!is_blank(after))
      fail(text_.line(), fmt::format("${}", g.name),
           fmt::format("unexpected \"{}\" after the end of ${}; the next group or case "
                       "begins on a new card",
                       fortran::excerpt(after), g.name));
    text_.next_line();
  }

  [[noreturn]] void unknown_name(const GroupInfo& g, std::string_view name, int at) const {
    const std::string key = fortran::upper(name);
    for (const auto& other : kGroups)
      if (&other != &g && find_var(other, name) != nullptr)
        fail(at, key,
             fmt::format("{} is a variable of ${}, not of ${}{}", key, other.name, g.name,
                         &other == &start_group()
                             ? fmt::format(" (is the ${} group's terminator missing?)", g.name)
                             : std::string()));
    std::vector<std::string_view> names;
    for (const auto& v : g.vars) names.push_back(v.name);
    fail(at, key,
         fmt::format("unknown variable of ${}; did you mean {}?", g.name,
                     models::nearest_word(name, names)));
  }

  // One index of a subscript: a positive integer literal.
  long long read_index(const Var& var, int at) {
    if (!text_.skip_separators(false))
      fail(at, var.name, fmt::format("{}( is not closed", var.name));
    const std::string_view text = text_.read_token(",)");
    int v = 0;
    const NumberStatus st = fortran::scan_fortran_integer(text, v);
    if (st == NumberStatus::out_of_range || (st == NumberStatus::ok && v < 1))
      fail(text_.line(), var.name,
           fmt::format("index {} of {} is out of range: indices start at 1", text, var.name));
    if (st != NumberStatus::ok)
      fail(text_.line(), var.name,
           fmt::format("\"{}\" is not an index of {}; expected a positive integer",
                       fortran::excerpt(text), var.name));
    return v;
  }

  Item read_item(const GroupInfo& g) {
    Item it;
    it.line = text_.line();
    const std::string_view name = text_.read_name();
    it.var = find_var(g, name);
    if (it.var == nullptr) unknown_name(g, name, it.line);
    const Var& var = *it.var;

    const auto found = [&] {
      return text_.at_end() ? std::string("the end of the deck")
                            : fmt::format("\"{}\"", fortran::excerpt(text_.rest()));
    };
    if (!text_.skip_separators(false))
      fail(it.line, var.name, fmt::format("expected '=' after {}, found {}", name, found()));
    if (text_.cur() == '(') {
      text_.advance();
      for (;;) {
        if (it.nsub == 2)
          fail(text_.line(), var.name, fmt::format("{} takes at most two indices", var.name));
        it.sub[static_cast<std::size_t>(it.nsub++)] = read_index(var, it.line);
        if (!text_.skip_separators(false)) break;
        if (text_.cur() == ',') {
          text_.advance();
          continue;
        }
        if (text_.cur() == ')') break;
        fail(text_.line(), var.name,
             fmt::format("expected ',' or ')' in the indices of {}, found {}", var.name,
                         found()));
      }
      if (text_.at_end()) fail(it.line, var.name, fmt::format("{}( is not closed", var.name));
      text_.advance();  // ')'
      const int want = var.shape == Shape::scalar ? 0 : var.shape == Shape::vector ? 1 : 2;
      if (it.nsub != want)
        fail(it.line, var.name,
             want == 0 ? fmt::format("{} is a single value, not an array: write {}=v",
                                     var.name, var.name)
             : want == 1
                 ? fmt::format("{} is a vector: write {}(i)=a,b,...", var.name, var.name)
                 : fmt::format("{} is a matrix: write {}(i,j)=a,b,... (filled column by "
                               "column)",
                               var.name, var.name));
      if (!text_.skip_separators(false))
        fail(it.line, var.name, fmt::format("expected '=' after {}(...), found {}", name, found()));
    }
    if (text_.cur() != '=')
      fail(it.line, var.name, fmt::format("expected '=' after {}, found {}", name, found()));
    text_.advance();
    read_values(it);
    return it;
  }

  // The list after '=': values separated by commas or blanks; an empty item between commas
  // leaves its element. The list ends at the next name or at a terminator.
  void read_values(Item& it) {
    const Var& var = *it.var;
    for (;;) {
      if (!text_.skip_separators(false)) break;
      const char c = text_.cur();
      if (c == ',') {
        it.values.push_back(Value{text_.line(), false, 0});
        text_.advance();
        continue;
      }
      if (is_alpha(c) || c == '$' || c == '&' || c == '/') break;
      const std::string_view text = text_.read_token(",$&/=");
      if (text.empty())
        fail(text_.line(), var.name,
             fmt::format("unexpected '{}' in the values of {}", c, var.name));
      it.values.push_back(Value{text_.line(), true, number(var, text)});
      if (text_.skip_separators(false) && text_.cur() == ',') text_.advance();
    }
    if (it.values.empty())
      fail(it.line, var.name,
           fmt::format("missing value after {}=; expected {} (an element left as it is is "
                       "written {}=,)",
                       var.name, expected_value(var), var.name));
  }

  static std::string expected_value(const Var& var) {
    return var.type == Type::integer
               ? fmt::format("an INTEGER such as {}=1", var.name)
               : std::string("a FORTRAN real such as 1., .5, -2.8125E5 or 1.D0");
  }

  double number(const Var& var, std::string_view text) const {
    if (var.type == Type::integer) {
      int v = 0;
      switch (fortran::scan_fortran_integer(text, v)) {
        case NumberStatus::ok:
          return v;
        case NumberStatus::out_of_range:
          fail(text_.line(), var.name,
               fmt::format("\"{}\" is out of the range of an INTEGER", fortran::excerpt(text)));
        case NumberStatus::malformed:
          break;
      }
      double d = 0;
      if (fortran::scan_fortran_real(text, d) != NumberStatus::malformed)
        fail(text_.line(), var.name,
             fmt::format("\"{}\" is not an integer; {} is an INTEGER, e.g. {}=1",
                         fortran::excerpt(text), var.name, var.name));
      fail(text_.line(), var.name,
           fmt::format("\"{}\" is not a number; expected {}", fortran::excerpt(text),
                       expected_value(var)));
    }
    double d = 0;
    switch (fortran::scan_fortran_real(text, d)) {
      case NumberStatus::ok:
        break;
      case NumberStatus::out_of_range:
        fail(text_.line(), var.name,
             fmt::format("\"{}\" is out of the range of a double (a finite number with "
                         "|x| between 2.2E-308 and 1.8E308, or 0)",
                         fortran::excerpt(text)));
      case NumberStatus::malformed:
        fail(text_.line(), var.name,
             fmt::format("\"{}\" is not a number; expected {}", fortran::excerpt(text),
                         expected_value(var)));
    }
    if (!std::isfinite(d))
      fail(text_.line(), var.name,
           fmt::format("\"{}\" is not a finite number", fortran::excerpt(text)));
    return d;
  }

  fortran::DeckCursor text_;
  const std::string& file_;
};

}  // namespace

std::vector<Case> read_deck(std::string_view text, const std::string& file) {
  require_utf8(text, file);
  return DeckReader(text, file).read();
}

}  // namespace kytoon::app::dynalist
