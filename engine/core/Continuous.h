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
// exp([A B e; 0 0 0; 0 0 0]·dt) (Padé with scaling and squaring), computed
// in states scaled by exact powers of two so that the matrix — with the
// output matrix `c`, when given, weighing each state as the outputs read
// it — is balanced, and returned in the states as given. A realization
// whose states differ in scale by many orders (a companion form of a
// high-order filter, coefficients from 1 to ω¹²; a pole at 1e300 rad/s) is
// otherwise far from normal, and the exponential loses most of its digits
// (tests/python/test_exact_hold.py: Butterworth low-passes of orders 2–12
// against a 50-digit exact hold).
// Balancing (Parlett and Reinsch, as LAPACK's gebal): a ← D⁻¹·a·D with D
// diagonal powers of two (so exactly) that makes each row and column of the
// off-diagonal part alike in norm, column i also counting outputs(i) (how
// outputs read state i; none when empty). Returns D. A diagram's states
// live on scales far apart — a mirror's metres beside a cavity's √W
// fields, a companion form's states from 1 to ω¹² — and exponentials,
// eigen-solvers and solves on the raw matrix lose their small parts in the
// rounding of the large ones; on the balanced one they do not.
Eigen::VectorXd Balance(Eigen::MatrixXd& a, const Eigen::VectorXd& outputs = Eigen::VectorXd());

struct HeldStep {
  Eigen::MatrixXd ad, bd;
  Eigen::VectorXd ed;
};
HeldStep ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double dt,
                       const Eigen::VectorXd& e = Eigen::VectorXd(),
                       const Eigen::MatrixXd& c = Eigen::MatrixXd());

}  // namespace e2e
