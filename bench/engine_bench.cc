// The engine's own overhead: a generated diagram of simple blocks with
// feedback through Delays. Reports time per block-step and heap allocations
// per step (the goal: ≤ 10 ns per block-step, no allocation).
//
// Each cell is  sum = in + 0.5·delay(sum)  with `in` the previous cell's
// output, so the diagram is one long feedthrough chain closed by Delays.
#include <benchmark/benchmark.h>

#include "bench/AllocationCounter.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Registry.h"

namespace {

e2e::Diagram ChainOfCells(int cells) {
  e2e::Diagram d;
  d.top.name = "chain";
  d.top.dir = ".";
  auto block = [&](std::string name, std::string type,
                   std::vector<std::pair<std::string, std::string>> params) {
    e2e::BlockDef b{std::move(name), std::move(type), {}, {"bench", 1}, ".", ""};
    for (auto& [k, v] : params) b.params.push_back({k, v, {"bench", 1}, {}});
    d.top.blocks.push_back(std::move(b));
  };
  auto connect = [&](std::string from, std::string to) {
    d.top.connects.push_back({std::move(from), std::move(to), {"bench", 1}});
  };
  block("src", "Sine", {{"frequency", "1"}});
  std::string prev = "src.out";
  for (int i = 0; i < cells; ++i) {
    const std::string c = "c" + std::to_string(i);
    block(c + "_sum", "Sum", {});
    block(c + "_z", "Delay", {});
    block(c + "_g", "Gain", {{"k", "0.5"}});
    connect(prev, c + "_sum.in1");
    connect(c + "_g.out", c + "_sum.in2");
    connect(c + "_sum.out", c + "_z.in");
    connect(c + "_z.out", c + "_g.in");
    prev = c + "_sum.out";
  }
  return d;
}

void BM_EngineBlockStep(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  e2e::ModelOptions options;
  options.rate = 16384;
  options.duration = 1;
  e2e::Model model =
      e2e::BuildModel(ChainOfCells(cells), "bench", e2e::StandardPrimitives(), options);
  e2e::Simulator sim(model);
  const long before = e2e::bench::allocations.load();
  long steps = 0;
  for (auto _ : state) {
    sim.Step();
    ++steps;
  }
  const long allocs = e2e::bench::allocations.load() - before;
  const double blocks = static_cast<double>(model.blocks.size());
  state.counters["blocks"] = blocks;
  state.counters["time_per_block_step"] = benchmark::Counter(
      blocks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_step"] = static_cast<double>(allocs) / std::max(1L, steps);
}
BENCHMARK(BM_EngineBlockStep)->Arg(333)->Arg(1000)->Arg(3333);

}  // namespace

BENCHMARK_MAIN();
