// The suspension boxes of boxes/suspension.xml: the sensor constraint of
// eq. (82) and the equivalence of the whole controller loop with forces
// formed directly from the mirror coordinates (eqs. 97–98).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/Harness.h"

namespace e2e::test {

TEST(Suspension, FourSensorSignalsKeepTheConstraintOfEq82) {
  Model m = BuildXml(R"(<diagram name="s" rate="16384" duration="10">
      <include file="suspension.xml"/>
      <block name="g" type="Sine"><param name="amplitude" value="1e-6"/>
        <param name="frequency" value="0.7"/></block>
      <block name="sus" type="SuspensionLOS"><param name="pitch0" value="3e-6"/>
        <param name="yaw0" value="-2e-6"/><param name="g_x" value="1"/></block>
      <connect from="g.out" to="sus.x_sp"/><connect from="g.out" to="sus.yaw_sp"/>
      <probe name="m1" signal="sus.m1"/><probe name="m2" signal="sus.m2"/>
      <probe name="m3" signal="sus.m3"/><probe name="m4" signal="sus.m4"/></diagram>)");
  auto p = RunProbes(m);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < p["m1"].size(); ++k) {
    scale = std::max({scale, std::fabs(p["m1"][k]), std::fabs(p["m2"][k])});
    worst = std::max(worst, std::fabs(p["m1"][k] - p["m2"][k] + p["m3"][k] - p["m4"][k]));
  }
  EXPECT_GT(scale, 1e-7);
  EXPECT_LE(worst, 4 * 2.2e-16 * scale);  // rounding of the four sums
}

TEST(Suspension, WholeLoopEqualsForcesFormedFromTheCoordinates) {
  // The same filters G1…G3, once through sensors → input matrix →
  // controller → output matrix → coils, once as F = −m·G1(x),
  // τ = −I·G2(θ), −I·G3(φ) straight from the mirror (eqs. 97–98).
  const std::string common = R"(<param name="m" value="10.5"/><param name="R" value="0.125"/>
      <param name="H" value="0.10"/><param name="l" value="0.442"/><param name="b" value="6.83e-3"/>
      <param name="R1" value="1.67e-2"/><param name="R2" value="0.126"/>)";
  Model loop = BuildXml(R"(<diagram name="loop" rate="16384" duration="20">
      <include file="suspension.xml"/>
      <block name="sus" type="SuspendedMirror">)" +
                        common + R"(
        <param name="Rm" value="0.085"/><param name="x0" value="1e-6"/>
        <param name="pitch0" value="2e-6"/><param name="yaw0" value="-1e-6"/>
        <param name="g_x" value="1.5"/><param name="g_pitch" value="7"/>
        <param name="g_yaw" value="6"/>
        <param name="filter_pitch" value='zpk([0],[10;40],6.283185307179586,"n")'/></block>
      <probe name="x" signal="sus.x"/><probe name="pitch" signal="sus.pitch"/>
      <probe name="yaw" signal="sus.yaw"/></diagram>)");
  const char* vel = "zpk([0],[30;30],6.283185307179586,&quot;n&quot;)";
  const char* pitch_filter = "zpk([0],[10;40],6.283185307179586,&quot;n&quot;)";
  Model direct = BuildXml(std::string(R"(<diagram name="direct" rate="16384" duration="20">
      <param name="I" value="10.5*(3*0.125^2 + 0.10^2)/12"/>
      <block name="mirror" type="RigidBody">)") +
                          common + R"(
        <param name="x0" value="1e-6"/><param name="pitch0" value="2e-6"/>
        <param name="yaw0" value="-1e-6"/></block>
      <block name="G1" type="FilterBank"><param name="design" value=")" +
                          vel + R"("/>
        <param name="gain" value="-10.5*1.5"/></block>
      <block name="G2" type="FilterBank">
        <param name="design" value=")" +
                          std::string(pitch_filter) + R"("/>
        <param name="gain" value="-I*7"/></block>
      <block name="G3" type="FilterBank"><param name="design" value=")" +
                          vel + R"("/>
        <param name="gain" value="-I*6"/></block>
      <connect from="mirror.x" to="G1.in"/><connect from="G1.out" to="mirror.F_x"/>
      <connect from="mirror.pitch" to="G2.in"/><connect from="G2.out" to="mirror.tau_pitch"/>
      <connect from="mirror.yaw" to="G3.in"/><connect from="G3.out" to="mirror.tau_yaw"/>
      <probe name="x" signal="mirror.x"/><probe name="pitch" signal="mirror.pitch"/>
      <probe name="yaw" signal="mirror.yaw"/></diagram>)");
  auto a = RunProbes(loop), b = RunProbes(direct);
  for (const char* name : {"x", "pitch", "yaw"}) {
    double scale = 0, worst = 0;
    for (size_t k = 0; k < a[name].size(); ++k) {
      scale = std::max(scale, std::fabs(b[name][k]));
      worst = std::max(worst, std::fabs(a[name][k] - b[name][k]));
    }
    EXPECT_LT(worst / scale, 1e-12) << name;
    // And the loop does damp: the motion at the end is far below the start.
    EXPECT_LT(std::fabs(a[name].back()), 0.05 * scale) << name;
  }
}

}  // namespace e2e::test
