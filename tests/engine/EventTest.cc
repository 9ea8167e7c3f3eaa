// Events: a parameter changed during a run (<event time= set=>, run --event).
#include <gtest/gtest.h>

#include "engine/compile/Compile.h"
#include "engine/io/Csv.h"
#include "engine/model/Builder.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {
namespace {

const char* kGainAndIntegrator = R"(<diagram name="e" rate="1000" duration="0.03">
  <param name="gain" value="1"/>
  <block name="c" type="Constant"><param name="value" value="1"/></block>
  <block name="g" type="Gain"><param name="k" value="gain"/></block>
  <block name="i" type="Integrator"/>
  <connect from="c.out" to="g.in"/><connect from="g.out" to="i.in"/>
  <event time="0.0105" set="gain=3"/>
  <event time="0.02" set="c.value=-1"/>
  <probe name="y" signal="g.out"/><probe name="x" signal="i.out"/>
</diagram>)";

// The same diagram in C++ (engine/model/Builder.h).
DiagramBuilder GainAndIntegrator() {
  DiagramBuilder d("e");
  d.Rate(1000).Duration(0.03).Param("gain", 1);
  d.Add("c", "Constant").Set("value", 1);
  d.Add("g", "Gain").Set("k", "gain");
  d.Add("i", "Integrator");
  d.Connect("c.out", "g.in").Connect("g.out", "i.in");
  d.Event(0.0105, "gain=3").Event(0.02, "c.value=-1");
  d.Probe("y", "g.out").Probe("x", "i.out");
  return d;
}

// A change at T takes effect at the first step with t ≥ T (k = 11 for
// 10.5 ms at 1 kHz; k = 20 for 20 ms exactly), and the states carry on.
TEST(Events, TakeEffectAtTheFirstStepAtOrAfterTheirTime) {
  const Model m = GainAndIntegrator().Build(StandardPrimitives());
  EXPECT_EQ(RunProbes(BuildXml(kGainAndIntegrator)), RunProbes(m));  // the file's, to the bit
  ASSERT_EQ(m.events.size(), 2u);
  EXPECT_EQ(m.events[0].step, 11);
  EXPECT_EQ(m.events[1].step, 20);
  auto r = RunProbes(m);
  double integral = 0;
  for (long k = 0; k < 30; ++k) {
    const double expect = k < 11 ? 1.0 : (k < 20 ? 3.0 : -3.0);
    EXPECT_EQ(r["y"][k], expect) << k;
    EXPECT_DOUBLE_EQ(r["x"][k], integral) << k;  // forward Euler: the state before this step
    integral += expect / 1000;
  }
  // A second run of the same simulator starts from the diagram's own values.
  auto again = RunProbes(m);
  EXPECT_EQ(again["y"], r["y"]);
}

// run --event T:NAME=VALUE does what <event> does.
TEST(Events, CommandLineEventsAreDiagramEvents) {
  const std::string dir = TempDir();
  std::string plain = kGainAndIntegrator;
  for (const char* e : {"  <event time=\"0.0105\" set=\"gain=3\"/>\n",
                        "  <event time=\"0.02\" set=\"c.value=-1\"/>\n"})
    plain.erase(plain.find(e), std::string(e).size());
  const std::string a = WriteTemp("a.xml", kGainAndIntegrator), b = WriteTemp("b.xml", plain);
  ASSERT_EQ(RunCli("run " + a + " -o " + dir + "/a.csv").status, 0);
  const CliResult r =
      RunCli("run " + b + " --event 0.0105:gain=3 --event 0.02:c.value=-1 -o " + dir + "/b.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable ta = ReadCsv(dir + "/a.csv", true), tb = ReadCsv(dir + "/b.csv", true);
  EXPECT_EQ(ta.columns, tb.columns);
}

// Every probe of `m` compiled as `run` compiles it (fused, batched).
std::vector<std::vector<double>> RunCompiled(const Model& m) {
  const Program program = Compile(m, CompileOptions{});
  Simulator sim(program);
  MemorySink memory(program);
  e2e::Run(program, sim, {&memory});
  return memory.series();
}

// An event rebuilds only the blocks whose values it changes (their
// digests): `gain=3` the gain, `c.value=-1` the constant. The unit gain
// that fusion would bypass, and the constant it would fold, stay as drawn
// because an event changes them; the compiled run is the one as built.
TEST(Events, ChangeOnlyTheBlocksTheyTouch) {
  const Model m = BuildXml(kGainAndIntegrator);
  ASSERT_EQ(m.events.size(), 2u);
  using Changed = std::vector<std::pair<std::string, int>>;
  EXPECT_EQ(m.events[0].changed, (Changed{{"g", 1}}));
  EXPECT_EQ(m.events[1].changed, (Changed{{"c", 0}}));
  const auto built = RunProbes(m);
  const auto compiled = RunCompiled(m);
  EXPECT_EQ(compiled[0], built.at("y"));
  EXPECT_EQ(compiled[1], built.at("x"));
}

// A name a primitive reads inside its own text (a design string's corner)
// is part of what the block was built from: an event that changes it
// rebuilds the filter, and at t = 0 the run is the diagram built so.
TEST(Events, ReachTheNamesInsideATextParameter) {
  const std::string xml = R"x(<diagram name="e" rate="1024" duration="0.05">
  <param name="fc" value="30"/>
  <block name="n" type="WhiteNoise"/>
  <block name="f" type="Filter"><param name="design" value='zpk([],[fc],1,"n")'/></block>
  <connect from="n.out" to="f.in"/>
  <probe name="y" signal="f.out"/>EVENT
</diagram>)x";
  auto with = [&](const std::string& event) {
    std::string text = xml;
    text.replace(text.find("EVENT"), 5, event);
    return text;
  };
  const Model m = BuildXml(with(R"(<event time="0" set="fc=40"/>)"));
  ASSERT_EQ(m.events.size(), 1u);
  EXPECT_EQ(m.events[0].changed, (std::vector<std::pair<std::string, int>>{{"f", 1}}));
  ModelOptions set;
  set.sets["fc"] = "40";
  const auto given = RunProbes(BuildXml(with(""), set));
  EXPECT_EQ(RunProbes(m), given);
  EXPECT_NE(RunProbes(BuildXml(with(""))), given);
}

}  // namespace
}  // namespace e2e::test
