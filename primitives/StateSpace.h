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

#include "engine/core/Catalogue.h"
#include "engine/core/Continuous.h"

namespace e2e {

class LinearSystem final : public Primitive<LinearSystem> {
 public:
  // `form` in its domain; `rate` the block's rate (for the hold of a
  // continuous one); names of the ports as given.
  LinearSystem(ContinuousForm form, bool continuous, double rate, Eigen::VectorXd x0,
               std::vector<std::string> inputs, std::vector<std::string> outputs,
               std::vector<std::string> states);
  void Initialize(const Frame& f) const override;
  void Output(const Frame& f, Tick) const override;
  void Update(const Frame& f, Tick) const override;
  const ContinuousForm* Continuous() const override { return continuous_ ? form_.get() : nullptr; }
  std::string Describe() const override;

 private:
  std::shared_ptr<const ContinuousForm> form_;  // as declared
  bool continuous_;
  Eigen::MatrixXd ad_, bd_;  // the step: the hold of a continuous form, or A and B
  Eigen::VectorXd x0_;
};

// Checks the shapes of A (N×N), B (N×M), C (P×N), D (P×M); an empty matrix
// stands for one with a zero dimension, and an absent D for zeros. Throws
// ParamError naming the matrix.
void CheckShapes(ContinuousForm& form);

}  // namespace e2e
