#include "primitives/FilterBank.h"

#include <algorithm>

#include "engine/Registry.h"
#include "primitives/Primitives.h"

namespace e2e {

FilterBankBlock::FilterBankBlock(Cascade cascade, double offset, double gain, double limit)
    : filter_(std::move(cascade)), offset_(offset), gain_(gain), limit_(limit) {
  AddInput("in", "");
  AddOutput("out", "", filter_.HasFeedthrough());
  for (const auto& s : filter_.state_names()) AddState(s);
}

void FilterBankBlock::Output(const double* const* in, double* out, const double* x, Tick t) {
  const double shifted = *in[0] + offset_;
  const double* p = &shifted;
  double y;
  filter_.Output(&p, &y, x, t);
  y *= gain_;
  out[0] = limit_ > 0 ? std::clamp(y, -limit_, limit_) : y;
}

void FilterBankBlock::Update(const double* const* in, double* x, Tick t) {
  const double shifted = *in[0] + offset_;
  const double* p = &shifted;
  filter_.Update(&p, x, t);
}

std::unique_ptr<Block> MakeFilterBank(const Params& p, const BuildContext& c) {
  if (p.Number("limit") < 0) throw ParamError("limit", "limit must not be negative (0: none)");
  return std::make_unique<FilterBankBlock>(CascadeFromParams(p, c, false), p.Number("offset"),
                                           p.Number("gain"), p.Number("limit"));
}

}  // namespace e2e
