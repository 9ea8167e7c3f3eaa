// Step: out = before for t < time, after for t ≥ time. No inputs.
#include <cmath>
#include <limits>

#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

// The first step with t_k ≥ time; far beyond any run, the largest step.
long FirstStep(double time, double rate) {
  const double k = std::ceil(time * rate - 1e-9);
  if (!(k < 4e18)) return std::numeric_limits<long>::max();
  return k < 0 ? 0 : static_cast<long>(k);
}

class StepSource final : public Primitive<StepSource> {
 public:
  StepSource(double time, double before, double after, double rate)
      : Primitive(Signature().Out("out", "", Through::None)),
        first_(FirstStep(time, rate)),
        before_(before),
        after_(after) {}
  void Output(const Frame& f, Tick t) const override {
    f.out[0] = t.k >= first_ ? after_ : before_;
  }

 private:
  long first_;  // the first step with t_k ≥ time, free of rounding in k/rate
  double before_, after_;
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
