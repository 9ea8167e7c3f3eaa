// Gain: out = k·in, direct feedthrough, linear.
#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Gain final : public Bodied<Gain> {
 public:
  explicit Gain(double k)
      : Bodied(Signature().In("in").Out("out", "", Through::All).Linear(), {k}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.k(0) * e.in(0));
  }
};

}  // namespace

extern const PrimitiveType kGain{
    "Gain",
    "out = k·in",
    {Required(Num("k", "", "", "the gain"))},
    [](const Params& p, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<Gain>(p.Number("k"));
    },
    {{"k", "1"}}};

}  // namespace e2e
