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

#include "engine/core/Number.h"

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

// One cascade in any evaluation E (engine/core/Body.h: a scalar frame,
// lanes, dual numbers): the constants b0 c0 c1 d0 d1 of section j are
// e.k(kbase + 5j + 0…4), its states e.x(xbase + 2j), e.x(xbase + 2j + 1),
// its noted input e.scratch(vbase + j). In the three ways a step runs it:
//   kOutput: the output for input u, noting each section's input;
//   kCommit: the state update from the noted inputs (u unused);
//   kBoth:   both in one pass, when the input is known by the output's time.
enum CascadeOp { kOutput, kCommit, kBoth };
// The loop over sections: `kCount` of them (known, so that the compiler
// unrolls it and keeps the indices constant), or `count` when kCount is 0.
template <CascadeOp kOp, int kCount, class E, class T>
E2E_INLINE T CascadeLoop(const E& e, int kbase, int xbase, int vbase, int count, T u) {
  const int n = kCount > 0 ? kCount : count;
  for (int j = 0; j < n; ++j) {
    const int c = kbase + 5 * j, x = xbase + 2 * j;
    const T x1 = e.x(x), x2 = e.x(x + 1);
    const T in = kOp == kCommit ? e.scratch(vbase + j) : u;
    if constexpr (kOp != kCommit) {
      if constexpr (kOp == kOutput) e.set_scratch(vbase + j, in);
      u = e.k(c) * in + e.k(c + 1) * x1 + e.k(c + 2) * x2;
    }
    if constexpr (kOp != kOutput) {
      e.set_x(x, x1 + x2);
      e.set_x(x + 1, x2 + (in - e.k(c + 3) * x1 - e.k(c + 4) * x2));
    }
  }
  return u;
}
// Cascades of up to four sections (a filter module's, a damping loop's)
// run unrolled; longer ones loop. The same operations either way.
template <CascadeOp kOp, class E, class T>
E2E_INLINE T CascadeOf(const E& e, int kbase, int xbase, int vbase, int count, T u) {
  switch (count) {
    case 1:
      return CascadeLoop<kOp, 1>(e, kbase, xbase, vbase, count, u);
    case 2:
      return CascadeLoop<kOp, 2>(e, kbase, xbase, vbase, count, u);
    case 3:
      return CascadeLoop<kOp, 3>(e, kbase, xbase, vbase, count, u);
    case 4:
      return CascadeLoop<kOp, 4>(e, kbase, xbase, vbase, count, u);
    default:
      return CascadeLoop<kOp, 0>(e, kbase, xbase, vbase, count, u);
  }
}

// A filter module's output limit (LimitOf, engine/core/Number.h).
inline double ApplyLimit(double y, double limit) { return LimitOf(y, limit); }

// The same on arrays of sections (for blocks written without a body):
// states x two per section, noted inputs v.
struct SectionArrays {
  const double* konst;
  double* xs;
  double* v;
  double k(int i) const { return konst[i]; }
  double x(int i) const { return xs[i]; }
  void set_x(int i, double value) const { xs[i] = value; }
  double scratch(int i) const { return v[i]; }
  void set_scratch(int i, double value) const { v[i] = value; }
};
static_assert(sizeof(Section) == 5 * sizeof(double), "a section is its five constants");
inline const double* SectionConstants(const Section* s) { return &s->b0; }

inline double RunSections(const Section* s, int count, double u, const double* x, double* v) {
  return CascadeOf<kOutput>(SectionArrays{SectionConstants(s), const_cast<double*>(x), v}, 0, 0, 0,
                            count, u);
}
inline void CommitSections(const Section* s, int count, const double* v, double* x) {
  CascadeOf<kCommit>(SectionArrays{SectionConstants(s), x, const_cast<double*>(v)}, 0, 0, 0, count,
                     0.0);
}
inline double RunAndCommitSections(const Section* s, int count, double u, double* x) {
  return CascadeOf<kBoth>(SectionArrays{SectionConstants(s), x, nullptr}, 0, 0, 0, count, u);
}

}  // namespace e2e
