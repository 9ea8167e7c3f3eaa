#include "engine/run/Simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/compile/Batch.h"
#include "engine/core/Error.h"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace e2e {

Simulator::Simulator(const Model& model)
    : model_(model), plan_(model, context_), dt_(1.0 / model.rate) {
  // Found by path and type: a batch may have the path of an instance, an
  // optical network that of the box holding it.
  for (const Event& e : model.events)
    for (const auto& [path, index] : e.changed) {
      const std::string& type = e.model->blocks[index].type;
      if (event_blocks_.count(path + '\n' + type)) continue;
      int b = 0;
      while (b < static_cast<int>(model.blocks.size()) &&
             (model.blocks[b].path != path || model.blocks[b].type != type))
        ++b;
      if (b == static_cast<int>(model.blocks.size()))
        throw std::logic_error("internal: the block '" + path +
                               "' an event changes was compiled away");
      event_blocks_[path + '\n' + type] = b;
    }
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

void Simulator::Apply(const Event& event) {
  for (const auto& [path, index] : event.changed)
    plan_.Replace(event_blocks_.at(path + '\n' + event.model->blocks[index].type),
                  *event.model->blocks[index].block);
  changed_ = changed_ || !event.changed.empty();
}

void Simulator::Reset(std::uint64_t seed) {
  if (changed_)
    for (const auto& [path, b] : event_blocks_) plan_.Replace(b, *model_.blocks[b].block);
  changed_ = false;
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

}  // namespace e2e
