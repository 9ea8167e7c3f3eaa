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

#include <algorithm>
#include <vector>

#include "engine/Block.h"
#include "engine/Params.h"
#include "primitives/FilterDesign.h"

namespace e2e {

// A section's coefficients and, from an output to its update, its input v.
struct FilterStage : Section {
  double v = 0;
};

// The sections s[0..count) with their states x (two per section), in the
// three ways a step can run them. The output for input u, noting each
// section's input for CommitSections:
inline double RunSections(FilterStage* s, int count, double u, const double* x) {
  for (int j = 0; j < count; ++j, ++s, x += 2) {
    s->v = u;
    u = s->b0 * u + s->c0 * x[0] + s->c1 * x[1];
  }
  return u;
}
// the state update from the noted inputs:
inline void CommitSections(const FilterStage* s, int count, double* x) {
  for (int j = 0; j < count; ++j, ++s, x += 2) {
    const double x1 = x[0], x2 = x[1];
    x[0] = x1 + x2;
    x[1] = x2 + (s->v - s->d0 * x1 - s->d1 * x2);
  }
}
// and both in one pass, when the input is known by the time of the output.
inline double RunAndCommitSections(const FilterStage* s, int count, double u, double* x) {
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

class FilterBlock : public Block {
 public:
  E2E_CLONEABLE(FilterBlock)
  explicit FilterBlock(Cascade cascade);
  void Output(const double* const* in, double* out, const double* x, Tick) override {
    out[0] = Run(*in[0], x);
  }
  void Update(const double* const* in, double* x, Tick) override { Commit(*in[0], x); }
  void OutputAndUpdate(const double* const* in, double* out, double* x, Tick) override {
    out[0] = RunAndCommit(*in[0], x);
  }
  const Cascade& cascade() const { return cascade_; }
  bool feedthrough() const { return feedthrough_; }
  double offset() const { return offset_; }
  double gain() const { return gain_; }
  double limit() const { return limit_; }

  // Runs the cascade on one sample, updating the states in place.
  static double Step(const Section* sections, int count, double* x, double u);

 protected:
  // For FilterBank: its gain, offset and limit are kept here, before the
  // sections, so that a step reads one run of memory.
  FilterBlock(Cascade cascade, double offset, double gain, double limit);

  // The output for input u, noting each section's input for Commit.
  double Run(double u, const double* x) { return RunSections(stages(), count_, u, x); }
  // The state update for input u. A block without feedthrough computes its
  // output before its input is known; the section inputs are formed here.
  void Commit(double u, double* x) {
    if (!feedthrough_) Run(u, x);
    CommitSections(stages(), count_, x);
  }
  // Run then Commit in one pass, for when the input is known.
  double RunAndCommit(double u, double* x) const {
    return RunAndCommitSections(stages(), count_, u, x);
  }

  double offset_ = 0, gain_ = 1, limit_ = 0;

 private:
  using Stage = FilterStage;
  static constexpr int kInline = 4;  // sections kept inside the object
  Stage* stages() { return count_ <= kInline ? inline_ : many_.data(); }
  const Stage* stages() const { return count_ <= kInline ? inline_ : many_.data(); }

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
