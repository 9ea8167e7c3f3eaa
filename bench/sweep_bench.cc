// What a sweep costs beyond its members' simulations, and how it scales on
// threads (docs/sweeps.md). Prints figures; medians of REPEAT runs:
//
//   build/bench/sweep_bench [REPEAT]
//
// 1. Scaling: 16 members of examples/seismic_sos.xml's damped SOS at
//    16384 Hz on seismic noise, 8 s each, --reduce asd, on 1 and 2 threads:
//    members per second and their ratio (the goal: ≥ 1.8 on 2 cores).
// 2. Overhead: 1000 members of 0.05 s (820 steps) each, --reduce rms,
//    written to an HDF5 file, on one thread, against the same 1000 runs
//    stepped by hand on one simulator (reseeded, probes recorded, the RMS
//    taken): (sweep − by hand) / 1000 per member (the goal: < 5 ms).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/compile/Compile.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "engine/sweep/Sweep.h"
#include "engine/sweep/SweepFile.h"
#include "primitives/Registry.h"

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

e2e::SweepDefinition Definition(double duration, long seeds, e2e::Reduce reduce) {
  e2e::SweepDefinition d;
  d.diagram = E2ESIM_SOURCE_DIR "/examples/seismic_sos.xml";
  d.rate = 16384;
  d.duration = duration;
  d.seeds = seeds;
  d.reduce = reduce;
  d.welch.segment = 16384;
  d.axes = {e2e::ParseSweepAxis("sus.g_x=1,2")};
  return d;
}

// Seconds for a sweep of `d` on `threads` threads, its results written to `file` (or kept).
double Sweep(const e2e::SweepDefinition& d, int threads, const std::string& file) {
  const auto t0 = Clock::now();
  e2e::SweepRunner runner(d, e2e::StandardPrimitives());
  std::vector<long> all(d.members());
  for (long m = 0; m < d.members(); ++m) all[m] = m;
  if (file.empty()) {
    long ok = 0;
    e2e::RunMembers(runner, all, threads, [&](e2e::MemberResult&& r) { ok += r.ok; });
    if (ok != d.members()) std::abort();
  } else {
    e2e::SweepFile out(file, d, runner.probes(), false);
    e2e::RunMembers(runner, all, threads, [&](e2e::MemberResult&& r) { out.Write(r); });
    out.Finish("complete");
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The same members stepped by hand: one model per setting, one simulator,
// reseeded for each member, the probes recorded and their RMS taken.
double ByHand(const e2e::SweepDefinition& d) {
  const auto t0 = Clock::now();
  double sink = 0;
  for (long s = 0; s < d.settings(); ++s) {
    e2e::ModelOptions o;
    o.sets["sus.g_x"] = d.Setting(s)[0];
    o.rate = d.rate;
    o.duration = d.duration;
    const e2e::Program program =
        e2e::Compile(e2e::LoadModel(d.diagram, e2e::StandardPrimitives(), o), {});
    e2e::Simulator sim(program);
    for (long j = 0; j < d.seeds; ++j) {
      e2e::MemorySink memory(program);
      e2e::RunControl control;
      control.seed = d.SeedOf(s * d.seeds + j);
      e2e::Run(program, sim, {&memory}, control);
      for (const auto& x : memory.series()) {
        double q = 0;
        for (double v : x) q += v * v;
        sink += std::sqrt(q / x.size());
      }
    }
  }
  if (!(sink > 0)) std::abort();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeat = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const auto scaling = Definition(8, 8, e2e::Reduce::kAsd);
  std::vector<double> one, two;
  for (int r = 0; r < repeat; ++r) {
    one.push_back(Sweep(scaling, 1, ""));
    two.push_back(Sweep(scaling, 2, ""));
  }
  const double m = static_cast<double>(scaling.members());
  std::printf("scaling: %ld members of %g s at %g Hz (--reduce asd), median of %d\n",
              scaling.members(), *scaling.duration, *scaling.rate, repeat);
  std::printf("  1 thread:  %.3f s  %.2f members/s\n", Median(one), m / Median(one));
  std::printf("  2 threads: %.3f s  %.2f members/s  (%.2fx)\n", Median(two), m / Median(two),
              Median(one) / Median(two));

  const auto small = Definition(0.05, 500, e2e::Reduce::kRms);
  const std::string file =
      (std::filesystem::temp_directory_path() / "e2esim_sweep_bench.h5").string();
  std::vector<double> sweep, hand;
  for (int r = 0; r < repeat; ++r) {
    sweep.push_back(Sweep(small, 1, file));
    hand.push_back(ByHand(small));
  }
  std::filesystem::remove(file);
  const double per = (Median(sweep) - Median(hand)) / small.members();
  std::printf("overhead: %ld members of %g s (--reduce rms, HDF5), one thread, median of %d\n",
              small.members(), *small.duration, repeat);
  std::printf("  sweep %.3f s, by hand %.3f s: %.3f ms per member beyond its simulation\n",
              Median(sweep), Median(hand), 1e3 * per);
  return 0;
}
