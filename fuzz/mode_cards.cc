// Fuzz target of the CALBALM / CALBLM2 card reader (read_mode_cards, app/modeplot_command.h):
// the text is read as a longitudinal and as a lateral deck (both phi/psi units), and the
// scene of every case is built as `kytoon modeplot --cards` builds it before drawing (its
// std::invalid_argument is how render/mode_shape.h refuses options, as modeplot expects).
#include <stdexcept>

#include "app/modeplot_command.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kytoon;
  using render::ModeAxis;
  const std::string_view text = fuzz::as_text(data, size);
  for (const auto& reading :
       {std::pair{ModeAxis::longitudinal, app::CardPhiUnit::deg_per_deg},
        std::pair{ModeAxis::lateral, app::CardPhiUnit::deg_per_deg},
        std::pair{ModeAxis::lateral, app::CardPhiUnit::rad_per_deg}}) {
    const ModeAxis axis = reading.first;
    const app::CardPhiUnit unit = reading.second;
    std::vector<app::ModeplotCase> cases;
    if (!fuzz::run_reader([&] { cases = app::read_mode_cards(text, "fuzz.cards", axis, unit); }))
      continue;
    KYTOON_FUZZ_CHECK(!cases.empty());
    for (const auto& c : cases) {
      KYTOON_FUZZ_CHECK(c.mode.axis == axis);
      fuzz::run_reader([&] {
        try {
          const render::ModeScene s = render::build_mode_scene(c.mode, c.options);
          KYTOON_FUZZ_CHECK(static_cast<int>(s.frames.size()) == c.options.frames);
        } catch (const std::invalid_argument&) {
        }
      });
    }
  }
  return 0;
}
