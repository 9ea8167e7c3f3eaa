#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/compile/Fuse.h"
#include "engine/run/Simulator.h"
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

// The largest difference of probe `name` between two runs, relative to
// its largest value in the first (which must not be 0).
double WorstRelative(std::map<std::string, std::vector<double>>& a,
                     std::map<std::string, std::vector<double>>& b, const std::string& name) {
  double scale = 0, worst = 0;
  for (size_t k = 0; k < a[name].size(); ++k) {
    scale = std::max(scale, std::fabs(a[name][k]));
    worst = std::max(worst, std::fabs(a[name][k] - b[name][k]));
  }
  EXPECT_GT(scale, 0) << name;
  return worst / scale;
}

TEST(Fuse, FoldsTheControllerMatricesAndKeepsTheTrajectory) {
  Model plain = BuildXml(With("")), fused = BuildXml(With(""));
  const size_t before = fused.blocks.size();
  const int removed = FuseLinearBlocks(fused);
  // OSEM·input → one matrix, output·coils → one, the three force sums
  // bypassed, the G4 constant dropped: 13 blocks become 7 (noise, mirror,
  // two matrices, three damping filters).
  EXPECT_EQ(before, 13u);
  EXPECT_EQ(removed, 6);
  std::vector<std::string> types;
  for (const FlatBlock& b : fused.blocks) types.push_back(b.type);
  std::sort(types.begin(), types.end());
  EXPECT_EQ(types,
            (std::vector<std::string>{"FilterBank", "FilterBank", "FilterBank", "FusedMatrix",
                                      "FusedMatrix", "RigidBody", "WhiteNoise"}));
  auto a = RunProbes(plain), b = RunProbes(fused);
  for (const char* name : {"x", "pitch", "yaw"})
    EXPECT_LT(WorstRelative(a, b, name), 1e-12) << name;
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

// Blocks at a rate of their own are fused with neighbours of that rate
// only: a controller's matrices at a quarter of the rate fold at that rate;
// a pass-through that samples a faster signal for a faster reader
// stays (it holds between its steps); one whose input has its own rate goes.
TEST(Fuse, BlocksOfOneRateFuseAndKeepTheirRate) {
  const std::string xml = R"xml(<diagram name="m" rate="1024" duration="2">
      <block name="s" type="Sine"><param name="frequency" value="3"/></block>
      <block name="n" type="WhiteNoise"><param name="sigma" value="1"/></block>
      <block name="in" type="Matrix" rate="256"><param name="rows" value="1 2; 3 -1"/></block>
      <block name="f1" type="FilterBank" rate="256"><param name="design" value="zpk([],[5],1,&quot;n&quot;)"/></block>
      <block name="f2" type="FilterBank" rate="256"><param name="design" value="zpk([1],[20;20],1,&quot;n&quot;)"/></block>
      <block name="out" type="Matrix" rate="256"><param name="rows" value="1 1"/></block>
      <block name="hold" type="Gain" rate="256"><param name="k" value="1"/></block>
      <block name="z" type="Delay"/>
      <block name="through" type="Gain" rate="256"><param name="k" value="1"/></block>
      <block name="m" type="Gain"><param name="k" value="3"/></block>
      <block name="g4" type="Gain" rate="256"><param name="k" value="5"/></block>
      <block name="g5" type="Gain" rate="256"><param name="k" value="2"/></block>
      <block name="fast" type="Gain"><param name="k" value="7"/></block>
      <connect from="s.out" to="in.in1"/><connect from="n.out" to="in.in2"/>
      <connect from="in.out1" to="f1.in"/><connect from="in.out2" to="f2.in"/>
      <connect from="f1.out" to="out.in1"/><connect from="f2.out" to="out.in2"/>
      <connect from="n.out" to="hold.in"/><connect from="hold.out" to="z.in"/>
      <connect from="out.out1" to="through.in"/><connect from="through.out" to="m.in"/>
      <connect from="n.out" to="g4.in"/><connect from="g4.out" to="g5.in"/>
      <connect from="g5.out" to="fast.in"/>
      <probe name="held" signal="z.out"/><probe name="ctrl" signal="m.out"/>
      <probe name="g" signal="fast.out"/></diagram>)xml";
  Model plain = BuildXml(xml), fused = BuildXml(xml);
  FuseLinearBlocks(fused);
  std::map<std::string, long> period_of;
  for (const FlatBlock& b : fused.blocks) period_of[b.type + " " + b.path] = b.period;
  EXPECT_EQ(period_of["Matrix in"], 4);
  EXPECT_EQ(period_of["FilterBank f1"], 4);
  EXPECT_EQ(period_of["FusedMatrix through"], 4);  // out folded into through, at 256 Hz
  EXPECT_EQ(period_of["Gain hold"], 4);            // kept: it holds n between its steps for z
  EXPECT_GE(fused.FindBlock("g5"), 0);             // g4 folded into it, still at 256 Hz
  EXPECT_EQ(fused.FindBlock("g4"), -1);
  EXPECT_EQ(fused.FindBlock("out"), -1);
  EXPECT_EQ(period_of["FusedMatrix g5"], 4);
  EXPECT_GE(fused.FindBlock("fast"), 0);  // not merged across rates
  auto a = RunProbes(plain), b = RunProbes(fused);
  for (const char* name : {"held", "ctrl", "g"})
    EXPECT_LT(WorstRelative(a, b, name), 1e-12) << name;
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

// A controller of three channels between two matrices: a FilterBank with an
// offset, a gain and a limit that clips, a plain Filter, and a FilterBank of
// three sections; the output matrix reads them out of order. SUBST is
// replaced to vary the diagram.
const char* kController = R"(<diagram name="c" rate="1024" duration="4">
    <block name="s1" type="Sine"><param name="frequency" value="3"/></block>
    <block name="s2" type="Sine"><param name="frequency" value="7"/>
      <param name="amplitude" value="0.5"/></block>
    <block name="box_in" type="Matrix"><param name="rows" value="1 0.5; -0.25 2; 0.75 -1"/></block>
    <block name="f1" type="FilterBank"><param name="design" value='zpk([1],[10;20],1,"n")'/>
      <param name="offset" value="0.1"/><param name="gain" value="3"/>
      <param name="limit" value="LIMIT"/></block>
    <block name="f2" type="Filter"><param name="design" value='zpk([],[5],1,"n")'/></block>
    <block name="f3" type="FilterBank"><param name="design" value='zpk([2;3],[30;40;50;60;70],1,"n")'/>
      <param name="gain" value="-2"/></block>
    <block name="out" type="Matrix"><param name="rows" value="1 2 3; -4 0.5 6"/></block>
    <connect from="s1.out" to="box_in.in1"/><connect from="s2.out" to="box_in.in2"/>
    <connect from="box_in.out1" to="f1.in"/><connect from="box_in.out2" to="f2.in"/>
    <connect from="box_in.out3" to="f3.in"/>
    <connect from="f3.out" to="out.in1"/><connect from="f1.out" to="out.in2"/>
    <connect from="f2.out" to="out.in3"/>
    <probe name="y1" signal="out.out1"/><probe name="y2" signal="out.out2"/>SUBST</diagram>)";

std::string Controller(const std::string& limit, const std::string& subst = "") {
  std::string s = kController;
  s.replace(s.find("LIMIT"), 5, limit);
  s.replace(s.find("SUBST"), 5, subst);
  return s;
}

// The same with f2 given as one section: "b0 b1 b2 a0 a1 a2".
std::string ControllerWithF2(const std::string& sos) {
  const std::string design = R"(<param name="design" value='zpk([],[5],1,"n")'/>)";
  std::string s = Controller("0");
  s.replace(s.find(design), design.size(), R"(<param name="sos" value=")" + sos + R"("/>)");
  return s;
}

int CountType(const Model& m, const std::string& type) {
  return static_cast<int>(std::count_if(m.blocks.begin(), m.blocks.end(),
                                        [&](const FlatBlock& b) { return b.type == type; }));
}

TEST(Fuse, AControllersFiltersStayBlocksAndItsNumbersStayTheSame) {
  for (const char* limit : {"0", "0.8"}) {
    Model plain = BuildXml(Controller(limit)), fused = BuildXml(Controller(limit));
    // The matrices have nothing to fold into: the controller runs as drawn.
    EXPECT_EQ(FuseLinearBlocks(fused), 0);
    EXPECT_EQ(CountType(fused, "Filter") + CountType(fused, "FilterBank"), 3);
    auto a = RunProbes(plain), b = RunProbes(fused);
    double peak = 0;
    for (const char* name : {"y1", "y2"}) {
      ASSERT_EQ(a[name].size(), 4096u);
      for (size_t k = 0; k < a[name].size(); ++k) {
        ASSERT_EQ(b[name][k], a[name][k]) << name << " at step " << k;
        peak = std::max(peak, std::fabs(a[name][k]));
      }
    }
    EXPECT_GT(peak, 0.1);
  }
  // The limit does clip: the two runs differ.
  Model a = BuildXml(Controller("0")), b = BuildXml(Controller("0.8"));
  EXPECT_NE(RunProbes(a)["y1"], RunProbes(b)["y1"]);
}

TEST(Fuse, AStateThatBlowsUpIsNamedAsInTheDiagram) {
  Model m = BuildXml(ControllerWithF2("1 0 0 1 -2.5 0"));  // a pole at z = 2.5
  FuseLinearBlocks(m);
  try {
    RunProbes(m);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("out.out1"), std::string::npos) << e.what();
  }
}

}  // namespace e2e::test
