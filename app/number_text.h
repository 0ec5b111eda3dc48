// Numbers as the result files spell them, written straight into a character buffer: the
// tables' shortest round-trip form (the text of fmt's "{}") and the JSON summaries' form (the
// text of nlohmann::json's dump). No allocation, no string per number.
#pragma once

#include <cstdint>

namespace kytoon::app {

// Room for any number written by these functions.
inline constexpr int kNumberTextBytes = 32;

// Shortest round-trip decimal form of a finite `x`, exactly as fmt::format("{}", x) writes
// it: "0.25", "-3", "1e-05", "1.2345e+20". Writes at most 24 characters at `out`; returns the
// end.
char* write_shortest(char* out, double x);

// The JSON form of a double as nlohmann::json's dump writes it: "1.0", "0.25", "1e-05",
// "null" when not finite. At most 25 characters.
char* write_json_number(char* out, double x);

// A signed integer in decimal.
char* write_integer(char* out, std::int64_t n);

}  // namespace kytoon::app
