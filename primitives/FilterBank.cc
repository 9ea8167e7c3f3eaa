#include "primitives/FilterBank.h"

#include <algorithm>

#include "engine/Registry.h"
#include "primitives/Primitives.h"

namespace e2e {

std::unique_ptr<Block> MakeFilterBank(const Params& p, const BuildContext& c) {
  if (p.Number("limit") < 0) throw ParamError("limit", "limit must not be negative (0: none)");
  return std::make_unique<FilterBankBlock>(CascadeFromParams(p, c, false), p.Number("offset"),
                                           p.Number("gain"), p.Number("limit"));
}

}  // namespace e2e
