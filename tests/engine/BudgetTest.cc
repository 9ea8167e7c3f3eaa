// Noise budgets: each source's line is |T|·its ASD, and the quadrature sum
// is what a long run shows.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "engine/analysis/Budget.h"
#include "engine/analysis/Spectrum.h"
#include "engine/io/Csv.h"
#include "primitives/support/AsdTarget.h"
#include "primitives/support/FilterDesign.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

const char* kTwoNoises = R"(<diagram name="b" rate="256" duration="400">
  <block name="n1" type="WhiteNoise"><param name="sigma" value="1"/><param name="seed" value="1"/></block>
  <block name="n2" type="WhiteNoise"><param name="sigma" value="0.01"/><param name="seed" value="2"/></block>
  <block name="lp" type="Filter"><param name="design" value='zpk([],[5;5],1,"n")'/></block>
  <block name="s" type="Sum"/>
  <connect from="n1.out" to="lp.in"/><connect from="lp.out" to="s.in1"/>
  <connect from="n2.out" to="s.in2"/>
  <probe name="y" signal="s.out"/></diagram>)";

}  // namespace

TEST(Budget, EachSourcesLineIsItsTransferTimesItsSpectrum) {
  ModelOptions o;
  o.need_duration = false;
  Model m = BuildXml(kTwoNoises, o);
  std::vector<double> f;
  for (double x = 0.1; x < 128; x *= 1.1) f.push_back(x);
  const NoiseBudgetResult b = NoiseBudget(m, *m.FindAnyOutput("s.out"), f);
  ASSERT_EQ(b.terms.size(), 2u);
  EXPECT_EQ(b.terms[0].name, "n1.out");
  EXPECT_EQ(b.terms[1].name, "n2.out");
  // Independently: the filter's own sections, and σ·√(2/rate).
  const Cascade lp = Bilinear(ParseDesign("zpk([],[5;5],1,\"n\")", 256), 256);
  const double white = std::sqrt(2.0 / 256);
  for (size_t j = 0; j < f.size(); ++j) {
    const double t1 = std::abs(lp.Response(f[j], 256)) * white, t2 = 0.01 * white;
    EXPECT_NEAR(b.terms[0].asd[j], t1, 1e-9 * t1) << f[j];
    EXPECT_NEAR(b.terms[1].asd[j], t2, 1e-9 * t2) << f[j];
    EXPECT_NEAR(b.total[j], std::hypot(t1, t2), 1e-9 * std::hypot(t1, t2)) << f[j];
  }
  // A diagram without noise has no budget.
  Model quiet = BuildXml(R"(<diagram name="q" rate="256" duration="1">
    <block name="s" type="Sine"><param name="frequency" value="1"/></block>
    <block name="g" type="Gain"><param name="k" value="2"/></block>
    <connect from="s.out" to="g.in"/>
    <probe name="y" signal="g.out"/></diagram>)",
                         o);
  EXPECT_THROW(NoiseBudget(quiet, *quiet.FindAnyOutput("g.out"), f), std::invalid_argument);
}

TEST(Budget, TheSumIsWhatALongRunShows) {
  const std::string d = WriteTemp("budget.xml", kTwoNoises);
  const std::string csv = d.substr(0, d.rfind('/')) + "/budget.csv";
  const CliResult r =
      RunCli("budget " + d + " --out s.out --simulate --segment 1024 --fmax 100 -o " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ReadCsv(csv);
  const auto& total = t.columns[t.Find("total")];
  const auto& sim = t.columns[t.Find("simulated")];
  ASSERT_GT(t.rows(), 300u);
  // 400 s in segments of 4 s: about 199 averages, so a bin's ASD scatters
  // by about 4 %; their mean power by much less.
  double mean = 0, worst = 0;
  for (size_t j = 0; j < t.rows(); ++j) {
    const double ratio = sim[j] / total[j];
    mean += ratio * ratio / t.rows();
    worst = std::max(worst, std::fabs(ratio - 1));
  }
  EXPECT_NEAR(mean, 1, 0.02);
  EXPECT_LT(worst, 0.35);
  // Bad requests: one message each.
  EXPECT_EQ(RunCli("budget " + d).status, 2);
  const CliResult bad = RunCli("budget " + d + " --out nosuch.out");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--out"), std::string::npos) << bad.err;
}

}  // namespace e2e::test

namespace e2e::test {

// A SeismicNoise declares the spectrum it makes: its target, to the
// design's accuracy over the band it is designed for (NLNM: 0.39 dB,
// docs/seismic.md).
TEST(Budget, GroundMotionDeclaresItsTargetSpectrum) {
  ModelOptions o;
  o.need_duration = false;
  Model m = BuildXml(R"(<diagram name="g" rate="1024" duration="1">
    <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/></block>
    <block name="g" type="Gain"><param name="k" value="1"/></block>
    <connect from="ground.out" to="g.in"/><probe name="y" signal="g.out"/></diagram>)",
                     o);
  std::vector<double> f;
  for (double x = 0.01; x < 256; x *= 1.2) f.push_back(x);
  const NoiseBudgetResult b = NoiseBudget(m, *m.FindAnyOutput("g.out"), f);
  const AsdTarget nlnm = AsdTarget::Peterson("NLNM");
  for (size_t j = 0; j < f.size(); ++j)
    EXPECT_LT(std::fabs(20 * std::log10(b.total[j] / nlnm(f[j]))), 0.4) << f[j];
}

}  // namespace e2e::test

namespace e2e::test {

// A noise given by its density (WhiteNoise asd) is the same noise at every
// rate: the budget gives the density exactly, a run's Welch estimate gives
// it within its statistics, at 2048, 4096 and 16384 Hz, alone and through
// a filter (a 10 Hz pole).
TEST(Budget, ANoiseGivenByItsDensityIsTheSameAtEveryRate) {
  const double asd = 3e-9;
  for (const double rate : {2048.0, 4096.0, 16384.0}) {
    ModelOptions o;
    o.rate = rate;
    Model m = BuildXml(R"(<diagram name="n" rate="16384" duration="64">
      <block name="n" type="WhiteNoise"><param name="asd" value="3e-9"/></block>
      <block name="f" type="Filter"><param name="design" value='zpk([],[10],1,"n")'/></block>
      <connect from="n.out" to="f.in"/>
      <probe name="n" signal="n.out"/><probe name="f" signal="f.out"/></diagram>)",
                       o);
    const std::vector<double> freqs = {1, 5, 10, 40, 100, 300};
    const NoiseBudgetResult alone = NoiseBudget(m, *m.FindAnyOutput("n.out"), freqs);
    const NoiseBudgetResult filtered = NoiseBudget(m, *m.FindAnyOutput("f.out"), freqs);
    for (size_t j = 0; j < freqs.size(); ++j) {
      EXPECT_NEAR(alone.total[j], asd, 1e-12 * asd) << rate;
      // The pole's analog form, |1/(1 + i f/10)|, which the digital filter
      // follows to 1e-3 well below the rate (its warping grows as (f/rate)²).
      const double h = 1 / std::hypot(1, freqs[j] / 10);
      if (freqs[j] <= 10) {
        EXPECT_NEAR(filtered.total[j], asd * h, 1e-3 * asd * h) << rate << " " << freqs[j];
      }
    }
    const auto runs = RunProbes(m);
    WelchOptions w;
    w.segment = static_cast<size_t>(rate * 4);  // 0.25 Hz bins, 31 segments with overlap
    const Spectrum s = WelchAsd(runs.at("n"), rate, w);
    // The mean density over 20–200 Hz (720 bins): within 2% (its spread is ~0.3%).
    double sum = 0;
    int bins = 0;
    for (size_t j = 0; j < s.f.size(); ++j)
      if (s.f[j] >= 20 && s.f[j] <= 200) {
        sum += s.asd[j] * s.asd[j];
        ++bins;
      }
    EXPECT_NEAR(std::sqrt(sum / bins), asd, 0.02 * asd) << rate;
  }
}

TEST(Budget, ANoiseIsGivenBySigmaOrByDensityNotBoth) {
  EXPECT_THROW(BuildXml(R"(<diagram name="n" duration="1"><block name="n" type="WhiteNoise">
    <param name="asd" value="1e-9"/><param name="sigma" value="1"/></block></diagram>)"),
               DiagramError);
  EXPECT_THROW(BuildXml(R"(<diagram name="n" duration="1"><block name="n" type="WhiteNoise">
    <param name="asd" value="-1e-9"/></block></diagram>)"),
               DiagramError);
  // sigma = asd·√(rate/2): 1e-9·√8192 at 16384 Hz.
  const Model m = BuildXml(R"(<diagram name="n" rate="16384" duration="1">
    <block name="n" type="WhiteNoise"><param name="asd" value="1e-9"/></block>
    <probe name="n" signal="n.out"/></diagram>)");
  const auto r = RunProbes(m);
  double q = 0;
  for (double v : r.at("n")) q += v * v;
  EXPECT_NEAR(std::sqrt(q / r.at("n").size()), 1e-9 * std::sqrt(8192.0),
              0.02e-9 * std::sqrt(8192.0));
}

}  // namespace e2e::test

namespace e2e::test {

// One frequency is a budget (--points 1, --fmin = --fmax), the same number
// as that frequency in a longer list; --points with --simulate, whose
// frequencies are the run's, is refused rather than ignored.
TEST(Budget, OneFrequencyIsABudgetAndPointsWithSimulateIsRefused) {
  const std::string d = std::string(E2ESIM_SOURCE_DIR) + "/examples/seismic_sos.xml";
  const CliResult one = RunCli("budget " + d + " --out sus.x --points 1 --fmin 10 --fmax 10");
  ASSERT_EQ(one.status, 0) << one.err;
  const CliResult two = RunCli("budget " + d + " --out sus.x --points 2 --fmin 10 --fmax 20");
  ASSERT_EQ(two.status, 0) << two.err;
  const auto lines = [](const std::string& text) {
    std::vector<std::string> v;
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const auto a = lines(one.out), b = lines(two.out);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(a[0], b[0]);  // the header
  EXPECT_EQ(a[1], b[1]);  // 10 Hz, to the digit
  EXPECT_EQ(a[1].rfind("10,", 0), 0u) << a[1];
  const CliResult both = RunCli("budget " + d + " --out sus.x --simulate --points 50");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--points: with --simulate"), std::string::npos) << both.err;
}

}  // namespace e2e::test
