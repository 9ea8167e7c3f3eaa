#include "primitives/support/NoiseShaping.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/kernels/Sections.h"

namespace e2e {

namespace {

constexpr double kMaxSlope = 20;  // decades of ASD per decade of frequency

struct Pair {
  double lf, lq;  // log10 f0 (Hz, analog), log10 Q
};

double Factor(double fa, const Pair& p) {  // log10 |1 + (s/ω0)/Q + (s/ω0)²| at s = i·2π·fa
  const double x = fa / std::pow(10.0, p.lf), q = std::pow(10.0, p.lq);
  const double re = 1 - x * x, im = x / q;
  return 0.5 * std::log10(re * re + im * im);
}

struct Fit {
  double log_gain = 0;
  std::vector<Pair> zeros, poles;

  double LogMagnitude(double fa) const {
    double v = log_gain;
    for (const Pair& z : zeros) v += Factor(fa, z);
    for (const Pair& p : poles) v -= Factor(fa, p);
    return v;
  }
  std::vector<double*> Parameters() {
    std::vector<double*> out{&log_gain};
    for (auto* list : {&zeros, &poles})
      for (Pair& p : *list) {
        out.push_back(&p.lf);
        out.push_back(&p.lq);
      }
    return out;
  }
};

std::vector<Pair> PairUp(std::vector<double> corners, double far) {
  std::sort(corners.begin(), corners.end());
  if (corners.size() % 2) corners.push_back(far);
  std::vector<Pair> pairs;
  for (size_t i = 0; i + 1 < corners.size(); i += 2) {
    const double f1 = corners[i], f2 = corners[i + 1];
    pairs.push_back(
        {0.5 * (std::log10(f1) + std::log10(f2)), std::log10(std::sqrt(f1 * f2) / (f1 + f2))});
  }
  return pairs;
}

// The fit as roots; its gain, 10^log_gain · Π ω_p² / Π ω_z², as a logarithm
// in *log10_gain (it may be far outside the range of a double).
AnalogZpk ToZpk(const Fit& fit, double* log10_gain) {
  AnalogZpk z;
  double lg = fit.log_gain;
  auto roots = [](const Pair& p, std::vector<Complex>& into) {
    const double w = 2 * M_PI * std::pow(10.0, p.lf), q = std::pow(10.0, p.lq);
    const double disc = 1 / (4 * q * q) - 1;
    if (disc >= 0) {
      into.push_back(w * (-1 / (2 * q) + std::sqrt(disc)));
      into.push_back(w * (-1 / (2 * q) - std::sqrt(disc)));
    } else {
      into.push_back(Complex(-w / (2 * q), w * std::sqrt(-disc)));
      into.push_back(Complex(-w / (2 * q), -w * std::sqrt(-disc)));
    }
    return w * w;
  };
  for (const Pair& p : fit.zeros) lg -= std::log10(roots(p, z.zeros));
  for (const Pair& p : fit.poles) lg += std::log10(roots(p, z.poles));
  z.gain = 1;
  *log10_gain = lg;
  return z;
}

}  // namespace

namespace {

// The fit of a shaping filter to a target over a grid of (warped) digital
// frequencies: the rational log-magnitude fit, its weights, and the steps
// of the design.
struct ShapingFit {
  const std::function<double(double)>& target;
  double fs, fmin;
  std::vector<double> fa, want, base, weight;
  size_t m = 0;
  Fit fit;

  double Warp(double f) const { return fs / M_PI * std::tan(M_PI * f / fs); }
  double Level(double f) const {  // log10 of the wanted |H| at digital frequency f
    return std::log10(target(std::max(f, fmin)) * std::sqrt(fs / 2));
  }

  // The fitting grid, 40 points a decade, in digital frequency.
  void Grid() {
    const double f_lo = fmin / 10, f_hi = 0.45 * fs;
    for (double u = std::log10(f_lo); u <= std::log10(f_hi); u += 0.025) {
      const double f = std::pow(10.0, u);
      fa.push_back(Warp(f));
      want.push_back(Level(f));
      base.push_back(f >= 3 * fmin && f <= fs / 4 ? 1.0 : 0.3);
    }
    m = fa.size();
    weight = base;
  }

  // 1. Corners by slope tracking over the warped axis; a cancelling pair at
  // each knee; the gain by the weighted mean.
  void Corners() {
    const double tau = 0.05;
    std::vector<double> zeros, poles;
    double slope_filter = 0, excess = 0;
    std::vector<double> knees;
    double last_slope = 0;
    for (size_t i = 1; i < m; ++i) {
      const double du = std::log10(fa[i]) - std::log10(fa[i - 1]);
      const double slope = (want[i] - want[i - 1]) / du;
      // Ground motion and instrument noise change by a few decades per decade;
      // a filter that followed much more would need hundreds of sections.
      if (!(std::fabs(slope) <= kMaxSlope))
        throw std::invalid_argument(
            fmt::format("the target changes by {:.3g} decades per decade near {:.4g} Hz; a "
                        "shaping filter follows at most {:g}",
                        std::fabs(slope), fa[i], kMaxSlope));
      if (i > 1 && std::fabs(slope - last_slope) > 0.25 &&
          (knees.empty() || std::log10(fa[i - 1] / knees.back()) > 0.15))
        knees.push_back(fa[i - 1]);
      last_slope = slope;
      excess += (slope_filter - slope) * du;
      while (excess > tau) {
        poles.push_back(fa[i]);
        slope_filter -= 1;
        excess -= du;
        if (excess <= tau) break;
      }
      while (excess < -tau) {
        zeros.push_back(fa[i]);
        slope_filter += 1;
        excess += du;
        if (excess >= -tau) break;
      }
    }
    const double far = fa.back() * 30;
    while (zeros.size() > poles.size()) poles.push_back(far);
    fit.zeros = PairUp(zeros, far);
    fit.poles = PairUp(poles, far);
    while (fit.zeros.size() > fit.poles.size()) fit.poles.push_back({std::log10(far), -0.3});
    // A cancelling pole and zero pair at each knee of the target gives the
    // fit room to follow it.
    for (double k : knees) {
      fit.zeros.push_back({std::log10(k), -0.15});
      fit.poles.push_back({std::log10(k), -0.15});
    }
    double sum = 0, wsum = 0;
    for (size_t i = 0; i < m; ++i) {
      sum += base[i] * (want[i] - fit.LogMagnitude(fa[i]));
      wsum += base[i];
    }
    fit.log_gain = sum / wsum;
  }

  // The weighted residuals and, if asked, their Jacobian over the parameters.
  // For g = ½·log10 D, D = (1 − x²)² + (x/Q)², x = f/f0:
  // ∂g/∂log10 f0 = −x·D'(x)/(2D),  ∂g/∂log10 Q = −(x/Q)²/D.
  void Evaluate(int np, Eigen::VectorXd& r, Eigen::MatrixXd* jac) const {
    r.resize(m);
    if (jac) jac->setZero(m, np);
    // Each pair's corner and Q once, not at every point of the grid.
    std::vector<double> f0s, qs;
    for (const auto* list : {&fit.zeros, &fit.poles})
      for (const Pair& p : *list) {
        f0s.push_back(std::pow(10.0, p.lf));
        qs.push_back(std::pow(10.0, p.lq));
      }
    for (size_t i = 0; i < m; ++i) {
      double v = fit.log_gain;
      int col = 1;
      size_t k = 0;
      for (int side = 0; side < 2; ++side) {
        const auto& list = side == 0 ? fit.zeros : fit.poles;
        const double sign = side == 0 ? 1.0 : -1.0;
        for (size_t n = 0; n < list.size(); ++n, ++k) {
          const double x = fa[i] / f0s[k], q = qs[k];
          const double re = 1 - x * x, xq = x / q;
          const double d = re * re + xq * xq;
          v += sign * 0.5 * std::log10(d);
          if (jac) {
            const double dd = -4 * x * re + 2 * x / (q * q);
            (*jac)(i, col) = weight[i] * sign * (-x * dd / (2 * d));
            (*jac)(i, col + 1) = weight[i] * sign * (-xq * xq / d);
          }
          col += 2;
        }
      }
      if (jac) (*jac)(i, 0) = weight[i];
      r(i) = weight[i] * (v - want[i]);
    }
  }

  // 2. Levenberg–Marquardt on the weighted log-magnitude error; r: the
  // residuals at the end.
  void LevenbergMarquardt(Eigen::VectorXd& r) {
    std::vector<double*> params = fit.Parameters();
    const int np = static_cast<int>(params.size());
    Eigen::VectorXd r_new;
    Eigen::MatrixXd j;
    Evaluate(np, r, &j);
    double lambda = 1e-3;
    for (int iter = 0; iter < 60; ++iter) {
      const Eigen::MatrixXd jtj = j.transpose() * j;
      const Eigen::VectorXd g = j.transpose() * r;
      bool improved = false, converged = false;
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        Eigen::MatrixXd a = jtj;
        a.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
        const Eigen::VectorXd step = a.ldlt().solve(-g);
        std::vector<double> saved(np);
        for (int k = 0; k < np; ++k) {
          saved[k] = *params[k];
          *params[k] += step(k);
        }
        for (auto* list : {&fit.zeros, &fit.poles})
          for (Pair& p : *list) p.lq = std::clamp(p.lq, -4.0, 1.3);
        Evaluate(np, r_new, nullptr);
        if (r_new.squaredNorm() < r.squaredNorm()) {
          improved = true;
          converged = r.squaredNorm() - r_new.squaredNorm() < 1e-8 * r.squaredNorm();
          lambda = std::max(lambda / 3, 1e-9);
          Evaluate(np, r, &j);
        } else {
          for (int k = 0; k < np; ++k) *params[k] = saved[k];
          lambda *= 4;
        }
      }
      if (!improved || converged) break;
    }
  }

  // 3. Discretized, with the error of the digital filter itself; false if
  // the fit does not discretize.
  bool Discretize(ShapingFilter* out_filter) const {
    ShapingFilter& out = *out_filter;
    double lg = 0;
    const AnalogZpk zpk = ToZpk(fit, &lg);
    try {
      out.cascade = BilinearScaled(zpk, fs, kPrewarpNone, lg);  // designed on the warped axis
    } catch (const std::invalid_argument&) {
      return false;
    }
    out.fmin = 3 * fmin;
    out.fmax = fs / 4;
    for (double u = std::log10(3 * fmin); u <= std::log10(fs / 4); u += 0.01) {
      const double f = std::pow(10.0, u);
      const double err = 20 * (std::log10(std::abs(out.cascade.Response(f, fs))) - Level(f));
      out.max_error_db = std::max(out.max_error_db, std::fabs(err));
      if (!std::isfinite(err)) out.max_error_db = INFINITY;
    }
    return true;
  }

  // Toward the minimax fit: weigh each point by its error (Lawson).
  void Reweigh(const Eigen::VectorXd& r) {
    double mean = 0;
    for (size_t i = 0; i < m; ++i) mean += std::fabs(r(i) / weight[i]) / m;
    for (size_t i = 0; i < m; ++i)
      weight[i] =
          std::min(weight[i] * std::sqrt(0.2 + std::fabs(r(i) / weight[i]) / mean), 20 * base[i]);
  }
};

}  // namespace

ShapingFilter DesignShapingFilter(const std::function<double(double)>& target, double rate,
                                  double fmin) {
  ShapingFit s{target, rate, fmin, {}, {}, {}, {}, 0, {}};
  s.Grid();
  s.Corners();
  ShapingFilter best;
  best.max_error_db = 1e9;
  for (int round = 0; round < 5; ++round) {
    Eigen::VectorXd r;
    s.LevenbergMarquardt(r);
    ShapingFilter out;
    if (!s.Discretize(&out)) continue;
    if (out.max_error_db < best.max_error_db) best = out;
    if (best.max_error_db < 0.15) break;
    s.Reweigh(r);
  }
  if (best.cascade.sections.empty() || !(best.max_error_db < 1e9))
    throw std::invalid_argument(
        "no shaping filter follows this target at this rate (is it steeper than about 20 "
        "decades per decade, or below 1e-300?)");
  return best;
}

std::vector<double> StationaryStateRoot(const Cascade& cascade) {
  const int n = 2 * static_cast<int>(cascade.sections.size());
  const int count = static_cast<int>(cascade.sections.size());
  // The state-space form of one step, column by column.
  Eigen::MatrixXd a(n, n);
  Eigen::VectorXd b(n);
  std::vector<double> x(n);
  for (int c = 0; c <= n; ++c) {
    std::fill(x.begin(), x.end(), 0.0);
    if (c < n) x[c] = 1;
    RunAndCommitSections(cascade.sections.data(), count, c < n ? 0.0 : 1.0, x.data());
    for (int r = 0; r < n; ++r) (c < n ? a(r, c) : b(r)) = x[r];
  }
  // Σ = Σ_k A^k b bᵀ (A^k)ᵀ by doubling: Σ ← Σ + A_j Σ A_jᵀ, A_j ← A_j².
  Eigen::MatrixXd sigma = b * b.transpose();
  Eigen::MatrixXd ak = a;
  for (int it = 0; it < 64; ++it) {
    sigma += ak * sigma * ak.transpose();
    ak = ak * ak;
    if (ak.cwiseAbs().maxCoeff() < 1e-14) break;
  }
  // Square root through the correlation matrix, for conditioning.
  Eigen::VectorXd scale = sigma.diagonal().cwiseMax(0).cwiseSqrt();
  for (int i = 0; i < n; ++i)
    if (scale(i) == 0) scale(i) = 1;
  const Eigen::MatrixXd corr = scale.asDiagonal().inverse() * sigma * scale.asDiagonal().inverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(corr);
  const Eigen::MatrixXd root = scale.asDiagonal() * es.eigenvectors() *
                               es.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal();
  std::vector<double> out(static_cast<size_t>(n) * n);
  Eigen::Map<Eigen::MatrixXd>(out.data(), n, n) = root;
  return out;
}

}  // namespace e2e
