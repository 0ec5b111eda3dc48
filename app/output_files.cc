#include "app/output_files.h"

#include <cmath>
#include <fmt/format.h>
#include <unistd.h>

#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

void check_replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "--out", "exists and is not a folder");
  if (fs::is_empty(dir, ec)) return;
  // The JSON summary every command writes.
  for (const char* marker : {"summary.json", "crosscheck.json", "linearization.json"})
    if (fs::exists(dir / marker, ec)) return;
  throw InputError(dir.string(), 0, "--out",
                   "exists and is not an earlier kytoon result (no summary.json, "
                   "crosscheck.json or linearization.json); choose another folder, kytoon "
                   "does not replace folders it did not write");
}

StagedDirectory::StagedDirectory(fs::path final_path) : final_(std::move(final_path)) {
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  staging_ = parent / fmt::format(".{}.partial-{}", final_.filename().string(), ::getpid());
  fs::remove_all(staging_);
  fs::create_directories(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  check_replaceable(final_);
  std::error_code ec;
  const fs::path old = final_.parent_path() /
                       fmt::format(".{}.old-{}", final_.filename().string(), ::getpid());
  if (fs::exists(final_, ec)) fs::rename(final_, old);
  fs::rename(staging_, final_);
  committed_ = true;
  fs::remove_all(old, ec);
}

CsvTable::CsvTable(fs::path file, std::vector<std::string> columns)
    : file_(std::move(file)), columns_(std::move(columns)) {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    body_ += columns_[i];
    body_ += i + 1 < columns_.size() ? ',' : '\n';
  }
}

CsvTable& CsvTable::number(double x) {
  if (!std::isfinite(x))
    throw NumericalError(fmt::format("{}: the value of column {} at {} = {} is not finite ({})",
                                     file_.string(), columns_.at(cell_), columns_.at(0),
                                     row_key_, x));
  return text(fmt::format("{}", x));
}

CsvTable& CsvTable::text(std::string_view s) {
  if (cell_ == 0) row_key_ = std::string(s);
  if (cell_ > 0) body_ += ',';
  body_ += s;
  ++cell_;
  return *this;
}

void CsvTable::end_row() {
  if (cell_ != columns_.size())
    throw std::logic_error(fmt::format("{}: row has {} cells for {} columns", file_.string(),
                                       cell_, columns_.size()));
  body_ += '\n';
  cell_ = 0;
}

void CsvTable::write() const { write_text_file(file_, body_); }

void write_text_file(const fs::path& file, std::string_view content) {
  std::ofstream out(file, std::ios::binary);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", file.string()));
}

}  // namespace kytoon::app
