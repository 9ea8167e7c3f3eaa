// Small dense matrix products out = A·u, each sum taken in order
// j = 0, 1, … whatever the shape, unrolled for shapes up to 4 × 4 (the
// matrices of suspension controllers).
#pragma once

namespace e2e {

// A row-major rows × cols matrix A times contiguous u.
using DenseKernel = void (*)(const double* a, const double* u, double* out, int rows, int cols);
DenseKernel DenseKernelFor(int rows, int cols);

// The same with u_j = *in[j] (a block's inputs).
using GatherKernel = void (*)(const double* a, const double* const* in, double* out, int rows,
                              int cols);
GatherKernel GatherKernelFor(int rows, int cols);

}  // namespace e2e
