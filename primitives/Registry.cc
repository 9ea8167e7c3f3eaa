// The standard primitive catalogue: one explicit table, one line per
// primitive, sorted by type name (Catalogue checks the order). Each type is
// declared in its own source file, as `extern const PrimitiveType kName`.
#include "primitives/Registry.h"

#define E2E_PRIMITIVES(X) \
  X(ADC)                  \
  X(BeamSplitter)         \
  X(Constant)             \
  X(DAC)                  \
  X(Decimate)             \
  X(Delay)                \
  X(FabryPerot)           \
  X(FileSource)           \
  X(Filter)               \
  X(FilterBank)           \
  X(Gain)                 \
  X(HighPass)             \
  X(Integrator)           \
  X(Isolator)             \
  X(Laser)                \
  X(Matrix)               \
  X(Mirror)               \
  X(Modulator)            \
  X(Photodiode)           \
  X(Product)              \
  X(Ramp)                 \
  X(RigidBody)            \
  X(SampleHold)           \
  X(Saturation)           \
  X(SeismicNoise)         \
  X(Sine)                 \
  X(Space)                \
  X(StateSpace)           \
  X(Step)                 \
  X(Sum)                  \
  X(Switch)               \
  X(Threshold)            \
  X(TransferFunction)     \
  X(Upsample)             \
  X(WhiteNoise)

namespace e2e {

#define E2E_DECLARE(Name) extern const PrimitiveType k##Name;
E2E_PRIMITIVES(E2E_DECLARE)
#undef E2E_DECLARE

const Catalogue& StandardPrimitives() {
#define E2E_ENTRY(Name) &k##Name,
  static const Catalogue catalogue({E2E_PRIMITIVES(E2E_ENTRY)});
#undef E2E_ENTRY
  return catalogue;
}

}  // namespace e2e
