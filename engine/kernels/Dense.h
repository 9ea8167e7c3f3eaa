// Small dense matrix products out = A·in in any evaluation E
// (engine/core/Body.h): a_ij is constant e.k(i·cols + j), each sum taken
// from the first product on, in the order j = 0, 1, … whatever the shape,
// unrolled for shapes up to 4 × 4 (the matrices of suspension controllers).
// Matrix and the fused matrices of engine/compile/Fused.h are this.
#pragma once

#include <utility>
#include <vector>

#include "engine/core/Body.h"
#include "engine/core/Number.h"

namespace e2e {

template <int R, int C, class E>
E2E_INLINE void MatVecFixed(const E& e) {
  using T = typename E::T;
  T u[C];
  for (int j = 0; j < C; ++j) u[j] = e.in(j);
  for (int i = 0; i < R; ++i) {
    T s = e.k(i * C) * u[0];
    for (int j = 1; j < C; ++j) s = s + e.k(i * C + j) * u[j];
    e.out(i, s);
  }
}

template <int R, class E>
E2E_INLINE bool MatVecRows(const E& e, int cols) {
  switch (cols) {
    case 1:
      return MatVecFixed<R, 1>(e), true;
    case 2:
      return MatVecFixed<R, 2>(e), true;
    case 3:
      return MatVecFixed<R, 3>(e), true;
    case 4:
      return MatVecFixed<R, 4>(e), true;
    default:
      return false;
  }
}

template <class E>
E2E_INLINE void MatVec(const E& e, int rows, int cols) {
  using T = typename E::T;
  bool done = false;
  switch (rows) {
    case 1:
      done = MatVecRows<1>(e, cols);
      break;
    case 2:
      done = MatVecRows<2>(e, cols);
      break;
    case 3:
      done = MatVecRows<3>(e, cols);
      break;
    case 4:
      done = MatVecRows<4>(e, cols);
      break;
  }
  if (done) return;
  for (int i = 0; i < rows; ++i) {
    T s{};
    if (cols > 0) s = e.k(i * cols) * e.in(0);
    for (int j = 1; j < cols; ++j) s = s + e.k(i * cols + j) * e.in(j);
    e.out(i, s);
  }
}

// The body of a block that is out = A·in (Matrix, the fused matrices):
// A's entries are its constants, row-major.
template <class D>
class MatrixBody : public Bodied<D> {
 public:
  template <class E>
  E2E_INLINE void Out(E& e) const {
    MatVec(e, rows_, cols_);
  }
  std::vector<long> Structure() const { return {rows_, cols_}; }

 protected:
  MatrixBody(Signature s, int rows, int cols, const std::vector<double>& a)
      : Bodied<D>(std::move(s), a), rows_(rows), cols_(cols) {}

 private:
  int rows_, cols_;
};

}  // namespace e2e
