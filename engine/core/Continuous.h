// Continuous physics, declared by the block that has it.
//
// A primitive whose physics is continuous (a suspended body, a continuous
// state space, a transfer function in s) declares its dynamics as
//
//   dx/dt = A·x + B·u,   y = C·x + D·u
//
// over its declared states (x), inputs (u) and outputs (y), in that order
// (Block::Continuous). Alone, such a block steps itself exactly for inputs
// held over the step (zero-order hold, ZeroOrderHold below). Joined to other
// continuous blocks through blocks without state of their own (Gain, Matrix,
// Sum, Product, Saturation, …), it is stepped as part of one continuous
// system (engine/model/Continuous.h): a physical coupling is never sampled.
#pragma once

#include <Eigen/Dense>

namespace e2e {

struct ContinuousForm {
  Eigen::MatrixXd a, b, c, d;
  int states() const { return static_cast<int>(a.rows()); }
  int inputs() const { return static_cast<int>(b.cols()); }
  int outputs() const { return static_cast<int>(c.rows()); }
};

// The exact discretization of dx/dt = A·x + B·u + e over dt for u held:
// x_{k+1} = Ad·x_k + Bd·u_k + ed, from [Ad Bd ed; 0 I 0; 0 0 1] =
// exp([A B e; 0 0 0; 0 0 0]·dt) (Padé with scaling and squaring, after
// balancing nothing: the exponential of a block-triangular matrix).
struct HeldStep {
  Eigen::MatrixXd ad, bd;
  Eigen::VectorXd ed;
};
HeldStep ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double dt,
                       const Eigen::VectorXd& e = Eigen::VectorXd());

}  // namespace e2e
