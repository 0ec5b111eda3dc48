#include "app/number_text.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace kytoon::app {

namespace {

// "00" "01" ... "99": two digits at a time.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The decimal digits of `n` right-aligned to `end`; returns their start.
char* digits_backward(char* end, std::uint64_t n) {
  while (n >= 100) {
    const auto pair = static_cast<std::size_t>(n % 100) * 2;
    n /= 100;
    *--end = kDigitPairs[pair + 1];
    *--end = kDigitPairs[pair];
  }
  if (n >= 10) {
    const auto pair = static_cast<std::size_t>(n) * 2;
    *--end = kDigitPairs[pair + 1];
    *--end = kDigitPairs[pair];
  } else {
    *--end = static_cast<char>('0' + n);
  }
  return end;
}

}  // namespace

char* write_shortest(char* out, double x) {
  if (std::signbit(x)) {
    *out++ = '-';
    x = -x;
  }
  // The shortest decimal significand and exponent that reads back as x (fmt's Dragonbox,
  // the conversion fmt's "{}" uses); the layout below is fmt's general format without a
  // precision: fixed notation for decimal exponents in [-4, 16), else d.ddde±XX.
  const auto dec = fmt::detail::dragonbox::to_decimal(x);
  char digits[24];
  char* const digits_end = digits + sizeof digits;
  const char* first = digits_backward(digits_end, dec.significand);
  const int n = static_cast<int>(digits_end - first);
  const int e = dec.exponent;
  const int output_exp = e + n - 1;
  if (output_exp < -4 || output_exp >= 16) {
    *out++ = first[0];
    if (n > 1) {
      *out++ = '.';
      std::memcpy(out, first + 1, static_cast<std::size_t>(n - 1));
      out += n - 1;
    }
    *out++ = 'e';
    int ex = output_exp;
    if (ex < 0) {
      *out++ = '-';
      ex = -ex;
    } else {
      *out++ = '+';
    }
    if (ex >= 100) {
      char* const end = out + (ex >= 1000 ? 4 : 3);
      digits_backward(end, static_cast<std::uint64_t>(ex));
      return end;
    }
    const auto pair = static_cast<std::size_t>(ex) * 2;
    *out++ = kDigitPairs[pair];
    *out++ = kDigitPairs[pair + 1];
    return out;
  }
  if (e >= 0) {  // 1234e5 -> 123400000
    std::memcpy(out, first, static_cast<std::size_t>(n));
    out += n;
    std::memset(out, '0', static_cast<std::size_t>(e));
    return out + e;
  }
  if (n + e > 0) {  // 1234e-2 -> 12.34
    const int whole = n + e;
    std::memcpy(out, first, static_cast<std::size_t>(whole));
    out += whole;
    *out++ = '.';
    std::memcpy(out, first + whole, static_cast<std::size_t>(-e));
    return out - e;
  }
  // 1234e-6 -> 0.001234
  *out++ = '0';
  *out++ = '.';
  const int zeros = -(n + e);
  std::memset(out, '0', static_cast<std::size_t>(zeros));
  out += zeros;
  std::memcpy(out, first, static_cast<std::size_t>(n));
  return out + n;
}

char* write_json_number(char* out, double x) {
  if (!std::isfinite(x)) {
    std::memcpy(out, "null", 4);
    return out + 4;
  }
  return nlohmann::detail::to_chars(out, out + kNumberTextBytes, x);
}

char* write_integer(char* out, std::int64_t n) {
  char buf[24];
  char* const end = buf + sizeof buf;
  const std::uint64_t magnitude =
      n < 0 ? ~static_cast<std::uint64_t>(n) + 1 : static_cast<std::uint64_t>(n);
  const char* first = digits_backward(end, magnitude);
  if (n < 0) *out++ = '-';
  const auto len = static_cast<std::size_t>(end - first);
  std::memcpy(out, first, len);
  return out + len;
}

}  // namespace kytoon::app
