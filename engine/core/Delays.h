// Reading a signal between its samples, as weights over them: what a block
// with exact delays (a cavity, an optical network) precomputes once so that
// each step is a dot product.
#pragma once

#include <vector>

namespace e2e {

// The points of a Lagrange stencil (six: exact for values polynomial to
// fifth order over it).
inline constexpr int kLagrangeTaps = 6;

// Samples of a signal linear between its samples: w[m] multiplies the sample
// m steps back (0: this step's), for its value `back` seconds ago, times
// `scale`, added to *w (grown as needed).
void AddPoint(double back, double rate, double scale, std::vector<double>* w);
// ∫ of the same signal over [t − back1, t − back0], times `scale`, added.
void AddIntegral(double back0, double back1, double rate, double scale, std::vector<double>* w);
// The Lagrange weights on the nodes −2 … 3 for the value at u (centred for
// u in [0, 1]).
void LagrangeWeights(double u, double* w);

}  // namespace e2e
