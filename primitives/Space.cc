// Space: free propagation over a length L between its ports a and b, each
// way an exact delay L/c. The carrier's macroscopic phase is taken as a
// whole number of turns (lengths are set to the resonances they are built
// for; displacements and the laser's frequency move them); a component at
// f_j from the carrier turns by e^{−2πi·f_j·L/c}.
//
//   light    a, b
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  OpticalPart part;
  part.length = p.Number("length");
  Signature s;
  s.Optical("a").Optical("b");
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kSpace{"Space",
                                  "free space in an optical network: an exact delay each way",
                                  {Required(Num("length", "", "m", "length").In("(0, inf)"))},
                                  Build,
                                  {{"length", "4000"}},
                                  "light: a, b"};

}  // namespace e2e
