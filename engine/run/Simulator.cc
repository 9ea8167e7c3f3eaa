#include "engine/run/Simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/Error.h"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace e2e {

Simulator::Simulator(const Model& model)
    : model_(model), plan_(model, context_), dt_(1.0 / model.rate) {
  Reset();
}

void Simulator::Reset() {
  k_ = 0;
  plan_.Initialize();
}

void Simulator::ComputeOutputs() { plan_.Outputs({k_, k_ * dt_}); }

void Simulator::Advance() {
  plan_.Updates({k_, k_ * dt_});
  ++k_;
}

void Simulator::Step() {
  plan_.Step({k_, k_ * dt_});
  ++k_;
}

RunState Simulator::Save() const {
  RunState s;
  s.step = k_;
  s.x.assign(context_.x.begin(), context_.x.end() - 1);
  s.words.assign(context_.words.begin(), context_.words.end() - 1);
  return s;
}

void Simulator::Restore(const RunState& s) {
  if (s.x.size() + 1 != context_.x.size() || s.words.size() + 1 != context_.words.size())
    throw std::invalid_argument("a run state of another model (" + std::to_string(s.x.size()) +
                                " states, " + std::to_string(s.words.size()) + " words; this has " +
                                std::to_string(context_.x.size() - 1) + " and " +
                                std::to_string(context_.words.size() - 1) + ")");
  k_ = s.step;
  std::copy(s.x.begin(), s.x.end(), context_.x.begin());
  std::copy(s.words.begin(), s.words.end(), context_.words.begin());
}

void Simulator::CheckFinite() const {
  for (size_t b = 0; b < model_.blocks.size(); ++b) {
    const FlatBlock& fb = model_.blocks[b];
    // A fused block at the top level has an empty path and full port names.
    const std::string where = fb.path.empty() ? "" : fb.path + ".";
    for (size_t p = 0; p < fb.block->outputs().size(); ++p)
      if (!std::isfinite(Signal({static_cast<int>(b), static_cast<int>(p)})[0]))
        throw RunError("signal " + where + fb.block->outputs()[p].name + " became " +
                       (std::isnan(Signal({static_cast<int>(b), static_cast<int>(p)})[0])
                            ? "NaN"
                            : "infinite") +
                       " by t = " + std::to_string(k_ * dt_) + " s");
    for (size_t i = 0; i < fb.block->state_names().size(); ++i)
      if (!std::isfinite(context_.x[plan_.state_offset(static_cast<int>(b)) + i]))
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

void RunModel(const Model& model, Simulator& sim, const std::function<void(long)>& record,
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
