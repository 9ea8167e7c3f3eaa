// Product: out = in1·in2, direct feedthrough; not linear.
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Product final : public Primitive<Product> {
 public:
  Product() : Primitive(Signature().In("in1").In("in2").Out("out", "", Through::All)) {}
  void Output(const Frame& f, Tick) const override { f.out[0] = *f.in[0] * *f.in[1]; }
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
