// Laser: the source of an optical network (docs/optics.md, "Interferometers
// from components"): the carrier √(power·(1 + intensity)) at the wavelength,
// its frequency deviated by dnu. The network's fields are in the frame of
// the laser's phase θ(t) = 2π∫dnu, so that a space of delay τ turns its
// light by −(θ(t) − θ(t − τ)): the laser's frequency acts as the phase it
// gains over each path. Light arriving back at the laser is absorbed (an
// isolator).
//
//   inputs   dnu [Hz]        the frequency deviation from c/wavelength
//            intensity [1]   the relative power deviation
//   light    out
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  OpticalPart part;
  part.source = true;
  part.power = p.Number("power");
  part.wavelength = p.Number("wavelength");
  part.steady = p.Text("start") == "steady";
  part.substeps = static_cast<int>(p.Integer("substeps"));
  part.dnu_input = 0;
  part.intensity_input = 1;
  Signature s;
  s.In("dnu", "Hz", 1e-3).In("intensity", "", 1e-7).Optical("out");
  s.inputs[0].optional = s.inputs[1].optional = true;
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kLaser{
    "Laser",
    "the light of an optical network: a carrier of given power and wavelength, its frequency and "
    "intensity as inputs",
    {Num("power", "1", "W", "power").In("[0, inf)"),
     Num("wavelength", "1.064e-6", "m", "wavelength").In("(0, inf)"),
     Text("start", "steady",
          "the light at t = 0: steady (the network lit for long, inputs at 0) or empty (none)")
         .OneOf({"steady", "empty"}),
     Int("substeps", "0",
         "sub-steps per step of the network's light (0: as its loops need; docs/optics.md)")
         .In("[0, 4096]")},
    Build,
    {},
    "light: out (an optical port; light arriving there is absorbed)"};

}  // namespace e2e
