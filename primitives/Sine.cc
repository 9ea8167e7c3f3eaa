// Sine: out = offset + amplitude·sin(2π·frequency·t + phase). No inputs.
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

// Constants: amplitude, 2π·frequency, phase, offset.
class Sine final : public Bodied<Sine> {
 public:
  Sine(double a, double f, double phase, double offset)
      : Bodied(Signature().Out("out", "", Through::None), {a, 2 * M_PI * f, phase, offset}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    e.out(0, e.k(3) + e.k(0) * Sin(T{} + (e.k(1) * e.t() + e.k(2))));
  }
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
