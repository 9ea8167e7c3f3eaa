// WhiteNoise: out = sigma·n_k, n_k independent standard Gaussian samples
// (support/Random.h). Given by its one-sided amplitude spectral density
// `asd` instead, sigma = asd·√(rate/2) at the block's own rate: the same
// density at every rate (the budget's and a run's), where a sigma per sample
// gives √(2/rate)·sigma, a density that halves when the rate is 4 times. No inputs; the generator
// is the block's discrete state, seeded from the run's stream for the block
// (engine/core/Streams.h). As lanes, each lane draws from its own generator: the same samples.
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Streams.h"
#include "primitives/support/Random.h"

namespace e2e {

namespace {

class WhiteNoise final : public Bodied<WhiteNoise> {
 public:
  WhiteNoise(double sigma, std::uint64_t seed)
      : Bodied(Signature().Out("out", "", Through::None).Words(kGaussianWords).Noise(), {sigma}),
        seed_(seed) {}
  // Independent samples of σ: a flat one-sided density σ·√(2/rate).
  bool NoiseAsd(int, double, double rate, double* asd) const override {
    *asd = constants()[0] * std::sqrt(2 / rate);
    return true;
  }
  void Initialize(const Frame& f) const override {
    SeedGaussian(f.words, GeneratorSeed(f.stream, seed_));
  }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.k(0) * NextGaussianOf<typename E::T, typename E::U>(WordsOf<E>{e, 0}));
  }

 private:
  std::uint64_t seed_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext& ctx) {
  const long seed = p.Integer("seed");
  double sigma = p.Number("sigma");
  if (p.Given("asd")) {
    if (p.Given("sigma"))
      throw ParamError("asd", "give sigma (per sample) or asd (per √Hz), not both");
    sigma = p.Number("asd") * std::sqrt(ctx.rate / 2);
  }
  return std::make_unique<WhiteNoise>(sigma, static_cast<std::uint64_t>(seed));
}

}  // namespace

extern const PrimitiveType kWhiteNoise{
    "WhiteNoise",
    "independent Gaussian samples of standard deviation sigma, or of one-sided density asd",
    {Num("sigma", "1", "", "standard deviation of each sample").In("[0, inf)"),
     Num("asd", "", "1/√Hz",
         "instead of sigma: the one-sided amplitude spectral density (the output's unit per "
         "√Hz), the same at every rate: sigma = asd·√(rate/2)")
         .In("[0, inf)"),
     Int("seed", "0", "mixed with the run's seed and the block's path into its stream")
         .In("[0, inf)")},
    Build};

}  // namespace e2e
