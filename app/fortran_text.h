// The text of FORTRAN card decks, as kytoon's NAMELIST readers see it (the 1973 card decks,
// app/namelist_deck.h, and DYNALIST II decks, app/dynalist_deck.h): lines, blanks, names
// compared without regard to case, the title card, FORTRAN numeric literals and the cursor
// both readers move through a deck with.
#pragma once

#include <cctype>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kytoon::app {

// A FORTRAN real or integer literal: [sign] digits [. digits] [E|D [sign] digits], at least
// one digit before or after the point. Returns false if `s` is not one.
bool parse_fortran_real(std::string_view s, double& value);

namespace fortran {

inline bool is_blank_char(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
inline bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
inline bool is_alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
inline bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}
inline char upper(char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); }

// Equal but for the case of ASCII letters.
bool iequal(std::string_view a, std::string_view b);
// `s` in upper case.
std::string upper(std::string_view s);

bool is_blank(std::string_view s);  // empty or blanks only
std::string_view trim_right(std::string_view s);
std::string_view trim(std::string_view s);

// A short excerpt of a line for messages: trimmed, at most 40 characters.
std::string excerpt(std::string_view s);

// The title of a title (identification) card: columns 1-80, trailing blanks removed
// (without cutting a UTF-8 sequence in two).
std::string card_title(std::string_view card);

// The lines of `text` without their line ends (LF or CR LF); a UTF-8 byte-order mark at
// the start is dropped. Line k of the deck is element k - 1.
std::vector<std::string_view> split_lines(std::string_view text);

enum class NumberStatus { ok, malformed, out_of_range };

// A FORTRAN real or integer literal (see parse_fortran_real); out_of_range when it does
// not fit a double (overflow, or underflow to a subnormal or zero).
NumberStatus scan_fortran_real(std::string_view s, double& value);

// A FORTRAN integer literal: [sign] digits; out_of_range outside the range of int.
NumberStatus scan_fortran_integer(std::string_view s, int& value);

// True if `lead` and the name after it close a NAMELIST group: `$`, `$END` or `&END`.
bool is_terminator(char lead, std::string_view name);

// A card that opens with `$` or `&` (after blanks): a group head or a terminator.
struct GroupMark {
  char lead;              // '$' or '&'
  std::string_view name;  // the name after it, as written; empty for a lone `$`
  std::string_view text;  // the lead and the name, as written
};

// The reader's place in the cards of a deck: a card (line) and a column in it. The text
// the cursor is made from must outlive it. Members that read the current card (`card`,
// `rest`, `cur`, `read_name`, ...) require `!at_end()`; `cur` also a column before the
// card's end.
class DeckCursor {
 public:
  explicit DeckCursor(std::string_view text) : lines_(split_lines(text)) {}

  int line() const { return static_cast<int>(li_) + 1; }  // of the current card (1-based)
  // The deck's last line, 1 for an empty deck (where errors about the whole deck point).
  int last_line() const { return lines_.empty() ? 1 : static_cast<int>(lines_.size()); }
  bool at_end() const { return li_ >= lines_.size(); }

  std::string_view card() const { return lines_[li_]; }
  std::string_view rest() const { return card().substr(pos_); }  // from the column on
  std::string_view before() const { return card().substr(0, pos_); }  // up to the column
  char cur() const { return card()[pos_]; }

  void advance() { ++pos_; }  // past the current character
  void next_line() {
    ++li_;
    pos_ = 0;
  }
  // Moves to the first card from the current one on that is not blank (or to the end), at
  // its first column.
  void skip_blank_lines();
  // Skips blanks on the current card.
  void skip_blanks();
  // Skips blanks and, if `commas`, commas, moving on to later cards. False at the end of
  // the text.
  bool skip_separators(bool commas);

  // The run of name characters (letters, digits, '_') from the column on, moved past.
  std::string_view read_name();
  // The run of characters from the column on that are neither blanks nor in `delimiters`:
  // `peek_token` leaves the column where it is, `read_token` moves past the run.
  std::string_view peek_token(std::string_view delimiters) const;
  std::string_view read_token(std::string_view delimiters);

  // The group head or terminator that the current card opens with, if it opens with one.
  std::optional<GroupMark> group_mark() const;

 private:
  std::vector<std::string_view> lines_;
  std::size_t li_ = 0;   // current card (0-based)
  std::size_t pos_ = 0;  // current column in it (0-based)
};

}  // namespace fortran
}  // namespace kytoon::app
