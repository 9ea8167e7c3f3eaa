// Delay: out_k = in_{k−samples}, and `initial` before the first input has
// arrived. No direct feedthrough, so it breaks feedback loops; linear.
//
// State: the last `samples` inputs, oldest first (d1 … dS):
//   out_k = d1;   d_i ← d_{i+1};   dS ← in_k
#include <fmt/format.h>

#include <algorithm>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

Signature DelaySignature(long samples) {
  Signature s;
  s.In("in").Out("out", "", Through::None);
  for (long i = 0; i < samples; ++i) s.State(fmt::format("d{}", i + 1));
  return s.Linear();
}

class Delay final : public Bodied<Delay> {
 public:
  Delay(long samples, double initial)
      : Bodied(DelaySignature(samples)), samples_(samples), initial_(initial) {}
  void Initialize(const Frame& f) const override { std::fill(f.x, f.x + samples_, initial_); }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.x(0));
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    for (int i = 0; i + 1 < samples_; ++i) e.set_x(i, e.x(i + 1));
    e.set_x(static_cast<int>(samples_ - 1), e.in(0));
  }
  std::vector<long> Structure() const { return {samples_}; }

 private:
  long samples_;
  double initial_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const long n = p.Integer("samples");
  return std::make_unique<Delay>(n, p.Number("initial"));
}

}  // namespace

extern const PrimitiveType kDelay{
    "Delay",
    "out[k] = in[k - samples]; no feedthrough (breaks feedback loops)",
    {Int("samples", "1", "delay in steps").In("[1, 1000000]"),
     Num("initial", "0", "", "output before the first input arrives")},
    Build};

}  // namespace e2e
