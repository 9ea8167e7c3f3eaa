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
  // The output for input u, noting each section's input for Commit.
  double Run(double u, const double* x) {
    double* v = inputs();
    const Section* s = sections();
    for (int j = 0; j < count_; ++j, ++s, x += 2) {
      v[j] = u;
      u = s->b0 * u + s->c0 * x[0] + s->c1 * x[1];
    }
    return u;
  }
  // The state update for input u. A block without feedthrough computes its
  // output before its input is known; the section inputs are formed here.
  void Commit(double u, double* x) {
    if (!feedthrough_) Run(u, x);
    const double* v = inputs();
    const Section* s = sections();
    for (int j = 0; j < count_; ++j, ++s, x += 2) {
      const double x1 = x[0], x2 = x[1];
      x[0] = x1 + x2;
      x[1] = x2 + (v[j] - s->d0 * x1 - s->d1 * x2);
    }
  }

 private:
  static constexpr int kInline = 4;  // sections kept inside the object
  const Section* sections() const {
    return count_ <= kInline ? inline_sections_ : cascade_.sections.data();
  }
  double* inputs() { return count_ <= kInline ? inline_inputs_ : section_inputs_.data(); }

  int count_;
  bool feedthrough_;
  Section inline_sections_[kInline];
  double inline_inputs_[kInline];  // v_j of the current step, from Output
  Cascade cascade_;
  std::vector<double> section_inputs_;
};

// The cascade that the parameters of a Filter or FilterBank describe.
// `with_roots`: zeros/poles/gain/plane are among the parameters.
Cascade CascadeFromParams(const Params& p, const BuildContext& c, bool with_roots);

}  // namespace e2e
