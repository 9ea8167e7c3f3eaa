// Isolator: a Faraday isolator in an optical network, three ports. Light
// entering `in` leaves at `out`, transmitted t = √(1 − loss); light entering
// `out` (going back) leaves at `reject`, t again, but for the fraction
// `isolation` of its power that leaks through to `in` (√isolation in
// amplitude: 1e-3 is 30 dB); light entering `reject` is absorbed. No
// surface moves and no light pushes: it has no inputs or outputs. Its
// physics is its description (engine/core/Optics.h); nothing in the engine
// names it.
//
//   light    in, out, reject
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const double loss = p.Number("loss"), isolation = p.Number("isolation");
  if (!(isolation + loss <= 1))
    throw ParamError("isolation", "isolation + loss must be at most 1 (the light going back)");
  const double t = std::sqrt(1 - loss);
  OpticalPart part;
  part.couplings.push_back({0, 1, t, -1, 0, 0, false});  // in → out
  part.couplings.push_back(
      {1, 2, std::sqrt(1 - loss - isolation), -1, 0, 0, false});  // out → reject
  if (isolation > 0) part.couplings.push_back({1, 0, std::sqrt(isolation), -1, 0, 0, false});
  Signature s;
  s.Optical("in").Optical("out").Optical("reject");
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kIsolator{
    "Isolator",
    "a Faraday isolator in an optical network: in to out, out back to reject, a leak back to in",
    {Num("loss", "0", "", "power lost passing it, either way").In("[0, 1)"),
     Num("isolation", "1e-3", "", "the power fraction of the light going back that reaches in")
         .In("[0, 1]")},
    Build,
    {},
    "light: in, out (transmitted from in), reject (the light going back)"};

}  // namespace e2e
