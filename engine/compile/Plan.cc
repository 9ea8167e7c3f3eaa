#include "engine/compile/Plan.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "engine/compile/Batch.h"
#include "engine/core/Streams.h"

namespace e2e {

namespace {}

Plan::Plan(const Model& model, Context& c) {
  Copy(model, c, Layout(model, c));
  Program(model);
  if (multirate_) ListPhases();
}

Plan::Offsets Plan::Layout(const Model& model, Context& c) {
  const size_t n = model.blocks.size();
  signal_offset_.resize(n);
  state_offset_.resize(n);
  word_offset_.resize(n);
  Offsets at{std::vector<size_t>(n), std::vector<size_t>(n)};
  std::vector<size_t>&scratch_offset = at.scratch, &input_offset = at.input;
  size_t outputs = 0, states = 0, words = 0, scratch = 0, inputs = 0;
  // A batch (IsBatch, engine/compile/Batch.h: its rows threads share out) has each of its runs
  // start and end on a 64-byte line, so that no line holds values of two threads (or of its and
  // another block's) and its rows' vector loads do not straddle lines.
  constexpr size_t kLine = 64 / sizeof(double);  // values (and words) per line
  bool any_aligned = false;
  auto line_up = [](size_t& at) { at = (at + kLine - 1) / kLine * kLine; };
  auto align_all = [&] {
    line_up(outputs);
    line_up(states);
    line_up(words);
    line_up(scratch);
  };
  // Storage in execution order, so that one step walks memory forward.
  for (int b : model.order) {
    const Block& block = *model.blocks[b].block;
    const bool aligned = IsBatch(block);
    any_aligned |= aligned;
    if (aligned) align_all();
    signal_offset_[b] = static_cast<int>(outputs);
    state_offset_[b] = static_cast<int>(states);
    word_offset_[b] = static_cast<int>(words);
    scratch_offset[b] = scratch;
    input_offset[b] = inputs;
    outputs += block.outputs().size();
    states += block.state_names().size();
    words += block.signature().words;
    scratch += block.signature().scratch;
    inputs += block.inputs().size();
    if (aligned) align_all();
  }
  const size_t slack = any_aligned ? kLine : 0;
  c.signals.assign(outputs + slack + 1, 0.0);
  c.x.assign(states + slack + 1, 0.0);
  c.words.assign(words + slack + 1, 0);
  c.scratch.assign(scratch + slack + 1, 0.0);
  if (any_aligned) {
    // The vectors' memory is 16-byte aligned: every offset moves by the
    // values up to the first line (the values before it stay 0, unused).
    auto shift = [](const void* data) {
      const auto address = reinterpret_cast<std::uintptr_t>(data);
      return static_cast<int>((64 - address % 64) % 64 / 8);
    };
    const int ds = shift(c.signals.data()), dx = shift(c.x.data()), dw = shift(c.words.data()),
              dc = shift(c.scratch.data());
    for (int b : model.order) {
      signal_offset_[b] += ds;
      state_offset_[b] += dx;
      word_offset_[b] += dw;
      scratch_offset[b] += static_cast<size_t>(dc);
    }
  }
  c.inputs.assign(inputs + 1, nullptr);
  return at;
}

void Plan::Copy(const Model& model, Context& c, const Offsets& at) {
  const std::vector<size_t>&scratch_offset = at.scratch, &input_offset = at.input;
  for (int b : model.order) {
    const FlatBlock& fb = model.blocks[b];
    for (size_t i = 0; i < fb.drivers.size(); ++i) {
      const SignalRef d = fb.drivers[i];
      c.inputs[input_offset[b] + i] =
          d.connected() ? c.signals.data() + signal_offset_[d.block] + d.port : &kOpenInput;
    }
  }

  // The copies, each after its frame, in execution order.
  copies_.assign(model.blocks.size(), nullptr);
  {
    const Arena::Active active(&arena_);
    for (int b : model.order) {
      const Block& block = *model.blocks[b].block;
      if (block.Align() > 16)
        throw std::logic_error("block " + model.blocks[b].path +
                               " needs more than 16-byte alignment");
      char* memory = static_cast<char*>(arena_.Allocate(kFrameBytes + block.Size(), 16));
      new (memory) Frame{c.inputs.data() + input_offset[b],
                         c.signals.data() + signal_offset_[b],
                         c.x.data() + state_offset_[b],
                         c.words.data() + word_offset_[b],
                         c.scratch.data() + scratch_offset[b],
                         0,
                         0};
      copies_[b] = block.CopyInto(memory + kFrameBytes);
    }
  }
  for (int b : model.order) {
    output_order_.push_back(copies_[b]);
    output_period_.push_back(model.blocks[b].period);
    multirate_ |= model.blocks[b].period != 1;
    paths_.push_back(model.blocks[b].path);
    if (!copies_[b]->state_names().empty()) {
      with_state_.push_back(copies_[b]);
      update_period_.push_back(model.blocks[b].period);
    }
  }
}

// Step(): a block's update goes right after the last output it needs, its
// own or that of one of its drivers.
void Plan::Program(const Model& model) {
  std::vector<int> position(model.blocks.size(), 0);
  for (size_t i = 0; i < model.order.size(); ++i) position[model.order[i]] = static_cast<int>(i);
  std::vector<std::vector<const Block*>> updates_after(model.order.size());
  for (int b : model.order) {
    if (copies_[b]->state_names().empty()) continue;
    int last = position[b];
    for (const SignalRef& d : model.blocks[b].drivers)
      if (d.connected()) last = std::max(last, position[d.block]);
    updates_after[last].push_back(copies_[b]);
  }
  for (size_t i = 0; i < model.order.size(); ++i) {
    const Block* b = output_order_[i];
    const auto& after = updates_after[i];
    const bool both = std::find(after.begin(), after.end(), b) != after.end();
    program_.push_back(reinterpret_cast<std::uintptr_t>(b) | (both ? kBoth : kOutput));
    program_period_.push_back(model.blocks[model.order[i]].period);
    // The others are independent of each other: any order will do.
    for (const Block* u : after)
      if (u != b) {
        program_.push_back(reinterpret_cast<std::uintptr_t>(u) | kUpdate);
        program_period_.push_back(
            update_period_[std::find(with_state_.begin(), with_state_.end(), u) -
                           with_state_.begin()]);
      }
  }
}

void Plan::ListPhases() {
  long common = 1;
  for (const long p : program_period_) {
    common = common / std::gcd(common, p) * p;
    if (common > 4096) return;  // a long common period: the steps test k % P instead
  }
  for (long phase = 0; phase < common; ++phase) {
    phase_begin_.push_back(static_cast<std::uint32_t>(phase_ops_.size()));
    for (size_t i = 0; i < program_.size(); ++i)
      if (phase % program_period_[i] == 0)
        phase_ops_.push_back(
            {program_[i], common / program_period_[i], phase / program_period_[i]});
  }
  phase_begin_.push_back(static_cast<std::uint32_t>(phase_ops_.size()));
  common_ = common;
}

void Plan::Replace(int b, const Block& fresh) {
  Block* old = copies_[b];
  if (fresh.Size() != old->Size() || fresh.Align() > 16)
    throw std::logic_error("Plan::Replace: a block of another layout");
  const Arena::Active active(&arena_);
  void* memory = old;
  old->~Block();
  copies_[b] = fresh.CopyInto(memory);
}

Plan::~Plan() {
  for (Block* b : copies_)
    if (b) b->~Block();
}

void Plan::Initialize(std::uint64_t seed) {
  for (size_t i = 0; i < output_order_.size(); ++i) {
    const Block* b = output_order_[i];
    MutableFrameOf(b).stream = BlockStream(seed, paths_[i]);
    MutableFrameOf(b).run_seed = seed;
    b->Initialize(FrameOf(b));
  }
}

void Plan::Outputs(Tick tick) const {
  if (multirate_) {
    for (size_t i = 0; i < output_order_.size(); ++i) {
      const long p = output_period_[i];
      if (tick.k % p == 0)
        output_order_[i]->Output(FrameOf(output_order_[i]), {tick.k / p, tick.t});
    }
    return;
  }
  for (const Block* b : output_order_) b->Output(FrameOf(b), tick);
}

void Plan::Updates(Tick tick) const {
  if (multirate_) {
    for (size_t i = 0; i < with_state_.size(); ++i) {
      const long p = update_period_[i];
      if (tick.k % p == 0) with_state_[i]->Update(FrameOf(with_state_[i]), {tick.k / p, tick.t});
    }
    return;
  }
  for (const Block* b : with_state_) b->Update(FrameOf(b), tick);
}

// Both paths are calls in tail position: Step itself sets up no frame.
void Plan::Step(Tick tick) const {
  if (multirate_)
    StepMultirate(tick);
  else
    StepSingleRate(tick);
}

void Plan::StepSingleRate(Tick tick) const {
  for (const std::uintptr_t op : program_) Run(op, tick);
}

void Plan::StepMultirate(Tick tick) const {
  if (!phase_begin_.empty()) {
    // The entries that run at this phase of the common period, listed once.
    // A block's own step k / P is q·(L/P) + phase/P, with q = k / L: no
    // division per block.
    // Consecutive steps (a run) advance the phase by one; any other step
    // (the first, or one asked for out of turn) divides.
    const long common = common_;
    long q = next_q_, phase = next_phase_;
    if (tick.k != next_k_) {
      q = tick.k / common;
      phase = tick.k - q * common;
    }
    const PhaseOp* const end = phase_ops_.data() + phase_begin_[phase + 1];
    for (const PhaseOp* e = phase_ops_.data() + phase_begin_[phase]; e != end; ++e)
      Run(e->op, {q * e->periods + e->offset, tick.t});
    next_k_ = tick.k + 1;
    if (++phase == common) {
      phase = 0;
      ++q;
    }
    next_q_ = q;
    next_phase_ = phase;
    return;
  }
  for (size_t i = 0; i < program_.size(); ++i) {
    const long p = program_period_[i];
    if (tick.k % p != 0) continue;
    const Tick own{tick.k / p, tick.t};
    Run(program_[i], own);
  }
}

}  // namespace e2e
