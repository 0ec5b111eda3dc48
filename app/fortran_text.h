// The text of FORTRAN card decks, as kytoon's NAMELIST readers see it (the 1973 card decks,
// app/namelist_deck.h, and DYNALIST II decks, app/dynalist_deck.h): lines, blanks, names
// compared without regard to case, the title card and FORTRAN numeric literals.
#pragma once

#include <cctype>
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

}  // namespace fortran
}  // namespace kytoon::app
