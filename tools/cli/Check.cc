// e2esim check: load and schedule; print the execution order and warnings.
#include <fmt/format.h>

#include "engine/compile/Compile.h"
#include "engine/diagram/Diagram.h"
#include "primitives/Registry.h"
#include "tools/cli/Common.h"

namespace e2e {

int CheckCommand(const std::string& diagram, const std::vector<std::string>& sets) {
  ModelOptions options;
  options.sets = ParseSets(sets);
  options.need_duration = false;
  const Model m = LoadWithStandardPrimitives(diagram, options);
  fmt::print("{}: {} blocks, rate {} Hz, duration {} s ({} steps)\n", m.name, m.blocks.size(),
             m.rate, m.duration, m.steps);
  fmt::print("execution order:\n");
  int i = 0;
  for (int b : m.order) {
    const FlatBlock& fb = m.blocks[b];
    fmt::print("  {:4}  {:<32} {:<14}{}\n", ++i, fb.path, fb.type,
               fb.block->HasFeedthrough() ? "" : "  (no feedthrough)");
  }
  if (!m.groups.empty()) {
    // engine/model/Continuous.h: each stepped as one continuous system.
    fmt::print("continuous groups:\n");
    for (const ContinuousGroupInfo& g : m.groups) {
      std::string members;
      for (const std::string& b : g.members) members += (members.empty() ? "" : ", ") + b;
      fmt::print("  {:<32} {} states, {}: {}\n", g.path.empty() ? "(top level)" : g.path, g.states,
                 g.linear ? "linear, exact hold"
                          : fmt::format("nonlinear, rk4 with {} sub-steps", m.integrator.substeps),
                 members);
    }
  }
  if (!m.probes.empty()) {
    fmt::print("probes:\n");
    for (const Probe& p : m.probes)
      fmt::print("  {:<20} {}{}\n", p.name, m.ProbeTarget(p),
                 p.every > 1
                     ? fmt::format(p.filtered ? "  decimated by {} (filtered, engine/run/Daq.h)"
                                              : "  every {}",
                                   p.every)
                     : "");
  }
  // What `run` makes of it: the box instances it steps together as lanes
  // (engine/compile/Batch.h), and the boxes of several instances that stay
  // one by one, with the reason.
  const Program program = Compile(m, {});
  const BatchReport& batches = program.report().batches;
  if (!batches.batched.empty() || !batches.scalar.empty()) {
    fmt::print("run batches:\n");
    for (const auto& g : batches.batched)
      fmt::print("  {} instances of {} as lanes of one block ({} blocks each after fusion)\n",
                 g.instances, g.box, g.blocks);
    for (const auto& [box, why] : batches.scalar) fmt::print("  {} one by one: {}\n", box, why);
  }
  PrintWarnings(m);
  return 0;
}

}  // namespace e2e
