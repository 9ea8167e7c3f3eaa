#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "engine/compile/Fuse.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {

// y[k] = u[k] + a·y[k−1] with a unit step: y[k] = (1 − a^(k+1)) / (1 − a).
// With a = 0.5 every value is a dyadic fraction, so the match is exact.
TEST(Simulator, FeedbackThroughDelayMatchesClosedFormExactly) {
  Model m = BuildXml(R"(<diagram name="fb" rate="100" duration="0.5">
      <param name="a" value="0.5"/>
      <block name="u" type="Step"/>
      <block name="sum" type="Sum"/>
      <block name="z" type="Delay"/>
      <block name="g" type="Gain"><param name="k" value="a"/></block>
      <connect from="u.out" to="sum.in1"/>
      <connect from="g.out" to="sum.in2"/>
      <connect from="sum.out" to="z.in"/>
      <connect from="z.out" to="g.in"/>
      <probe name="y" signal="sum.out"/>
    </diagram>)");
  auto p = RunProbes(m);
  ASSERT_EQ(p["y"].size(), 50u);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(p["y"][k], (1 - std::pow(0.5, k + 1)) / 0.5) << k;
}

TEST(Simulator, ProbesWithEveryRecordSteps0NAnd2N) {
  Model m = BuildXml(R"(<diagram name="p" rate="10" duration="2">
      <block name="s" type="Sine"><param name="frequency" value="1"/></block>
      <probe name="all" signal="s.out"/>
      <probe name="some" signal="s.out" every="4"/>
    </diagram>)");
  auto p = RunProbes(m);
  ASSERT_EQ(p["all"].size(), 20u);
  ASSERT_EQ(p["some"].size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(p["some"][i], p["all"][4 * i]);
  EXPECT_NEAR(p["all"][3], std::sin(2 * M_PI * 0.3), 1e-15);
}

TEST(Simulator, UpdatesSeeTheSameStepsValues) {
  // Two delays in a ring swap their values every step, whatever their order.
  Model m = BuildXml(R"(<diagram name="ring" rate="1" duration="4">
      <block name="a" type="Delay"><param name="initial" value="1"/></block>
      <block name="b" type="Delay"><param name="initial" value="2"/></block>
      <connect from="a.out" to="b.in"/>
      <connect from="b.out" to="a.in"/>
      <probe name="a" signal="a.out"/>
    </diagram>)");
  auto p = RunProbes(m);
  EXPECT_EQ(p["a"], (std::vector<double>{1, 2, 1, 2}));
}

TEST(Simulator, StepsAreRoundOfDurationTimesRate) {
  ModelOptions o;
  o.duration = 0.0105;
  Model m = BuildXml(R"(<diagram name="n" rate="1000" duration="1">
      <block name="c" type="Constant"/><probe name="c" signal="c.out"/></diagram>)",
                     o);
  EXPECT_EQ(m.steps, 11);  // round(10.5) = 11
}

TEST(Simulator, NonFiniteSignalIsARunError) {
  Model m = BuildXml(R"(<diagram name="blow" rate="1" duration="2000">
      <block name="u" type="Step"/>
      <block name="sum" type="Sum"/>
      <block name="z" type="Delay"/>
      <block name="g" type="Gain"><param name="k" value="10"/></block>
      <connect from="u.out" to="sum.in1"/>
      <connect from="g.out" to="sum.in2"/>
      <connect from="sum.out" to="z.in"/>
      <connect from="z.out" to="g.in"/>
    </diagram>)");
  EXPECT_THROW(RunProbes(m), RunError);
}

// Step() interleaves the updates with the outputs; every signal and state
// must be what ComputeOutputs() then Advance() give, to the bit. The diagram
// has the orders that matter: a mirror without feedthrough read before its
// inputs are computed, feedthrough filters, a strictly proper filter, two
// delays in a ring, and noise.
TEST(Simulator, StepIsComputeOutputsThenAdvanceToTheBit) {
  const std::string xml = R"(<diagram name="d" rate="2048" duration="1">
      <include file="suspension.xml"/>
      <block name="g" type="WhiteNoise"><param name="sigma" value="1e-7"/></block>
      <block name="sus" type="SuspensionSOS"><param name="g_x" value="3"/>
        <param name="pitch0" value="1e-6"/><param name="yaw0" value="1e-6"/></block>
      <connect from="g.out" to="sus.x_sp"/>
      <block name="late" type="Filter"><param name="sos" value="0 0.05 0 1 -1.5 0.6"/></block>
      <block name="a" type="Delay"><param name="initial" value="1"/></block>
      <block name="b" type="Delay"><param name="initial" value="2"/></block>
      <block name="sum" type="Sum"/>
      <connect from="sum.out" to="late.in"/>
      <connect from="late.out" to="a.in"/>
      <connect from="a.out" to="b.in"/>
      <connect from="b.out" to="sum.in1"/>
      <connect from="sus.x" to="sum.in2"/>
    </diagram>)";
  for (const bool fuse : {false, true}) {
    Model one = BuildXml(xml), two = BuildXml(xml);
    if (fuse) {
      FuseLinearBlocks(one);
      FuseLinearBlocks(two);
    }
    Simulator phases(one), step(two);
    ASSERT_EQ(one.blocks.size(), two.blocks.size());
    for (long k = 0; k < 2048; ++k) {
      phases.ComputeOutputs();
      phases.Advance();
      step.Step();
      ASSERT_EQ(phases.states(), step.states()) << "step " << k;
      for (size_t b = 0; b < one.blocks.size(); ++b)
        for (int p = 0; p < static_cast<int>(one.blocks[b].block->outputs().size()); ++p)
          ASSERT_EQ(*phases.Signal({static_cast<int>(b), p}),
                    *step.Signal({static_cast<int>(b), p}))
              << one.blocks[b].path << " step " << k;
    }
    EXPECT_EQ(step.step(), 2048);
    // The ring of delays and the suspension did move.
    Model fresh = BuildXml(xml);
    EXPECT_NE(step.states(), Simulator(fresh).states());
  }
}

// A run flushes subnormal numbers to zero (Simulator.h says why), and the
// thread's mode is back afterwards.
TEST(Simulator, ARunFlushesSubnormalsToZero) {
  Model m = BuildXml(R"(<diagram name="halve" rate="1" duration="1100">
      <block name="z" type="Delay"><param name="initial" value="1"/></block>
      <block name="g" type="Gain"><param name="k" value="0.5"/></block>
      <connect from="z.out" to="g.in"/><connect from="g.out" to="z.in"/>
      <probe name="y" signal="z.out"/></diagram>)");
  const std::vector<double> y = RunProbes(m)["y"];
  ASSERT_EQ(y.size(), 1100u);
  for (int k = 0; k <= 1022; ++k) ASSERT_EQ(y[k], std::ldexp(1.0, -k)) << k;
#if defined(__SSE2__) || defined(__aarch64__)
  for (int k = 1023; k < 1100; ++k) ASSERT_EQ(y[k], 0.0) << k;
#endif
  volatile double tiny = std::ldexp(1.0, -1030);
  EXPECT_EQ(tiny * 2, std::ldexp(1.0, -1029));
}

// A damped suspension on seismic noise, with white noise and a delay:
// every kind of state a run carries (continuous, a generator's words, a
// shaping filter's state, fused and not).
const char* kNoisySuspension = R"(<diagram name="n" rate="2048" duration="2">
    <include file="suspension.xml"/>
    <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/>
      <param name="seed" value="3"/></block>
    <block name="w" type="WhiteNoise"><param name="sigma" value="1e-9"/></block>
    <block name="sum" type="Sum"/>
    <block name="late" type="Delay"><param name="samples" value="3"/></block>
    <block name="sus" type="SuspendedMirror">
      <param name="g_x" value="12"/><param name="g_pitch" value="9.7"/>
      <param name="g_yaw" value="10.7"/></block>
    <connect from="ground.out" to="sum.in1"/><connect from="w.out" to="sum.in2"/>
    <connect from="sum.out" to="late.in"/><connect from="late.out" to="sus.x_sp"/>
    <probe name="x" signal="sus.x"/><probe name="pitch" signal="sus.pitch"/>
  </diagram>)";

std::vector<double> RunAlone(const Program& program) {
  Simulator sim(program);
  std::vector<double> out;
  RowSink first([&](const Row& r) { out.push_back(r.value(0)); });
  Run(program, sim, {&first});
  return out;
}
std::vector<double> RunAlone(const Model& m) { return RunAlone(Compile(m, AsBuilt())); }

TEST(Simulator, TwoSimulatorsOfOneModelRunAtOnceInTwoThreads) {
  for (const bool fuse : {false, true}) {
    Model m = BuildXml(kNoisySuspension);
    if (fuse) FuseLinearBlocks(m);
    const Program program = Compile(m, AsBuilt());
    const std::vector<double> alone = RunAlone(program);
    std::vector<double> a, b;
    std::thread ta([&] { a = RunAlone(program); });
    std::thread tb([&] { b = RunAlone(program); });
    ta.join();
    tb.join();
    ASSERT_EQ(alone.size(), 4096u);
    EXPECT_EQ(a, alone);
    EXPECT_EQ(b, alone);
    // The noise did move the mirror.
    EXPECT_GT(*std::max_element(alone.begin(), alone.end()) -
                  *std::min_element(alone.begin(), alone.end()),
              0);
  }
}

TEST(Simulator, ARunSavedMidwayAndRestoredIntoAFreshSimulatorContinuesBitForBit) {
  for (const bool fuse : {false, true}) {
    Model m = BuildXml(kNoisySuspension);
    if (fuse) FuseLinearBlocks(m);
    const std::vector<double> alone = RunAlone(m);
    RunState half;
    {
      Simulator first(m);
      for (long k = 0; k < 1500; ++k) first.Step();
      half = first.Save();
      // Spoil the first simulator afterwards: the saved state is a copy.
      for (long k = 0; k < 10; ++k) first.Step();
    }
    EXPECT_EQ(half.step, 1500);
    EXPECT_FALSE(half.words.empty());  // the generators' state is part of it
    Simulator second(m);
    second.Restore(half);
    const double* x = second.Signal(m.probes[0].signal);
    for (long k = 1500; k < 4096; ++k) {
      second.Step();
      ASSERT_EQ(*x, alone[k]) << "step " << k << (fuse ? " fused" : "");
    }
    // A state of another model is refused.
    Model other = BuildXml(R"(<diagram name="d" rate="10" duration="1">
        <block name="z" type="Delay"/></diagram>)");
    Simulator wrong(other);
    EXPECT_THROW(wrong.Restore(half), std::invalid_argument);
  }
}

}  // namespace e2e::test
