// Filter: a digital IIR filter, a cascade of second-order sections in delta
// form (primitives/FilterDesign.h explains the form and why).
//
//   input  in,  output out
//   per section j, input v_j (v_1 = in, v_{j+1} = y_j), states x1, x2:
//     y_j = b0·v_j + c0·x1 + c1·x2
//     x1 ← x1 + x2,   x2 ← x2 + (v_j − d0·x1 − d1·x2)
//   out = y of the last section
//
// Direct feedthrough unless the product of the b0 is 0 (a strictly proper
// filter, which breaks a feedback loop). Note that the bilinear transform of
// a strictly proper analog design is not strictly proper: it has zeros at
// Nyquist and b0 ≠ 0.
//
// Specified by one of: zeros/poles/gain/plane (s-plane roots), sos, design (a
// foton design string), or foton/module/sections (a CDS filter file).
#pragma once

#include <vector>

#include "engine/Block.h"
#include "engine/Params.h"
#include "primitives/FilterDesign.h"

namespace e2e {

class FilterBlock : public Block {
 public:
  E2E_CLONEABLE(FilterBlock)
  explicit FilterBlock(Cascade cascade);
  void Output(const double* const* in, double* out, const double* x, Tick) override {
    out[0] = Run(*in[0], x);
  }
  void Update(const double* const* in, double* x, Tick) override { Commit(*in[0], x); }
  const Cascade& cascade() const { return cascade_; }

  // Runs the cascade on one sample, updating the states in place.
  static double Step(const Section* sections, int count, double* x, double u);

 protected:
  // For FilterBank: its gain, offset and limit are kept here, before the
  // sections, so that a step reads one run of memory.
  FilterBlock(Cascade cascade, double offset, double gain, double limit);

  // The output for input u, noting each section's input for Commit.
  double Run(double u, const double* x) {
    Stage* s = stages();
    for (int j = 0; j < count_; ++j, ++s, x += 2) {
      s->v = u;
      u = s->b0 * u + s->c0 * x[0] + s->c1 * x[1];
    }
    return u;
  }
  // The state update for input u. A block without feedthrough computes its
  // output before its input is known; the section inputs are formed here.
  void Commit(double u, double* x) {
    if (!feedthrough_) Run(u, x);
    const Stage* s = stages();
    for (int j = 0; j < count_; ++j, ++s, x += 2) {
      const double x1 = x[0], x2 = x[1];
      x[0] = x1 + x2;
      x[1] = x2 + (s->v - s->d0 * x1 - s->d1 * x2);
    }
  }

  double offset_ = 0, gain_ = 1, limit_ = 0;

 private:
  // A section's coefficients and, from Output to Update, its input v_j.
  struct Stage : Section {
    double v = 0;
  };
  static constexpr int kInline = 4;  // sections kept inside the object
  Stage* stages() { return count_ <= kInline ? inline_ : many_.data(); }

  int count_;
  bool feedthrough_;
  Stage inline_[kInline];
  std::vector<Stage> many_;  // when there are more than kInline
  Cascade cascade_;
};

// The cascade that the parameters of a Filter or FilterBank describe.
// `with_roots`: zeros/poles/gain/plane are among the parameters.
Cascade CascadeFromParams(const Params& p, const BuildContext& c, bool with_roots);

}  // namespace e2e
