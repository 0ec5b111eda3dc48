#include "app/number_text.h"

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

// Two digits of x < 100 at out.
inline void pair_at(char* out, std::uint32_t x) { std::memcpy(out, kDigitPairs + 2 * x, 2); }

// The 8 digits of x < 10^8, with leading zeros, at out: four independent pairs.
inline void eight_digits_at(char* out, std::uint32_t x) {
  const std::uint32_t hi = x / 10000, lo = x % 10000;
  pair_at(out, hi / 100);
  pair_at(out + 2, hi % 100);
  pair_at(out + 4, lo / 100);
  pair_at(out + 6, lo % 100);
}

// The digits of x < 10^8 without leading zeros, right-aligned to `end`; returns their start.
inline char* small_backward(char* end, std::uint32_t x) {
  while (x >= 100) {
    end -= 2;
    pair_at(end, x % 100);
    x /= 100;
  }
  if (x >= 10) {
    end -= 2;
    pair_at(end, x);
  } else {
    *--end = static_cast<char>('0' + x);
  }
  return end;
}

// The decimal digits of `n` right-aligned to `end`; returns their start. Eight digits at a
// time in 32-bit arithmetic (a significand has up to 17).
char* digits_backward(char* end, std::uint64_t n) {
  constexpr std::uint64_t k8 = 100000000;
  if (n < k8) return small_backward(end, static_cast<std::uint32_t>(n));
  std::uint64_t q = n / k8;
  eight_digits_at(end - 8, static_cast<std::uint32_t>(n - q * k8));
  end -= 8;
  if (q >= k8) {
    const std::uint64_t q2 = q / k8;
    eight_digits_at(end - 8, static_cast<std::uint32_t>(q - q2 * k8));
    end -= 8;
    q = q2;
  }
  return small_backward(end, static_cast<std::uint32_t>(q));
}

// Copies of a fixed size (a few register moves, no call) of up to 24 bytes of digits: the
// source and the destination have that room (kNumberTextBytes).
inline void copy24(char* to, const char* from) { std::memcpy(to, from, 24); }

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
  char digits[48];  // the digits end at digits + 24; 24 more bytes may be read past them
  char* const digits_end = digits + 24;
  const char* first = digits_backward(digits_end, dec.significand);
  const int n = static_cast<int>(digits_end - first);
  const int e = dec.exponent;
  const int output_exp = e + n - 1;
  if (output_exp < -4 || output_exp >= 16) {
    out[0] = first[0];
    if (n > 1) {
      out[1] = '.';
      copy24(out + 2, first + 1);
      out += n + 1;
    } else {
      out += 1;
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
      small_backward(end, static_cast<std::uint32_t>(ex));
      return end;
    }
    pair_at(out, static_cast<std::uint32_t>(ex));
    return out + 2;
  }
  if (e >= 0) {  // 1234e5 -> 123400000 (n + e <= 16)
    copy24(out, first);
    std::memcpy(out + n, "0000000000000000", 16);
    return out + n + e;
  }
  if (n + e > 0) {  // 1234e-2 -> 12.34
    const int whole = n + e;
    copy24(out, first);
    out[whole] = '.';
    copy24(out + whole + 1, first + whole);
    return out + n + 1;
  }
  // 1234e-6 -> 0.001234 (at most 3 zeros after the point)
  const int zeros = -(n + e);
  std::memcpy(out, "0.000", 5);
  copy24(out + 2 + zeros, first);
  return out + 2 + zeros + n;
}

std::string shortest_text(double x) {
  char buf[kNumberTextBytes];
  return std::string(buf, write_shortest(buf, x));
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
