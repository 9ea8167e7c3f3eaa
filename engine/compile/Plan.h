// The compile step: a scheduled Model into a runtime plan.
//
// A plan holds a copy of every block of the model, placed one after another
// in execution order in its own arena, each right after its Frame (the
// pointers to its inputs, outputs, state, words and scratch in the run's
// Context) and followed by its run-time sized constants. The step sequence
// is a list of those copies' addresses with what to call on each:
//
//   for each block b in schedule order:
//     Output(b), then the Update of every block whose inputs are now all
//     known (right after the last output it reads); where that is b's own
//     Update, one OutputAndUpdate(b)
//
// A block with a rate of its own (FlatBlock::period P > 1) is called only on
// the steps k with k % P == 0, with its own step index k / P; between them
// its outputs keep their values (held) and its state does not move.
//
// A block reads and writes only its own state, so this gives to the bit
// what all outputs then all updates give, but a box instance's constants
// are read once per step while they are in the cache.
//
// A plan reads the model only while it is compiled: several plans (several
// simulators) of one model can run at once in several threads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/Arena.h"
#include "engine/core/Block.h"
#include "engine/core/Context.h"
#include "engine/model/Model.h"

namespace e2e {

class Plan {
 public:
  // Lays out `context` for the model and binds the copies to it.
  Plan(const Model& model, Context& context);
  ~Plan();
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;

  // By model block index.
  int signal_offset(int b) const { return signal_offset_[b]; }
  int state_offset(int b) const { return state_offset_[b]; }
  int word_offset(int b) const { return word_offset_[b]; }

  // Every block's initial state, its random stream drawn from `seed`
  // (engine/core/Streams.h).
  void Initialize(std::uint64_t seed);
  void Outputs(Tick tick) const;  // every output, in schedule order
  void Updates(Tick tick) const;  // every update
  void Step(Tick tick) const;     // the sequence above
  bool multirate() const { return multirate_; }
  // The copies, by model index.
  const std::vector<Block*>& copies() const { return copies_; }
  // Puts a copy of `fresh` in the place of block b's (an event: the same
  // type and layout, other values); its states and outputs stay.
  void Replace(int b, const Block& fresh);

 private:
  // Each copy sits this many bytes after its frame.
  static constexpr std::size_t kFrameBytes = (sizeof(Frame) + 15) & ~std::size_t{15};
  static const Frame& FrameOf(const Block* b) {
    return *reinterpret_cast<const Frame*>(reinterpret_cast<const char*>(b) - kFrameBytes);
  }
  static Frame& MutableFrameOf(const Block* b) { return const_cast<Frame&>(FrameOf(b)); }

  [[gnu::noinline]] void StepMultirate(Tick tick) const;
  [[gnu::noinline]] void StepSingleRate(Tick tick) const;
  // One program entry: what its low bits say to call on the copy.
  static void Run(std::uintptr_t op, Tick tick) {
    const Block* b = reinterpret_cast<const Block*>(op & ~std::uintptr_t{kOpBits});
    switch (op & kOpBits) {
      case kOutput:
        b->Output(FrameOf(b), tick);
        break;
      case kBoth:
        b->OutputAndUpdate(FrameOf(b), tick);
        break;
      default:
        b->Update(FrameOf(b), tick);
    }
  }
  void ListPhases();
  // The constructor's three parts: where every block's values live (the
  // scratch and input offsets returned), the copies after their frames,
  // and the step program.
  struct Offsets {
    std::vector<size_t> scratch, input;
  };
  Offsets Layout(const Model& model, Context& c);
  void Copy(const Model& model, Context& c, const Offsets& at);
  void Program(const Model& model);
  Arena arena_;
  std::vector<Block*> copies_;  // by model index
  std::vector<int> signal_offset_, state_offset_, word_offset_;
  std::vector<const Block*> output_order_, with_state_;
  std::vector<std::string> paths_;  // in output order
  // A copy's address, its low bits saying what to call (copies are 16-byte aligned).
  enum Op : std::uintptr_t { kOutput = 0, kUpdate = 1, kBoth = 2, kOpBits = 3 };
  std::vector<std::uintptr_t> program_;
  // Multi-rate: each copy's period (by output order, and by program entry);
  // empty when every block runs at the diagram's rate.
  std::vector<long> output_period_, update_period_, program_period_;
  bool multirate_ = false;
  // Multi-rate, when the common period L of the rates is at most 4096: for
  // each phase k % L, the program entries that run then (and their periods).
  struct PhaseOp {
    std::uintptr_t op;
    long periods, offset;  // L / P and phase / P: the block's own step is q·periods + offset
  };
  // All phases' entries one after another; phase k's are
  // phase_ops_[phase_begin_[k]] to phase_ops_[phase_begin_[k + 1]].
  std::vector<PhaseOp> phase_ops_;
  std::vector<std::uint32_t> phase_begin_;
  long common_ = 0;  // L, when phase_begin_ is listed
  // Where the next step falls in the common period, kept from the last step
  // so that a run of consecutive steps needs no division: valid when the
  // step asked for is next_k_.
  mutable long next_k_ = -1, next_q_ = 0, next_phase_ = 0;
};

}  // namespace e2e
