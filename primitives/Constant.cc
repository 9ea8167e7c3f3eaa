// Constant: out = value. No inputs.
#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Constant final : public Bodied<Constant> {
 public:
  explicit Constant(double v) : Bodied(Signature().Out("out", "", Through::None), {v}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, typename E::T{} + e.k(0));
  }
};

}  // namespace

extern const PrimitiveType kConstant{
    "Constant",
    "out = value",
    {Num("value", "1", "", "the constant output")},
    [](const Params& p, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<Constant>(p.Number("value"));
    }};

}  // namespace e2e
