#include "app/output_files.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <fcntl.h>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <set>
#include <sys/syscall.h>
#include <unistd.h>
#include <utility>

#include "app/input_text.h"
#include "app/number_text.h"
#include "app/version.h"
#include "models/errors.h"

namespace kytoon::app {

namespace fs = std::filesystem;

namespace {

constexpr std::array<ResultKind, 10> kKinds = {ResultKind::sweep,      ResultKind::plot,
                                               ResultKind::modeplot,   ResultKind::simulate,
                                               ResultKind::crosscheck, ResultKind::linearize,
                                               ResultKind::render,     ResultKind::dynalist,
                                               ResultKind::gust,       ResultKind::study};

std::optional<ResultKind> parse_kind(const std::string& s) {
  for (ResultKind k : kKinds)
    if (kind_name(k) == s) return k;
  return std::nullopt;
}

std::string result_text(ResultKind k) { return fmt::format("a `kytoon {}` result", kind_name(k)); }

// Up to three names of a list, then how many more.
std::string some_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 3) s += fmt::format(" and {} more", names.size() - 3);
  return s;
}

// The relative paths of everything under `dir` (folders too), sorted.
std::vector<std::string> tree_entries(const fs::path& dir, bool files_only) {
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (files_only && it->is_directory()) continue;
    out.push_back(it->path().lexically_relative(dir).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<nlohmann::json> try_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    return read_result_json(file, "", "");
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// A result written before the marker files, recognised by its JSON summary.
// Mode plots were written beside other files under any name: recognised only in the output
// folder itself, not in the folders above it (`with_modeplot`).
std::optional<ResultKind> legacy_kind(const fs::path& dir, bool with_modeplot = true) {
  std::error_code ec;
  if (const auto j = try_json(dir / "summary.json"); j && j->is_object()) {
    if (j->contains("simulation") && fs::exists(dir / "trajectory.csv", ec))
      return ResultKind::simulate;
    if (j->contains("cases") || (j->contains("case") && j->contains("inputs")))
      return ResultKind::sweep;
  }
  if (try_json(dir / "crosscheck.json")) return ResultKind::crosscheck;
  if (try_json(dir / "linearization.json")) return ResultKind::linearize;
  if (const auto j = try_json(dir / "manifest.json"); j && j->is_object() && j->contains("frames"))
    return ResultKind::render;
  if (!with_modeplot) return std::nullopt;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".json") continue;
    const auto j = try_json(e.path());
    if (j && j->is_object() && j->contains("kytoon") && (*j)["kytoon"].is_object() &&
        (*j)["kytoon"].value("command", "") == "modeplot")
      return ResultKind::modeplot;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// Removal of the staging folders on a signal.
//
// The handler must be async-signal-safe: no allocation, no locks, no C++ library. It keeps
// a fixed table of absolute paths (filled by normal code before the folder is created) and
// removes each tree with openat / getdents64 / unlinkat / close on stack buffers, which are
// plain system calls. nftw and std::filesystem allocate and are not safe in a handler; only
// setting a flag would leave the staging folder behind while a long computation (a sweep of
// many speeds, a simulation) does not look at the flag. After the removal the handler
// restores the default action and raises the signal again, so that the process ends as the
// signal asks (exit status 128 + signal for the shell).

constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;
char g_staging[kSlots][kPathBytes];
volatile std::sig_atomic_t g_used[kSlots];

struct LinuxDirent64 {
  unsigned long long d_ino;
  long long d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  // the name follows, NUL-terminated
};

void remove_tree_at(int parent, const char* name, int depth) {
  if (::unlinkat(parent, name, 0) == 0) return;
  if (depth > 16) return;
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[4096];
  for (int pass = 0; pass < 4; ++pass) {  // entries removed while reading: read again
    ::lseek(fd, 0, SEEK_SET);
    bool any = false;
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const auto* d = reinterpret_cast<const LinuxDirent64*>(buf + off);
        off += d->d_reclen;
        const char* s = reinterpret_cast<const char*>(d) + offsetof(LinuxDirent64, d_type) + 1;
        if (s[0] == '.' && (s[1] == '\0' || (s[1] == '.' && s[2] == '\0'))) continue;
        any = true;
        remove_tree_at(fd, s, depth + 1);
      }
    }
    if (!any) break;
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}

void remove_staging_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i])
      for (int attempt = 0; attempt < 3; ++attempt) {  // frame writers may still add files
        remove_tree_at(AT_FDCWD, g_staging[i], 0);
        if (::access(g_staging[i], F_OK) != 0) break;
      }
  // SA_RESETHAND restored the default action; the signal is delivered again on return.
  ::raise(sig);
}

int register_staging(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() + 1 > kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i)
    if (!g_used[i]) {
      std::memcpy(g_staging[i], s.c_str(), s.size() + 1);
      g_used[i] = 1;
      return i;
    }
  return -1;
}

void unregister_staging(int slot) {
  if (slot >= 0) g_used[slot] = 0;
}

[[noreturn]] void cannot(const fs::path& p, const std::string& what, const std::error_code& ec) {
  throw InputError(p.string(), 0, "", fmt::format("cannot {}: {}", what, ec.message()));
}

void write_marker(const fs::path& file, ResultKind kind, const std::vector<std::string>& files) {
  const nlohmann::json j = {{"kind", std::string(kind_name(kind))},
                            {"kytoon", kVersion},
                            {"files", files}};
  write_text_file(file, j.dump(1) + "\n");
}

}  // namespace

std::string_view kind_name(ResultKind kind) {
  switch (kind) {
    case ResultKind::sweep: return "sweep";
    case ResultKind::plot: return "plot";
    case ResultKind::modeplot: return "modeplot";
    case ResultKind::simulate: return "simulate";
    case ResultKind::crosscheck: return "crosscheck";
    case ResultKind::linearize: return "linearize";
    case ResultKind::render: return "render";
    case ResultKind::dynalist: return "dynalist";
    case ResultKind::gust: return "gust";
    case ResultKind::study: return "study";
  }
  return "?";
}

void write_result_marker(const fs::path& dir, ResultKind kind, const std::vector<std::string>& files) {
  const fs::path tmp = dir / fmt::format(".kytoon-result.tmp-{}", ::getpid());
  write_marker(tmp, kind, files);
  std::error_code ec;
  fs::rename(tmp, dir / kResultMarker, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    cannot(dir / kResultMarker, "write", ec);
  }
}

std::optional<ResultKind> result_kind(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  if (fs::exists(dir / kResultMarker, ec)) {
    const auto j = try_json(dir / kResultMarker);
    return j && j->is_object() ? parse_kind(j->value("kind", "")) : std::nullopt;
  }
  return legacy_kind(dir, false);
}

FolderContent inspect_folder(const fs::path& dir) {
  FolderContent c;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (ec || !fs::exists(st)) return c;
  if (!fs::is_directory(st)) {
    c.state = FolderContent::State::not_a_folder;
    c.description = "a file, not a folder";
    return c;
  }
  std::vector<std::string> entries;
  try {
    entries = tree_entries(dir, false);
  } catch (const fs::filesystem_error& e) {
    cannot(dir, "read the folder", e.code());
  }
  if (entries.empty()) {
    c.state = FolderContent::State::empty;
    c.description = "nothing";
    return c;
  }
  const fs::path marker = dir / kResultMarker;
  if (fs::exists(marker, ec)) {
    std::optional<nlohmann::json> j = try_json(marker);
    std::optional<ResultKind> kind;
    std::vector<std::string> files;
    try {
      if (j && j->is_object()) {
        kind = parse_kind(j->value("kind", ""));
        files = j->value("files", std::vector<std::string>{});
      }
    } catch (const nlohmann::json::exception&) {
      kind.reset();
    }
    if (!kind) {
      c.state = FolderContent::State::foreign;
      c.description = fmt::format("a {} that kytoon cannot read", kResultMarker);
      return c;
    }
    // Everything in it must be listed (or be a folder of listed files).
    std::set<std::string> known(files.begin(), files.end());
    known.insert(kResultMarker);
    for (const auto& f : files)
      for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path())
        known.insert(p.generic_string());
    std::vector<std::string> extra;
    for (const auto& e : entries)
      if (!known.count(e)) extra.push_back(e);
    if (!extra.empty()) {
      c.state = FolderContent::State::foreign;
      c.description = fmt::format("{} and files kytoon did not write ({})", result_text(*kind),
                                  some_names(extra));
      return c;
    }
    c.state = FolderContent::State::kytoon;
    c.kind = kind;
    c.files = files;
    c.description = result_text(*kind);
    return c;
  }
  if (const auto kind = legacy_kind(dir)) {
    c.state = FolderContent::State::kytoon;
    c.kind = kind;
    c.files = entries;
    c.description = result_text(*kind);
    return c;
  }
  c.state = FolderContent::State::foreign;
  std::vector<std::string> top;
  for (const auto& e : entries)
    if (e.find('/') == std::string::npos) top.push_back(e);
  c.description = fmt::format("files kytoon did not write ({})", some_names(top));
  return c;
}

void check_output_folder(const fs::path& dir, ResultKind kind, bool force,
                         const std::string& option) {
  using State = FolderContent::State;
  // Inside another result: its next run would replace this folder with it.
  std::error_code ec;
  fs::path abs = fs::absolute(dir, ec).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();  // "DIR/"
  for (fs::path p = abs.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (!fs::is_directory(p, ec)) continue;
    std::optional<ResultKind> outer;
    if (fs::exists(p / kResultMarker, ec)) {
      const auto j = try_json(p / kResultMarker);
      outer = j && j->is_object() ? parse_kind(j->value("kind", "")) : std::nullopt;
      if (!outer) outer = ResultKind::sweep;  // unreadable marker: still kytoon's folder
    } else {
      outer = legacy_kind(p, false);
    }
    if (outer)
      throw InputError(dir.string(), 0, option,
                       fmt::format("lies inside {}, {}, which its next run replaces whole; "
                                   "choose a folder outside it",
                                   p.string(), result_text(*outer)));
    if (p == p.parent_path()) break;
  }
  const FolderContent c = inspect_folder(dir);
  switch (c.state) {
    case State::absent:
    case State::empty: return;
    case State::not_a_folder:
      throw InputError(dir.string(), 0, option, "exists and is a file, not a folder");
    case State::foreign:
      throw InputError(dir.string(), 0, option,
                       fmt::format("holds {}; kytoon writes only into a new or empty folder or "
                                   "one holding its own earlier {} result, and never deletes "
                                   "what it did not write: choose another folder",
                                   c.description, kind_name(kind)));
    case State::kytoon:
      if (*c.kind == kind || force) return;
      throw InputError(dir.string(), 0, option,
                       fmt::format("holds {}, not {}; choose another folder, or give --force to "
                                   "replace that result",
                                   c.description, result_text(kind)));
  }
}

StagedDirectory::StagedDirectory(fs::path final_path, ResultKind kind, bool force,
                                 WriteMode mode)
    : final_(std::move(final_path)), kind_(kind), force_(force), mode_(mode) {
  check_output_folder(final_, kind_, force_);
  std::error_code ec;
  fs::path abs = fs::absolute(final_, ec).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();
  const fs::path parent = abs.parent_path();
  fs::create_directories(parent, ec);
  if (ec) cannot(parent, "create the folder", ec);
  staging_ = parent / fmt::format(".{}.partial-{}", abs.filename().string(), ::getpid());
  slot_ = register_staging(staging_);
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) {
    unregister_staging(slot_);
    cannot(staging_, "create the staging folder", ec);
  }
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  unregister_staging(slot_);
}

void StagedDirectory::commit() {
  check_output_folder(final_, kind_, force_);
  const FolderContent before = inspect_folder(final_);
  std::error_code ec;
  std::vector<std::string> files;
  try {
    files = tree_entries(staging_, true);
  } catch (const fs::filesystem_error& e) {
    cannot(staging_, "read the staging folder", e.code());
  }
  const bool merge = mode_ == WriteMode::merge && before.state == FolderContent::State::kytoon &&
                     before.kind == kind_;
  if (merge) {
    std::set<std::string> all(before.files.begin(), before.files.end());
    for (const auto& f : files) {
      const fs::path to = final_ / f;
      fs::create_directories(to.parent_path(), ec);
      if (ec) cannot(to.parent_path(), "create the folder", ec);
      fs::rename(staging_ / f, to, ec);
      if (ec) cannot(to, "write", ec);
      all.insert(f);
    }
    all.erase(kResultMarker);
    const fs::path tmp = staging_ / kResultMarker;
    write_marker(tmp, kind_, std::vector<std::string>(all.begin(), all.end()));
    fs::rename(tmp, final_ / kResultMarker, ec);
    if (ec) cannot(final_ / kResultMarker, "write", ec);
    committed_ = true;
    fs::remove_all(staging_, ec);
    unregister_staging(slot_);
    return;
  }
  write_marker(staging_ / kResultMarker, kind_, files);
  const fs::path old = staging_.parent_path() /
                       fmt::format(".{}.old-{}", staging_.filename().string().substr(1), ::getpid());
  const bool had = before.state != FolderContent::State::absent;
  if (had) {
    fs::rename(final_, old, ec);
    if (ec) cannot(final_, "move the earlier result aside", ec);
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code ignored;
    if (had) fs::rename(old, final_, ignored);
    cannot(final_, "write", ec);
  }
  committed_ = true;
  unregister_staging(slot_);
  if (had) fs::remove_all(old, ec);
}

void install_staging_cleanup_handlers() {
  struct sigaction sa {};
  sa.sa_handler = remove_staging_and_reraise;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

namespace {

[[noreturn]] void cannot_write(const fs::path& file, int error) {
  throw InputError(file.string(), 0, "", fmt::format("cannot write: {}", std::strerror(error)));
}

// Creates (or truncates) `file` for writing; -1 with errno set on failure.
int open_for_writing(const fs::path& file) {
  return ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
}

// All of `data` to `fd` (in as few system calls as the kernel takes); false with errno set.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

CsvTable::CsvTable(fs::path file, std::vector<std::string> columns)
    : file_(std::move(file)), columns_(std::move(columns)), last_(columns_.size()) {
  // Not cleared: only the bytes written are ever read (no page touched before its use).
  capacity_ = kFlushBytes + 4096;
  body_ = std::make_unique_for_overwrite<char[]>(capacity_);
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const std::string& c = columns_[i];
    char* p = room(c.size() + 1);
    std::memcpy(p, c.data(), c.size());
    p[c.size()] = i + 1 < columns_.size() ? ',' : '\n';
    size_ += c.size() + 1;
  }
}

CsvTable::~CsvTable() {
  if (fd_ < 0) return;
  ::close(fd_);
  std::error_code ignored;
  fs::remove(file_, ignored);  // write() was not reached: the file is incomplete
}

char* CsvTable::room(std::size_t bytes) {
  if (size_ + bytes > capacity_) {  // a row longer than the slack: grow
    const std::size_t capacity = std::max(2 * capacity_, size_ + bytes);
    auto body = std::make_unique_for_overwrite<char[]>(capacity);
    std::memcpy(body.get(), body_.get(), size_);
    body_ = std::move(body);
    capacity_ = capacity;
  }
  return body_.get() + size_;
}

void CsvTable::not_finite(double x) const {
  throw NumericalError(fmt::format("{}: the value of column {} at {} = {} is not finite ({})",
                                   file_.string(), columns_.at(cell_), columns_.at(0),
                                   std::string_view(body_.get() + row_start_, row_key_length_),
                                   x));
}

NumberText NumberText::of(double x) {
  NumberText t;
  if (!std::isfinite(x)) return t;
  char buf[kNumberTextBytes];
  const char* const end = write_shortest(buf, x);
  t.bits = std::bit_cast<std::uint64_t>(x);
  t.length = static_cast<unsigned char>(end - buf);
  std::memcpy(t.text, buf, t.length);
  return t;
}

NumberText NumberText::negated() const {
  NumberText n;
  if (length == 0) return n;
  n.bits = bits ^ (std::uint64_t{1} << 63);
  if (text[0] == '-') {
    n.length = static_cast<unsigned char>(length - 1);
    std::memcpy(n.text, text + 1, n.length);
  } else {
    n.text[0] = '-';
    std::memcpy(n.text + 1, text, length);
    n.length = static_cast<unsigned char>(length + 1);
  }
  return n;
}

CsvTable& CsvTable::number(double x) { return number_of(x, nullptr); }

CsvTable& CsvTable::number(double x, const NumberText& formatted) {
  return number_of(x, &formatted);
}

CsvTable& CsvTable::number_of(double x, const NumberText* formatted) {
  if (!std::isfinite(x)) not_finite(x);
  // Shortest round-trip form, formatted in place (no string per number), or the text of the
  // column's previous number when it is the same or its negative.
  char* p = room(1 + kNumberTextBytes);
  char* const start = p;
  if (cell_ == 0) row_start_ = size_;
  else *p++ = ',';
  char* const cell = p;
  char* end;
  LastNumber* const last = cell_ < last_.size() ? &last_[cell_] : nullptr;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  if (last && last->bits == bits) {
    std::memcpy(p, last->text, sizeof last->text);
    end = p + last->length;
  } else if (last && (last->bits ^ kSign) == bits) {
    // The previous number negated (the other root of a complex pair): its text with the
    // sign changed, as the shortest form of -x is '-' and that of x.
    const bool negative = last->text[0] == '-';
    const std::size_t from = negative ? 1 : 0;
    if (!negative) *p++ = '-';
    std::memcpy(p, last->text + from, sizeof last->text - 1);
    end = p + (last->length - from);
  } else {
    if (formatted && formatted->bits == bits) {
      std::memcpy(p, formatted->text, sizeof formatted->text);
      end = p + formatted->length;
    } else {
      end = write_shortest(p, x);
    }
    if (last) {
      last->bits = bits;
      last->length = static_cast<unsigned char>(end - p);
      std::memcpy(last->text, p, static_cast<std::size_t>(end - p));
    }
  }
  if (cell_ == 0) row_key_length_ = static_cast<std::size_t>(end - cell);
  size_ += static_cast<std::size_t>(end - start);
  ++cell_;
  return *this;
}

CsvTable& CsvTable::text(std::string_view s) {
  char* p = room(1 + s.size());
  if (cell_ == 0) {
    row_start_ = size_;
    row_key_length_ = s.size();
  } else {
    *p++ = ',';
    ++size_;
  }
  std::memcpy(p, s.data(), s.size());
  size_ += s.size();
  ++cell_;
  return *this;
}

void CsvTable::end_row() {
  if (cell_ != columns_.size())
    throw std::logic_error(fmt::format("{}: row has {} cells for {} columns", file_.string(),
                                       cell_, columns_.size()));
  *room(1) = '\n';
  ++size_;
  cell_ = 0;
  if (size_ >= kFlushBytes) flush();
}

void CsvTable::flush() {
  if (fd_ < 0) {
    fd_ = open_for_writing(file_);
    if (fd_ < 0) cannot_write(file_, errno);
  }
  if (!write_all(fd_, body_.get(), size_)) cannot_write(file_, errno);
  size_ = 0;
}

void CsvTable::write() {
  if (fd_ < 0) {
    write_text_file(file_, std::string_view(body_.get(), size_));
    size_ = 0;
    return;
  }
  flush();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) cannot_write(file_, errno);
}

void write_text_file(const fs::path& file, std::string_view content) {
  const int fd = open_for_writing(file);
  if (fd < 0) cannot_write(file, errno);
  const bool written = write_all(fd, content.data(), content.size());
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) cannot_write(file, !written ? write_errno : errno);
}

void write_second_name(const fs::path& original, const fs::path& copy, std::string_view content) {
  std::error_code ec;
  fs::create_hard_link(original, copy, ec);
  if (ec) write_text_file(copy, content);
}

nlohmann::json read_result_json(const fs::path& file, const std::string& key,
                                const std::string& expected) {
  const std::string what = expected.empty() ? std::string("a JSON file written by kytoon") : expected;
  const std::string text = read_input_file(file.string(), key, what);
  require_utf8(text, file.string(), key);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string(), 0, key,
                     fmt::format("is not valid JSON (at byte {}); expected {}", e.byte, what));
  }
}

}  // namespace kytoon::app
