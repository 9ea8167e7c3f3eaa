// Runs a Model step by step (interface.md, "What one step does").
//
// Storage is flat: one buffer holds every output port of every block, one
// holds every state, and each block gets pointers into them once, before the
// first step. The loop then makes one virtual call per block per phase and
// nothing else: no allocation, no lookup by name.
#pragma once

#include <functional>
#include <vector>

#include "engine/Model.h"

namespace e2e {

class Simulator {
 public:
  explicit Simulator(Model& model);

  // Re-creates the blocks of a model one after another in execution order,
  // so that a step walks their constants through memory forwards rather
  // than across a heap fragmented by loading. Call before constructing a
  // Simulator on the model.
  static void Relocate(Model& model);

  // Initial state, cursors rewound, time back to step 0.
  void Reset();
  // Outputs of step k (in schedule order); then, for Advance, the updates.
  void ComputeOutputs();
  void Advance();
  long step() const { return k_; }

  const double* Signal(SignalRef s) const { return out_ptr_[s.block] + s.port; }
  double* State(int block) { return x_ptr_[block]; }
  const std::vector<double>& states() const { return x_; }
  std::vector<double>& states() { return x_; }
  // Offset of each block's first state in states().
  const std::vector<int>& state_offset() const { return state_offset_; }

  // Throws RunError naming the first signal or state that is NaN or infinite.
  void CheckFinite() const;

 private:
  struct Slot {
    Block* block;
    const double* const* in;
    double* out;
    double* x;
  };
  Model& model_;
  std::vector<double> signals_;
  std::vector<double> x_;
  std::vector<const double*> input_ptrs_;
  std::vector<double*> out_ptr_, x_ptr_;
  std::vector<int> state_offset_;
  std::vector<Slot> output_order_;  // schedule order
  std::vector<Slot> with_state_;    // blocks whose Update does something
  long k_ = 0;
  double dt_;
};

// Runs the whole model, calling `record(k)` after the outputs of every step.
// Checks for non-finite values every 256 steps and at the end.
void RunModel(Model& model, Simulator& sim, const std::function<void(long)>& record,
              const std::function<void(long)>& progress = nullptr);

}  // namespace e2e
