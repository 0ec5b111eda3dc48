// Fuzz target of the study reader (app/study_file.h): parse_study on any text, as a study
// file in scenarios/ (so that a base such as "lrc-reference.toml" is found), then the cases,
// the columns of study.csv and the balloons of the first and last case, as `kytoon study`
// makes them before it runs any.
#include "app/study_command.h"
#include "app/study_file.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  app::StudyDefinition study;
  if (!fuzz::run_reader([&] {
        study = app::parse_study(fuzz::as_text(data, size),
                                 std::string(KYTOON_SOURCE_DIR) + "/scenarios/fuzz-study.toml");
      }))
    return 0;
  std::vector<app::StudyCase> cases;
  if (!fuzz::run_reader([&] { cases = app::study_cases(study); })) return 0;
  KYTOON_FUZZ_CHECK(!cases.empty() && cases.size() <= app::kMaxStudyCases);
  for (const auto& c : cases) KYTOON_FUZZ_CHECK(c.values.size() == study.parameters.size());
  fuzz::run_reader([&] { KYTOON_FUZZ_CHECK(app::study_columns(study).size() >= 4); });
  fuzz::run_reader([&] { app::validate_case(app::study_case_config(study, cases.front())); });
  fuzz::run_reader([&] { app::validate_case(app::study_case_config(study, cases.back())); });
  return 0;
}
