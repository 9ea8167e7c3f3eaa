// Noise budgets: each source's line is |T|·its ASD, and the quadrature sum
// is what a long run shows.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/Budget.h"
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
