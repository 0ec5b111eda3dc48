// Fuzz target of the DYNALIST II deck reader (app/dynalist_deck.h): read_deck on any text,
// then the invariants of what it returns (every array sized by its count, every case closed
// by NTYPE=5).
#include <cmath>
#include <variant>

#include "app/dynalist_deck.h"
#include "fuzz/fuzz_support.h"

namespace {

using namespace kytoon::app::dynalist;

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

void check(const Compo& c) {
  if (c.igen != 0) {
    KYTOON_FUZZ_CHECK(c.amass.size() == 0 && c.phi.size() == 0);
    KYTOON_FUZZ_CHECK(c.nu == (c.igen == 1 ? 14 : 6) && c.nfree == c.nu);
    return;
  }
  const int n = c.ncon + c.nrigs + c.nfree;
  KYTOON_FUZZ_CHECK(c.nu >= 1 && c.nu <= kMaxCoordinates && n >= 1 && n <= kMaxCoordinates);
  for (const auto* m : {&c.amass, &c.damp, &c.stiff})
    KYTOON_FUZZ_CHECK(m->rows() == n && m->cols() == n && finite(*m));
  KYTOON_FUZZ_CHECK(c.phi.rows() == c.nu && c.phi.cols() == n && finite(c.phi));
}

void check(const Editt& e) {
  KYTOON_FUZZ_CHECK(!e.nmode2.empty());
  KYTOON_FUZZ_CHECK(e.modes.size() == e.nmode2.size() && e.nmode2_lines.size() == e.nmode2.size());
  for (std::size_t i = 0; i < e.nmode2.size(); ++i) {
    KYTOON_FUZZ_CHECK(e.modes[i].size() == static_cast<std::size_t>(e.nmode2[i]));
    for (int m : e.modes[i]) KYTOON_FUZZ_CHECK(m >= 1);
  }
}

void check(const Syn& s) {
  KYTOON_FUZZ_CHECK(s.ncomp >= 1 && s.prenam.size() == static_cast<std::size_t>(s.ncomp));
  KYTOON_FUZZ_CHECK(s.g.rows() == s.nrowg && s.g.size() <= kMaxMatrixElements && finite(s.g));
  KYTOON_FUZZ_CHECK(s.kdep.size() == static_cast<std::size_t>(s.nrowg));
}

void check(const Shake& s) {
  const auto naxle = static_cast<std::size_t>(s.naxle);
  KYTOON_FUZZ_CHECK(s.naxle >= 1 && s.laxle.size() == naxle && s.forc0.size() == naxle &&
                    s.forc1.size() == naxle && s.forc2.size() == naxle &&
                    s.phase.size() == naxle);
  KYTOON_FUZZ_CHECK(s.nlook >= 1 && s.look.size() == static_cast<std::size_t>(s.nlook) &&
                    s.nplot.size() == s.look.size());
  KYTOON_FUZZ_CHECK(s.modes.size() == static_cast<std::size_t>(s.more));
  KYTOON_FUZZ_CHECK(s.psd.size() == static_cast<std::size_t>(s.npsd) &&
                    s.cycls.size() == s.psd.size());
  KYTOON_FUZZ_CHECK(s.omin > 0 && s.omax > s.omin && s.nstep >= 1 && s.kind >= 0 &&
                    s.kind <= 2);
  KYTOON_FUZZ_CHECK(s.size > 0 && s.size <= kMaxPlotSize);
}

void check(const std::monostate&) {}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = kytoon::fuzz::as_text(data, size);
  std::vector<Case> cases;
  if (!kytoon::fuzz::run_reader([&] { cases = read_deck(text, "fuzz.deck"); })) return 0;
  KYTOON_FUZZ_CHECK(!cases.empty());
  for (const auto& c : cases) {
    KYTOON_FUZZ_CHECK(c.line >= 1 && !c.steps.empty() && c.steps.back().ntype == 5);
    for (std::size_t k = 0; k < c.steps.size(); ++k) {
      const Step& s = c.steps[k];
      KYTOON_FUZZ_CHECK(s.ntype >= 1 && s.ntype <= 5 && s.line > c.line);
      KYTOON_FUZZ_CHECK((s.ntype == 5) == (k + 1 == c.steps.size()));
      KYTOON_FUZZ_CHECK(static_cast<int>(s.group.index()) == s.ntype % 5);
      std::visit([](const auto& g) { check(g); }, s.group);
    }
  }
  return 0;
}
