// Probes recorded as DAQ channels (<probe … decimate="N"/>, engine/run/Daq.h):
// filtered, then every N-th step, so that what lies above the new Nyquist
// frequency does not fold into the band kept; every="N" keeps the plain
// samples, aliases and all.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/Budget.h"
#include "engine/analysis/Rest.h"
#include "engine/analysis/Spectrum.h"
#include "engine/io/ReadFile.h"
#include "engine/run/Daq.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

// The mean power of an ASD over [lo, hi] Hz, as an amplitude.
double BandAsd(const Spectrum& s, double lo, double hi) {
  double sum = 0;
  int n = 0;
  for (size_t j = 0; j < s.f.size(); ++j)
    if (s.f[j] >= lo && s.f[j] <= hi) {
      sum += s.asd[j] * s.asd[j];
      ++n;
    }
  return n ? std::sqrt(sum / n) : NAN;
}

}  // namespace

// The filter as docs and Daq.h describe it, for N = 16 at 16384 Hz (the new
// Nyquist frequency 512 Hz) and for N = 4 at 2048 Hz.
TEST(Daq, TheFilterIsTheDocumentedButterworth) {
  for (const auto& [n, rate] : {std::pair{16L, 16384.0}, std::pair{4L, 2048.0}}) {
    const DaqFilter daq(n, rate);
    const double fn = rate / (2.0 * n);
    EXPECT_DOUBLE_EQ(daq.corner_hz(), 0.75 * fn);
    EXPECT_NEAR(std::abs(daq.Response(1e-6 * fn)), 1, 1e-12);
    for (double f = 0.01 * fn; f <= 0.4 * fn; f += 0.01 * fn)
      EXPECT_NEAR(std::abs(daq.Response(f)), 1, 2e-6) << f;
    EXPECT_NEAR(std::abs(daq.Response(0.75 * fn)), std::sqrt(0.5), 1e-12);
    EXPECT_LT(20 * std::log10(std::abs(daq.Response(1.6 * fn))), -66);
    for (double f = 1.6 * fn; f < rate / 2; f *= 1.1)
      EXPECT_LT(std::abs(daq.Response(f)), std::abs(daq.Response(1.6 * fn)) * 1.0000001) << f;
    // The group delay at low frequencies: 6.39/(2π·f_c), Σ 2 sin θ over the poles.
    double sines = 0;
    for (int j = 0; j < 5; ++j) sines += 2 * std::sin((2 * j + 1) * M_PI / 20);
    const double f = 1e-3 * fn, df = 1e-6 * fn;
    const double delay =
        -(std::arg(daq.Response(f + df)) - std::arg(daq.Response(f - df))) / (2 * M_PI * 2 * df);
    // (The analog prototype's corner is prewarped: 2·rate·tan(π·f_c/rate).)
    const double wc = 2 * rate * std::tan(M_PI * daq.corner_hz() / rate);
    EXPECT_NEAR(delay, sines / wc, 1e-4 * delay);
    EXPECT_NEAR(delay, sines / (2 * M_PI * daq.corner_hz()), 0.04 * delay);
    EXPECT_NEAR(sines, 6.39, 0.005);
    EXPECT_NEAR(delay * rate / n, 2.7, 0.1);  // "about 2.7·N steps" (docs/guide.md)
  }
}

// White noise of a known density, probed both ways at 16384 Hz and kept
// every 16th step: the plain samples fold sixteen bands onto one (4 times
// the density), the DAQ channel keeps it (within statistics) up to 0.4 of
// its Nyquist frequency. A constant is recorded as it is (to rounding) from
// the first sample.
TEST(Daq, ADecimatedProbeKeepsTheDensityThePlainOneFolds) {
  const Model m = BuildXml(R"(<diagram name="w" rate="16384" duration="128">
    <block name="n" type="WhiteNoise"><param name="asd" value="2e-9"/></block>
    <block name="c" type="Constant"><param name="value" value="0.1"/></block>
    <probe name="daq" signal="n.out" decimate="16"/><probe name="plain" signal="n.out" every="16"/>
    <probe name="c" signal="c.out" decimate="16"/></diagram>)");
  EXPECT_TRUE(m.probes[0].filtered);
  EXPECT_FALSE(m.probes[1].filtered);
  EXPECT_EQ(m.probes[0].every, 16);
  const auto r = RunProbes(m);
  ASSERT_EQ(r.at("daq").size(), 128u * 1024);
  ASSERT_EQ(r.at("plain").size(), 128u * 1024);
  for (double v : r.at("c")) ASSERT_NEAR(v, 0.1, 1e-13 * 0.1);
  WelchOptions w;
  w.segment = 4096;  // 0.25 Hz at 1024 Hz
  const Spectrum daq = WelchAsd(r.at("daq"), 1024, w), plain = WelchAsd(r.at("plain"), 1024, w);
  for (const auto& [lo, hi] :
       {std::pair{5.0, 50.0}, std::pair{50.0, 150.0}, std::pair{150.0, 204.8}}) {
    EXPECT_NEAR(BandAsd(daq, lo, hi), 2e-9, 0.03 * 2e-9) << lo;
    EXPECT_NEAR(BandAsd(plain, lo, hi), 4 * 2e-9, 0.03 * 4 * 2e-9) << lo;
  }
}

// The issue's acceptance: the locked arm's error signal (examples/arm_lock.xml
// started locked, at rest), decimated by 16, against the noise budget up to
// 0.4 of the new Nyquist frequency (205 Hz), in bands: within 10%. With a
// flat sensor noise added to the error signal (read by the servo), as a
// commissioner's readout has, the plain samples would read 4 times it.
TEST(Daq, TheLockedArmsDecimatedErrorSignalIsItsBudget) {
  std::string text = ReadInputFile(std::string(E2ESIM_SOURCE_DIR) + "/examples/arm_lock.xml", {});
  const std::string plain = R"(<probe name="pdh_I" signal="arm.pdh_I" every="16"/>)";
  ASSERT_NE(text.find(plain), std::string::npos);
  text.replace(text.find(plain), plain.size(),
               R"(<probe name="pdh_I" signal="arm.pdh_I" decimate="16"/>)");
  ModelOptions o;
  o.sets = {{"offset", "0"}, {"trigger.initial", "high"}};
  o.duration = 96;
  const Model m = BuildXml(text, o);
  const Program program = Compile(m, AsBuilt());
  Simulator sim(program);
  const RunState rest = RestState(m);
  MemorySink memory(program);
  RunControl control;
  control.start = &rest;
  e2e::Run(program, sim, {&memory}, control);
  size_t at = 0;
  while (program.probes()[at].name != "pdh_I") ++at;
  WelchOptions w;
  w.segment = 8192;  // 0.125 Hz at 1024 Hz
  const Spectrum s = WelchAsd(memory.series()[at], 1024, w);
  const SignalRef out = *m.FindAnyOutput("arm.pdh_I");
  for (double lo = 10; lo < 205; lo *= 1.5) {
    const double hi = std::min(lo * 1.5, 204.8);
    std::vector<double> f;
    for (size_t j = 0; j < s.f.size(); ++j)
      if (s.f[j] >= lo && s.f[j] <= hi) f.push_back(s.f[j]);
    const NoiseBudgetResult b = NoiseBudget(m, out, f);
    double budget = 0;
    for (double t : b.total) budget += t * t;
    budget = std::sqrt(budget / f.size());
    EXPECT_NEAR(BandAsd(s, lo, hi) / budget, 1, 0.10) << lo << " to " << hi << " Hz";
  }
}

TEST(Daq, DecimateIsAWholeNumberAndNotBesideEvery) {
  for (const char* probe :
       {R"(<probe signal="n.out" decimate="2.5"/>)", R"(<probe signal="n.out" decimate="0"/>)",
        R"(<probe signal="n.out" decimate="8192"/>)",
        R"(<probe signal="n.out" decimate="4" every="4"/>)"}) {
    try {
      BuildXml(std::string(R"(<diagram name="w" rate="16384" duration="1">
        <block name="n" type="WhiteNoise"/>)") +
               probe + "</diagram>");
      ADD_FAILURE() << probe;
    } catch (const DiagramError& e) {
      EXPECT_EQ(e.where().line, 2) << e.what();
    }
  }
}

}  // namespace e2e::test
