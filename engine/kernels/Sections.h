// Second-order sections in delta form, the one realization of every digital
// filter of the engine (primitives/support/FilterDesign.h explains the form
// and why), and the loops that run a cascade of them.
//
//   H(z) = b0 + (c0 + c1·δ) / (δ² + d1·δ + d0),   δ = z − 1
//   per section j, input v_j (v_1 = u, v_{j+1} = y_j), states x1, x2:
//     y_j = b0·v_j + c0·x1 + c1·x2
//     x1 ← x1 + x2,   x2 ← x2 + (v_j − d0·x1 − d1·x2)
#pragma once

#include <algorithm>
#include <complex>
#include <vector>

namespace e2e {

using Complex = std::complex<double>;

struct Section {
  double b0 = 1, c0 = 0, c1 = 0, d0 = 0, d1 = 0;
};

struct Cascade {
  std::vector<Section> sections;
  double DirectGain() const;  // the product of the b0: 0 means no feedthrough
  Complex Response(double f_hz, double rate) const;
};

// The sections s[0..count) with their states x (two per section), in the
// three ways a step can run them. The output for input u, noting each
// section's input in v for CommitSections:
inline double RunSections(const Section* s, int count, double u, const double* x, double* v) {
  for (int j = 0; j < count; ++j, ++s, x += 2) {
    v[j] = u;
    u = s->b0 * u + s->c0 * x[0] + s->c1 * x[1];
  }
  return u;
}
// the state update from the noted inputs:
inline void CommitSections(const Section* s, int count, const double* v, double* x) {
  for (int j = 0; j < count; ++j, ++s, x += 2) {
    const double x1 = x[0], x2 = x[1];
    x[0] = x1 + x2;
    x[1] = x2 + (v[j] - s->d0 * x1 - s->d1 * x2);
  }
}
// and both in one pass, when the input is known by the time of the output.
inline double RunAndCommitSections(const Section* s, int count, double u, double* x) {
  for (int j = 0; j < count; ++j, ++s, x += 2) {
    const double x1 = x[0], x2 = x[1];
    const double y = s->b0 * u + s->c0 * x1 + s->c1 * x2;
    x[0] = x1 + x2;
    x[1] = x2 + (u - s->d0 * x1 - s->d1 * x2);
    u = y;
  }
  return u;
}

// A filter module's output limit: y clamped to ±limit, or y when limit is 0.
inline double ApplyLimit(double y, double limit) {
  return limit > 0 ? std::clamp(y, -limit, limit) : y;
}

}  // namespace e2e
