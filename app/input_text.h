// Reading a user's input file as text: it must be a regular file of bounded size, and UTF-8
// (titles reach JSON summaries and plot labels, which hold only UTF-8). Errors are
// InputError naming the file, the line and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace kytoon::app {

// Input files larger than this are refused before they are read (the largest deck or
// result table kytoon reads is a few MB).
inline constexpr std::uintmax_t kMaxInputBytes = 64u << 20;

// The whole of `path`. InputError(path, 0, key, ...) if it does not exist, is a folder or
// another non-regular file, cannot be read or exceeds kMaxInputBytes; `expected` says what
// the file should be ("a scenario (.toml) or card deck", ...).
std::string read_input_file(const std::string& path, const std::string& key,
                            const std::string& expected);

// Throws InputError(file, line, key, ...) at the first byte sequence of `text` that is not
// UTF-8, naming its line and column and the byte.
void require_utf8(std::string_view text, const std::string& file, const std::string& key = "");

}  // namespace kytoon::app
