// Switch: selects one of two inputs by a control input,
//
//   out_k = in2_k  if control_k ≥ threshold,
//           in1_k  otherwise (also when control_k is NaN),
//
// with direct feedthrough from all three. Together with Threshold it
// engages a servo (in2 the servo's drive, in1 zero or a held value).
// Not linear: the linearization holds the selection of the operating point.
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Switch final : public Bodied<Switch> {
 public:
  explicit Switch(double threshold)
      : Bodied(Signature().In("in1").In("in2").In("control").Out("out", "", Through::All),
               {threshold}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, Select(e.in(2) >= typename E::T{} + e.k(0), e.in(1), e.in(0)));
  }
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const double threshold = p.Number("threshold");
  return std::make_unique<Switch>(threshold);
}

}  // namespace

extern const PrimitiveType kSwitch{
    "Switch",
    "out = in2 when control ≥ threshold, else in1",
    {Num("threshold", "0.5", "", "the control level at or above which in2 is passed")},
    Build};

}  // namespace e2e
