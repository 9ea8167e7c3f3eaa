// Filter and FilterBank: digital IIR filters, a cascade of second-order
// sections in delta form (engine/kernels/Sections.h,
// support/FilterDesign.h).
//
//   Filter      input in, output out:  out = F(in)
//   FilterBank  a CDS filter module:   out = clamp(gain · F(in + offset), ±limit)
//                                      (limit 0: no limit)
//
// States sec1.x1, sec1.x2, sec2.x1, … (two per section). Direct feedthrough
// unless the product of the b0 is 0 (a strictly proper filter, which breaks
// a feedback loop). Note that the bilinear transform of a strictly proper
// analog design is not strictly proper: it has zeros at Nyquist and b0 ≠ 0.
// Linear when there is no limit.
//
// F is given by one of: zeros/poles/gain/plane (s-plane roots; Filter
// only), sos, design (a foton design string), or foton/module/sections (a
// CDS filter file). A FilterBank with nothing engaged passes its input.
#pragma once

#include <vector>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/kernels/Sections.h"
#include "primitives/support/Foton.h"

namespace e2e {

// Constants: offset, gain, limit, then b0 c0 c1 d0 d1 of each section.
class Filter final : public Bodied<Filter> {
 public:
  explicit Filter(Cascade cascade, double offset = 0, double gain = 1, double limit = 0);

  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, LimitOf(e.k(1) * CascadeOf<kOutput>(e, 3, 0, 0, count_, e.in(0) + e.k(0)), e.k(2)));
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    // Without feedthrough, Out ran before the input was known; the
    // sections' inputs are formed here.
    if (!feedthrough_) CascadeOf<kOutput>(e, 3, 0, 0, count_, e.in(0) + e.k(0));
    CascadeOf<kCommit>(e, 3, 0, 0, count_, typename E::T{});
  }
  template <class E>
  E2E_INLINE void OutNext(E& e) const {
    e.out(0, LimitOf(e.k(1) * CascadeOf<kBoth>(e, 3, 0, 0, count_, e.in(0) + e.k(0)), e.k(2)));
  }
  std::vector<long> Structure() const { return {count_, feedthrough_}; }
  // Its sections' product, where it is linear (no limit: a limit's
  // small-signal gain is the step's Jacobian's, 0 where it clips).
  bool ResponseAt(double f, double rate, const double*, std::vector<Complex>* g) const override {
    if (!linear()) return false;
    *g = {gain_ * cascade_.Response(f, rate)};
    return true;
  }

  const Cascade& cascade() const { return cascade_; }
  double offset() const { return offset_; }
  double gain() const { return gain_; }
  double limit() const { return limit_; }

 private:
  double offset_, gain_, limit_;
  int count_;
  bool feedthrough_;
  Cascade cascade_;
};

// The parameters that describe F; `with_roots`: zeros/poles/gain/plane too.
std::vector<ParamSpec> FilterParams(bool with_roots);

// The cascade of the `design` parameter (a foton design string) at the
// block's rate; throws ParamError about `design`.
Cascade DesignCascade(const Params& p, const BuildContext& c, double prewarp);
// The module of a foton file that foton= and module= name, checked against
// the diagram's rate, and its engaged sections (sections=, FM numbers 1–10
// in the order given); throws ParamError.
struct FotonModule {
  std::array<FotonSection, 10> fms;
  std::string path, module;
  std::vector<int> engaged;
  // A list of FM numbers in parameter `param`: each defined, none twice.
  std::vector<int> Parse(const Params& p, const std::string& param) const;
};
FotonModule ReadFotonModule(const Params& p, const BuildContext& c);

// The roots a list parameter names (zeros=, poles=): numbers, expressions,
// complex a+bi (TransferFunction reads them the same way).
std::vector<Complex> RootsParam(const Params& p, const std::string& name);

// The cascade that the parameters of a Filter or FilterBank describe.
Cascade CascadeFromParams(const Params& p, const BuildContext& c, bool with_roots);

}  // namespace e2e
