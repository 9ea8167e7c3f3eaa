// The random streams of a run (engine/core/Streams.h): a pure function of the
// run's seed and the block's path, independent across blocks and seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/core/Streams.h"
#include "engine/run/Simulator.h"
#include "tests/Harness.h"

namespace e2e {
namespace {

using test::BuildXml;
using test::RunProbes;

ModelOptions Seeded(std::uint64_t seed) {
  ModelOptions o;
  o.seed = seed;
  return o;
}

// Values of the seed sequence from an independent implementation (Python
// integers, the construction written out from the header's comment).
TEST(Streams, SeedSequenceMatchesAnIndependentImplementation) {
  EXPECT_EQ(BlockStream(0, "w"), 0x2858fe3abece99b1ull);
  EXPECT_EQ(GeneratorSeed(0x2858fe3abece99b1ull, 7), 0x45028e46f9259776ull);
  EXPECT_EQ(BlockStream(1, "sus.ground.noise"), 0x63b321cb0c20893aull);
  EXPECT_EQ(GeneratorSeed(0x63b321cb0c20893aull, 7), 0x46705ce903e566bfull);
  EXPECT_EQ(BlockStream(12345, "a_path_longer_than_8"), 0x312d1b3484899f7dull);
  EXPECT_EQ(GeneratorSeed(0x312d1b3484899f7dull, 7), 0xd66b18d2647a7866ull);
  // A path and the same path with a NUL padding differ (the length is absorbed).
  EXPECT_NE(BlockStream(0, "ab"), BlockStream(0, std::string("ab\0", 3)));
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (size_t k = 0; k < a.size(); ++k) ab += a[k] * b[k], aa += a[k] * a[k], bb += b[k] * b[k];
  return ab / std::sqrt(aa * bb);
}

// What a new user tried: sources of seeds 0 and 1, runs with --seed 0 and 1.
// Adding the run's seed to the block's made --seed 1's first source
// --seed 0's second.
TEST(Streams, SeedOneIsNotSeedZeroShifted) {
  const std::string xml = R"(<diagram name="s" rate="1000" duration="8">
      <block name="a" type="WhiteNoise"><param name="seed" value="0"/></block>
      <block name="b" type="WhiteNoise"><param name="seed" value="1"/></block>
      <probe name="a" signal="a.out"/><probe name="b" signal="b.out"/></diagram>)";
  Model zero = BuildXml(xml), one = BuildXml(xml, Seeded(1));
  auto r0 = RunProbes(zero), r1 = RunProbes(one);
  EXPECT_NE(r1["a"], r0["b"]);
  const double limit = 5 / std::sqrt(8000.0);
  EXPECT_LT(std::fabs(Correlation(r1["a"], r0["b"])), limit);
  EXPECT_LT(std::fabs(Correlation(r1["a"], r0["a"])), limit);
  EXPECT_LT(std::fabs(Correlation(r0["a"], r0["b"])), limit);
}

// 40 sources of one seed parameter, in 20 instances of one box, run with 4
// seeds: the 160 streams' 12720 cross-correlations are those of independent
// series — each within 5σ of zero, and their mean square 1/N to 10% (for N
// samples, r·√N is close to a standard normal deviate).
TEST(Streams, ManyStreamsAreMutuallyUncorrelated) {
  std::string xml = R"(<diagram name="many" rate="8192" duration="1">
      <box name="Pair"><block name="p" type="WhiteNoise"/>
        <block name="q" type="WhiteNoise"/></box>)";
  for (int i = 0; i < 20; ++i) xml += "<block name=\"i" + std::to_string(i) + "\" type=\"Pair\"/>";
  xml += "<probe signal=\"i*.*.out\"/></diagram>";
  std::vector<std::vector<double>> series;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    Model m = BuildXml(xml, Seeded(seed));
    for (auto& [name, values] : RunProbes(m)) series.push_back(values);
  }
  ASSERT_EQ(series.size(), 160u);
  const double n = static_cast<double>(series[0].size());
  double worst = 0, mean_square = 0;
  int pairs = 0;
  for (size_t i = 0; i < series.size(); ++i)
    for (size_t j = i + 1; j < series.size(); ++j) {
      const double r = Correlation(series[i], series[j]);
      worst = std::max(worst, std::fabs(r) * std::sqrt(n));
      mean_square += r * r * n;
      ++pairs;
    }
  mean_square /= pairs;
  EXPECT_LT(worst, 5.0);  // the largest of 12720 standard deviates: about 4
  EXPECT_NEAR(mean_square, 1.0, 0.1);
}

// A block's stream depends on its own path only: another block added before
// it, or a box renamed elsewhere, leaves it as it was.
TEST(Streams, AddingABlockChangesNoOtherStream) {
  const std::string two = R"(<diagram name="s" rate="100" duration="5">
      <block name="a" type="WhiteNoise"/>
      <block name="b" type="SeismicNoise"><param name="asd" value="1:1e-6 10:1e-8"/></block>
      <probe name="a" signal="a.out"/><probe name="b" signal="b.out"/></diagram>)";
  const std::string three = R"(<diagram name="s" rate="100" duration="5">
      <block name="c" type="WhiteNoise"/>
      <block name="b" type="SeismicNoise"><param name="asd" value="1:1e-6 10:1e-8"/></block>
      <block name="a" type="WhiteNoise"/>
      <probe name="a" signal="a.out"/><probe name="c" signal="c.out"/>
      <probe name="b" signal="b.out"/></diagram>)";
  Model m2 = BuildXml(two, Seeded(9)), m3 = BuildXml(three, Seeded(9));
  auto r2 = RunProbes(m2), r3 = RunProbes(m3);
  EXPECT_EQ(r2["a"], r3["a"]);
  EXPECT_EQ(r2["b"], r3["b"]);
  EXPECT_NE(r3["c"], r3["a"]);
}

// One model, reseeded: a simulator reset to seed s runs what a model built
// with --seed s runs, bit for bit, and back again.
TEST(Streams, OneModelReseededEqualsAModelBuiltWithThatSeed) {
  const std::string xml = R"(<diagram name="s" rate="100" duration="2">
      <block name="g" type="SeismicNoise"><param name="asd" value="0.1:1e-6 10:1e-9"/></block>
      <block name="w" type="WhiteNoise"><param name="seed" value="3"/></block>
      <block name="sum" type="Sum"/>
      <connect from="g.out" to="sum.in1"/><connect from="w.out" to="sum.in2"/></diagram>)";
  Model base = BuildXml(xml), seeded = BuildXml(xml, Seeded(5));
  auto run = [](const Model& m, Simulator& sim, std::uint64_t seed) {
    sim.Reset(seed);
    std::vector<double> out;
    const SignalRef s = *m.FindOutput("sum.out");
    for (long k = 0; k < m.steps; ++k) {
      sim.Step();
      out.push_back(*sim.Signal(s));
    }
    return out;
  };
  Simulator a(base), b(seeded);
  const auto five = run(seeded, b, 5);
  EXPECT_EQ(run(base, a, 5), five);
  EXPECT_NE(run(base, a, 0), five);
  EXPECT_EQ(run(base, a, 5), five);
}

}  // namespace
}  // namespace e2e
