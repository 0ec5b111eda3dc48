// Fuzz target of the CSV reader behind `kytoon plot`, `modeplot --case` and `render --case`
// (app/csv_file.h): parse_csv on any text, then csv_number on every cell and require_column
// on every header name and on one that is absent.
#include "app/csv_file.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  app::CsvFile f;
  if (!fuzz::run_reader([&] { f = app::parse_csv(fuzz::as_text(data, size), "fuzz.csv"); }))
    return 0;
  KYTOON_FUZZ_CHECK(!f.header.empty());
  KYTOON_FUZZ_CHECK(f.rows.size() == f.lines.size());
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    KYTOON_FUZZ_CHECK(f.rows[r].size() == f.header.size());
    for (std::size_t c = 0; c < f.header.size(); ++c)
      fuzz::run_reader([&] { app::csv_number(f, r, c); });
  }
  for (const auto& name : f.header) {
    std::size_t c = f.header.size();
    fuzz::run_reader([&] { c = app::require_column(f, name); });
    KYTOON_FUZZ_CHECK(c < f.header.size() && f.header[c] == name);
  }
  KYTOON_FUZZ_CHECK(!fuzz::run_reader([&] { app::require_column(f, "\n", " (absent)"); }));
  return 0;
}
