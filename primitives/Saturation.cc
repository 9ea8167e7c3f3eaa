// Saturation: out_k = clamp(in_k, lower, upper), direct feedthrough — an
// actuator's range (a coil driver's current, a DAC's volts).
//
// `limit` L gives the symmetric range ±L; `lower` and `upper` give it
// explicitly (then `limit` must not be given). A NaN input stays NaN, so
// that a failing run is not hidden behind a clipped value. Not linear; the
// linearization about a point inside the range sees a unit gain, outside
// it zero.
#include <fmt/format.h>

#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Saturation final : public Bodied<Saturation> {
 public:
  Saturation(double lower, double upper)
      : Bodied(Signature().In("in").Out("out", "", Through::All), {lower, upper}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    const T u = e.in(0), lo = T{} + e.k(0), hi = T{} + e.k(1);
    e.out(0, Clamp(u, lo, hi));
  }
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const bool limit = p.Given("limit"), lower = p.Given("lower"), upper = p.Given("upper");
  if (limit && (lower || upper))
    throw ParamError(lower ? "lower" : "upper",
                     "give either `limit` (a range ±limit) or `lower` and `upper`, not both");
  double lo, hi;
  if (limit) {
    const double l = p.Number("limit");
    lo = -l;
    hi = l;
  } else {
    if (!lower || !upper)
      throw ParamError(lower ? "upper" : "lower",
                       "give the range: `limit` (±limit), or both `lower` and `upper`");
    lo = p.Number("lower");
    hi = p.Number("upper");
    if (!(lo < hi))
      throw ParamError("upper", fmt::format("upper = {:g} must lie above lower = {:g}", hi, lo));
  }
  return std::make_unique<Saturation>(lo, hi);
}

}  // namespace

extern const PrimitiveType kSaturation{
    "Saturation",
    "out = in clamped to [lower, upper] (or ±limit)",
    {Num("limit", "", "", "the symmetric range ±limit").In("(0, inf)"),
     Num("lower", "", "", "the lower end of the range"),
     Num("upper", "", "", "the upper end of the range")},
    Build,
    {{"limit", "1"}}};

}  // namespace e2e
