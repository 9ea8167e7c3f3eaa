// Runs a Model step by step.
//
// The step contract, for a model whose blocks are in schedule order:
//
//   Reset():      k ← 0; for every block: Initialize(x_b, words_b)
//   Step():       t ← k / rate
//                 for every block b in schedule order:
//                   y_b ← Output(u_b, x_b, t)            u_b read from the drivers' y
//                 for every block b with state:
//                   x_b ← Update(u_b, x_b, t)            the same u_b, y as above
//                 k ← k + 1
//
// After Step() the signals are those of step k, the states those of k + 1.
// ComputeOutputs() then Advance() do the two halves; Step() interleaves
// them (engine/compile/Plan.h) with the same result to the bit.
//
// Runs go through engine/run/Run.h, which records the probes into sinks.
// A Simulator compiles its own Plan from the model and owns the Context the
// plan is bound to: the model is only read, so several simulators of one
// model may run at once, each in its own thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/compile/Compile.h"
#include "engine/compile/Plan.h"
#include "engine/core/Context.h"
#include "engine/model/Model.h"

namespace e2e {

class Simulator {
 public:
  explicit Simulator(const Model& model);
  // `threads` > 1: the model's batches (engine/compile/Batch.h) share their
  // lanes among that many threads, this one included; the results are
  // those of one thread to the bit.
  Simulator(const Model& model, int threads);
  // A simulator of a compiled program (engine/compile/Compile.h), for the
  // run call (engine/run/Run.h).
  explicit Simulator(const Program& program, int threads = 1)
      : Simulator(program.model(), threads) {}
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Initial state, time back to step 0; random streams from the model's
  // seed, or from `seed` (engine/core/Streams.h).
  void Reset();
  void Reset(std::uint64_t seed);
  // An event: the blocks it changes become those of its model (the diagram
  // built with the event's value), found by path in this simulator's model
  // (which compiling may have fused and batched around them); the run's
  // values stay. Reset() puts the model's own blocks back.
  void Apply(const Event& event);
  void ComputeOutputs();
  void Advance();
  void Step();
  long step() const { return k_; }

  const double* Signal(SignalRef s) const {
    return context_.signals.data() + plan_.signal_offset(s.block) + s.port;
  }
  double* State(int block) { return context_.x.data() + plan_.state_offset(block); }
  const std::vector<double>& states() const { return context_.x; }
  std::vector<double>& states() { return context_.x; }
  // Offset of each block's first state in states().
  int state_offset(int block) const { return plan_.state_offset(block); }
  // Offset of each block's first word in Save().words.
  int word_offset(int block) const { return plan_.word_offset(block); }

  // All that the run carries to its next step; Restore takes what Save gave
  // (from any simulator of the same model).
  RunState Save() const;
  void Save(RunState* into) const;  // reusing its memory
  void Restore(const RunState& state);

  // Whether every signal and state is finite (fast: one pass, no branches).
  bool AllFinite() const;
  // The first signal (in schedule order) or state that is NaN or infinite,
  // named by the diagram's path, and the step; "" if there is none.
  std::string FirstNonFinite() const;
  // Throws RunError with FirstNonFinite() if there is one.
  void CheckFinite() const;

 private:
  const Model& model_;
  Context context_;
  std::unique_ptr<class LaneTeam> team_;
  Plan plan_;
  long k_ = 0;
  double dt_;
  bool changed_ = false;
  // The blocks events change: each one's index in model_, by "PATH\nTYPE".
  std::map<std::string, int> event_blocks_;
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

}  // namespace e2e
