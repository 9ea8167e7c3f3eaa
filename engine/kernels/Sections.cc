#include "engine/kernels/Sections.h"

#include <cmath>

namespace e2e {

double Cascade::DirectGain() const {
  double g = 1;
  for (const Section& s : sections) g *= s.b0;
  return g;
}

Complex Cascade::Response(double f, double rate) const {
  const double theta = 2 * M_PI * f / rate;
  const double h = std::sin(theta / 2);
  const Complex delta(-2 * h * h, std::sin(theta));  // z − 1 without cancellation
  Complex out = 1;
  for (const Section& s : sections)
    out *= s.b0 + (s.c0 + s.c1 * delta) / (delta * delta + s.d1 * delta + s.d0);
  return out;
}

}  // namespace e2e
