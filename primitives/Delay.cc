// Delay: out_k = in_{k−samples}, and `initial` before the first input has
// arrived. No direct feedthrough, so it breaks feedback loops.
//
// State: the last `samples` inputs, oldest first (d1 … dS):
//   out_k = d1;   d_i ← d_{i+1};   dS ← in_k
#include <fmt/format.h>

#include <algorithm>

#include "engine/Registry.h"
#include "primitives/Primitives.h"

namespace e2e {

namespace {

class Delay : public Block {
 public:
  E2E_CLONEABLE(Delay)
  Delay(long samples, double initial) : samples_(samples), initial_(initial) {
    AddInput("in", "");
    AddOutput("out", "", false);
    for (long i = 0; i < samples; ++i) AddState(fmt::format("d{}", i + 1));
  }
  void InitialState(double* x) const override { std::fill(x, x + samples_, initial_); }
  void Output(const double* const*, double* out, const double* x, Tick) override { out[0] = x[0]; }
  void Update(const double* const* in, double* x, Tick) override {
    std::copy(x + 1, x + samples_, x);
    x[samples_ - 1] = *in[0];
  }

 private:
  long samples_;
  double initial_;
};

}  // namespace

std::unique_ptr<Block> MakeDelay(const Params& p, const BuildContext&) {
  const long n = p.Integer("samples");
  if (n < 1) throw ParamError("samples", "samples must be at least 1");
  if (n > 1000000) throw ParamError("samples", "samples must be at most 1000000");
  return std::make_unique<Delay>(n, p.Number("initial"));
}

}  // namespace e2e
