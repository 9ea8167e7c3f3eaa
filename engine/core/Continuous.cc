#include "engine/core/Continuous.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace e2e {

namespace {}  // namespace

Eigen::VectorXd Balance(Eigen::MatrixXd& a, const Eigen::VectorXd& outputs) {
  const Eigen::Index n = a.rows(), weighed = outputs.size();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n), out = outputs.cwiseAbs();
  for (int sweep = 0, changed = 1; changed && sweep < 1000; ++sweep) {
    changed = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = a.col(i).cwiseAbs().sum() - std::fabs(a(i, i)) + (i < weighed ? out(i) : 0);
      const double r = a.row(i).cwiseAbs().sum() - std::fabs(a(i, i));
      if (c == 0 || r == 0 || !std::isfinite(c) || !std::isfinite(r)) continue;
      double f = 1, cc = c, rr = r;
      while (cc < rr / 2) cc *= 2, rr /= 2, f *= 2;
      while (cc >= rr * 2) cc /= 2, rr *= 2, f /= 2;
      if (cc + rr < 0.95 * (c + r)) {
        d(i) *= f;
        a.row(i) /= f;
        a.col(i) *= f;
        if (i < weighed) out(i) *= f;
        changed = 1;
      }
    }
  }
  return d;
}

namespace {

// exp(m) computed balanced (Balance, the first states weighed by how the
// outputs read them), returned in m's own coordinates.
Eigen::MatrixXd BalancedExp(Eigen::MatrixXd m, const Eigen::VectorXd& outputs) {
  const Eigen::Index n = m.rows();
  const double norm = m.cwiseAbs().colwise().sum().maxCoeff();  // as given
  const Eigen::VectorXd d = Balance(m, outputs);
  // In extended precision (a 64-bit mantissa where long double has one),
  // rounded once, and checked against the same exponential in double: the
  // two differ by about the double one's error, and the extended one's
  // error is that times the ratio of their unit roundoffs. A matrix too far
  // from normal for either (eigenvectors of condition 1e8, say) is refused
  // rather than held wrongly; so is one whose exponential is not finite.
  using Ext = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const Ext me = m.cast<long double>();
  const Ext xe = me.exp();
  Eigen::MatrixXd x = xe.cast<double>();
  constexpr bool kExtended = std::numeric_limits<long double>::digits > 53;
  double error = 0;
  if (kExtended && x.allFinite()) {
    const Eigen::MatrixXd xd = m.exp();
    const double size = x.cwiseAbs().colwise().sum().maxCoeff();
    const double ratio = static_cast<double>(std::numeric_limits<long double>::epsilon() /
                                             std::numeric_limits<double>::epsilon());
    error = 10 * ratio * (xd - x).cwiseAbs().colwise().sum().maxCoeff() / size;
  }
  if (!x.allFinite() || !(error <= 1e-11))
    throw std::range_error(fmt::format(
        "its exact hold over a step cannot be computed to 1e-11 (the exponential of its matrix "
        "times the step, of norm {:.3g}, is {}): a matrix too far from normal, a pole far beyond "
        "the rate, or a system scaled past what a double holds",
        norm, x.allFinite() ? fmt::format("uncertain by {:.2g}", error) : "not finite"));
  // exp(D⁻¹·M·D) = D⁻¹·exp(M)·D.
  for (Eigen::Index i = 0; i < n; ++i) {
    x.row(i) *= d(i);
    x.col(i) /= d(i);
  }
  return x;
}

}  // namespace

HeldStep ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double dt,
                       const Eigen::VectorXd& e, const Eigen::MatrixXd& c_out) {
  const Eigen::Index n = a.rows(), m = b.cols(), c = e.size() > 0 ? 1 : 0;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m + c, n + m + c);
  aug.topLeftCorner(n, n) = a;
  aug.block(0, n, n, m) = b;
  if (c) aug.block(0, n + m, n, 1) = e;
  Eigen::VectorXd outputs = Eigen::VectorXd::Zero(n);
  if (c_out.cols() == n && c_out.rows() > 0) outputs = c_out.cwiseAbs().colwise().sum().transpose();
  const Eigen::MatrixXd x = BalancedExp(aug * dt, outputs);
  HeldStep s;
  s.ad = x.topLeftCorner(n, n);
  s.bd = x.block(0, n, n, m);
  s.ed = c ? Eigen::VectorXd(x.block(0, n + m, n, 1)) : Eigen::VectorXd::Zero(n);
  return s;
}

}  // namespace e2e
