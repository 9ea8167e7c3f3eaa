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
//   light    in, out
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const double f = p.Number("f_demod"), phase = p.Number("phase");
  if (!(f >= 0) || !std::isfinite(f)) throw ParamError("f_demod", "f_demod must be 0 or more");
  if (!std::isfinite(phase)) throw ParamError("phase", "the phase must be finite");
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
    part.readings.push_back(r);
  }
  Signature s;
  s.Out("P", "W", Through::All).Out("I", "W", Through::All).Out("Q", "W", Through::All);
  s.Optical("in").Optical("out");
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kPhotodiode{
    "Photodiode",
    "a photodetector in an optical network: power, and I and Q demodulated at any frequency",
    {Num("f_demod", "0", "Hz", "demodulation frequency (a difference of the light's frequencies)"),
     Num("phase", "0", "deg", "demodulation phase")},
    Build,
    {},
    "light: in (read), out (the light read, passed on)"};

}  // namespace e2e
