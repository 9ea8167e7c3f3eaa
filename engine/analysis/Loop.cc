#include "engine/analysis/Loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "engine/analysis/Linearize.h"

namespace e2e {

LoopPoint OpenLoopAt(Model& model, const std::string& dotted) {
  LoopPoint p;
  p.name = dotted;
  p.inputs = model.FindInputs(dotted);
  if (p.inputs.empty())
    throw std::invalid_argument(fmt::format("no input '{}' to open the loop at", dotted));
  for (const auto& [b, c] : p.inputs) {
    const FlatBlock& fb = model.blocks[b];
    const SignalRef d = fb.drivers[c];
    if (!d.connected()) {
      if (fb.type == "ContinuousGroup")
        throw std::invalid_argument(fmt::format(
            "'{}' is coupled inside the continuous group '{}' (a physical coupling, "
            "not a loop of the diagram's controllers): open the loop where a controller "
            "reads or drives the group",
            dotted, fb.path));
      throw std::invalid_argument(
          fmt::format("nothing drives '{}': there is no loop to open there", dotted));
    }
    if (p.driver.connected() && (d.block != p.driver.block || d.port != p.driver.port))
      throw std::invalid_argument(fmt::format("'{}' is driven by more than one signal", dotted));
    p.driver = d;
  }
  for (const auto& [b, c] : p.inputs) model.blocks[b].drivers[c] = SignalRef{};
  return p;
}

std::vector<std::complex<double>> LoopGain(const Model& opened, const LoopPoint& p,
                                           const std::vector<double>& frequencies) {
  return LoopGain(FrequencyResponder(opened), p, frequencies);
}

std::vector<std::complex<double>> LoopGain(const FrequencyResponder& opened, const LoopPoint& p,
                                           const std::vector<double>& frequencies) {
  std::vector<std::complex<double>> l = opened(p.inputs, p.driver, frequencies);
  for (auto& v : l) v = -v;
  return l;
}

namespace {

// The root of g between a and b (g(a), g(b) of opposite signs), by
// bisection in log f.
double Bisect(const std::function<double(double)>& g, double a, double b, double ga) {
  for (int i = 0; i < 200 && b - a > 1e-13 * b; ++i) {
    const double m = std::sqrt(a * b);
    const double gm = g(m);
    if (gm == 0) return m;
    if ((gm < 0) == (ga < 0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

}  // namespace

LoopMargins Margins(const Model& opened, const LoopPoint& p, double fmin, double fmax, int points) {
  const FrequencyResponder response(opened);  // the Jacobians once, for every bisection step
  auto at = [&](double f) { return LoopGain(response, p, {f})[0]; };
  std::vector<double> f(points);
  for (int i = 0; i < points; ++i)
    f[i] = points == 1 ? fmin : fmin * std::pow(fmax / fmin, i / double(points - 1));
  const std::vector<std::complex<double>> l = LoopGain(response, p, f);
  auto log_mag = [&](double x) { return std::log(std::abs(at(x))); };
  auto imag = [&](double x) { return at(x).imag(); };
  LoopMargins out;
  for (int i = 0; i + 1 < points; ++i) {
    const double m0 = std::log(std::abs(l[i])), m1 = std::log(std::abs(l[i + 1]));
    if (std::isfinite(m0) && std::isfinite(m1) && (m0 < 0) != (m1 < 0)) {
      const double fu = m0 == 0 ? f[i] : Bisect(log_mag, f[i], f[i + 1], m0);
      const std::complex<double> v = at(fu);
      const double phase = std::arg(v) * 180 / M_PI;
      // The lag (> 0) or lead (< 0) that would move this crossing onto −1,
      // signed by what meeting −1 there does (Loop.h): as it is where |L|
      // falls with frequency, the other way where it rises.
      const double turn = std::remainder(180 + phase, 360.0);
      out.unity_gain.push_back({fu, m1 < m0 ? turn : -turn, phase});
    }
    // Phase crossover: L crosses the negative real axis.
    const double i0 = l[i].imag(), i1 = l[i + 1].imag();
    if ((i0 < 0) != (i1 < 0) && (l[i].real() < 0 || l[i + 1].real() < 0)) {
      const double fp = i0 == 0 ? f[i] : Bisect(imag, f[i], f[i + 1], i0);
      const std::complex<double> v = at(fp);
      // Not where L passes through infinity (a pole on the unit circle).
      const double bound = 10 * std::max(std::abs(l[i]), std::abs(l[i + 1]));
      // Signed as the phase margin: −20·log10|L| where the phase falls
      // through −180° (Im L from negative to positive), the other way where
      // it rises.
      const double db = -20 * std::log10(std::abs(v));
      if (v.real() < 0 && std::abs(v) <= bound)
        out.phase_crossover.push_back({fp, i0 < i1 ? db : -db, 180});
    }
  }
  return out;
}

}  // namespace e2e
