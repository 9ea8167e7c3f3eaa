// Matrix: out_i = Σ_j rows_ij·in_j, an M×N gain matrix with direct
// feedthrough. Ports in1 … inN, out1 … outM. The OSEM sensor, input, output
// and coil matrices of a suspension controller are Matrix blocks.
#pragma once

#include <algorithm>
#include <vector>

#include "engine/Block.h"

namespace e2e {

class MatrixBlock : public Block {
 public:
  E2E_CLONEABLE(MatrixBlock)
  MatrixBlock(int rows, int cols, std::vector<double> row_major);
  void Output(const double* const* in, double* out, const double*, Tick) override;
  bool LinearMap(std::vector<double>* m) const override {
    *m = a_;
    return true;
  }
  using Kernel = void (*)(const double* a, const double* const* in, double* out, int rows,
                          int cols);
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  const std::vector<double>& entries() const { return a_; }

 private:
  int rows_, cols_;
  Kernel kernel_;     // unrolled for the small shapes of suspension controllers
  double small_[16];  // the entries, inline when they fit: read every step
  std::vector<double> a_;
};

// out = A·u for a row-major rows × cols matrix A and contiguous u, each sum
// taken in order j = 0, 1, … (as MatrixBlock does); unrolled for shapes up to
// 4 × 4.
using DenseKernel = void (*)(const double* a, const double* u, double* out, int rows, int cols);
DenseKernel DenseKernelFor(int rows, int cols);

}  // namespace e2e
