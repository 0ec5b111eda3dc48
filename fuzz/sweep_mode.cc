// Fuzz target of the reading of a `kytoon sweep` case folder by `modeplot --case` and
// `render --case` (read_sweep_mode, app/modeplot_command.h). The input is modes.csv, then a
// NUL byte, then aero.csv (no NUL: no aero.csv); both are written to longitudinal/ and
// lateral/ of a temporary case folder. The mode asked for is the first row's mode and speed
// (so that the found path is reached), then a name absent from the table.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/csv_file.h"
#include "app/modeplot_command.h"
#include "fuzz/fuzz_support.h"

namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) {
    std::fprintf(stderr, "kytoon fuzz: cannot write %s\n", p.c_str());
    std::abort();
  }
}

const fs::path& case_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("kytoon-fuzz-sweep-mode-" + std::to_string(getpid()));
    fs::create_directories(d / "longitudinal");
    fs::create_directories(d / "lateral");
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(case_dir(), ec);
    });
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  const std::string_view text = fuzz::as_text(data, size);
  const std::size_t nul = text.find('\0');
  const std::string_view modes = text.substr(0, nul);
  const fs::path& dir = case_dir();
  for (const char* axis : {"longitudinal", "lateral"}) {
    write_file(dir / axis / "modes.csv", modes);
    if (nul == std::string_view::npos)
      fs::remove(dir / axis / "aero.csv");
    else
      write_file(dir / axis / "aero.csv", text.substr(nul + 1));
  }

  std::string mode = "long-1";
  double speed = 1.0;
  fuzz::run_reader([&] {
    const app::CsvFile f = app::parse_csv(modes, "modes.csv");
    if (f.rows.empty() || !f.has("mode") || !f.has("V")) return;
    mode = f.rows[0][f.column("mode")];
    speed = app::csv_number(f, 0, f.column("V"));
  });
  for (const auto& axis : {std::optional<render::ModeAxis>{}, std::optional{render::ModeAxis::lateral}}) {
    fuzz::run_reader([&] {
      const app::ModeplotCase c = app::read_sweep_mode(dir, mode, speed, axis);
      KYTOON_FUZZ_CHECK(c.options.frames >= 1);
    });
  }
  KYTOON_FUZZ_CHECK(!fuzz::run_reader([&] { app::read_sweep_mode(dir, "long-\n", speed, {}); }));
  return 0;
}
