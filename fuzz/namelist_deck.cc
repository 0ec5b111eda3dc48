// Fuzz target of the report's card-deck reader (app/namelist_deck.h): read_card_deck on any
// text, then validate_case on every case it returns, as `kytoon sweep DECK` does.
#include <cmath>

#include "app/namelist_deck.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  const std::string_view text = fuzz::as_text(data, size);
  std::vector<app::CaseConfig> cases;
  if (!fuzz::run_reader([&] { cases = app::read_card_deck(text, "fuzz.deck"); })) return 0;
  KYTOON_FUZZ_CHECK(!cases.empty());
  for (const auto& c : cases) {
    KYTOON_FUZZ_CHECK(c.axes.size() == 1);
    KYTOON_FUZZ_CHECK(c.line >= 1);
    fuzz::run_reader([&] { app::validate_case(c); });
  }
  // The literal scanner alone, on the whole input and on its first word.
  double v = 0.0;
  if (app::parse_fortran_real(text, v)) KYTOON_FUZZ_CHECK(!std::isnan(v));
  return 0;
}
