#include "engine/run/Run.h"

#include <cmath>

#include "engine/core/Error.h"
#include "engine/run/Daq.h"
#include "engine/run/Probes.h"
#include "engine/run/Simulator.h"

namespace e2e {

namespace {

// Which probes record at each step, and where their values are: probe i records at k when k is its
// next multiple of every_i (kept, so that a step costs one comparison per probe, not a division).
class Recording {
 public:
  Recording(const Program& program, const ProbeValues& values) : values_(values) {
    for (const Probe& p : program.probes()) every_.push_back(p.every);
    next_.assign(every_.size(), 0);
    records_.assign(every_.size(), 0);
    // A probe decimated as a DAQ channel reads its filter's output (Daq.h).
    at_.assign(values.at(), values.at() + every_.size());
    filtered_out_.reserve(every_.size());
    for (size_t i = 0; i < every_.size(); ++i)
      if (program.probes()[i].filtered) {
        daq_.emplace_back(program.probes()[i].every, program.rate());
        daq_probe_.push_back(i);
        filtered_out_.push_back(0.0);
        at_[i] = &filtered_out_.back();
      }
    row_.at = at_.data();
    row_.records = records_.data();
    dt_ = 1.0 / program.rate();
    every_step_ = !every_.empty();
    for (long e : every_) every_step_ &= e == 1;
    if (every_step_) records_.assign(every_.size(), 1);
    row_.all = every_step_;
  }
  // The row of step k, or nullptr when no probe records at it.
  const Row* At(long k) {
    for (size_t j = 0; j < daq_.size(); ++j) {
      const double x = values_[daq_probe_[j]];
      if (k == 0) daq_[j].Start(x);
      filtered_out_[j] = daq_[j].Step(x);
    }
    if (every_step_) {  // the common case: every probe, every step
      row_.k = k;
      row_.t = static_cast<double>(k) * dt_;
      return &row_;
    }
    bool any = every_.empty(), all = true;
    for (size_t i = 0; i < every_.size(); ++i) {
      const bool now = k == next_[i];
      if (now) next_[i] += every_[i];
      records_[i] = now;
      any |= now;
      all &= now;
    }
    if (!any) return nullptr;
    row_.k = k;
    row_.t = static_cast<double>(k) * dt_;
    row_.all = all;
    return &row_;
  }

 private:
  const ProbeValues& values_;
  std::vector<long> every_, next_;
  std::vector<unsigned char> records_;
  std::vector<const double*> at_;
  std::vector<DaqFilter> daq_;
  std::vector<size_t> daq_probe_;
  std::vector<double> filtered_out_;  // never reallocated: at_ points into it
  Row row_;
  double dt_ = 0;
  bool every_step_ = false;
};

}  // namespace

RunOutcome Run(const Program& program, Simulator& sim, const std::vector<Sink*>& sinks,
               const RunControl& control) {
  const Model& model = program.model();
  const FlushSubnormals flush;
  if (control.seed)
    sim.Reset(*control.seed);
  else
    sim.Reset();
  if (control.start) sim.Restore(*control.start);
  // The probed values are checked every step, before they are recorded;
  // everything else every 256 steps, from a saved state. When a check fails,
  // the run goes back to that state and steps one at a time to name the
  // first signal that went wrong, and the step.
  std::vector<const double*> probed;
  for (const Probe& p : model.probes)
    probed.push_back(p.is_state() ? sim.State(p.signal.block) + p.state : sim.Signal(p.signal));
  ProbeValues values(model, sim);
  Recording recording(program, values);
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
    if ((k & 4095) == 0 && control.stop && control.stop()) return {true, k};
    if (next_event < model.events.size() && model.events[next_event].step == k) {
      while (next_event < model.events.size() && model.events[next_event].step == k)
        sim.Apply(model.events[next_event++]);
      sim.Save(&checkpoint);  // a failure is looked for with these blocks
    }
    sim.Step();
    for (const double* v : probed)
      if (!std::isfinite(*v)) fail();
    values.Next();
    if (const Row* row = recording.At(k))
      for (Sink* s : sinks) s->Write(*row);
    if ((k & 255) == 255) {
      if (!sim.AllFinite()) fail();
      sim.Save(&checkpoint);
      if (control.progress) control.progress(k + 1);
    }
  }
  if (!sim.AllFinite()) fail();
  return {false, model.steps};
}

}  // namespace e2e
