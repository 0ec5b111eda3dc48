// Reader of the report's card decks (NAMELIST $LONGDTA / $LATDATA); see namelist_deck.h.
#include "app/namelist_deck.h"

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
using fortran::NumberStatus;
using fortran::scan_fortran_real;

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

// End a value or a stray token (besides blanks): separator, terminators, '='.
constexpr std::string_view kDelimiters = ",$&/=";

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
  DeckReader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::vector<CaseConfig> read() {
    std::array<GroupState, kGroups.size()> states;
    std::vector<CaseConfig> cases;
    for (;;) {
      text_.skip_blank_lines();
      if (text_.at_end()) break;
      const int card = text_.line();
      reject_group_as_card();
      CaseConfig c;
      c.title = card_title(text_.card());
      c.source = file_;
      c.line = card;
      text_.next_line();
      const GroupInfo& g = read_group_start(card);
      GroupState& state = states[static_cast<std::size_t>(&g - kGroups.data())];
      read_group_body(g, state);
      c.params = state.params;
      c.set_at = state.set_at;
      c.axes = {g.axis};
      c.from_deck = true;
      c.axes_line = group_line_;
      cases.push_back(std::move(c));
    }
    if (cases.empty())
      throw InputError(file_, text_.last_line(), "",
                       "the deck holds no case: expected an identification card followed by "
                       "a NAMELIST group $LONGDTA or $LATDATA");
    return cases;
  }

 private:
  // A title line is not a group: a case whose identification card is missing would
  // otherwise take its group line as the title.
  void reject_group_as_card() const {
    const auto mark = text_.group_mark();
    if (!mark || find_group(mark->name) == nullptr) return;
    throw InputError(
        file_, text_.line(), std::string(mark->text),
        fmt::format("a NAMELIST group where an identification card was expected: each case "
                    "is a title line followed by its group"));
  }

  // `card` is the line of the identification card.
  const GroupInfo& read_group_start(int card) {
    text_.skip_blank_lines();
    if (text_.at_end())
      throw InputError(file_, card, "",
                       fmt::format("expected a NAMELIST group $LONGDTA or $LATDATA after the "
                                   "identification card at line {}, found the end of the deck",
                                   card));
    text_.skip_blanks();
    const char lead = text_.cur();
    if (lead != '$' && lead != '&')
      throw InputError(file_, text_.line(), "",
                       fmt::format("expected a NAMELIST group $LONGDTA or $LATDATA after the "
                                   "identification card at line {}, found \"{}\"",
                                   card, excerpt(text_.card())));
    text_.advance();
    const std::string_view name = text_.read_name();
    const GroupInfo* g = find_group(name);
    if (g == nullptr)
      throw InputError(file_, text_.line(), fmt::format("{}{}", lead, name),
                       fmt::format("unknown NAMELIST group; expected $LONGDTA or $LATDATA "
                                   "after the identification card at line {}",
                                   card));
    group_line_ = text_.line();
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
      if (!text_.skip_separators(true)) unterminated(g, "the end of the deck");
      const char c = text_.cur();
      if (c == '/') {
        text_.advance();
        return end_of_group(g);
      }
      if (c == '$' || c == '&') {
        const int at = text_.line();
        text_.advance();
        const std::string_view word = text_.read_name();
        if (fortran::is_terminator(c, word)) return end_of_group(g);
        if (find_group(word) != nullptr)
          unterminated(g, fmt::format("{}{} at line {}", c, word, at));
        throw InputError(file_, at, fmt::format("{}{}", c, word),
                         fmt::format("unexpected inside ${}; a group ends with {}", g.name,
                                     kTerminators));
      }
      if (!is_alpha(c))
        throw InputError(file_, text_.line(), fmt::format("${}", g.name),
                         fmt::format("expected a variable name, found \"{}\"",
                                     text_.peek_token(kDelimiters)));
      read_assignment(g, state);
    }
  }

  void read_assignment(const GroupInfo& g, GroupState& state) {
    const bool first_on_line = is_blank(text_.before());
    const int name_line = text_.line();
    const std::string_view name = text_.read_name();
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

    if (!text_.skip_separators(false) || text_.cur() != '=')
      throw InputError(file_, name_line, key,
                       fmt::format("expected '=' after {}, found {}", name,
                                   text_.at_end()
                                       ? std::string("the end of the deck")
                                       : fmt::format("\"{}\"", excerpt(text_.rest()))));
    text_.advance();

    const auto missing_value = [&] {
      return InputError(file_, name_line, key,
                        fmt::format("missing value after '{}='; expected {}", name,
                                    kRealExpected));
    };
    if (!text_.skip_separators(false)) throw missing_value();
    const std::string_view text = text_.read_token(kDelimiters);
    // "VMIN= NVEL=51": the word after '=' is the next name, not a value.
    if (text.empty() || fortran::trim(text_.rest()).starts_with('=')) throw missing_value();

    double value = 0.0;
    switch (scan_fortran_real(text, value)) {
      case NumberStatus::ok:
        break;
      case NumberStatus::malformed:
        throw InputError(file_, text_.line(), key,
                         fmt::format("\"{}\" is not a number; expected {}", text, kRealExpected));
      case NumberStatus::out_of_range:
        throw InputError(file_, text_.line(), key,
                         fmt::format("\"{}\" is out of the range of a double", text));
    }
    if (std::holds_alternative<int models::BalloonParameters::*>(info->member) &&
        (value != std::floor(value) || std::fabs(value) > static_cast<double>(INT_MAX)))
      throw InputError(file_, text_.line(), key,
                       fmt::format("\"{}\" is not an integer; {} is an INTEGER, e.g. {}=51",
                                   text, key, key));
    models::set_parameter(state.params, *info, value);
    state.set_at[key] = name_line;
  }

  void end_of_group(const GroupInfo& g) {
    const std::string_view after = text_.rest();
    if (!is_blank(after))
      throw InputError(file_, text_.line(), fmt::format("${}", g.name),
                       fmt::format("unexpected \"{}\" after the end of the group; the next "
                                   "case starts on a new line with its identification card",
                                   excerpt(after)));
    text_.next_line();
  }

  fortran::DeckCursor text_;
  const std::string& file_;
  int group_line_ = 0;  // line of the group being read (1-based)
};

}  // namespace

std::vector<CaseConfig> read_card_deck(std::string_view text, const std::string& file) {
  return DeckReader(text, file).read();
}

}  // namespace kytoon::app
