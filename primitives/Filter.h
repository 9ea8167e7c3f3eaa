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

#include "engine/compile/Arena.h"
#include "engine/core/Catalogue.h"
#include "engine/kernels/Sections.h"
#include "primitives/support/Foton.h"

namespace e2e {

class Filter final : public Primitive<Filter> {
 public:
  explicit Filter(Cascade cascade, double offset = 0, double gain = 1, double limit = 0);

  void Output(const Frame& f, Tick) const override {
    f.out[0] = ApplyLimit(
        gain_ * RunSections(sections_.data(), count_, *f.in[0] + offset_, f.x, f.scratch), limit_);
  }
  void Update(const Frame& f, Tick) const override {
    // Without feedthrough, Output ran before the input was known; the
    // sections' inputs are formed here.
    if (!feedthrough_) RunSections(sections_.data(), count_, *f.in[0] + offset_, f.x, f.scratch);
    CommitSections(sections_.data(), count_, f.scratch, f.x);
  }
  void OutputAndUpdate(const Frame& f, Tick) const override {
    f.out[0] = ApplyLimit(
        gain_ * RunAndCommitSections(sections_.data(), count_, *f.in[0] + offset_, f.x), limit_);
  }
  std::optional<SectionBank> Bank() const override;
  bool TransferAt(double f, double rate, std::vector<Complex>* g) const override {
    *g = {gain_ * cascade_.Response(f, rate)};
    return true;
  }

  const Cascade& cascade() const { return cascade_; }

 private:
  // What a step reads, first; the sections follow the block in a run.
  double offset_, gain_, limit_;
  int count_;
  bool feedthrough_;
  ArenaArray<Section> sections_;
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
