// Sine: out = offset + amplitude·sin(2π·frequency·t + phase). No inputs.
#include <cmath>

#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Sine final : public Primitive<Sine> {
 public:
  Sine(double a, double f, double phase, double offset)
      : Primitive(Signature().Out("out", "", Through::None)),
        a_(a),
        w_(2 * M_PI * f),
        phase_(phase),
        offset_(offset) {}
  void Output(const Frame& f, Tick t) const override {
    f.out[0] = offset_ + a_ * std::sin(w_ * t.t + phase_);
  }

 private:
  double a_, w_, phase_, offset_;
};

}  // namespace

extern const PrimitiveType kSine{
    "Sine",
    "out = offset + amplitude·sin(2π·frequency·t + phase)",
    {Num("amplitude", "1", "", ""), Required(Num("frequency", "", "Hz", "")),
     Num("phase", "0", "rad", ""), Num("offset", "0", "", "")},
    [](const Params& p, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<Sine>(p.Number("amplitude"), p.Number("frequency"), p.Number("phase"),
                                    p.Number("offset"));
    },
    {{"frequency", "1"}}};

}  // namespace e2e
