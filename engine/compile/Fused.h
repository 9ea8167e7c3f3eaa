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

class FusedMatrix final : public Bodied<FusedMatrix> {
 public:
  FusedMatrix(int cols, const std::vector<double>& row_major,
              const std::vector<std::string>& outputs);
  // Each out_i = Σ_j M_ij·in_j from the first product on, in the order of j.
  template <class E>
  E2E_INLINE void Out(E& e) const {
    MatVec(e, rows_, cols_);
  }
  std::vector<long> Structure() const { return {rows_, cols_}; }

 private:
  int rows_, cols_;
};

}  // namespace e2e
