// Writing result files safely: every table goes to a staging folder that is renamed to its
// final name only when the whole run succeeded, so an interrupted or failed run never leaves
// a folder that looks complete; and no non-finite number is ever written to a table.
#pragma once

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace kytoon::app {

// A folder being written under a temporary name next to `final_path`. commit() replaces
// `final_path` (which may hold an earlier kytoon result: one with a summary.json, or be
// empty); the destructor removes the staging folder if commit() was not reached.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

// Throws InputError if `dir` exists and is neither empty nor an earlier kytoon result
// (kytoon never replaces a folder it did not write).
void check_replaceable(const std::filesystem::path& dir);

// A CSV table: a header row, then rows of numbers (shortest round-trip form) or text.
// Refuses a non-finite number with a NumericalError naming the file, the row's first cell
// and the column.
class CsvTable {
 public:
  CsvTable(std::filesystem::path file, std::vector<std::string> columns);
  CsvTable& number(double x);
  CsvTable& text(std::string_view s);
  void end_row();
  void write() const;  // throws std::runtime_error if the file cannot be written

 private:
  std::filesystem::path file_;
  std::vector<std::string> columns_;
  std::string body_;
  std::size_t cell_ = 0;
  std::string row_key_;
};

// Writes `content` to `file`, throwing std::runtime_error on failure.
void write_text_file(const std::filesystem::path& file, std::string_view content);

}  // namespace kytoon::app
