#include "engine/compile/Compile.h"

#include <stdexcept>

#include "engine/compile/Fuse.h"
#include "engine/core/Error.h"
#include "engine/model/Scheduler.h"

namespace e2e {

CompileOptions::Batching ParseBatching(const std::string& text) {
  if (text == "exact") return CompileOptions::Batching::kExact;
  if (text == "fast") return CompileOptions::Batching::kFast;
  if (text == "off") return CompileOptions::Batching::kOff;
  throw std::invalid_argument("batch must be 'exact', 'fast' or 'off', not '" + text + "'");
}

Program Compile(Model&& source, const CompileOptions& options) {
  Program program(std::move(source));
  Model& model = program.model_;
  if (!options.probes.empty()) {
    try {
      AddProbes(model, options.probes);
    } catch (const std::invalid_argument& e) {
      // AddProbes says "PATTERN: why": the pattern is the setting's.
      const std::string what = e.what();
      const size_t colon = what.find(": ");
      if (colon == std::string::npos) throw DiagramError(AtSetting(options.probe_setting), what);
      throw DiagramError(AtSetting(options.probe_setting + " " + what.substr(0, colon)),
                         what.substr(colon + 2));
    }
    // A probe may read an output that nothing read before: ordered anew.
    model.order = ScheduleOrder(model);
  }
  // Named as drawn, before fusion moves them.
  for (Probe& p : model.probes) {
    if (!p.channel.empty()) continue;
    p.unit = model.ProbeUnit(p);
    p.channel = model.ProbeTarget(p);
  }
  CompileReport& report = program.report_;
  if (options.fuse) report.fused = FuseLinearBlocks(model);
  if (options.batching != CompileOptions::Batching::kOff) {
    LaneOptions lanes;
    lanes.fma = options.batching == CompileOptions::Batching::kFast;
    report.batches = BatchInstances(model, lanes);
  }
  return program;
}

}  // namespace e2e
