// Constant: out = value. No inputs.
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Constant final : public Primitive<Constant> {
 public:
  explicit Constant(double v) : Primitive(Signature().Out("out", "", Through::None)), value_(v) {}
  void Output(const Frame& f, Tick) const override { f.out[0] = value_; }
  std::optional<double> ConstantValue() const override { return value_; }

 private:
  double value_;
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
