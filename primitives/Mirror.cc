// Mirror: a surface of power transmissivity T and loss, r = √(1 − T − loss),
// t = √T: reflection +r on the front, −r on the back, transmission t both
// ways. Its position x [m] is along its normal from the front into it (the
// way light arriving at the front travels): light reflected on the front
// travels 2x further (e^{−2ik·x}), on the back 2x less. F [N] along the
// same normal: the momentum of the light arriving at and leaving the front,
// less that at the back, over c.
//
//   inputs   x [m]
//   outputs  F [N]
//   light    front, back
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const auto [r, t] = SurfaceAmplitudes(p);
  const double offset = p.Number("offset");
  OpticalPart part;
  part.couplings.push_back({0, 0, r, 0, 2, offset, false});
  part.couplings.push_back({1, 1, -r, 0, -2, offset, false});
  part.couplings.push_back({0, 1, t, -1, 0, 0, false});
  part.couplings.push_back({1, 0, t, -1, 0, 0, false});
  part.readings.push_back(ForceReading(0, {0}, {1}, 1));
  Signature s;
  s.In("x", "m", 1e-15).Out("F", "N", Through::All).Optical("front").Optical("back");
  s.inputs[0].optional = true;
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kMirror{
    "Mirror",
    "a mirror in an optical network: reflection, transmission and loss, moved by x, pushed by "
    "the light",
    {Required(Num("T", "", "", "power transmissivity").In("[0, 1]")),
     Num("loss", "0", "", "power lost per reflection").In("[0, 1]"),
     Num("offset", "0", "m", "a static displacement added to x")},
    Build,
    {{"T", "0.01"}},
    "light: front, back (reflection +r on the front, −r on the back)"};

}  // namespace e2e
