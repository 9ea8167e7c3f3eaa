// Photodiode: reads the light entering `in` and lets it go on to `out`
// unchanged (light entering `out` leaves at `in`, unread): left at the end
// of a beam it is a detector, placed in a beam it is a perfect pick-off.
//
//   P [W]     Σ|E_j|², the power (averaged over the radio frequencies)
//   I, Q [W]  the power's components at f_demod, P(t) ⊃ I·cos(2π·f_demod·t
//             + phase) − Q·sin(…): I + iQ = 2·Σ E_j·Ē_k·e^{−i·phase} over
//             the pairs with f_j − f_k = f_demod (a mixer with the local
//             oscillator 2·cos(2π·f_demod·t + phase), low-passed)
//
// shot_noise="1" adds the light's shot noise to each: white, of one-sided
// density 2·h·ν·P on P and 4·h·ν·P on I and on Q (the mixer folds the noise
// at f_demod ± f onto f; I and Q independent), P the power read at that
// step. Its samples come from a source block beside the network,
// "<photodiode>.shot" (a noise source: `budget` lists it, a measured `tf`
// switches it off), through the photodiode's inputs shot_P, shot_I, shot_Q.
//
//   light    in, out
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "engine/core/Streams.h"
#include "primitives/support/OpticalComponent.h"
#include "primitives/support/Random.h"

namespace e2e {

namespace {

// Unit white Gaussian samples for P, I and Q: independent, one generator.
class ShotNoise final : public Bodied<ShotNoise> {
 public:
  ShotNoise()
      : Bodied(Signature()
                   .Out("n_P", "", Through::None)
                   .Out("n_I", "", Through::None)
                   .Out("n_Q", "", Through::None)
                   .Words(kGaussianWords)
                   .Noise(),
               {}) {}
  bool NoiseAsd(int, double, double rate, double* asd) const override {
    *asd = std::sqrt(2 / rate);
    return true;
  }
  void Initialize(const Frame& f) const override {
    SeedGaussian(f.words, GeneratorSeed(f.stream, 0));
  }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    for (int k = 0; k < 3; ++k)
      e.out(k, NextGaussianOf<typename E::T, typename E::U>(WordsOf<E>{e, 0}));
  }
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const double f = p.Number("f_demod"), phase = p.Number("phase");
  const long shot = p.Integer("shot_noise");
  OpticalPart part;
  part.couplings.push_back({0, 1, 1.0, -1, 0, 0, false});
  part.couplings.push_back({1, 0, 1.0, -1, 0, 0, false});
  using W = OpticalReading::What;
  for (auto [what, out] :
       {std::pair{W::kPower, 0}, std::pair{W::kDemodI, 1}, std::pair{W::kDemodQ, 2}}) {
    OpticalReading r;
    r.what = what;
    r.output = out;
    r.port = 0;
    r.f_demod = f;
    r.phase = phase * M_PI / 180;
    if (shot) {
      r.noise = out;
      r.variance = what == W::kPower ? 1 : 2;
    }
    part.readings.push_back(r);
  }
  Signature s;
  s.Out("P", "W", Through::All).Out("I", "W", Through::All).Out("Q", "W", Through::All);
  if (shot) {
    s.OptionalIn("shot_P").OptionalIn("shot_I").OptionalIn("shot_Q");
    part.noise_source = [] { return std::unique_ptr<Block>(std::make_unique<ShotNoise>()); };
    part.noise_inputs = {0, 1, 2};
  }
  s.Optical("in").Optical("out");
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kPhotodiode{
    "Photodiode",
    "a photodetector in an optical network: power, and I and Q demodulated at any frequency",
    {Num("f_demod", "0", "Hz", "demodulation frequency (a difference of the light's frequencies)")
         .In("[0, inf)"),
     Num("phase", "0", "deg", "demodulation phase"),
     Int("shot_noise", "0", "1: the light's shot noise on P, I and Q (its source: <name>.shot)")
         .In("[0, 1]")},
    Build,
    {},
    "light: in (read), out (the light read, passed on)"};

}  // namespace e2e
