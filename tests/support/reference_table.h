// Reads the printed tables of the seed documents (CSV typed from the 1973 report) and the
// list of known OCR slips, for the tests that compare kytoon with the report.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace kytoon::testing {

// Folder of the shared reference tables; set by CMake (KYTOON_REFERENCE_DIR).
inline std::string reference_dir() { return KYTOON_REFERENCE_DIR; }

struct ReferenceTable {
  std::vector<std::string> columns;             // header row
  std::vector<std::vector<double>> rows;        // values
  std::vector<std::vector<std::string>> text;   // the same cells as typed

  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    throw std::runtime_error("reference table has no column " + name);
  }
};

inline std::vector<std::string> split_csv_line(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

inline ReferenceTable read_reference_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference table " + path);
  ReferenceTable t;
  std::string line;
  std::getline(in, line);
  t.columns = split_csv_line(line);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '\r') continue;
    auto cells = split_csv_line(line);
    std::vector<double> v;
    for (const auto& c : cells) {  // text cells (e.g. an axis name) read as NaN
      char* end = nullptr;
      const double x = std::strtod(c.c_str(), &end);
      v.push_back(end != c.c_str() && *end == '\0' ? x : std::nan(""));
    }
    t.rows.push_back(std::move(v));
    t.text.push_back(std::move(cells));
  }
  return t;
}

// One documented OCR slip: (file, V, column, printed text). Roots are "re;im".
struct OcrSlips {
  std::set<std::tuple<std::string, double, std::string, std::string>> cells;
  bool contains(const std::string& file, double V, const std::string& column,
                const std::string& printed) const {
    return cells.count({file, V, column, printed}) > 0;
  }
};

inline OcrSlips read_ocr_slips(const std::vector<std::string>& paths) {
  OcrSlips s;
  for (const auto& path : paths) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open OCR slip list " + path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '\r' || line.rfind("file,", 0) == 0 || line[0] == '#')
        continue;
      auto c = split_csv_line(line);
      if (c.size() < 4) throw std::runtime_error("malformed OCR slip line: " + line);
      s.cells.insert({c[0], std::stod(c[1]), c[2], c[3]});
    }
  }
  return s;
}

// The unit of the last digit the report printed for `x` with FORTRAN Gw.4 on the CDC 6600:
// fixed form with 4 significant digits for 0.1 <= |x| < 1e4, otherwise E form with a
// 5-digit mantissa (x.xxxxE+nn).
inline double g4_last_digit_unit(double x) {
  const double a = std::abs(x);
  if (a == 0.0) return 0.0;
  const int e = static_cast<int>(std::floor(std::log10(a)));
  const bool fixed = a >= 0.1 && a < 1e4;
  return std::pow(10.0, e - (fixed ? 3 : 4));
}

}  // namespace kytoon::testing
