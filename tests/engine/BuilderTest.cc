// Diagrams built in C++ (engine/model/Builder.h): the model of the XML the
// calls stand for, to the bit; errors at the C++ line of the call at fault.
#include <gtest/gtest.h>

#include "engine/model/Builder.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

// examples/seismic_sos.xml as calls, shortened, with a parameter of the
// diagram used by a block and a white ground added to the seismic one.
DiagramBuilder SeismicSos() {
  DiagramBuilder d("seismic_sos");
  d.Rate(1024).Duration(20);
  d.Param("white", 1e-9);
  d.Include("suspension.xml");
  d.Add("ground", "SeismicNoise").Set("model", "NLNM").Set("seed", 1);
  d.Add("white", "WhiteNoise").Set("sigma", "white").Set("seed", "3");
  d.Add("sum", "Sum");
  d.Add("sus", "SuspensionSOS").Set("g_x", 0.25);
  d.Connect("ground.out", "sum.in1");
  d.Connect("white.out", "sum.in2");
  d.Connect("sum.out", "sus.x_sp");
  d.Probe("ground", "sum.out", 4);
  d.Probe("x", "sus.x");
  d.Probe("pitch", "sus.pitch", 3);
  return d;
}

const char* kSeismicSosXml = R"(<diagram name="seismic_sos" rate="1024" duration="20">
  <param name="white" value="1e-9"/>
  <include file="suspension.xml"/>
  <block name="ground" type="SeismicNoise">
    <param name="model" value="NLNM"/><param name="seed" value="1"/></block>
  <block name="white" type="WhiteNoise">
    <param name="sigma" value="white"/><param name="seed" value="3"/></block>
  <block name="sum" type="Sum"/>
  <block name="sus" type="SuspensionSOS"><param name="g_x" value="0.25"/></block>
  <connect from="ground.out" to="sum.in1"/><connect from="white.out" to="sum.in2"/>
  <connect from="sum.out" to="sus.x_sp"/>
  <probe name="ground" signal="sum.out" every="4"/><probe name="x" signal="sus.x"/>
  <probe name="pitch" signal="sus.pitch" every="3"/>
</diagram>)";

}  // namespace

TEST(Builder, ADiagramOfCallsRunsAsItsXmlToTheBit) {
  const Model built = SeismicSos().Build(StandardPrimitives());
  const Model read = BuildXml(kSeismicSosXml);
  ASSERT_EQ(built.blocks.size(), read.blocks.size());
  for (size_t b = 0; b < built.blocks.size(); ++b) {
    EXPECT_EQ(built.blocks[b].path, read.blocks[b].path);
    EXPECT_EQ(built.blocks[b].type, read.blocks[b].type);
  }
  EXPECT_EQ(built.order, read.order);
  EXPECT_EQ(built.steps, 20 * 1024);
  const auto a = RunProbes(built), b = RunProbes(read);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.at("ground").size(), 20u * 1024 / 4);
  EXPECT_EQ(a.at("pitch").size(), (20u * 1024 + 2) / 3);
  // The mirror moved, and the diagram's parameter reached the white noise:
  // set to zero, the ground is the seismic one alone.
  double moved = 0;
  for (double x : a.at("x")) moved = std::max(moved, std::fabs(x));
  EXPECT_GT(moved, 1e-9);
  ModelOptions quiet;
  quiet.sets = {{"white", "0"}};
  const auto c = RunProbes(SeismicSos().Build(StandardPrimitives(), quiet));
  EXPECT_NE(c.at("ground"), a.at("ground"));
  quiet.sets = {{"white", "0"}};
  EXPECT_EQ(c, RunProbes(BuildXml(kSeismicSosXml, quiet)));
}

// docs/architecture.md's example, as printed there.
TEST(Builder, TheDocumentedExampleRuns) {
  DiagramBuilder d("damped");
  d.Rate(16384).Duration(10).Include("suspension.xml");
  d.Add("ground", "WhiteNoise").Set("sigma", 1e-9);
  d.Add("sus", "SuspensionSOS").Set("g_x", 12);
  d.Connect("ground.out", "sus.x_sp").Probe("x", "sus.x");
  const Program program = Compile(d.Build(StandardPrimitives()), {});
  Simulator sim(program);
  StatsSink stats(program);
  e2e::Run(program, sim, {&stats});
  // Driven by 1 nm per sample of white ground, the mirror moves by a
  // fraction of it (isolated above its modes) but does move.
  EXPECT_GT(stats.rms(0), 1e-13);
  EXPECT_LT(stats.rms(0), 1e-8);
}

// Each mistake is reported at the line of the call that made it.
TEST(Builder, AMistakeIsAtTheLineOfItsCall) {
  auto message = [](const DiagramBuilder& d) {
    try {
      d.Build(StandardPrimitives());
    } catch (const DiagramError& e) {
      return std::string(e.what());
    }
    return std::string("built");
  };
  const std::string here = __FILE__;
  {
    DiagramBuilder d("t");
    d.Duration(1);
    const int line = __LINE__ + 1;
    d.Add("g", "Gian").Set("k", 2);
    const std::string m = message(d);
    EXPECT_EQ(m.rfind(here + ":" + std::to_string(line) + ": error: ", 0), 0u) << m;
    EXPECT_NE(m.find("Gain"), std::string::npos) << m;  // the suggestion
  }
  {
    DiagramBuilder d("t");
    d.Duration(1);
    d.Add("g", "Gain").Set("k", 1);
    const int line = __LINE__ + 1;
    d.Add("h", "Gain").Set("k", "1/0");
    d.Connect("g.out", "h.in");
    const std::string m = message(d);
    EXPECT_EQ(m.rfind(here + ":" + std::to_string(line) + ": error: ", 0), 0u) << m;
  }
  {
    DiagramBuilder d("t");
    d.Duration(1);
    d.Add("g", "Gain").Set("k", 1);
    const int line = __LINE__ + 1;
    d.Connect("g.out", "g.nothing");
    const std::string m = message(d);
    EXPECT_EQ(m.rfind(here + ":" + std::to_string(line) + ": error: ", 0), 0u) << m;
    EXPECT_NE(m.find("nothing"), std::string::npos) << m;
  }
  {
    DiagramBuilder d("t");
    const int line = __LINE__ + 1;
    EXPECT_THROW(d.Include("no_such_library.xml"), DiagramError);
    try {
      d.Include("no_such_library.xml");
    } catch (const DiagramError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(here + ":" + std::to_string(line + 2) + ": error: ", 0),
                0u)
          << e.what();
    }
  }
}

}  // namespace e2e::test
