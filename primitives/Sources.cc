// Signal sources: no inputs, one output `out`, no state.
//
//   Constant    out = value
//   Step        out = before for t < time, after for t ≥ time
//   Sine        out = offset + amplitude·sin(2π·frequency·t + phase)
//   WhiteNoise  out = sigma·n_k, n_k independent standard Gaussian samples
#include <cmath>

#include "engine/Registry.h"
#include "primitives/Primitives.h"
#include "primitives/Random.h"

namespace e2e {

namespace {

class Constant : public Block {
 public:
  E2E_CLONEABLE(Constant)
  explicit Constant(double v) : value_(v) { AddOutput("out", "", false); }
  void Output(const double* const*, double* out, const double*, Tick) override { out[0] = value_; }
  bool ConstantOutput(double* v) const override {
    *v = value_;
    return true;
  }

 private:
  double value_;
};

class Step : public Block {
 public:
  E2E_CLONEABLE(Step)
  Step(double time, double before, double after, double rate)
      : first_(static_cast<long>(std::ceil(time * rate - 1e-9))), before_(before), after_(after) {
    AddOutput("out", "", false);
  }
  void Output(const double* const*, double* out, const double*, Tick t) override {
    out[0] = t.k >= first_ ? after_ : before_;
  }

 private:
  long first_;  // the first step with t_k ≥ time, free of rounding in k/rate
  double before_, after_;
};

class Sine : public Block {
 public:
  E2E_CLONEABLE(Sine)
  Sine(double a, double f, double phase, double offset)
      : a_(a), w_(2 * M_PI * f), phase_(phase), offset_(offset) {
    AddOutput("out", "", false);
  }
  void Output(const double* const*, double* out, const double*, Tick t) override {
    out[0] = offset_ + a_ * std::sin(w_ * t.t + phase_);
  }

 private:
  double a_, w_, phase_, offset_;
};

class WhiteNoise : public Block {
 public:
  E2E_CLONEABLE(WhiteNoise)
  WhiteNoise(double sigma, std::uint64_t seed) : sigma_(sigma), seed_(seed) {
    AddOutput("out", "", false);
  }
  void Start() override { rng_.Seed(seed_); }
  void Output(const double* const*, double* out, const double*, Tick) override {
    out[0] = sigma_ * rng_.Next();
  }

 private:
  double sigma_;
  std::uint64_t seed_;
  GaussianSource rng_;
};

}  // namespace

std::unique_ptr<Block> MakeConstant(const Params& p, const BuildContext&) {
  return std::make_unique<Constant>(p.Number("value"));
}

std::unique_ptr<Block> MakeStep(const Params& p, const BuildContext& c) {
  return std::make_unique<Step>(p.Number("time"), p.Number("before"), p.Number("after"), c.rate);
}

std::unique_ptr<Block> MakeSine(const Params& p, const BuildContext&) {
  return std::make_unique<Sine>(p.Number("amplitude"), p.Number("frequency"), p.Number("phase"),
                                p.Number("offset"));
}

std::unique_ptr<Block> MakeWhiteNoise(const Params& p, const BuildContext& c) {
  if (p.Number("sigma") < 0) throw ParamError("sigma", "sigma must not be negative");
  const long seed = p.Integer("seed");
  if (seed < 0) throw ParamError("seed", "seed must not be negative");
  return std::make_unique<WhiteNoise>(p.Number("sigma"),
                                      static_cast<std::uint64_t>(seed) + c.seed_offset);
}

}  // namespace e2e
