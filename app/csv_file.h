// Reading back the CSV tables kytoon writes (a header row, then rows of the same number of
// cells), for the commands that start from an earlier result (modeplot, render). Errors name
// the file, the line and the column.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace kytoon::app {

struct CsvFile {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // the file's line number of each row (blank lines are skipped)
  // Index of a column, header.size() if there is none.
  std::size_t column(const std::string& name) const;
  bool has(const std::string& name) const { return column(name) < header.size(); }
};

// Reads `path` (app/input_text.h's read_input_file: a missing, unreadable, non-regular or
// oversized file is InputError(path, 0, key, "...; expected <expected>")); an empty file or a
// row with the wrong number of cells is InputError naming the line.
CsvFile read_csv(const std::filesystem::path& path, const std::string& key,
                 const std::string& expected);

// Parses the text of a CSV table; `path` names it in messages (read_csv reads the file, then
// parses it with this). Same errors as read_csv, except that the file is not opened.
CsvFile parse_csv(std::string_view text, const std::filesystem::path& path);

// A text as a cell of kytoon's tables: a comma (the separator, which the readers split at
// wherever it stands) becomes ';', a line break a space.
std::string csv_cell(std::string_view text);

// The number in a cell; InputError(file, line, column) if it is not a finite number.
double csv_number(const CsvFile& f, std::size_t row, std::size_t col);

// The index of a column; InputError(file, 1, name, "the header (a,b,...) has no column
// NAME<hint>").
std::size_t require_column(const CsvFile& f, const std::string& name, const std::string& hint = "");

}  // namespace kytoon::app
