// Batches and threads (engine/compile/Batch.h): N seismically driven damped
// suspensions at 16384 Hz, the engine against the same arithmetic written
// tightly by hand. One command prints the whole table:
//
//   build/bench/batch_bench [N ...]        (default 1 10 100 1000 10000)
//   build/bench/batch_bench --scale [N] [RUNS]   (default 10000 5: see Scale)
//
// Each suspension is a box of a WhiteNoise (its suspension point) and the
// SuspendedMirror of boxes/suspension.xml (RigidBody, OSEM sensors, input
// matrix, three damping filter modules of two sections, output and coil
// matrices): per step one Gaussian sample and about 115 multiply-adds once
// the matrices are folded.
//
// Columns, ns per suspension-step (median of 5, the configurations of one N
// interleaved) and the real-time factor RTF (simulated s per wall s):
//   scalar     the engine as `run --batch off` runs it (fused, one block call each)
//   batched    `run` (exact: the scalar engine's numbers)
//   fast       `run --batch fast` (fused multiply-adds)
//   2 threads  `run --threads 2` (exact)
//   2t fast    `run --threads 2 --batch fast`
//   hand       a tight scalar loop: sensor and input matrices folded into one
//              3×3, output and coil matrices into another, only the mirror's
//              driven inputs applied, sections as the engine's
//   hand SIMD  the same across suspensions with AVX2 and FMA
//              (constants broadcast): what the hardware allows
//   arith      hand SIMD without the noise: the arithmetic alone
//   h AVX512   hand SIMD with AVX-512 (8 lanes per vector), where the machine
//   arith512   has it, with and without the noise
// the ratios batched/hand and fast/hand, and the memory of the engine's
// model (batched) per suspension.
//
// Every configuration is checked first: batched and 2 threads equal the
// scalar engine bit for bit, fast and the hand-written loops agree to 1e-12.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bench/AllocationCounter.h"
#include "bench/DampedSuspension.h"
#include "engine/compile/Batch.h"
#include "engine/compile/Capabilities.h"
#include "engine/compile/Fuse.h"
#include "engine/core/Streams.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Filter.h"
#include "primitives/Registry.h"
#include "primitives/RigidBody.h"
#include "primitives/support/Random.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace {

constexpr double kRate = 16384;

std::string DiagramFile(int n) {
  const std::string path = "/tmp/e2esim-batch-bench-" + std::to_string(n) + ".xml";
  std::ofstream f(path);
  f << "<diagram name=\"bench\" rate=\"16384\" duration=\"1\">\n"
       "<include file=\"suspension.xml\"/>\n"
       "<box name=\"Driven\"><param name=\"seed\" value=\"0\"/><output name=\"x\"/>\n"
       "<block name=\"ground\" type=\"WhiteNoise\"><param name=\"sigma\" value=\"1e-9\"/>"
       "<param name=\"seed\" value=\"seed\"/></block>\n"
    << e2e::bench::DampedSuspension("sus", e2e::bench::kDamper)
    << "<connect from=\"ground.out\" to=\"sus.x_sp\"/><connect from=\"sus.x\" to=\"x\"/></box>\n";
  for (int i = 0; i < n; ++i)
    f << "<block name=\"s" << i << "\" type=\"Driven\"><param name=\"seed\" value=\"" << i
      << "\"/></block>\n";
  f << "</diagram>\n";
  return path;
}

e2e::Model Build(int n) { return e2e::bench::LoadOneSecond(DiagramFile(n)); }

// ---- By hand ---------------------------------------------------------------------

// The constants of one suspension, read back from the engine's blocks (as
// drawn), folded.
struct Folded {
  double ad[36], bd[30];  // row-major
  double sense[9];        // (x, pitch, yaw) → controller inputs x1..x3: input·osem
  double drive[9];        // channels C1..C3 → forces f1..f3: coil·output
  e2e::Section sections[3][2];
  double gain[3];
  double sigma;
};

Folded FoldedFromModel(const e2e::Model& m, const std::string& p) {
  auto block = [&](const std::string& path) -> const e2e::Block& {
    return *m.blocks.at(m.FindBlock(p + path)).block;
  };
  Folded k{};
  const auto& rb = dynamic_cast<const e2e::RigidBody&>(block("sus.mirror"));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) k.ad[6 * i + j] = rb.Ad()(i, j);
    for (int j = 0; j < 5; ++j) k.bd[5 * i + j] = rb.Bd()(i, j);
  }
  const auto osem = *e2e::MatrixForm(block("sus.osem.U"));       // 4×3
  const auto input = *e2e::MatrixForm(block("sus.input.U4"));    // 4×4
  const auto output = *e2e::MatrixForm(block("sus.output.mU"));  // 4×4
  const auto coil = *e2e::MatrixForm(block("sus.coils.f"));      // 3×4
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0, d = 0;
      for (int q = 0; q < 4; ++q) {
        s += input[4 * i + q] * osem[3 * q + j];
        d += coil[4 * i + q] * output[4 * q + j];
      }
      k.sense[3 * i + j] = s;
      k.drive[3 * i + j] = d;
    }
  const char* banks[3] = {"sus.control.G1", "sus.control.G2", "sus.control.G3"};
  for (int c = 0; c < 3; ++c) {
    const auto& bank = dynamic_cast<const e2e::Filter&>(block(banks[c]));
    k.gain[c] = bank.gain();
    for (int j = 0; j < 2; ++j) k.sections[c][j] = bank.cascade().sections[j];
  }
  k.sigma = 1e-9;
  return k;
}

std::uint64_t GroundSeed(int i) {  // the stream the engine gives s<i>.ground with run seed 0
  return e2e::GeneratorSeed(e2e::BlockStream(0, "s" + std::to_string(i) + ".ground"),
                            static_cast<std::uint64_t>(i));
}

struct HandState {
  double x[6];
  double filter[3][4];
  std::uint64_t words[e2e::kGaussianWords];
};

// The tight scalar loop: one suspension-step; returns the mirror's x.
inline double TightStep(const Folded& k, HandState& h) {
  const double y0 = h.x[0], y1 = h.x[1], y2 = h.x[2];
  const double ground = k.sigma * e2e::NextGaussian(h.words);
  double f[3], c[3];
  for (int ch = 0; ch < 3; ++ch) {
    double u = k.sense[3 * ch] * y0 + k.sense[3 * ch + 1] * y1 + k.sense[3 * ch + 2] * y2;
    double* s = h.filter[ch];
    for (int j = 0; j < 2; ++j, s += 2) {
      const e2e::Section& q = k.sections[ch][j];
      const double x1 = s[0], x2 = s[1];
      const double out = q.b0 * u + q.c0 * x1 + q.c1 * x2;
      s[0] = x1 + x2;
      s[1] = x2 + (u - q.d0 * x1 - q.d1 * x2);
      u = out;
    }
    c[ch] = k.gain[ch] * u;
  }
  for (int i = 0; i < 3; ++i)
    f[i] = k.drive[3 * i] * c[0] + k.drive[3 * i + 1] * c[1] + k.drive[3 * i + 2] * c[2];
  double next[6];
  for (int i = 0; i < 6; ++i) {
    const double* a = k.ad + 6 * i;
    const double* b = k.bd + 5 * i;
    next[i] = a[0] * h.x[0] + a[1] * h.x[1] + a[2] * h.x[2] + a[3] * h.x[3] + a[4] * h.x[4] +
              a[5] * h.x[5] + b[0] * ground + b[2] * f[0] + b[3] * f[1] + b[4] * f[2];
  }
  std::copy(next, next + 6, h.x);
  return y0;
}

// The same across suspensions, four at a time: states as structure of
// arrays, constants broadcast (the bench's suspensions are identical).
struct SimdState {
  int n = 0;                      // padded to 8
  std::vector<double> x, filter;  // x[i·n + l], filter[(4ch + s)·n + l]
  std::vector<std::uint64_t> words;
  std::vector<double> ground;
};

// n suspensions at rest (padded to 8), generators unseeded.
SimdState MakeSimd(int n) {
  SimdState s;
  s.n = (n + 7) / 8 * 8;
  s.x.assign(6 * s.n, 0.0);
  s.filter.assign(12 * s.n, 0.0);
  s.words.assign(static_cast<size_t>(s.n) * e2e::kGaussianWords, 0);
  s.ground.assign(s.n, 0.0);
  return s;
}

#if defined(__x86_64__)
// The SIMD loop, written once for registers of W bits (256: AVX2 and FMA,
// 4 lanes; 512: AVX-512, 8 lanes) with the intrinsics of that width.
#define E2E_SIMD_STEP(W, VT)                                                                     \
  const int n = s.n;                                                                             \
  if (noise)                                                                                     \
    for (int l = 0; l < real; ++l)                                                               \
      s.ground[l] =                                                                              \
          k.sigma * e2e::NextGaussian(&s.words[static_cast<size_t>(l) * e2e::kGaussianWords]);   \
  double* x = s.x.data();                                                                        \
  double* fs = s.filter.data();                                                                  \
  for (int l = 0; l < n; l += (W / 64)) {                                                        \
    VT xv[6];                                                                                    \
    for (int i = 0; i < 6; ++i) xv[i] = _mm##W##_loadu_pd(x + i * n + l);                        \
    VT c[3];                                                                                     \
    for (int ch = 0; ch < 3; ++ch) {                                                             \
      VT u = _mm##W##_mul_pd(_mm##W##_set1_pd(k.sense[3 * ch]), xv[0]);                          \
      u = _mm##W##_fmadd_pd(_mm##W##_set1_pd(k.sense[3 * ch + 1]), xv[1], u);                    \
      u = _mm##W##_fmadd_pd(_mm##W##_set1_pd(k.sense[3 * ch + 2]), xv[2], u);                    \
      for (int j = 0; j < 2; ++j) {                                                              \
        const e2e::Section& q = k.sections[ch][j];                                               \
        double* p1 = fs + (4 * ch + 2 * j) * n + l;                                              \
        double* p2 = p1 + n;                                                                     \
        const VT x1 = _mm##W##_loadu_pd(p1), x2 = _mm##W##_loadu_pd(p2);                         \
        const VT out =                                                                           \
            _mm##W##_fmadd_pd(_mm##W##_set1_pd(q.c1), x2,                                        \
                              _mm##W##_fmadd_pd(_mm##W##_set1_pd(q.c0), x1,                      \
                                                _mm##W##_mul_pd(_mm##W##_set1_pd(q.b0), u)));    \
        _mm##W##_storeu_pd(p1, _mm##W##_add_pd(x1, x2));                                         \
        _mm##W##_storeu_pd(                                                                      \
            p2, _mm##W##_add_pd(                                                                 \
                    x2, _mm##W##_fnmadd_pd(_mm##W##_set1_pd(q.d1), x2,                           \
                                           _mm##W##_fnmadd_pd(_mm##W##_set1_pd(q.d0), x1, u)))); \
        u = out;                                                                                 \
      }                                                                                          \
      c[ch] = _mm##W##_mul_pd(_mm##W##_set1_pd(k.gain[ch]), u);                                  \
    }                                                                                            \
    VT f[3];                                                                                     \
    for (int i = 0; i < 3; ++i)                                                                  \
      f[i] = _mm##W##_fmadd_pd(                                                                  \
          _mm##W##_set1_pd(k.drive[3 * i + 2]), c[2],                                            \
          _mm##W##_fmadd_pd(_mm##W##_set1_pd(k.drive[3 * i + 1]), c[1],                          \
                            _mm##W##_mul_pd(_mm##W##_set1_pd(k.drive[3 * i]), c[0])));           \
    const VT g = _mm##W##_loadu_pd(s.ground.data() + l);                                         \
    for (int i = 0; i < 6; ++i) {                                                                \
      const double* a = k.ad + 6 * i;                                                            \
      const double* bb = k.bd + 5 * i;                                                           \
      VT v = _mm##W##_mul_pd(_mm##W##_set1_pd(a[0]), xv[0]);                                     \
      for (int j = 1; j < 6; ++j) v = _mm##W##_fmadd_pd(_mm##W##_set1_pd(a[j]), xv[j], v);       \
      v = _mm##W##_fmadd_pd(_mm##W##_set1_pd(bb[0]), g, v);                                      \
      for (int j = 0; j < 3; ++j) v = _mm##W##_fmadd_pd(_mm##W##_set1_pd(bb[2 + j]), f[j], v);   \
      _mm##W##_storeu_pd(x + i * n + l, v);                                                      \
    }                                                                                            \
  }

__attribute__((target("avx2,fma"))) void SimdStep(const Folded& k, SimdState& s, int real,
                                                  bool noise) {
  E2E_SIMD_STEP(256, __m256d)
}
__attribute__((target("avx2,fma,avx512f,avx512dq,avx512vl"))) void Simd512Step(const Folded& k,
                                                                               SimdState& s,
                                                                               int real,
                                                                               bool noise) {
  E2E_SIMD_STEP(512, __m512d)
}
#endif

// ---- Timing --------------------------------------------------------------------

double Seconds(const std::function<void(long)>& steps, long count) {
  const auto t0 = std::chrono::steady_clock::now();
  steps(count);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ns per suspension-step: steps enough for ~0.25 s, median of 5.
double Time(const std::function<void(long)>& steps, int n) {
  long count = 16;
  steps(count);
  while (Seconds(steps, count) < 0.05) count *= 2;
  count = std::max(1L, static_cast<long>(count * 0.25 / Seconds(steps, count)));
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) t.push_back(Seconds(steps, count) * 1e9 / (count * double(n)));
  std::nth_element(t.begin(), t.begin() + 2, t.end());
  return t[2];
}

struct Engine {
  e2e::Model model;
  std::unique_ptr<e2e::Simulator> sim;
  double mib = 0;
};

// probed: the mirror positions recorded (probes are outputs of a batch).
Engine MakeEngine(int n, const char* batch, int threads, bool probed = false) {
  Engine e;
  const long before = e2e::bench::bytes.load();
  e.model = Build(n);
  if (probed) {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back("s" + std::to_string(i) + ".sus.mirror.x");
    e2e::AddProbes(e.model, names);
  }
  e2e::FuseLinearBlocks(e.model);
  if (std::string(batch) != "off") {
    e2e::LaneOptions o;
    o.fma = std::string(batch) == "fast";
    e2e::BatchInstances(e.model, o);
  }
  e.sim = std::make_unique<e2e::Simulator>(e.model, threads);
  e.mib = (e2e::bench::bytes.load() - before) / 1048576.0;
  return e;
}

// The worst relative difference of the mirror positions from the scalar
// engine's over `steps`, for an engine, a tight loop and a SIMD loop.
struct Agreement {
  double batched = 0, threads = 0, fast = 0, hand = 0, simd = 0, simd512 = 0;
};

Agreement Check(int n, long steps) {
  const e2e::FlushSubnormals flush;
  Engine scalar = MakeEngine(n, "off", 1, true), batched = MakeEngine(n, "exact", 1, true),
         threads = MakeEngine(n, "exact", 2, true), fast = MakeEngine(n, "fast", 1, true);
  auto xs = [&](Engine& e) {
    std::vector<const double*> p;
    for (int i = 0; i < n; ++i) p.push_back(e.sim->Signal(e.model.probes[i].signal));
    return p;
  };
  const auto xa = xs(scalar), xb = xs(batched), xt = xs(threads), xf = xs(fast);
  e2e::Model drawn = Build(n);
  std::vector<Folded> k;
  std::vector<HandState> hand(n);
  SimdState simd = MakeSimd(n), simd8 = MakeSimd(n);
  for (int i = 0; i < n; ++i) {
    k.push_back(FoldedFromModel(drawn, "s" + std::to_string(i) + "."));
    HandState& h = hand[i];
    std::fill(&h.filter[0][0], &h.filter[0][0] + 12, 0.0);
    e2e::SeedGaussian(h.words, GroundSeed(i));
    std::copy(h.words, h.words + e2e::kGaussianWords, &simd.words[i * e2e::kGaussianWords]);
    std::copy(h.words, h.words + e2e::kGaussianWords, &simd8.words[i * e2e::kGaussianWords]);
    const auto& rb = dynamic_cast<const e2e::RigidBody&>(
        *drawn.blocks[drawn.FindBlock("s" + std::to_string(i) + ".sus.mirror")].block);
    std::uint64_t none[1];
    rb.Initialize({nullptr, nullptr, h.x, none, nullptr, 0});
    for (int j = 0; j < 6; ++j) simd.x[j * simd.n + i] = simd8.x[j * simd8.n + i] = h.x[j];
  }
  Agreement a;
  double scale = 0;
  for (long s = 0; s < steps; ++s) {
    scalar.sim->Step();
    batched.sim->Step();
    threads.sim->Step();
    fast.sim->Step();
    std::vector<double> simd_x(simd.x.begin(), simd.x.begin() + n),
        simd8_x(simd8.x.begin(), simd8.x.begin() + n);
#if defined(__x86_64__)
    if (e2e::HaveFma()) SimdStep(k[0], simd, n, true);
    if (e2e::HaveAvx512()) Simd512Step(k[0], simd8, n, true);
#endif
    for (int i = 0; i < n; ++i) {
      const double want = *xa[i];
      scale = std::max(scale, std::fabs(want));
      if (*xb[i] != want) a.batched = std::max(a.batched, 1.0);
      if (*xt[i] != want) a.threads = std::max(a.threads, 1.0);
      a.fast = std::max(a.fast, std::fabs(*xf[i] - want));
      a.hand = std::max(a.hand, std::fabs(TightStep(k[i], hand[i]) - want));
      if (e2e::HaveFma()) a.simd = std::max(a.simd, std::fabs(simd_x[i] - want));
      if (e2e::HaveAvx512()) a.simd512 = std::max(a.simd512, std::fabs(simd8_x[i] - want));
    }
  }
  a.fast /= scale;
  a.hand /= scale;
  a.simd /= scale;
  a.simd512 /= scale;
  return a;
}

}  // namespace

// The hand-written SIMD loops (AVX2 with FMA; AVX-512), with and without the
// noise; NaN where the machine has not the instructions.
void SimdTimes(const Folded& k, int n, double* t_simd, double* t_arith, double* t_simd8,
               double* t_arith8) {
  SimdState simd = MakeSimd(n);
  for (int i = 0; i < n; ++i)
    e2e::SeedGaussian(&simd.words[i * e2e::kGaussianWords], GroundSeed(i));
#if defined(__x86_64__)
  if (e2e::HaveFma()) {
    *t_simd = Time(
        [&](long c) {
          for (long s = 0; s < c; ++s) SimdStep(k, simd, n, true);
        },
        n);
    *t_arith = Time(
        [&](long c) {
          for (long s = 0; s < c; ++s) SimdStep(k, simd, n, false);
        },
        n);
  }
  if (e2e::HaveAvx512()) {
    SimdState simd8 = MakeSimd(n);
    for (int i = 0; i < n; ++i)
      e2e::SeedGaussian(&simd8.words[i * e2e::kGaussianWords], GroundSeed(i));
    *t_simd8 = Time(
        [&](long c) {
          for (long s = 0; s < c; ++s) Simd512Step(k, simd8, n, true);
        },
        n);
    *t_arith8 = Time(
        [&](long c) {
          for (long s = 0; s < c; ++s) Simd512Step(k, simd8, n, false);
        },
        n);
  }
#endif
}

// Steps of an engine, for Time.
std::function<void(long)> Stepping(Engine& e) {
  return [&e](long c) {
    for (long s = 0; s < c; ++s) e.sim->Step();
  };
}

// The tight hand-written loop over N suspensions, from the constants of
// the drawn model's first one.
struct HandLoop {
  explicit HandLoop(int n) : drawn(Build(n)), k(FoldedFromModel(drawn, "s0.")), hand(n) {
    for (int i = 0; i < n; ++i) {
      e2e::SeedGaussian(hand[i].words, GroundSeed(i));
      hand[i].x[1] = hand[i].x[2] = 1e-6;
    }
  }
  double Ns() {
    const int n = static_cast<int>(hand.size());
    return Time(
        [&](long c) {
          for (long s = 0; s < c; ++s)
            for (int i = 0; i < n; ++i) sink += TightStep(k, hand[i]);
        },
        n);
  }
  e2e::Model drawn;
  Folded k;
  std::vector<HandState> hand;
  double sink = 0;
};

// One row of the table: N suspensions in every mode and by hand.
void PrintRow(int n) {
  Engine scalar = MakeEngine(n, "off", 1);
  Engine batched = MakeEngine(n, "exact", 1);
  Engine fast = MakeEngine(n, "fast", 1);
  Engine two = MakeEngine(n, "exact", 2);
  Engine two_fast = MakeEngine(n, "fast", 2);
  HandLoop by_hand(n);
  const Folded& k = by_hand.k;
  const double t_scalar = Time(Stepping(scalar), n), t_batched = Time(Stepping(batched), n),
               t_fast = Time(Stepping(fast), n), t_two = Time(Stepping(two), n),
               t_two_fast = Time(Stepping(two_fast), n);
  const double t_hand = by_hand.Ns();
  double t_simd = NAN, t_arith = NAN, t_simd8 = NAN, t_arith8 = NAN;
  SimdTimes(k, n, &t_simd, &t_arith, &t_simd8, &t_arith8);
  auto rtf = [n](double ns) { return 1e9 / (ns * n * kRate); };
  std::printf(
      "%6d %8.1f %8.1f %8.1f %9.1f %8.1f %8.1f %9.1f %8.1f %8.1f %8.1f | %7.2f %7.2f %7.2f %7.2f "
      "| %6.2f %6.2f %8.2f\n",
      n, t_scalar, t_batched, t_fast, t_two, t_two_fast, t_hand, t_simd, t_arith, t_simd8, t_arith8,
      rtf(t_batched), rtf(t_fast), rtf(t_two_fast), rtf(t_hand), t_batched / t_hand,
      t_fast / t_hand, batched.mib * 1024 / n);
  std::fflush(stdout);
}

// `--scale N RUNS`: the acceptance of ten thousand suspensions (#34): RUNS
// runs, one after another, each timing N suspensions with --batch fast on
// one and on two threads and the tight hand-written loop beside them
// (each figure the median of 5 repetitions), then the median of the runs.
int Scale(int n, int runs) {
  Engine fast = MakeEngine(n, "fast", 1), two_fast = MakeEngine(n, "fast", 2);
  HandLoop loop(n);
  auto rtf = [n](double ns) { return 1e9 / (ns * n * kRate); };
  std::printf(
      "%d suspensions at 16384 Hz, --batch fast: ns per suspension-step, real-time factor\n", n);
  std::printf("%4s %8s %8s %8s | %8s %8s\n", "run", "1 thread", "2 thr", "hand", "RTF 2thr",
              "2thr/hand");
  std::vector<double> one, two, by_hand;
  for (int r = 0; r < runs; ++r) {
    one.push_back(Time(Stepping(fast), n));
    two.push_back(Time(Stepping(two_fast), n));
    by_hand.push_back(loop.Ns());
    std::printf("%4d %8.2f %8.2f %8.2f | %8.2f %8.2f\n", r + 1, one.back(), two.back(),
                by_hand.back(), rtf(two.back()), two.back() / by_hand.back());
    std::fflush(stdout);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf("median %6.2f %8.2f %8.2f | %8.2f %8.2f%s\n", median(one), median(two),
              median(by_hand), rtf(median(two)), median(two) / median(by_hand),
              loop.sink == 12345.678 ? " " : "");
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scale") {
    const e2e::FlushSubnormals flush;
    return Scale(argc > 2 ? std::atoi(argv[2]) : 10000, argc > 3 ? std::atoi(argv[3]) : 5);
  }
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1, 10, 100, 1000, 10000};

  const Agreement a = Check(12, 3 * static_cast<long>(kRate));
  std::printf(
      "checked over 3 s of 12 suspensions: batched %s, 2 threads %s the scalar engine; "
      "fast %.1e, hand %.1e, hand SIMD %.1e, hand AVX-512 %.1e relative\n",
      a.batched == 0 ? "equal to" : "DIFFERENT FROM",
      a.threads == 0 ? "equal to" : "DIFFERENT FROM", a.fast, a.hand, a.simd, a.simd512);
  if (a.batched != 0 || a.threads != 0 || !(a.fast < 1e-12) || !(a.hand < 1e-12) ||
      !(a.simd < 1e-12) || !(a.simd512 < 1e-12))
    return 1;

  std::printf(
      "\nN damped suspensions with seismic noise at 16384 Hz: ns per suspension-step "
      "(median of 5), real-time factor\n");
  std::printf("%6s %8s %8s %8s %9s %8s %8s %9s %8s %8s %8s | %7s %7s %7s %7s | %6s %6s %8s\n", "N",
              "scalar", "batched", "fast", "2 threads", "2t fast", "hand", "hand SIMD", "arith",
              "h AVX512", "arith512", "RTF bat", "RTF fast", "RTF 2tf", "RTF hand", "bat/h",
              "fast/h", "KiB/susp");
  const e2e::FlushSubnormals flush;
  for (const int n : sizes) PrintRow(n);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::printf(
      "(RTF: simulated s per wall s; KiB/susp: the batched model's memory per "
      "suspension; peak resident memory %.0f MiB)\n",
      u.ru_maxrss / 1024.0);
  return 0;
}
