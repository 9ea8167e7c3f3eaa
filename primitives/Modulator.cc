// Modulator: a phase modulator, e^{iΓ·sin(2π·f_mod·t)} on the light going
// from `in` to `out`: component f_j gives f_j + m·f_mod with amplitude
// J_m(Γ), m = −N … N. N is `order`, or (order = 0) the least for which the
// power in the orders left out, 1 − J_0² − 2·Σ J_m², is at most `accuracy`.
// Light going from `out` to `in` passes unmodulated (a travelling-wave
// modulator acts on the light going its way).
//
//   light    in, out
#include <fmt/format.h>

#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/OpticalComponent.h"

namespace e2e {

namespace {

constexpr int kMaxOrder = 50;

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  OpticalPart part;
  part.f_mod = p.Number("f_mod");
  const double depth = p.Number("depth"), accuracy = p.Number("accuracy");
  const long order = p.Integer("order");
  int n = static_cast<int>(order);
  if (n == 0) {
    double kept = std::pow(std::cyl_bessel_j(0.0, depth), 2);
    for (n = 1; n <= kMaxOrder; ++n) {
      kept += 2 * std::pow(std::cyl_bessel_j(static_cast<double>(n), depth), 2);
      if (1 - kept <= accuracy) break;
    }
    if (n > kMaxOrder)
      throw ParamError("accuracy",
                       fmt::format("needs more than {} orders at this depth", kMaxOrder));
  }
  for (int m = -n; m <= n; ++m) {
    const double j = std::cyl_bessel_j(static_cast<double>(std::abs(m)), depth);
    part.bessel.push_back(m < 0 && (m % 2) ? -j : j);  // J_{−m} = (−1)^m·J_m
  }
  part.couplings.push_back({0, 1, 1.0, -1, 0, 0, true});
  part.couplings.push_back({1, 0, 1.0, -1, 0, 0, false});
  Signature s;
  s.Optical("in").Optical("out");
  return std::make_unique<OpticalComponent>(std::move(s), std::move(part));
}

}  // namespace

extern const PrimitiveType kModulator{
    "Modulator",
    "a phase modulator: sidebands at multiples of f_mod, Bessel orders to a stated accuracy",
    {Required(Num("f_mod", "", "Hz", "modulation frequency").In("(0, inf)")),
     Required(Num("depth", "", "rad", "modulation depth Γ").In("(0, 20]")),
     Int("order", "0", "highest Bessel order kept (0: the least that meets accuracy)")
         .In(fmt::format("[0, {}]", kMaxOrder)),
     Num("accuracy", "1e-9", "", "the largest power fraction left in the orders dropped")
         .In("(0, 1)")},
    Build,
    {{"f_mod", "9e6"}, {"depth", "0.3"}},
    "light: in, out (modulated from in to out)"};

}  // namespace e2e
