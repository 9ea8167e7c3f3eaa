#include "engine/kernels/Dense.h"

#include <array>
#include <utility>

namespace e2e {

namespace {

void AnyGather(const double* a, const double* const* in, double* out, int rows, int cols) {
  for (int i = 0; i < rows; ++i, a += cols) {
    double s = 0;
    for (int j = 0; j < cols; ++j) s += a[j] * *in[j];
    out[i] = s;
  }
}

void AnyDense(const double* a, const double* u, double* out, int rows, int cols) {
  for (int i = 0; i < rows; ++i, a += cols) {
    double s = 0;
    for (int j = 0; j < cols; ++j) s += a[j] * u[j];
    out[i] = s;
  }
}

// Unrolled for R × C; the kernels' rows and cols arguments are then unused.
template <int R, int C>
struct DenseRun {
  static void Run(const double* a, const double* u, double* out, int, int) {
    for (int i = 0; i < R; ++i, a += C) {
      double s = 0;
      for (int j = 0; j < C; ++j) s += a[j] * u[j];
      out[i] = s;
    }
  }
};
template <int R, int C>
struct GatherRun {
  static void Run(const double* a, const double* const* in, double* out, int, int) {
    double u[C];
    for (int j = 0; j < C; ++j) u[j] = *in[j];
    DenseRun<R, C>::Run(a, u, out, R, C);
  }
};

template <class K, template <int, int> class F>
struct Table {
  template <int R, int... C>
  static constexpr std::array<K, sizeof...(C)> Row(std::integer_sequence<int, C...>) {
    return {&F<R, C + 1>::Run...};
  }
};

// Kernels for shapes up to 4×4, by [rows − 1][cols − 1].
template <class K, template <int, int> class F>
K Select(int rows, int cols, K any) {
  using Cols = std::make_integer_sequence<int, 4>;
  using T = Table<K, F>;
  static const std::array<std::array<K, 4>, 4> table = {
      T::template Row<1>(Cols{}), T::template Row<2>(Cols{}), T::template Row<3>(Cols{}),
      T::template Row<4>(Cols{})};
  if (rows >= 1 && rows <= 4 && cols >= 1 && cols <= 4) return table[rows - 1][cols - 1];
  return any;
}

}  // namespace

DenseKernel DenseKernelFor(int rows, int cols) {
  return Select<DenseKernel, DenseRun>(rows, cols, &AnyDense);
}

GatherKernel GatherKernelFor(int rows, int cols) {
  return Select<GatherKernel, GatherRun>(rows, cols, &AnyGather);
}

}  // namespace e2e
