// Google Benchmark's flags for benchmarks whose ratios are the result:
// medians of `repetitions`, the repetitions of every benchmark of the
// program shuffled together (on a shared machine the speed drifts over a
// run; timing one case after the other would put the drift into the
// ratio). Flags given on the command line come after these and win.
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace e2e::bench {

inline void InitializeInterleaved(int argc, char** argv, int repetitions) {
  static std::vector<std::string> defaults;
  defaults = {"--benchmark_repetitions=" + std::to_string(repetitions),
              "--benchmark_enable_random_interleaving=true",
              "--benchmark_report_aggregates_only=true"};
  static std::vector<char*> args;
  args = {argv[0]};
  for (std::string& d : defaults) args.push_back(d.data());
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
}

}  // namespace e2e::bench
