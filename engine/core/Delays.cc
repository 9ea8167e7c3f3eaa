#include "engine/core/Delays.h"

#include <algorithm>
#include <cmath>

namespace e2e {

void AddPoint(double back, double rate, double scale, std::vector<double>* w) {
  const double q = back * rate;
  const long i = static_cast<long>(std::floor(q));
  const double fr = q - i;
  if (w->size() < static_cast<size_t>(i + 2)) w->resize(i + 2, 0.0);
  (*w)[i] += scale * (1 - fr);
  (*w)[i + 1] += scale * fr;
}

void AddIntegral(double back0, double back1, double rate, double scale, std::vector<double>* w) {
  const double a = back0 * rate, b = back1 * rate;
  for (long i = static_cast<long>(std::floor(a)); i < b; ++i) {
    const double p = std::max(a, static_cast<double>(i)), q = std::min(b, i + 1.0);
    if (!(q > p)) continue;
    if (w->size() < static_cast<size_t>(i + 2)) w->resize(i + 2, 0.0);
    const double up = p - i, uq = q - i, wu = (uq * uq - up * up) / 2;
    (*w)[i] += scale * ((q - p) - wu) / rate;
    (*w)[i + 1] += scale * wu / rate;
  }
}

void LagrangeWeights(double u, double* w) {
  constexpr int n = kLagrangeTaps;
  for (int q = 0; q < n; ++q) {
    const double pq = q - n / 2 + 1;
    double v = 1;
    for (int r = 0; r < n; ++r)
      if (r != q) v *= (u - (r - n / 2 + 1)) / (pq - (r - n / 2 + 1));
    w[q] = v;
  }
}

}  // namespace e2e
