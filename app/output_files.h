// Writing result files safely: every table goes to a staging folder that is renamed to its
// final name only when the whole command succeeded, so an interrupted or failed run never
// leaves a folder that looks complete; no non-finite number is ever written to a table; and a
// command writes only into a folder it creates or one that holds kytoon's own earlier output
// of the same kind (docs/outputs.md, "Result folders").
//
// Every result folder holds a marker file `.kytoon-result` (JSON): the kind of result, the
// kytoon version and the list of the files kytoon wrote there. A folder is replaced only if
// it is absent or empty, or holds kytoon's own result whose marker lists every file in it
// (a file the user added is never deleted); of the same kind, or of another kind with
// --force. Results of versions without the marker are recognised by their JSON summary.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kytoon::app {

// The kinds of result folder, one per writing command.
enum class ResultKind {
  sweep, plot, modeplot, simulate, crosscheck, linearize, render, dynalist, gust, study
};

// "sweep", "plot", ... (the `kind` of the marker file).
std::string_view kind_name(ResultKind kind);

// The marker file of a result folder.
inline constexpr const char* kResultMarker = ".kytoon-result";

// What a folder holds.
struct FolderContent {
  enum class State { absent, empty, kytoon, foreign, not_a_folder } state = State::absent;
  std::optional<ResultKind> kind;  // with State::kytoon
  std::string description;         // e.g. "a `kytoon sweep` result", "files kytoon did not
                                   // write (notes.txt, ...)"
  std::vector<std::string> files;  // with State::kytoon: the files kytoon wrote (relative)
};

// Inspects `dir`: absent, empty, kytoon's own result (with its marker or, for older
// versions, its JSON summary) or something else.
FolderContent inspect_folder(const std::filesystem::path& dir);

// The kind of kytoon result `dir` holds, from its marker (or, for older versions, its JSON
// summary), without looking at the rest of its content; nothing if it is not one.
std::optional<ResultKind> result_kind(const std::filesystem::path& dir);

// How a command writes into its folder.
enum class WriteMode {
  replace,  // the folder is replaced whole (sweep, simulate, crosscheck, linearize, render,
            // dynalist)
  merge,    // the new files are added to those of an earlier result of the same kind, and
            // replace the files of the same name (plot, modeplot: one folder, several plots)
};

// Throws InputError(dir, 0, option, ...) unless `dir` may receive a result of `kind`: it is
// absent or empty, or holds kytoon's own result of the same kind (or of another kind, with
// `force`) and nothing else; and it does not lie inside another kytoon result (which that
// command's next run would replace). The message names the folder and what it holds.
void check_output_folder(const std::filesystem::path& dir, ResultKind kind, bool force,
                         const std::string& option = "--out");

// A folder being written under a temporary name `.NAME.partial-PID` next to `final_path`.
// commit() checks the final folder again (check_output_folder), writes the marker and
// renames the staging folder into place (or, in merge mode, moves its files into the
// earlier result); the destructor removes the staging folder if commit() was not reached.
// While it exists the staging folder is registered for removal when the process receives
// SIGINT, SIGTERM or SIGHUP (install_staging_cleanup_handlers).
class StagedDirectory {
 public:
  StagedDirectory(std::filesystem::path final_path, ResultKind kind, bool force,
                  WriteMode mode = WriteMode::replace);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, staging_;
  ResultKind kind_;
  bool force_;
  WriteMode mode_;
  int slot_ = -1;  // in the signal handler's list
  bool committed_ = false;
};

// Installs the handlers of SIGINT, SIGTERM and SIGHUP that remove the registered staging
// folders and then end the process by the same signal. Called once by main().
void install_staging_cleanup_handlers();

// A number and its shortest round-trip text, formatted once for the several tables that
// write it (CsvTable::number(x, text)).
struct NumberText {
  std::uint64_t bits = ~std::uint64_t{0};  // the number's bits; a NaN: no text
  unsigned char length = 0;
  char text[31];
  // The text of x (none if x is not finite).
  static NumberText of(double x);
  // The text of -x: the shortest text of -x is '-' and that of x.
  NumberText negated() const;
};

// A CSV table: a header row, then rows of numbers (shortest round-trip form) or text.
// Refuses a non-finite number with a NumericalError naming the file, the row's first cell
// and the column. Rows are kept in a buffer of kFlushBytes that is written to the file
// whenever it fills (the file is opened at the first such write), so that a large table
// costs no more memory than that; write() writes the rest and closes the file. A table
// destroyed before write() removes the part of its file it wrote (nothing half-written is
// left, also when an exception ends the command).
class CsvTable {
 public:
  static constexpr std::size_t kFlushBytes = 256 * 1024;
  CsvTable(std::filesystem::path file, std::vector<std::string> columns);
  ~CsvTable();
  CsvTable(const CsvTable&) = delete;
  CsvTable& operator=(const CsvTable&) = delete;
  CsvTable& number(double x);
  // The same, with the text of x taken from `formatted` when that is x's (else formatted).
  CsvTable& number(double x, const NumberText& formatted);
  CsvTable& text(std::string_view s);
  void end_row();
  void write();  // throws InputError naming the file if it cannot be written

 private:
  CsvTable& number_of(double x, const NumberText* formatted);
  void flush();                      // the complete rows of the buffer to the file
  char* room(std::size_t bytes);     // where to write `bytes` more (the buffer grows)
  [[noreturn]] void not_finite(double x) const;
  // The last number formatted in a column and its text: a column that repeats its value from
  // row to row (the speed of the rows of one speed, a constant coefficient) or negates it
  // (the imaginary parts of a complex pair) reuses it.
  using LastNumber = NumberText;
  std::filesystem::path file_;
  std::vector<std::string> columns_;
  std::vector<LastNumber> last_;
  std::unique_ptr<char[]> body_;     // the rows not yet written: body_[0, size_)
  std::size_t size_ = 0, capacity_ = 0;
  int fd_ = -1;                      // the file, once opened
  std::size_t cell_ = 0;
  std::size_t row_start_ = 0, row_key_length_ = 0;  // the row's first cell in body_
};

// Writes the marker of the result folder `dir` (kytoon's own, of `kind`, holding `files`)
// in one step (a temporary file renamed over the old marker). For a result that is written in
// place while it grows (a parameter study): `files` names every file it may hold.
void write_result_marker(const std::filesystem::path& dir, ResultKind kind,
                         const std::vector<std::string>& files);

// Writes `content` to `file`, throwing InputError naming the file (and the system's reason)
// on failure.
void write_text_file(const std::filesystem::path& file, std::string_view content);

// A second file `copy` with the content of `original`, which was just written with
// `content`: another name of the same file where the file system has hard links (the bytes
// are not written twice), else `content` written again.
void write_second_name(const std::filesystem::path& original, const std::filesystem::path& copy,
                       std::string_view content);

// Reads a JSON file of an earlier result (summary.json, manifest.json, ...): a regular file
// of bounded size, UTF-8, valid JSON. InputError(file, 0, key, ...) otherwise, saying what
// the file was expected to be.
nlohmann::json read_result_json(const std::filesystem::path& file, const std::string& key,
                                const std::string& expected);

}  // namespace kytoon::app
