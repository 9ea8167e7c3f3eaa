// FilterBank: a CDS filter module.
//
//   input in, output out
//   out = clamp(gain · F(in + offset), ±limit)     (limit 0: no limit)
//
// F is the engaged sections in series — from a foton file (foton, module,
// sections), a design string or sos — run by the same code as Filter; the
// states are F's (sec1.x1, sec1.x2, …).
#pragma once

#include "primitives/Filter.h"

namespace e2e {

class FilterBankBlock : public Block {
 public:
  E2E_CLONEABLE(FilterBankBlock)
  FilterBankBlock(Cascade cascade, double offset, double gain, double limit);
  void Output(const double* const* in, double* out, const double* x, Tick t) override;
  void Update(const double* const* in, double* x, Tick t) override;
  bool IsLinear() const override { return limit_ == 0; }

  const Cascade& cascade() const { return filter_.cascade(); }
  double offset() const { return offset_; }
  double gain() const { return gain_; }
  double limit() const { return limit_; }

 private:
  FilterBlock filter_;
  double offset_, gain_, limit_;
};

}  // namespace e2e
