// The text of FORTRAN card decks; see fortran_text.h.
#include "app/fortran_text.h"

#include <charconv>
#include <cstddef>
#include <system_error>

namespace kytoon::app {
namespace fortran {

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (upper(a[i]) != upper(b[i])) return false;
  return true;
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = upper(c);
  return u;
}

bool is_blank(std::string_view s) {
  for (char c : s)
    if (!is_blank_char(c)) return false;
  return true;
}

std::string_view trim_right(std::string_view s) {
  while (!s.empty() && is_blank_char(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank_char(s.front())) s.remove_prefix(1);
  return trim_right(s);
}

std::string excerpt(std::string_view s) {
  s = trim(s);
  if (s.size() <= 40) return std::string(s);
  return std::string(s.substr(0, 37)) + "...";
}

std::string card_title(std::string_view card) {
  if (card.size() > 80) {
    std::size_t cut = 80;
    while (cut > 0 && (static_cast<unsigned char>(card[cut]) & 0xC0u) == 0x80u) --cut;
    card = card.substr(0, cut);
  }
  return std::string(trim_right(card));
}

std::vector<std::string_view> split_lines(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte-order mark
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return lines;
}

namespace {

// Moves past an optional sign at s[i]; appends '-' to `buf` for a minus (std::from_chars
// takes no '+').
void copy_sign(std::string_view s, std::size_t& i, std::string& buf) {
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    if (s[i] == '-') buf.push_back('-');
    ++i;
  }
}

// Appends the run of digits at s[i] to `buf` and moves past it; returns its length.
std::size_t copy_digits(std::string_view s, std::size_t& i, std::string& buf) {
  std::size_t n = 0;
  for (; i < s.size() && is_digit(s[i]); ++i, ++n) buf.push_back(s[i]);
  return n;
}

// The number `buf` spells in the form std::from_chars reads.
template <class T>
NumberStatus convert(const std::string& buf, T& value) {
  T v{};
  const char* end = buf.data() + buf.size();
  const auto [ptr, ec] = std::from_chars(buf.data(), end, v);
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc() || ptr != end) return NumberStatus::malformed;
  value = v;
  return NumberStatus::ok;
}

}  // namespace

NumberStatus scan_fortran_real(std::string_view s, double& value) {
  std::string buf;  // the literal in the form std::from_chars reads
  buf.reserve(s.size());
  std::size_t i = 0;
  copy_sign(s, i, buf);
  const std::size_t int_digits = copy_digits(s, i, buf);
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    buf.push_back('.');
    ++i;
    frac_digits = copy_digits(s, i, buf);
  }
  if (int_digits + frac_digits == 0) return NumberStatus::malformed;
  if (i < s.size() && (upper(s[i]) == 'E' || upper(s[i]) == 'D')) {
    buf.push_back('e');
    ++i;
    copy_sign(s, i, buf);
    if (copy_digits(s, i, buf) == 0) return NumberStatus::malformed;
  }
  if (i != s.size()) return NumberStatus::malformed;
  return convert(buf, value);
}

NumberStatus scan_fortran_integer(std::string_view s, int& value) {
  std::string buf;
  std::size_t i = 0;
  copy_sign(s, i, buf);
  if (copy_digits(s, i, buf) == 0 || i != s.size()) return NumberStatus::malformed;
  return convert(buf, value);
}

bool is_terminator(char lead, std::string_view name) {
  return (lead == '$' && name.empty()) || iequal(name, "END");
}

void DeckCursor::skip_blank_lines() {
  while (!at_end() && is_blank(card())) ++li_;
  pos_ = 0;
}

void DeckCursor::skip_blanks() {
  const std::string_view l = card();
  while (pos_ < l.size() && is_blank_char(l[pos_])) ++pos_;
}

bool DeckCursor::skip_separators(bool commas) {
  while (!at_end()) {
    const std::string_view l = card();
    while (pos_ < l.size() && (is_blank_char(l[pos_]) || (commas && l[pos_] == ','))) ++pos_;
    if (pos_ < l.size()) return true;
    next_line();
  }
  return false;
}

std::string_view DeckCursor::read_name() {
  const std::string_view l = card();
  const std::size_t start = pos_;
  while (pos_ < l.size() && is_name_char(l[pos_])) ++pos_;
  return l.substr(start, pos_ - start);
}

std::string_view DeckCursor::peek_token(std::string_view delimiters) const {
  const std::string_view r = rest();
  std::size_t n = 0;
  while (n < r.size() && !is_blank_char(r[n]) && delimiters.find(r[n]) == std::string_view::npos)
    ++n;
  return r.substr(0, n);
}

std::string_view DeckCursor::read_token(std::string_view delimiters) {
  const std::string_view token = peek_token(delimiters);
  pos_ += token.size();
  return token;
}

std::optional<GroupMark> DeckCursor::group_mark() const {
  const std::string_view l = trim(card());
  if (l.empty() || (l[0] != '$' && l[0] != '&')) return std::nullopt;
  std::size_t n = 1;
  while (n < l.size() && is_name_char(l[n])) ++n;
  return GroupMark{l[0], l.substr(1, n - 1), l.substr(0, n)};
}

}  // namespace fortran

bool parse_fortran_real(std::string_view s, double& value) {
  return fortran::scan_fortran_real(s, value) == fortran::NumberStatus::ok;
}

}  // namespace kytoon::app
