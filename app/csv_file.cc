#include "app/csv_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/input_text.h"
#include "models/errors.h"

namespace kytoon::app {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(' ');
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_commas(const std::string& l) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = l.find(',', start);
    cells.push_back(trim(l.substr(start, comma == std::string::npos ? std::string::npos
                                                                     : comma - start)));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

}  // namespace

std::size_t CsvFile::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
}

CsvFile parse_csv(std::string_view text, const std::filesystem::path& path) {
  CsvFile f;
  f.path = path;
  int n = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string line(text.substr(0, nl));
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    if (f.header.empty()) {
      f.header = split_commas(line);
      continue;
    }
    f.rows.push_back(split_commas(line));
    f.lines.push_back(n);
    if (f.rows.back().size() != f.header.size())
      throw InputError(path.string(), n, "row",
                       fmt::format("{} cells for the {} columns of the header",
                                   f.rows.back().size(), f.header.size()));
  }
  if (f.header.empty()) throw InputError(path.string(), 1, "header", "the file is empty");
  return f;
}

std::string csv_cell(std::string_view text) {
  std::string s(text);
  for (char& c : s)
    if (c == ',') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  return s;
}

CsvFile read_csv(const std::filesystem::path& path, const std::string& key,
                 const std::string& expected) {
  return parse_csv(read_input_file(path.string(), key, expected), path);
}

double csv_number(const CsvFile& f, std::size_t row, std::size_t col) {
  const std::string& s = f.rows[row][col];
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    throw InputError(f.path.string(), f.lines[row], f.header[col],
                     fmt::format("expected a finite number, got \"{}\"", s));
  return v;
}

std::size_t require_column(const CsvFile& f, const std::string& name, const std::string& hint) {
  const std::size_t c = f.column(name);
  if (c == f.header.size())
    throw InputError(f.path.string(), 1, name,
                     fmt::format("the header ({}) has no column {}{}", fmt::join(f.header, ","),
                                 name, hint));
  return c;
}

}  // namespace kytoon::app
