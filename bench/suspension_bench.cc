// Interferometer-scale speed: N damped suspensions at 16384 Hz in the engine,
// against the same arithmetic written by hand.
//
// Each suspension is the SuspendedMirror box of boxes/suspension.xml — a
// RigidBody, OSEM sensor and input matrices, three damping filter banks of
// two second-order sections each, the output and coil matrices and the
// force sums — driven by white noise at its suspension point. The
// hand-written model uses the very matrices and sections the engine built
// (read back from its blocks), fixed-size Eigen for the mirror and plain
// arrays elsewhere, and is checked to give the same numbers.
//
// Both run with subnormal numbers flushed to zero, as `run` does (see
// engine/Simulator.h).
//
// Prints, for N = 1, 10, 100, 1000: ns per simulated step per suspension for
// both, their ratio, the real-time factor (simulated s per wall s), the
// memory the model takes, and the peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "bench/AllocationCounter.h"
#include "bench/DampedSuspension.h"
#include "bench/Interleaved.h"
#include "engine/compile/Capabilities.h"
#include "engine/compile/Fuse.h"
#include "engine/core/Streams.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Filter.h"
#include "primitives/Registry.h"
#include "primitives/RigidBody.h"
#include "primitives/support/Random.h"

namespace {

constexpr double kRate = 16384;

std::string DiagramFile(int n) {
  const std::string path = "/tmp/e2esim-bench-suspensions-" + std::to_string(n) + ".xml";
  std::ofstream f(path);
  f << "<diagram name=\"bench\" rate=\"16384\" duration=\"1\">\n"
       "<include file=\"suspension.xml\"/>\n"
    << "<param name=\"damper\" value='" << e2e::bench::kDamper << "'/>\n";
  for (int i = 0; i < n; ++i) {
    f << "<block name=\"g" << i << "\" type=\"WhiteNoise\"><param name=\"sigma\" value=\"1e-9\"/>"
      << "<param name=\"seed\" value=\"" << i << "\"/></block>\n"
      << e2e::bench::DampedSuspension("s" + std::to_string(i), "damper") << "<connect from=\"g" << i
      << ".out\" to=\"s" << i << ".x_sp\"/>\n";
  }
  f << "</diagram>\n";
  return path;
}

e2e::Model Build(int n) { return e2e::bench::LoadOneSecond(DiagramFile(n)); }

// ---- The same model by hand -------------------------------------------------

struct HandSuspension {
  Eigen::Matrix<double, 6, 6> ad;
  Eigen::Matrix<double, 6, 5> bd;
  Eigen::Matrix<double, 6, 1> x;
  double osem[12], input[16], output[16], coil[12];
  e2e::Section sections[3][2];
  double filter_state[3][4];
  double gain[3];
  double sigma;
  e2e::GaussianSource rng;
};

template <int R, int C>
inline void MatVec(const double* a, const double* in, double* out) {
  for (int i = 0; i < R; ++i, a += C) {
    double s = 0;
    for (int j = 0; j < C; ++j) s += a[j] * in[j];
    out[i] = s;
  }
}

inline double Bank(HandSuspension& h, int f, double u, double* v) {
  for (int j = 0; j < 2; ++j) {
    const e2e::Section& s = h.sections[f][j];
    v[j] = u;
    u = s.b0 * u + s.c0 * h.filter_state[f][2 * j] + s.c1 * h.filter_state[f][2 * j + 1];
  }
  return u * h.gain[f];
}

inline void BankUpdate(HandSuspension& h, int f, const double* v) {
  for (int j = 0; j < 2; ++j) {
    const e2e::Section& s = h.sections[f][j];
    double* x = &h.filter_state[f][2 * j];
    const double x1 = x[0], x2 = x[1];
    x[0] = x1 + x2;
    x[1] = x2 + (v[j] - s.d0 * x1 - s.d1 * x2);
  }
}

// One step; returns the mirror's x output.
inline double HandStep(HandSuspension& h) {
  const double y[3] = {h.x(0), h.x(1), h.x(2)};
  const double ground = h.sigma * h.rng.Next();
  double m[4], q[4], c[4], v[4], f[3], section_in[3][2];
  MatVec<4, 3>(h.osem, y, m);
  MatVec<4, 4>(h.input, m, q);
  for (int k = 0; k < 3; ++k) c[k] = Bank(h, k, q[k] + 0.0, section_in[k]);
  c[3] = 0;
  MatVec<4, 4>(h.output, c, v);
  MatVec<3, 4>(h.coil, v, f);
  for (int k = 0; k < 3; ++k) BankUpdate(h, k, section_in[k]);
  const Eigen::Matrix<double, 5, 1> u(ground, 0.0, (0.0 + f[0]) + 0.0, (0.0 + f[1]) + 0.0,
                                      (0.0 + f[2]) + 0.0);
  const Eigen::Matrix<double, 6, 1> next = h.ad * h.x + h.bd * u;
  h.x = next;
  return y[0];
}

// Reads the engine's constants back, so both run the same numbers.
std::vector<HandSuspension> HandFromModel(const e2e::Model& m, int n) {
  std::vector<HandSuspension> out(n);
  auto block = [&](const std::string& path) -> const e2e::Block& {
    return *m.blocks.at(m.FindBlock(path)).block;
  };
  auto copy = [](const e2e::Block& b, double* into) {
    const auto e = *e2e::MatrixForm(b);
    std::copy(e.begin(), e.end(), into);
  };
  for (int i = 0; i < n; ++i) {
    const std::string p = "s" + std::to_string(i) + ".";
    HandSuspension& h = out[i];
    const auto& rb = dynamic_cast<const e2e::RigidBody&>(block(p + "mirror"));
    h.ad = rb.Ad();
    h.bd = rb.Bd().leftCols<5>();
    std::uint64_t no_words[1];
    rb.Initialize({nullptr, nullptr, h.x.data(), no_words, nullptr, 0});
    copy(block(p + "osem.U"), h.osem);
    copy(block(p + "input.U4"), h.input);
    copy(block(p + "output.mU"), h.output);
    copy(block(p + "coils.f"), h.coil);
    const char* banks[3] = {"control.G1", "control.G2", "control.G3"};
    for (int k = 0; k < 3; ++k) {
      const auto& bank = dynamic_cast<const e2e::Filter&>(block(p + banks[k]));
      h.gain[k] = bank.gain();
      for (int j = 0; j < 2; ++j) h.sections[k][j] = bank.cascade().sections[j];
      std::fill(h.filter_state[k], h.filter_state[k] + 4, 0.0);
    }
    h.sigma = 1e-9;
    // The stream the engine gives block g<i> with run seed 0 (engine/core/Streams.h).
    h.rng.Seed(e2e::GeneratorSeed(e2e::BlockStream(0, "g" + std::to_string(i)),
                                  static_cast<std::uint64_t>(i)));
  }
  return out;
}

// The two agree: the mirror positions of every suspension over 3 s.
double CheckSameNumbers(bool fuse) {
  const int n = 3;
  e2e::Model m = Build(n);
  auto hand = HandFromModel(m, n);
  if (fuse) e2e::FuseLinearBlocks(m);
  e2e::Simulator sim(m);
  const e2e::FlushSubnormals flush;  // as `run` does
  std::vector<const double*> xs;
  for (int i = 0; i < n; ++i)
    xs.push_back(sim.Signal(*m.FindOutput("s" + std::to_string(i) + ".mirror.x")));
  double worst = 0, scale = 0;
  for (long k = 0; k < 3 * static_cast<long>(kRate); ++k) {
    sim.Step();
    for (int i = 0; i < n; ++i) {
      const double want = HandStep(hand[i]);
      worst = std::max(worst, std::fabs(*xs[i] - want));
      scale = std::max(scale, std::fabs(want));
    }
  }
  return worst / scale;
}

// state.range(1): 1 as `run` executes the model (fused);
// 0 without fusion, as `run` would execute a diagram in which
// nothing can be fused (every signal probed, say).
void BM_Engine(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const long before = e2e::bench::bytes.load();
  e2e::Model m = Build(n);
  if (state.range(1)) e2e::FuseLinearBlocks(m);
  e2e::Simulator sim(m);
  const long model_bytes = e2e::bench::bytes.load() - before;
  const e2e::FlushSubnormals flush;  // as `run` does
  for (auto _ : state) sim.Step();
  state.counters["ns_per_suspension_step"] = benchmark::Counter(
      1e-9 * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["realtime_factor"] =
      benchmark::Counter(1 / kRate, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["model_MiB"] = model_bytes / 1048576.0;
  state.counters["blocks"] = static_cast<double>(m.blocks.size());
}

void BM_Hand(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  e2e::Model m = Build(n);
  auto hand = HandFromModel(m, n);
  const e2e::FlushSubnormals flush;  // the same arithmetic mode as the engine's
  double sink = 0;
  for (auto _ : state) {
    for (auto& h : hand) sink += HandStep(h);
  }
  benchmark::DoNotOptimize(sink);
  state.counters["ns_per_suspension_step"] = benchmark::Counter(
      1e-9 * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["realtime_factor"] =
      benchmark::Counter(1 / kRate, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["model_MiB"] = n * sizeof(HandSuspension) / 1048576.0;
}

BENCHMARK(BM_Engine)->ArgsProduct({{1, 10, 100, 1000}, {0, 1}})->MinTime(1.0);
BENCHMARK(BM_Hand)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->MinTime(1.0);

// Collects the per-suspension figures to print the comparison at the end.
class Summary : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.benchmark_name();
      const bool engine = name.rfind("BM_Engine", 0) == 0;
      const size_t slash = name.find('/');
      const int n = std::stoi(name.substr(slash + 1));
      const bool fused = engine && name.substr(name.find('/', slash + 1) + 1, 1) == "1";
      auto& row = rows_[n];
      if (engine && !fused) {
        row.plain = r.counters.at("ns_per_suspension_step");
        continue;
      }
      (engine ? row.engine : row.hand) = r.counters.at("ns_per_suspension_step");
      (engine ? row.engine_rt : row.hand_rt) = r.counters.at("realtime_factor");
      (engine ? row.engine_mib : row.hand_mib) = r.counters.at("model_MiB");
    }
  }
  void Print(double agreement, double fused_agreement) const {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    std::printf("\nengine against hand-written C++ (16384 Hz; median where repeated)\n");
    std::printf("%6s %12s %12s %8s %12s %8s %10s %10s %10s %9s\n", "N", "engine", "hand", "ratio",
                "unfused", "ratio", "engine RTF", "hand RTF", "engine MiB", "hand MiB");
    for (const auto& [n, r] : rows_)
      std::printf("%6d %12.1f %12.1f %8.3f %12.1f %8.3f %10.2f %10.2f %10.2f %9.3f\n", n, r.engine,
                  r.hand, r.engine / r.hand, r.plain, r.plain / r.hand, r.engine_rt, r.hand_rt,
                  r.engine_mib, r.hand_mib);
    std::printf(
        "(ns per simulated step per suspension; engine: as `run` executes it, with "
        "load-time fusion; unfused: the diagram as drawn; RTF: simulated seconds per "
        "wall "
        "second)\npeak resident memory %.1f MiB; engine and hand-written mirror positions "
        "agree to %.1e relative (fused: %.1e)\n",
        u.ru_maxrss / 1024.0, agreement, fused_agreement);
  }

 private:
  struct Row {
    double engine = 0, hand = 0, plain = 0, engine_rt = 0, hand_rt = 0, engine_mib = 0,
           hand_mib = 0;
  };
  std::map<int, Row> rows_;
};

}  // namespace

int main(int argc, char** argv) {
  e2e::bench::InitializeInterleaved(argc, argv, 5);  // medians of 5, shuffled
  const double agreement = CheckSameNumbers(false), fused = CheckSameNumbers(true);
  if (!(agreement < 1e-12) || !(fused < 1e-12)) {
    std::fprintf(stderr, "the engine and the hand-written model disagree: %g (fused %g)\n",
                 agreement, fused);
    return 1;
  }
  Summary summary;
  benchmark::RunSpecifiedBenchmarks(&summary);
  summary.Print(agreement, fused);
  return 0;
}
