// SampleHold: out[k] = in[k], held between steps — a sampled signal.
//
// Between continuous blocks, a Gain or a wire is a physical coupling and
// is stepped as part of one continuous system (engine/model/Continuous.h).
// A SampleHold in the path makes it a sampled one instead: what it reads is
// sampled at the block's steps and what it drives is held over them, as a
// digital controller sees and drives the plant. Direct feedthrough.
#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class SampleHold final : public Bodied<SampleHold> {
 public:
  SampleHold() : Bodied(Signature().In("in").Out("out", "", Through::All).Linear().Samples()) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.in(0));
  }
};

}  // namespace

extern const PrimitiveType kSampleHold{
    "SampleHold",
    "out = in, sampled at the block's steps and held between them (a boundary of continuous "
    "groups)",
    {},
    [](const Params&, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<SampleHold>();
    },
    {}};

}  // namespace e2e
