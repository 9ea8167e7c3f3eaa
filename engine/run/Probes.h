// The values a model's probes record at the step just run.
//
// A probed output is read where the step wrote it. A probed state is the
// state the step began from — x_k, from which that step's outputs were
// computed — so a state and the outputs it drives line up in time; after
// Step() the simulator itself already holds x_{k+1} (see Simulator.h).
#pragma once

#include <vector>

#include "engine/model/Model.h"
#include "engine/run/Simulator.h"

namespace e2e {

class ProbeValues {
 public:
  ProbeValues(const Model& model, Simulator& sim);
  ProbeValues(const ProbeValues&) = delete;
  ProbeValues& operator=(const ProbeValues&) = delete;

  // Before the first step to record (after Reset or Restore).
  void Begin();
  // After each step: the values become that step's.
  void Next();
  size_t size() const { return now_.size(); }
  double operator[](size_t i) const { return *now_[i]; }
  // Where each value is (for a row: engine/run/Sink.h); stable for the run.
  const double* const* at() const { return now_.data(); }
  // What the simulator holds now for probe i (for states: x_{k+1}), for
  // checking values before they are recorded.
  const double* live(size_t i) const { return live_[i]; }

 private:
  std::vector<const double*> now_, live_;
  std::vector<double> held_, pending_;
};

}  // namespace e2e
