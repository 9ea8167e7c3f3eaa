// FilterBank: a CDS filter module (Filter.h).
#include "primitives/Filter.h"

namespace e2e {

namespace {

std::vector<ParamSpec> BankParams() {
  std::vector<ParamSpec> p = {Num("offset", "0", "", "added to the input"),
                              Num("gain", "1", "", "output gain"),
                              Num("limit", "0", "", "output limit (0: none)")};
  const auto rest = FilterParams(false);
  p.insert(p.end(), rest.begin(), rest.end());
  return p;
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  if (p.Number("limit") < 0) throw ParamError("limit", "limit must not be negative (0: none)");
  return std::make_unique<Filter>(CascadeFromParams(p, c, false), p.Number("offset"),
                                  p.Number("gain"), p.Number("limit"));
}

}  // namespace

extern const PrimitiveType kFilterBank{
    "FilterBank", "CDS filter module: out = clamp(gain·F(in + offset), ±limit)", BankParams(),
    Build};

}  // namespace e2e
