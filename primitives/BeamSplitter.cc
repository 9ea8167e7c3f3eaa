// BeamSplitter: a Mirror met at an angle α: reflection +r between front1 and
// front2, −r between back1 and back2, transmission t from front1 to back1
// and from front2 to back2 (and back). Its displacement x along its normal
// changes a reflected path by 2x·cos α; F is the light's force along the
// normal, cos α times the momenta's.
//
//   inputs   x [m]
//   outputs  F [N]
//   light    front1, front2, back1, back2
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const auto [r, t] = SurfaceAmplitudes(p);
  const double angle = p.Number("angle"), offset = p.Number("offset");
  const double along = std::cos(angle * M_PI / 180);
  OpticalPart part;
  enum { kF1, kF2, kB1, kB2 };
  for (auto [a, b] : {std::pair{kF1, kF2}, std::pair{kF2, kF1}})
    part.couplings.push_back({a, b, r, 0, 2 * along, offset, false});
  for (auto [a, b] : {std::pair{kB1, kB2}, std::pair{kB2, kB1}})
    part.couplings.push_back({a, b, -r, 0, -2 * along, offset, false});
  for (auto [a, b] :
       {std::pair{kF1, kB1}, std::pair{kB1, kF1}, std::pair{kF2, kB2}, std::pair{kB2, kF2}})
    part.couplings.push_back({a, b, t, -1, 0, 0, false});
  part.readings.push_back(ForceReading(0, {kF1, kF2}, {kB1, kB2}, along));
  Signature s;
  s.In("x", "m", 1e-15).Out("F", "N", Through::All);
  for (const char* name : {"front1", "front2", "back1", "back2"}) s.Optical(name);
  s.inputs[0].optional = true;
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kBeamSplitter{
    "BeamSplitter",
    "a beam splitter in an optical network: a mirror met at an angle, four ports",
    {Num("T", "0.5", "", "power transmissivity").In("[0, 1]"),
     Num("loss", "0", "", "power lost per reflection").In("[0, 1]"),
     Num("angle", "45", "deg", "angle of incidence").In("[0, 90)"),
     Num("offset", "0", "m", "a static displacement added to x")},
    Build,
    {},
    "light: front1, front2 (reflect into each other, +r), back1, back2 (−r); front1–back1 and "
    "front2–back2 transmit"};

}  // namespace e2e
