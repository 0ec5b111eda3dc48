// Numbers as the result files spell them, written straight into a character buffer: the
// tables' shortest round-trip form (the text of fmt's "{}") and the JSON summaries' form (the
// text of nlohmann::json's dump). No allocation, no string per number.
#pragma once

#include <cstdint>
#include <string>

namespace kytoon::app {

// The room each of these functions needs at `out`: a number is at most 25 characters, but
// they copy fixed-size blocks (faster than a copy of the exact length) past its end.
inline constexpr int kNumberTextBytes = 56;

// Shortest round-trip decimal form of a finite `x`, exactly as fmt::format("{}", x) writes
// it: "0.25", "-3", "1e-05", "1.2345e+20". Returns the end of the text.
char* write_shortest(char* out, double x);

// The same as a string.
std::string shortest_text(double x);

// The JSON form of a double as nlohmann::json's dump writes it: "1.0", "0.25", "1e-05",
// "null" when not finite.
char* write_json_number(char* out, double x);

// A signed integer in decimal.
char* write_integer(char* out, std::int64_t n);

}  // namespace kytoon::app
