// Fuzz target of the TOML scenario reader (app/scenario_file.h): read_scenario on any text,
// then validate_case on every case it returns, as `kytoon sweep FILE.toml` does.
#include "app/scenario_file.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  std::vector<app::CaseConfig> cases;
  if (!fuzz::run_reader([&] { cases = app::read_scenario(fuzz::as_text(data, size), "fuzz.toml"); }))
    return 0;
  KYTOON_FUZZ_CHECK(!cases.empty());
  for (const auto& c : cases) fuzz::run_reader([&] { app::validate_case(c); });
  return 0;
}
