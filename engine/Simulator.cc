#include "engine/Simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/Error.h"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace e2e {

namespace {
const double kZero = 0.0;  // what an unconnected input reads
}

Simulator::Simulator(Model& model) : model_(model), dt_(1.0 / model.rate) {
  const size_t n = model.blocks.size();
  std::vector<int> out_offset(n);
  state_offset_.resize(n);
  size_t outputs = 0, states = 0, inputs = 0;
  // Blocks are laid out in execution order so one step walks memory forward.
  for (int b : model.order) {
    out_offset[b] = static_cast<int>(outputs);
    state_offset_[b] = static_cast<int>(states);
    outputs += model.blocks[b].block->outputs().size();
    states += model.blocks[b].block->state_names().size();
    inputs += model.blocks[b].block->inputs().size();
  }
  signals_.assign(outputs + 1, 0.0);
  x_.assign(states + 1, 0.0);
  input_ptrs_.resize(inputs + 1);
  out_ptr_.resize(n);
  x_ptr_.resize(n);
  for (size_t b = 0; b < n; ++b) {
    out_ptr_[b] = signals_.data() + out_offset[b];
    x_ptr_[b] = x_.data() + state_offset_[b];
  }
  size_t next_input = 0;
  std::vector<const double* const*> in_ptr(n);
  for (int b : model.order) {
    in_ptr[b] = input_ptrs_.data() + next_input;
    for (const SignalRef& d : model.blocks[b].drivers)
      input_ptrs_[next_input++] = d.connected() ? out_ptr_[d.block] + d.port : &kZero;
  }
  for (int b : model.order) {
    Block* block = model.blocks[b].block.get();
    block->bound_ = {in_ptr[b], out_ptr_[b], x_ptr_[b]};
    output_order_.push_back(block);
    if (!block->state_names().empty()) with_state_.push_back(block);
  }
  // Step(): a block's update goes right after the last output it needs,
  // its own or that of one of its drivers.
  std::vector<int> position(n, 0);
  for (size_t i = 0; i < model.order.size(); ++i) position[model.order[i]] = static_cast<int>(i);
  std::vector<std::vector<Block*>> updates_after(model.order.size());
  for (int b : model.order) {
    if (model.blocks[b].block->state_names().empty()) continue;
    int last = position[b];
    for (const SignalRef& d : model.blocks[b].drivers)
      if (d.connected()) last = std::max(last, position[d.block]);
    updates_after[last].push_back(model.blocks[b].block.get());
  }
  // When the update goes right after the block's own output, one call does both.
  for (size_t i = 0; i < model.order.size(); ++i) {
    Block* b = output_order_[i];
    const auto& after = updates_after[i];
    const bool both = std::find(after.begin(), after.end(), b) != after.end();
    program_.push_back(reinterpret_cast<std::uintptr_t>(b) | (both ? kBoth : kOutput));
    // The others are independent of each other: any order will do.
    for (Block* u : after)
      if (u != b) program_.push_back(reinterpret_cast<std::uintptr_t>(u) | kUpdate);
  }
  model.bound_simulator = this;
  Reset();
}

Simulator::~Simulator() {
  if (model_.bound_simulator == this) model_.bound_simulator = nullptr;
}

void Simulator::CheckBound() const {
  if (model_.bound_simulator != this)
    throw std::logic_error("the blocks of " + model_.file +
                           " were bound to another Simulator or relocated");
}

void Simulator::Relocate(Model& model) {
  auto arena = std::make_shared<BlockArena>();
  std::vector<std::unique_ptr<Block>> copies(model.blocks.size());
  {
    BlockArena::Active active(arena.get());
    for (int b : model.order) copies[b] = model.blocks[b].block->Clone();
  }
  for (size_t b = 0; b < copies.size(); ++b)
    if (copies[b]) model.blocks[b].block = std::move(copies[b]);
  // Blocks placed in an earlier arena are gone now; it can go too.
  model.arena = std::move(arena);
  model.bound_simulator = nullptr;
}

void Simulator::Reset() {
  k_ = 0;
  for (size_t b = 0; b < model_.blocks.size(); ++b) {
    model_.blocks[b].block->Start();
    model_.blocks[b].block->InitialState(x_ptr_[b]);
  }
}

void Simulator::ComputeOutputs() {
  CheckBound();
  const Tick tick{k_, k_ * dt_};
  for (Block* b : output_order_) b->Output(b->bound_.in, b->bound_.out, b->bound_.x, tick);
}

void Simulator::Advance() {
  CheckBound();
  const Tick tick{k_, k_ * dt_};
  for (Block* b : with_state_) b->Update(b->bound_.in, b->bound_.x, tick);
  ++k_;
}

void Simulator::Step() {
  CheckBound();
  const Tick tick{k_, k_ * dt_};
  for (const std::uintptr_t op : program_) {
    Block* b = reinterpret_cast<Block*>(op & ~std::uintptr_t{kOpBits});
    switch (op & kOpBits) {
      case kOutput:
        b->Output(b->bound_.in, b->bound_.out, b->bound_.x, tick);
        break;
      case kBoth:
        b->OutputAndUpdate(b->bound_.in, b->bound_.out, b->bound_.x, tick);
        break;
      default:
        b->Update(b->bound_.in, b->bound_.x, tick);
    }
  }
  ++k_;
}

void Simulator::CheckFinite() const {
  for (size_t b = 0; b < model_.blocks.size(); ++b) {
    const FlatBlock& fb = model_.blocks[b];
    // A fused block at the top level has an empty path and full port names.
    const std::string where = fb.path.empty() ? "" : fb.path + ".";
    for (size_t p = 0; p < fb.block->outputs().size(); ++p)
      if (!std::isfinite(out_ptr_[b][p]))
        throw RunError("signal " + where + fb.block->outputs()[p].name + " became " +
                       (std::isnan(out_ptr_[b][p]) ? "NaN" : "infinite") +
                       " by t = " + std::to_string(k_ * dt_) + " s");
    for (size_t i = 0; i < fb.block->state_names().size(); ++i)
      if (!std::isfinite(x_ptr_[b][i]))
        throw RunError("state " + where + fb.block->state_names()[i] +
                       " became non-finite by t = " + std::to_string(k_ * dt_) + " s");
  }
}

#if defined(__SSE2__)
FlushSubnormals::FlushSubnormals() : saved_(_mm_getcsr()) {
  _mm_setcsr(static_cast<unsigned>(saved_) |
             0x8040);  // flush to zero (bit 15), denormals are zero (bit 6)
}
FlushSubnormals::~FlushSubnormals() { _mm_setcsr(static_cast<unsigned>(saved_)); }
#elif defined(__aarch64__)
FlushSubnormals::FlushSubnormals() {
  asm volatile("mrs %0, fpcr" : "=r"(saved_));
  const std::uint64_t flushing = saved_ | (std::uint64_t{1} << 24);  // FZ
  asm volatile("msr fpcr, %0" : : "r"(flushing));
}
FlushSubnormals::~FlushSubnormals() { asm volatile("msr fpcr, %0" : : "r"(saved_)); }
#else
FlushSubnormals::FlushSubnormals() = default;
FlushSubnormals::~FlushSubnormals() = default;
#endif

void RunModel(Model& model, Simulator& sim, const std::function<void(long)>& record,
              const std::function<void(long)>& progress) {
  const FlushSubnormals flush;
  sim.Reset();
  for (long k = 0; k < model.steps; ++k) {
    sim.Step();
    if (record) record(k);
    if ((k & 255) == 255) {
      sim.CheckFinite();
      if (progress) progress(k + 1);
    }
  }
  sim.CheckFinite();
}

}  // namespace e2e
