#include <gtest/gtest.h>

#include <cmath>

#include "engine/Fuse.h"
#include "engine/Simulator.h"
#include "tests/Harness.h"

namespace e2e::test {

const char* kDamped = R"(<diagram name="d" rate="2048" duration="5">
    <include file="suspension.xml"/>
    <block name="g" type="WhiteNoise"><param name="sigma" value="1e-7"/></block>
    <block name="sus" type="SuspensionLOS"><param name="g_x" value="3"/>
      <param name="pitch0" value="1e-6"/><param name="yaw0" value="1e-6"/></block>
    <connect from="g.out" to="sus.x_sp"/>
    <probe name="x" signal="sus.x"/><probe name="pitch" signal="sus.pitch"/>
    <probe name="yaw" signal="sus.yaw"/>PROBES</diagram>)";

std::string With(const std::string& probes) {
  std::string s = kDamped;
  s.replace(s.find("PROBES"), 6, probes);
  return s;
}

TEST(Fuse, FoldsTheControllerMatricesAndKeepsTheTrajectory) {
  Model plain = BuildXml(With("")), fused = BuildXml(With(""));
  const size_t before = fused.blocks.size();
  const int removed = FuseLinearBlocks(fused);
  Simulator::Relocate(fused);
  // OSEM·input → one matrix, output·coils → one, the three force sums
  // bypassed, the G4 constant dropped: 13 blocks become 7.
  EXPECT_EQ(before, 13u);
  EXPECT_EQ(removed, 6);
  auto a = RunProbes(plain), b = RunProbes(fused);
  for (const char* name : {"x", "pitch", "yaw"}) {
    double scale = 0, worst = 0;
    for (size_t k = 0; k < a[name].size(); ++k) {
      scale = std::max(scale, std::fabs(a[name][k]));
      worst = std::max(worst, std::fabs(a[name][k] - b[name][k]));
    }
    EXPECT_LT(worst, 1e-12 * scale) << name;
  }
}

TEST(Fuse, ProbedSignalsAreNotFusedAway) {
  Model m = BuildXml(
      With(R"(<probe name="m1" signal="sus.m1"/><probe name="F" signal="sus.coil_F_x"/>)"));
  Model plain = BuildXml(
      With(R"(<probe name="m1" signal="sus.m1"/><probe name="F" signal="sus.coil_F_x"/>)"));
  FuseLinearBlocks(m);
  EXPECT_GE(m.FindBlock("sus.sus.osem.U"), 0);
  auto a = RunProbes(plain), b = RunProbes(m);
  for (const char* name : {"m1", "F", "x"}) {
    double scale = 0;
    for (double v : a[name]) scale = std::max(scale, std::fabs(v));
    EXPECT_GT(scale, 0) << name;
    for (size_t k = 0; k < a[name].size(); ++k)
      ASSERT_NEAR(b[name][k], a[name][k], 1e-12 * scale) << name << " at step " << k;
  }
}

TEST(Fuse, ChainOfGainsBecomesOneMatrixWithTheProduct) {
  Model m = BuildXml(R"(<diagram name="g" rate="10" duration="1">
      <block name="s" type="Sine"><param name="frequency" value="1"/></block>
      <block name="a" type="Gain"><param name="k" value="2"/></block>
      <block name="b" type="Sum"><param name="signs" value="+-"/></block>
      <block name="c" type="Gain"><param name="k" value="3"/></block>
      <block name="z" type="Delay"/>
      <connect from="s.out" to="a.in"/><connect from="a.out" to="b.in1"/>
      <connect from="s.out" to="b.in2"/><connect from="b.out" to="c.in"/>
      <connect from="c.out" to="z.in"/><probe name="y" signal="z.out"/></diagram>)");
  EXPECT_EQ(FuseLinearBlocks(m), 2);
  auto y = RunProbes(m)["y"];
  for (size_t k = 1; k < y.size(); ++k)
    EXPECT_NEAR(y[k], 3 * (2 - 1) * std::sin(2 * M_PI * (k - 1) / 10.0), 1e-15);
}

}  // namespace e2e::test
