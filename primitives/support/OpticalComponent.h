// The block of an optical component (Laser, Modulator, Mirror, BeamSplitter,
// Space, Photodiode): its ports and its description of what its light does
// (engine/core/Optics.h). It is never stepped itself: the optical network
// it belongs to is (engine/model/Optics.h).
#pragma once

#include <cmath>
#include <stdexcept>
#include <utility>

#include "engine/core/Block.h"
#include "engine/core/Optics.h"
#include "engine/core/Params.h"

namespace e2e {

class OpticalComponent final : public Primitive<OpticalComponent> {
 public:
  OpticalComponent(Signature s, OpticalPart part)
      : Primitive(std::move(s)), part_(std::move(part)) {}
  const OpticalPart* Optics() const override { return &part_; }
  void Output(const Frame&, Tick) const override {
    throw std::logic_error("an optical component runs inside its optical network");
  }

 private:
  OpticalPart part_;
};

// The force of the light on a surface, along its normal from the front into
// it: the momentum of the light arriving at and leaving the front, less that
// at the back, times `along` (cos of the angle of incidence).
inline OpticalReading ForceReading(int output, std::vector<int> front, std::vector<int> back,
                                   double along) {
  OpticalReading r;
  r.what = OpticalReading::What::kForce;
  r.output = output;
  for (int p : front) r.terms.push_back({p, true, along}), r.terms.push_back({p, false, along});
  for (int p : back) r.terms.push_back({p, true, -along}), r.terms.push_back({p, false, -along});
  return r;
}

inline  // A surface's transmissivity and loss (each declared in [0, 1]), checked
        // together; r and t.
    std::pair<double, double>
    SurfaceAmplitudes(const Params& p) {
  const double t = p.Number("T"), l = p.Number("loss");
  if (!(t + l <= 1)) throw ParamError("loss", "T + loss must be at most 1");
  return {std::sqrt(1 - t - l), std::sqrt(t)};
}

}  // namespace e2e
