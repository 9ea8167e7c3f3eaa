// Product: out = in1·in2, direct feedthrough; not linear.
#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Product final : public Bodied<Product> {
 public:
  Product() : Bodied(Signature().In("in1").In("in2").Out("out", "", Through::All)) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.in(0) * e.in(1));
  }
};

}  // namespace

extern const PrimitiveType kProduct{
    "Product",
    "out = in1·in2",
    {},
    [](const Params&, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<Product>();
    }};

}  // namespace e2e
