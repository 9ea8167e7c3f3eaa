// Filter throughput: ns per second-order section per sample, for cascades of
// 1 to 10 sections (a CDS filter bank with every FM engaged).
#include <benchmark/benchmark.h>

#include <vector>

#include "primitives/support/FilterDesign.h"

namespace {

void BM_FilterSections(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  e2e::AnalogZpk zpk;
  for (int j = 0; j < n; ++j) {
    const double f = 0.1 * (j + 1);
    zpk.poles.push_back({-2 * M_PI * f * 0.1, 2 * M_PI * f});
    zpk.poles.push_back({-2 * M_PI * f * 0.1, -2 * M_PI * f});
    zpk.zeros.push_back({-2 * M_PI * f * 2, 0});
  }
  const e2e::Cascade c = e2e::Bilinear(zpk, 16384);
  std::vector<double> x(2 * c.sections.size(), 0.0);
  double u = 1, y = 0;
  for (auto _ : state) {
    y = e2e::RunAndCommitSections(c.sections.data(), static_cast<int>(c.sections.size()), u,
                                  x.data());
    u = -u;
    benchmark::DoNotOptimize(y);
  }
  state.counters["time_per_section_sample"] = benchmark::Counter(
      static_cast<double>(c.sections.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FilterSections)->Arg(1)->Arg(2)->Arg(4)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
