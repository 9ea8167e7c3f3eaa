#include "engine/run/Simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/compile/Batch.h"
#include "engine/core/Error.h"
#include "engine/run/Probes.h"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace e2e {

Simulator::Simulator(const Model& model)
    : model_(model), plan_(model, context_), dt_(1.0 / model.rate) {
  Reset();
}

Simulator::Simulator(const Model& model, int threads) : Simulator(model) {
  if (threads > 1) {
    team_ = std::make_unique<LaneTeam>(threads);
    UseTeam(plan_.copies(), team_.get());
  }
}

Simulator::~Simulator() = default;

void Simulator::Reset() { Reset(model_.seed); }

void Simulator::Apply(const Model& changed) {
  for (size_t b = 0; b < changed.blocks.size(); ++b)
    plan_.Replace(static_cast<int>(b), *changed.blocks[b].block);
  changed_ = &changed != &model_;
}

void Simulator::Reset(std::uint64_t seed) {
  if (changed_) Apply(model_);
  k_ = 0;
  plan_.Initialize(seed);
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
  Save(&s);
  return s;
}

void Simulator::Save(RunState* s) const {
  s->step = k_;
  s->x.assign(context_.x.begin(), context_.x.end() - 1);
  s->words.assign(context_.words.begin(), context_.words.end() - 1);
  // With several rates a slow block's outputs hold between its steps: they
  // are part of what the run carries.
  if (plan_.multirate())
    s->held.assign(context_.signals.begin(), context_.signals.end() - 1);
  else
    s->held.clear();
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
  if (s.held.size() + 1 == context_.signals.size())
    std::copy(s.held.begin(), s.held.end(), context_.signals.begin());
}

std::string Simulator::FirstNonFinite() const {
  const double t = k_ * dt_;
  const std::string when =
      fmt::format("at t = {:g} s (step {})", (k_ > 0 ? k_ - 1 : 0) * dt_, k_ > 0 ? k_ - 1 : 0);
  for (int b : model_.order) {
    const FlatBlock& fb = model_.blocks[b];
    // A fused block at the top level has an empty path and full port names.
    const std::string where = fb.path.empty() ? "" : fb.path + ".";
    for (size_t p = 0; p < fb.block->outputs().size(); ++p) {
      const double v = *Signal({b, static_cast<int>(p)});
      if (!std::isfinite(v))
        return "signal " + where + fb.block->outputs()[p].name + " became " +
               (std::isnan(v) ? "NaN " : "infinite ") + when;
    }
  }
  for (int b : model_.order) {
    const FlatBlock& fb = model_.blocks[b];
    const std::string where = fb.path.empty() ? "" : fb.path + ".";
    for (size_t i = 0; i < fb.block->state_names().size(); ++i)
      if (!std::isfinite(context_.x[plan_.state_offset(b) + i]))
        return "state " + where + fb.block->state_names()[i] +
               " became non-finite by t = " + fmt::format("{:g}", t) + " s (step " +
               std::to_string(k_) + ")";
  }
  return "";
}

void Simulator::CheckFinite() const {
  const std::string bad = FirstNonFinite();
  if (!bad.empty()) throw RunError(bad);
}

bool Simulator::AllFinite() const {
  // Any NaN or infinity makes the sum NaN; four sums keep the loop vectorizable.
  double s[4] = {0, 0, 0, 0};
  auto add = [&s](const std::vector<double>& v) {
    const size_t n = v.size() & ~size_t{3};
    for (size_t i = 0; i < n; i += 4)
      for (int j = 0; j < 4; ++j) s[j] += v[i + j] * 0.0;
    for (size_t i = n; i < v.size(); ++i) s[0] += v[i] * 0.0;
  };
  add(context_.signals);
  add(context_.x);
  return s[0] + s[1] + s[2] + s[3] == 0.0;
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
              const std::function<void(long)>& progress, ProbeValues* values,
              std::optional<std::uint64_t> seed, const RunState* start) {
  const FlushSubnormals flush;
  if (seed)
    sim.Reset(*seed);
  else
    sim.Reset();
  if (start) sim.Restore(*start);
  // The probed values are checked every step, before they are recorded;
  // everything else every 256 steps, from a saved state. When a check fails,
  // the run goes back to that state and steps one at a time to name the
  // first signal that went wrong, and the step.
  std::vector<const double*> probed;
  for (const Probe& p : model.probes)
    probed.push_back(p.is_state() ? sim.State(p.signal.block) + p.state : sim.Signal(p.signal));
  if (values) values->Begin();
  RunState checkpoint;
  sim.Save(&checkpoint);
  size_t next_event = 0;
  auto fail = [&]() {
    sim.Restore(checkpoint);
    while (sim.step() < model.steps) {
      sim.Step();
      sim.CheckFinite();
    }
    throw RunError("a value became non-finite, but stepping again did not reproduce it");
  };
  for (long k = 0; k < model.steps; ++k) {
    if (next_event < model.events.size() && model.events[next_event].step == k) {
      while (next_event < model.events.size() && model.events[next_event].step == k)
        sim.Apply(*model.events[next_event++].model);
      sim.Save(&checkpoint);  // a failure is looked for with these blocks
    }
    sim.Step();
    for (const double* v : probed)
      if (!std::isfinite(*v)) fail();
    if (values) values->Next();
    if (record) record(k);
    if ((k & 255) == 255) {
      if (!sim.AllFinite()) fail();
      sim.Save(&checkpoint);
      if (progress) progress(k + 1);
    }
  }
  if (!sim.AllFinite()) fail();
}

}  // namespace e2e
