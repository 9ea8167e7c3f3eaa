// What load-time fusion (engine/compile/Fuse.h) and batching
// (engine/compile/Batch.h) read of a block: derived from what it declares
// and from its body (engine/core/Body.h), never declared for them. A
// primitive knows nothing of this file.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "engine/core/Block.h"
#include "engine/core/Body.h"
#include "engine/core/Lanes.h"

namespace e2e {

// The matrix M (row-major, rows = outputs) of a memoryless linear map
// out = M·in: a block with a body, declared linear, without state, words,
// scratch or noise, that does not read the time and whose outputs are 0
// for inputs 0; M is its exact Jacobian.
std::optional<std::vector<double>> MatrixForm(const Block& block);

// ConstantValue: engine/core/Body.h.

// The blocks `lanes` (all of one type) as one lane kernel, from their
// body; nullptr for blocks without one, or of different structure.
std::shared_ptr<const LaneKernel> LanesOf(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options);

}  // namespace e2e
