// The block that load-time fusion makes (engine/compile/Fuse.h); never
// written in a diagram.
//
// FusedMatrix: out = M·in, a chain of linear memoryless blocks folded into
// one matrix (ports in1…inN, and the outputs of the block it replaces, all
// with feedthrough). Like a primitive it is written as a body
// (engine/core/Body.h), so it batches as lanes.
#pragma once

#include <string>
#include <vector>

#include "engine/core/Body.h"
#include "engine/kernels/Dense.h"

namespace e2e {

// Each out_i = Σ_j M_ij·in_j from the first product on, in the order of j.
class FusedMatrix final : public MatrixBody<FusedMatrix> {
 public:
  FusedMatrix(int cols, const std::vector<double>& row_major,
              const std::vector<std::string>& outputs);
};

}  // namespace e2e
