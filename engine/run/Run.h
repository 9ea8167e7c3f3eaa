// The one run call: a program (engine/compile/Compile.h) for its whole
// span, its probes' rows handed to sinks (engine/run/Sink.h).
//
// The run starts from Reset() (the model's seed, or `seed`), then from
// `start` when given (a state Save() gave: the diagram at rest,
// engine/analysis/Rest.h). Subnormal numbers are flushed while it runs
// (Simulator.h, FlushSubnormals). A NaN or infinity anywhere stops it with
// a RunError that names the first signal or state that had one and its
// step; no sink ever sees a probed value that is not finite (probed values
// are checked every step, everything else every 256 steps).
//
// `stop` is polled before the first step and every 4096 steps: when it
// says true the run ends there (the rows written are those of the steps
// before) and the outcome says so; the sinks are not finished — the front
// end decides whether a partial result is kept. `progress(k)` is called
// every 256 steps with the steps done.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "engine/compile/Compile.h"
#include "engine/core/Context.h"
#include "engine/run/Sink.h"

namespace e2e {

class Simulator;

struct RunControl {
  std::optional<std::uint64_t> seed;
  const RunState* start = nullptr;
  std::function<bool()> stop;
  std::function<void(long)> progress;
};

struct RunOutcome {
  bool stopped = false;
  long steps = 0;  // steps run and recorded: a stopped run's next step
};

// `sim` must be a simulator of `program` (Simulator(program, threads)).
RunOutcome Run(const Program& program, Simulator& sim, const std::vector<Sink*>& sinks,
               const RunControl& control = {});

}  // namespace e2e
