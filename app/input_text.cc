#include "app/input_text.h"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <system_error>

#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

std::string read_input_file(const std::string& path, const std::string& key,
                            const std::string& expected) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw InputError(path, 0, key, fmt::format("cannot open it: no such file; expected {}", expected));
  if (fs::is_directory(st))
    throw InputError(path, 0, key, fmt::format("is a folder; expected {}", expected));
  if (!fs::is_regular_file(st))
    throw InputError(path, 0, key, fmt::format("is not a regular file; expected {}", expected));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, key, fmt::format("cannot read it; expected {}", expected));
  if (size > kMaxInputBytes)
    throw InputError(path, 0, key,
                     fmt::format("is {} bytes, more than the {} MB an input file may have; "
                                 "expected {}",
                                 size, kMaxInputBytes >> 20, expected));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, key, fmt::format("cannot open it; expected {}", expected));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw InputError(path, 0, key, fmt::format("cannot read it; expected {}", expected));
  return text;
}

void require_utf8(std::string_view text, const std::string& file, const std::string& key) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned min = 0;
    if (c < 0x80) n = 1;
    else if ((c & 0xE0) == 0xC0) n = 2, min = 0x80;
    else if ((c & 0xF0) == 0xE0) n = 3, min = 0x800;
    else if ((c & 0xF8) == 0xF0) n = 4, min = 0x10000;
    bool ok = n > 0 && i + n <= text.size();
    unsigned cp = n == 1 ? c : n == 2 ? (c & 0x1Fu) : n == 3 ? (c & 0x0Fu) : (c & 0x07u);
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      ok = (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    ok = ok && (n == 1 || cp >= min) && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok)
      throw InputError(file, line, key,
                       fmt::format("byte 0x{:02X} at column {} is not UTF-8 text; save the file "
                                   "as UTF-8 (e.g. iconv -f latin1 -t utf-8)",
                                   c, i - line_start + 1));
    i += n;
  }
}

}  // namespace kytoon::app
