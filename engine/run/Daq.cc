#include "engine/run/Daq.h"

#include <cmath>

namespace e2e {

DaqFilter::DaqFilter(long factor, double rate) : rate_(rate) {
  corner_ = 0.75 * rate / (2.0 * static_cast<double>(factor));
  // The analog prototype's corner, prewarped: ωc = 2·rate·tan(π·fc/rate).
  const double k = std::tan(M_PI * corner_ / rate);  // ωc / (2·rate)
  constexpr int n = 2 * kSections;
  for (int j = 0; j < kSections; ++j) {
    // A conjugate pair of the Butterworth poles, s/ωc = −sin θ ± i·cos θ,
    // θ = (2j + 1)π/(2n): the section 1/(s² + 2 sin θ·s + 1) in s/ωc,
    // bilinear with s/ωc = (1/k)(z − 1)/(z + 1).
    const double theta = (2 * j + 1) * M_PI / (2 * n);
    const double c = 2 * std::sin(theta);
    const double d = 1 + c * k + k * k;  // the normalizer of z²'s coefficient
    Section& s = sections_[j];
    s.b0 = k * k / d;
    s.b1 = 2 * k * k / d;
    s.b2 = k * k / d;
    s.a1 = 2 * (k * k - 1) / d;
    s.a2 = (1 - c * k + k * k) / d;
  }
}

void DaqFilter::Start(double x0) {
  // Each section has unity gain at DC: at rest its output is its input.
  for (Section& s : sections_) {
    s.s2 = (s.b2 - s.a2) * x0;
    s.s1 = (s.b1 - s.a1) * x0 + s.s2;
  }
}

std::complex<double> DaqFilter::Response(double f) const {
  const std::complex<double> z1 = std::exp(std::complex<double>(0, -2 * M_PI * f / rate_));
  std::complex<double> h = 1;
  for (const Section& s : sections_)
    h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
  return h;
}

}  // namespace e2e
