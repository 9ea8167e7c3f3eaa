#include "engine/core/Continuous.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace e2e {

HeldStep ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double dt,
                       const Eigen::VectorXd& e) {
  const Eigen::Index n = a.rows(), m = b.cols(), c = e.size() > 0 ? 1 : 0;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m + c, n + m + c);
  aug.topLeftCorner(n, n) = a;
  aug.block(0, n, n, m) = b;
  if (c) aug.block(0, n + m, n, 1) = e;
  const Eigen::MatrixXd x = (aug * dt).exp();
  HeldStep s;
  s.ad = x.topLeftCorner(n, n);
  s.bd = x.block(0, n, n, m);
  s.ed = c ? Eigen::VectorXd(x.block(0, n + m, n, 1)) : Eigen::VectorXd::Zero(n);
  return s;
}

}  // namespace e2e
