// WhiteNoise: out = sigma·n_k, n_k independent standard Gaussian samples
// (support/Random.h). No inputs; the generator is the block's discrete state,
// seeded from the run's stream for the block (engine/core/Streams.h).
#include "engine/core/Catalogue.h"
#include "engine/core/Streams.h"
#include "primitives/support/Random.h"

namespace e2e {

namespace {

class WhiteNoise final : public Primitive<WhiteNoise> {
 public:
  WhiteNoise(double sigma, std::uint64_t seed)
      : Primitive(Signature().Out("out", "", Through::None).Words(kGaussianWords).Noise()),
        sigma_(sigma),
        seed_(seed) {}
  void Initialize(const Frame& f) const override {
    SeedGaussian(f.words, GeneratorSeed(f.stream, seed_));
  }
  void Output(const Frame& f, Tick) const override { f.out[0] = sigma_ * NextGaussian(f.words); }

 private:
  double sigma_;
  std::uint64_t seed_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  if (p.Number("sigma") < 0) throw ParamError("sigma", "sigma must not be negative");
  const long seed = p.Integer("seed");
  if (seed < 0) throw ParamError("seed", "seed must not be negative");
  return std::make_unique<WhiteNoise>(p.Number("sigma"), static_cast<std::uint64_t>(seed));
}

}  // namespace

extern const PrimitiveType kWhiteNoise{
    "WhiteNoise",
    "independent Gaussian samples of standard deviation sigma",
    {Num("sigma", "1", "", "standard deviation"),
     Int("seed", "0", "mixed with the run's seed and the block's path into its stream")},
    Build};

}  // namespace e2e
