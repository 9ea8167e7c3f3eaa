// FilterBank: a CDS filter module.
//
//   input in, output out
//   out = clamp(gain · F(in + offset), ±limit)     (limit 0: no limit)
//
// F is the engaged sections in series — from a foton file (foton, module,
// sections), a design string or sos — run by the same code as Filter; the
// states are F's (sec1.x1, sec1.x2, …).
#pragma once

#include <algorithm>

#include "primitives/Filter.h"

namespace e2e {

class FilterBankBlock : public FilterBlock {
 public:
  E2E_CLONEABLE(FilterBankBlock)
  FilterBankBlock(Cascade cascade, double offset, double gain, double limit)
      : FilterBlock(std::move(cascade), offset, gain, limit) {}
  void Output(const double* const* in, double* out, const double* x, Tick) override {
    out[0] = ApplyLimit(gain_ * Run(*in[0] + offset_, x), limit_);
  }
  void Update(const double* const* in, double* x, Tick) override { Commit(*in[0] + offset_, x); }
  void OutputAndUpdate(const double* const* in, double* out, double* x, Tick) override {
    out[0] = ApplyLimit(gain_ * RunAndCommit(*in[0] + offset_, x), limit_);
  }
  bool IsLinear() const override { return limit_ == 0; }
};

}  // namespace e2e
