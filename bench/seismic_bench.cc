// SeismicNoise: the cost per sample of the running generator, and the time
// and accuracy of its design, for the targets of the tests.
#include <benchmark/benchmark.h>

#include <chrono>

#include "primitives/Filter.h"
#include "primitives/support/AsdTarget.h"
#include "primitives/support/NoiseShaping.h"
#include "primitives/support/Random.h"

namespace {

e2e::AsdTarget Target(int which) {
  switch (which) {
    case 0:
      return e2e::AsdTarget::Peterson("NLNM");
    case 1:
      return e2e::AsdTarget::Peterson("NHNM");
    default:
      return e2e::AsdTarget::FromPoints({{0.01, 1e-4}, {100, 1e-12}});
  }
}
const char* kNames[] = {"NLNM", "NHNM", "f^-2"};

void BM_SeismicSample(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(1));
  const e2e::AsdTarget t = Target(static_cast<int>(state.range(0)));
  const auto t0 = std::chrono::steady_clock::now();
  const e2e::ShapingFilter f = e2e::DesignShapingFilter([&](double x) { return t(x); }, rate, 1e-3);
  const double design_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> x(2 * f.cascade.sections.size(), 0.0);
  e2e::GaussianSource rng(1);
  for (auto _ : state) {
    const double y = e2e::RunAndCommitSections(f.cascade.sections.data(),
                                               static_cast<int>(f.cascade.sections.size()),
                                               rng.Next(), x.data());
    benchmark::DoNotOptimize(y);
  }
  state.SetLabel(kNames[state.range(0)]);
  state.counters["sections"] = static_cast<double>(f.cascade.sections.size());
  state.counters["design_error_dB"] = f.max_error_db;
  state.counters["design_ms"] = design_ms;
}
BENCHMARK(BM_SeismicSample)->Args({0, 16384})->Args({1, 16384})->Args({2, 16384})->Args({0, 2048});

}  // namespace

BENCHMARK_MAIN();
