// Step: out = before for t < time, after for t ≥ time. No inputs.
#include <cmath>
#include <limits>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

// The first step with t_k ≥ time; far beyond any run, the largest step.
long FirstStep(double time, double rate) {
  const double k = std::ceil(time * rate - 1e-9);
  if (!(k < 4e18)) return std::numeric_limits<long>::max();
  return k < 0 ? 0 : static_cast<long>(k);
}

// Constants: the first step with t_k ≥ time (free of rounding in k/rate;
// a step index below 2^53 is exact as a double), before, after.
class StepSource final : public Bodied<StepSource> {
 public:
  StepSource(double time, double before, double after, double rate)
      : Bodied(Signature().Out("out", "", Through::None),
               {static_cast<double>(FirstStep(time, rate)), before, after}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    const T k = T{} + static_cast<double>(e.step());
    e.out(0, Select(k >= T{} + e.k(0), T{} + e.k(2), T{} + e.k(1)));
  }
};

}  // namespace

extern const PrimitiveType kStep{
    "Step",
    "out = before for t < time, after for t ≥ time",
    {Num("time", "0", "s", ""), Num("before", "0", "", ""), Num("after", "1", "", "")},
    [](const Params& p, const BuildContext& c) -> std::unique_ptr<Block> {
      return std::make_unique<StepSource>(p.Number("time"), p.Number("before"), p.Number("after"),
                                          c.rate);
    }};

}  // namespace e2e
