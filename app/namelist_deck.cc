// Reader of the report's card decks (NAMELIST $LONGDTA / $LATDATA); see namelist_deck.h.
#include "app/namelist_deck.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstddef>
#include <map>
#include <variant>

#include <fmt/format.h>

#include "app/fortran_text.h"
#include "models/errors.h"

namespace kytoon::app {
namespace {

using fortran::card_title;
using fortran::excerpt;
using fortran::iequal;
using fortran::is_alpha;
using fortran::is_blank;
using fortran::is_blank_char;
using fortran::is_name_char;
using fortran::NumberStatus;
using fortran::scan_fortran_real;
using fortran::split_lines;
using fortran::trim;

constexpr std::string_view kRealExpected = "a FORTRAN real such as 1., .5, 0.1E+01 or 1.D0";
constexpr std::string_view kTerminators = "$, $END, &END or /";

struct GroupInfo {
  std::string_view name;  // upper case, without the leading $ or &
  unsigned bit;           // models::NamelistGroup
  linear::Axis axis;
};

constexpr std::array kGroups = {
    GroupInfo{"LONGDTA", models::kLongdta, linear::Axis::longitudinal},
    GroupInfo{"LATDATA", models::kLatdata, linear::Axis::lateral},
};

// The running values of one group: as in the FORTRAN programs, each NAMELIST read changes
// only the variables it names.
struct GroupState {
  models::BalloonParameters params;
  std::map<std::string, int> set_at;
};

// Ends a value or a stray token (besides blanks): separator, terminators, '='.
bool is_delimiter(char c) { return std::string_view(",$&/=").find(c) != std::string_view::npos; }

const GroupInfo* find_group(std::string_view name) {
  for (const auto& g : kGroups)
    if (iequal(g.name, name)) return &g;
  return nullptr;
}

// The names a group accepts, as the report spells them (LATDATA writes DELCM as DELCLM).
std::vector<std::string_view> group_names(const GroupInfo& g) {
  std::vector<std::string_view> names;
  for (const auto& info : models::parameter_table())
    if ((info.groups & g.bit) != 0) names.push_back(info.name);
  if (g.bit == models::kLatdata) names.push_back("DELCLM");
  return names;
}

class DeckReader {
 public:
  DeckReader(std::string_view text, const std::string& file)
      : lines_(split_lines(text)), file_(file) {}

  std::vector<CaseConfig> read() {
    std::array<GroupState, kGroups.size()> states;
    std::vector<CaseConfig> cases;
    for (;;) {
      skip_blank_lines();
      if (at_end()) break;
      const std::size_t card = li_;
      reject_group_as_card();
      CaseConfig c;
      c.title = card_title(lines_[card]);
      c.source = file_;
      c.line = line_number(card);
      ++li_;
      const GroupInfo& g = read_group_start(card);
      GroupState& state = states[static_cast<std::size_t>(&g - kGroups.data())];
      read_group_body(g, state);
      c.params = state.params;
      c.set_at = state.set_at;
      c.axes = {g.axis};
      cases.push_back(std::move(c));
    }
    if (cases.empty())
      throw InputError(file_, std::max(1, static_cast<int>(lines_.size())), "",
                       "the deck holds no case: expected an identification card followed by "
                       "a NAMELIST group $LONGDTA or $LATDATA");
    return cases;
  }

 private:
  static int line_number(std::size_t index) { return static_cast<int>(index) + 1; }
  int line() const { return line_number(li_); }
  bool at_end() const { return li_ >= lines_.size(); }
  std::string_view rest() const { return lines_[li_].substr(pos_); }
  char cur() const { return lines_[li_][pos_]; }

  void skip_blank_lines() {
    while (!at_end() && is_blank(lines_[li_])) ++li_;
    pos_ = 0;
  }

  // Skips blanks and, if `commas`, commas, moving on to later lines. False at the end of
  // the text.
  bool skip_separators(bool commas) {
    while (!at_end()) {
      const std::string_view l = lines_[li_];
      while (pos_ < l.size() && (is_blank_char(l[pos_]) || (commas && l[pos_] == ','))) ++pos_;
      if (pos_ < l.size()) return true;
      ++li_;
      pos_ = 0;
    }
    return false;
  }

  std::string_view read_name() {
    const std::string_view l = lines_[li_];
    const std::size_t start = pos_;
    while (pos_ < l.size() && is_name_char(l[pos_])) ++pos_;
    return l.substr(start, pos_ - start);
  }

  // A title line is not a group: a case whose identification card is missing would
  // otherwise take its group line as the title.
  void reject_group_as_card() const {
    const std::string_view l = trim(lines_[li_]);
    if (l.size() < 2 || (l[0] != '$' && l[0] != '&')) return;
    std::size_t n = 1;
    while (n < l.size() && is_name_char(l[n])) ++n;
    if (find_group(l.substr(1, n - 1)) == nullptr) return;
    throw InputError(
        file_, line(), std::string(l.substr(0, n)),
        fmt::format("a NAMELIST group where an identification card was expected: each case "
                    "is a title line followed by its group"));
  }

  const GroupInfo& read_group_start(std::size_t card) {
    skip_blank_lines();
    if (at_end())
      throw InputError(file_, line_number(card), "",
                       fmt::format("expected a NAMELIST group $LONGDTA or $LATDATA after the "
                                   "identification card at line {}, found the end of the deck",
                                   line_number(card)));
    const std::string_view l = lines_[li_];
    while (pos_ < l.size() && is_blank_char(l[pos_])) ++pos_;
    if (cur() != '$' && cur() != '&')
      throw InputError(file_, line(), "",
                       fmt::format("expected a NAMELIST group $LONGDTA or $LATDATA after the "
                                   "identification card at line {}, found \"{}\"",
                                   line_number(card), excerpt(l)));
    const char lead = cur();
    ++pos_;
    const std::string_view name = read_name();
    const GroupInfo* g = find_group(name);
    if (g == nullptr)
      throw InputError(file_, line(), fmt::format("{}{}", lead, name),
                       fmt::format("unknown NAMELIST group; expected $LONGDTA or $LATDATA "
                                   "after the identification card at line {}",
                                   line_number(card)));
    group_line_ = line();
    return *g;
  }

  [[noreturn]] void unterminated(const GroupInfo& g, std::string_view before) const {
    throw InputError(file_, group_line_, fmt::format("${}", g.name),
                     fmt::format("the NAMELIST group started at line {} is not terminated by "
                                 "{} before {}",
                                 group_line_, kTerminators, before));
  }

  // Reads assignments up to and including the group's terminator.
  void read_group_body(const GroupInfo& g, GroupState& state) {
    for (;;) {
      if (!skip_separators(true)) unterminated(g, "the end of the deck");
      const char c = cur();
      if (c == '/') {
        ++pos_;
        return end_of_group(g);
      }
      if (c == '$' || c == '&') {
        const int at = line();
        ++pos_;
        const std::string_view word = read_name();
        if ((c == '$' && word.empty()) || iequal(word, "END")) return end_of_group(g);
        if (find_group(word) != nullptr)
          unterminated(g, fmt::format("{}{} at line {}", c, word, at));
        throw InputError(file_, at, fmt::format("{}{}", c, word),
                         fmt::format("unexpected inside ${}; a group ends with {}", g.name,
                                     kTerminators));
      }
      if (!is_alpha(c)) {
        std::size_t n = 0;
        const std::string_view r = rest();
        while (n < r.size() && !is_blank_char(r[n]) && !is_delimiter(r[n])) ++n;
        throw InputError(file_, line(), fmt::format("${}", g.name),
                         fmt::format("expected a variable name, found \"{}\"", r.substr(0, n)));
      }
      read_assignment(g, state);
    }
  }

  void read_assignment(const GroupInfo& g, GroupState& state) {
    const bool first_on_line = is_blank(lines_[li_].substr(0, pos_));
    const int name_line = line();
    const std::string_view name = read_name();
    const models::ParameterInfo* info = models::find_parameter(name);
    if (info == nullptr) {
      std::string what = fmt::format("unknown variable of ${}; did you mean {}?", g.name,
                                     models::nearest_word(name, group_names(g)));
      if (first_on_line && name_line != group_line_)
        what += fmt::format(" (if this line is the next identification card, the group "
                            "started at line {} lacks its terminator {})",
                            group_line_, kTerminators);
      throw InputError(file_, name_line, std::string(name), what);
    }
    const std::string key(info->name);
    if ((info->groups & g.bit) == 0) {
      const std::string_view other = g.bit == models::kLongdta ? "LATDATA" : "LONGDTA";
      throw InputError(file_, name_line, key,
                       fmt::format("{} belongs to ${}, not to ${}", key, other, g.name));
    }

    if (!skip_separators(false) || cur() != '=')
      throw InputError(file_, name_line, key,
                       fmt::format("expected '=' after {}, found {}", name,
                                   at_end() ? std::string("the end of the deck")
                                            : fmt::format("\"{}\"", excerpt(rest()))));
    ++pos_;

    const auto missing_value = [&] {
      return InputError(file_, name_line, key,
                        fmt::format("missing value after '{}='; expected {}", name,
                                    kRealExpected));
    };
    if (!skip_separators(false)) throw missing_value();
    const std::string_view l = lines_[li_];
    const std::size_t start = pos_;
    while (pos_ < l.size() && !is_blank_char(l[pos_]) && !is_delimiter(l[pos_])) ++pos_;
    const std::string_view text = l.substr(start, pos_ - start);
    // "VMIN= NVEL=51": the word after '=' is the next name, not a value.
    std::size_t next = pos_;
    while (next < l.size() && is_blank_char(l[next])) ++next;
    if (text.empty() || (next < l.size() && l[next] == '=')) throw missing_value();

    double value = 0.0;
    switch (scan_fortran_real(text, value)) {
      case NumberStatus::ok:
        break;
      case NumberStatus::malformed:
        throw InputError(file_, line(), key,
                         fmt::format("\"{}\" is not a number; expected {}", text, kRealExpected));
      case NumberStatus::out_of_range:
        throw InputError(file_, line(), key,
                         fmt::format("\"{}\" is out of the range of a double", text));
    }
    if (std::holds_alternative<int models::BalloonParameters::*>(info->member) &&
        (value != std::floor(value) || std::fabs(value) > static_cast<double>(INT_MAX)))
      throw InputError(file_, line(), key,
                       fmt::format("\"{}\" is not an integer; {} is an INTEGER, e.g. {}=51",
                                   text, key, key));
    models::set_parameter(state.params, *info, value);
    state.set_at[key] = name_line;
  }

  void end_of_group(const GroupInfo& g) {
    const std::string_view after = rest();
    if (!is_blank(after))
      throw InputError(file_, line(), fmt::format("${}", g.name),
                       fmt::format("unexpected \"{}\" after the end of the group; the next "
                                   "case starts on a new line with its identification card",
                                   excerpt(after)));
    ++li_;
    pos_ = 0;
  }

  std::vector<std::string_view> lines_;
  const std::string& file_;
  std::size_t li_ = 0;   // current line (0-based)
  std::size_t pos_ = 0;  // current column in it (0-based)
  int group_line_ = 0;   // line of the group being read (1-based)
};

}  // namespace

std::vector<CaseConfig> read_card_deck(std::string_view text, const std::string& file) {
  return DeckReader(text, file).read();
}

}  // namespace kytoon::app
