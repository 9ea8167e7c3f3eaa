// StateSpace: a linear system given by its matrices.
//
//   inputs   in1 … inM
//   outputs  out1 … outP   (outᵢ reads inⱼ directly where Dᵢⱼ ≠ 0)
//   states   x1 … xN
//
//   continuous:  dx/dt = A·x + B·u,   y = C·x + D·u
//   discrete:    x[k+1] = A·x[k] + B·u[k],   y[k] = C·x[k] + D·u[k]
//
// A continuous one declares its matrices (Block::Continuous): alone it
// steps by their exact zero-order hold, coupled to other continuous blocks
// it is part of one continuous system (engine/model/Continuous.h). A
// discrete one is a digital filter at the block's rate: a boundary of
// continuous groups. TransferFunction builds this block from num/den or
// zeros/poles/gain (primitives/TransferFunction.cc).
#pragma once

#include <memory>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Continuous.h"

namespace e2e {

// Constants: C (row-major), D, then the step's Ad and Bd (the hold of a
// continuous form, or A and B). Each sum from 0 in the order of its terms;
// the columns of open inputs skipped.
class LinearSystem final : public Bodied<LinearSystem> {
 public:
  // `form` in its domain; `rate` the block's rate (for the hold of a
  // continuous one); names of the ports as given.
  LinearSystem(ContinuousForm form, bool continuous, double rate, Eigen::VectorXd x0,
               std::vector<std::string> inputs, std::vector<std::string> outputs,
               std::vector<std::string> states);
  void Initialize(const Frame& f) const override;
  template <class E>
  E2E_INLINE void Out(E& e) const {
    for (int i = 0; i < p_; ++i) {
      typename E::T s{};
      for (int j = 0; j < n_; ++j) s = s + e.k(i * n_ + j) * e.x(j);
      for (int j = 0; j < m_; ++j)
        if (reads_[i * m_ + j] && !e.open(j)) s = s + e.k(d_ + i * m_ + j) * e.in(j);
      e.out(i, s);
    }
  }
  // x⁺ = Ad·x + Bd·u, formed in scratch (one value per state), then kept.
  template <class E>
  E2E_INLINE void Next(E& e) const {
    for (int i = 0; i < n_; ++i) {
      typename E::T s{};
      for (int j = 0; j < n_; ++j) s = s + e.k(ad_ + i * n_ + j) * e.x(j);
      for (int j = 0; j < m_; ++j)
        if (!e.open(j)) s = s + e.k(bd_ + i * m_ + j) * e.in(j);
      e.set_scratch(i, s);
    }
    for (int i = 0; i < n_; ++i) e.set_x(i, e.scratch(i));
  }
  std::vector<long> Structure() const;
  const ContinuousForm* Continuous() const override { return continuous_ ? form_.get() : nullptr; }
  std::string Describe() const override;

 private:
  std::shared_ptr<const ContinuousForm> form_;  // as declared
  bool continuous_;
  int n_, m_, p_;
  int d_, ad_, bd_;          // where D, Ad and Bd start among the constants
  std::vector<char> reads_;  // D_ij ≠ 0: output i reads input j
  Eigen::VectorXd x0_;
};

// Checks the shapes of A (N×N), B (N×M), C (P×N), D (P×M); an empty matrix
// stands for one with a zero dimension, and an absent D for zeros. Throws
// ParamError naming the matrix.
void CheckShapes(ContinuousForm& form);

}  // namespace e2e
