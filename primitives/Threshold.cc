// Threshold: a comparator with hysteresis, for triggers (a lock servo that
// engages when the transmitted power rises, and lets go when it falls).
//
//   the state s (low or high) of step k, from s of step k−1:
//     s_k = high  if in_k ≥ on,
//           low   if in_k < off,
//           s_{k−1} otherwise (off ≤ in_k < on: the hysteresis band);
//   out_k = s_k ? high : low,   s_{−1} = initial.
//
// The output reads the input of its own step (direct feedthrough). The
// state is a discrete one (a word), so the linearization holds it: the
// comparator's output is flat about any operating point.
#include <fmt/format.h>

#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

// Constants: on, off, high, low.
class Threshold final : public Bodied<Threshold> {
 public:
  Threshold(double on, double off, double high, double low, bool initial)
      : Bodied(Signature().In("in").Out("out", "", Through::All).Words(1), {on, off, high, low}),
        initial_(initial) {}
  void Initialize(const Frame& f) const override { f.words[0] = initial_ ? 1 : 0; }
  // The state is a word, advanced by Out as a random source's is (the
  // engine calls Output once per step): the block has no Next. High from
  // in ≥ on, low below off, else (in the band, or NaN) held.
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    using U = typename E::U;
    const T in = e.in(0);
    const U high = U{} + 1ull, low = U{};
    const U s = Select(in >= T{} + e.k(0), high, Select(in < T{} + e.k(1), low, e.word(0)));
    e.set_word(0, s);
    e.out(0, Select(s != 0ull, T{} + e.k(2), T{} + e.k(3)));
  }

 private:
  bool initial_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const double on = p.Number("on");
  const double off = p.Given("off") ? p.Number("off") : on;
  if (off > on)
    throw ParamError("off", fmt::format("off = {:g} lies above on = {:g}: the output must "
                                        "rise at `on` and fall below `off` ≤ on",
                                        off, on));
  const double high = p.Number("high"), low = p.Number("low");
  const std::string& initial = p.Text("initial");
  return std::make_unique<Threshold>(on, off, high, low, initial == "high");
}

}  // namespace

extern const PrimitiveType kThreshold{
    "Threshold",
    "comparator with hysteresis: out = high from in ≥ on until in < off, else low",
    {Required(Num("on", "", "", "the level at or above which the output goes high")),
     Num("off", "", "", "the level below which it goes low again (default: on; ≤ on)"),
     Num("high", "1", "", "the output when high"), Num("low", "0", "", "the output when low"),
     Text("initial", "low", "the state before the first step: low or high").OneOf({"low", "high"})},
    Build,
    {{"on", "1"}}};

}  // namespace e2e
