// Runs a Model step by step (interface.md, "What one step does").
//
// Storage is flat: one buffer holds every output port of every block, one
// holds every state, and each block is bound to its places in them once,
// before the first step (the binding is kept in the block). The loop then
// walks a list of blocks making one virtual call per block and phase and
// nothing else: no allocation, no lookup by name. A model runs in one
// Simulator at a time: making another binds the blocks to the new one.
//
// Step() runs each block's update as soon as its inputs of the step are
// known, rather than all updates after all outputs: a block reads and
// writes only its own state, so the result is the same to the bit, but a
// box instance's constants are read once per step while they are still in
// the cache, instead of once for the outputs and again, after the whole
// model has gone through the cache, for the updates.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/Model.h"

namespace e2e {

class Simulator {
 public:
  explicit Simulator(Model& model);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Re-creates the blocks of a model one after another in execution order,
  // so that a step walks their constants through memory forwards rather
  // than across a heap fragmented by loading. Call before constructing a
  // Simulator on the model.
  static void Relocate(Model& model);

  // Initial state, cursors rewound, time back to step 0.
  void Reset();
  // Outputs of step k (in schedule order); then, for Advance, the updates.
  // These throw std::logic_error if another Simulator has bound the blocks.
  void ComputeOutputs();
  void Advance();
  // The same as ComputeOutputs() then Advance(), interleaved for speed.
  // Afterwards the signals are still those of step k, the states those of
  // step k + 1.
  void Step();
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
  void CheckBound() const;
  Model& model_;
  std::vector<double> signals_;
  std::vector<double> x_;
  std::vector<const double*> input_ptrs_;
  std::vector<double*> out_ptr_, x_ptr_;
  std::vector<int> state_offset_;
  std::vector<Block*> output_order_;  // schedule order
  std::vector<Block*> with_state_;    // blocks that have a state
  // Step()'s sequence: a block's address, its low bits saying what to call
  // (blocks are at least 16-byte aligned).
  enum Op : std::uintptr_t { kOutput = 0, kUpdate = 1, kBoth = 2, kOpBits = 3 };
  std::vector<std::uintptr_t> program_;
  long k_ = 0;
  double dt_;
};

// While alive, arithmetic on this thread flushes results too small to be
// normal numbers (below 2.2e-308) to zero and reads such inputs as zero; the
// previous mode comes back with it. A run needs it: a damped degree of
// freedom that nothing drives (a suspension's yaw, with the ground moving
// along x only) decays into that range after a minute or two of simulated
// time, and arithmetic on subnormal numbers is many times slower on common
// processors. For a physical quantity the change is nil: those values are
// zero. (x86 with SSE2 and AArch64; elsewhere it does nothing.)
class FlushSubnormals {
 public:
  FlushSubnormals();
  ~FlushSubnormals();
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
  std::uint64_t saved_ = 0;
};

// Runs the whole model with Step() (subnormals flushed, see above), calling `record(k)` after every
// step (the signals are those of step k). Checks for non-finite values every 256 steps and at the
// end.
void RunModel(Model& model, Simulator& sim, const std::function<void(long)>& record,
              const std::function<void(long)>& progress = nullptr);

}  // namespace e2e
