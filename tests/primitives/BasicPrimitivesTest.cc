#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>

#include "engine/core/Catalogue.h"
#include "tests/Harness.h"

namespace e2e::test {

TEST(Constant, ComputesOutput) {
  EXPECT_EQ(RunPrimitive("Constant", {{"value", "2.5"}}, {}, 3)[0],
            (std::vector<double>{2.5, 2.5, 2.5}));
}

TEST(Step, SwitchesAtTime) {
  auto y = RunPrimitive("Step", {{"time", "0.002"}, {"before", "-1"}, {"after", "3"}}, {}, 5);
  EXPECT_EQ(y[0], (std::vector<double>{-1, -1, 3, 3, 3}));
}

TEST(Sine, ComputesOutput) {
  auto y = RunPrimitive(
      "Sine", {{"amplitude", "2"}, {"frequency", "50"}, {"phase", "0.1"}, {"offset", "1"}}, {}, 20);
  for (int k = 0; k < 20; ++k)
    EXPECT_NEAR(y[0][k], 1 + 2 * std::sin(2 * M_PI * 50 * k / 1000.0 + 0.1), 1e-14);
}

TEST(WhiteNoise, HasTheGivenSigmaAndIsReproducible) {
  auto a = RunPrimitive("WhiteNoise", {{"sigma", "3"}, {"seed", "7"}}, {}, 200000)[0];
  auto b = RunPrimitive("WhiteNoise", {{"sigma", "3"}, {"seed", "7"}}, {}, 1000)[0];
  auto c = RunPrimitive("WhiteNoise", {{"sigma", "3"}, {"seed", "8"}}, {}, 1000)[0];
  EXPECT_TRUE(std::equal(b.begin(), b.end(), a.begin()));
  const double mean = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  double var = 0, cross = 0;
  for (size_t k = 0; k < a.size(); ++k) var += (a[k] - mean) * (a[k] - mean) / a.size();
  for (size_t k = 0; k < c.size(); ++k) cross += b[k] * c[k] / (9.0 * c.size());
  EXPECT_NEAR(mean, 0, 5 * 3 / std::sqrt(2e5));
  EXPECT_NEAR(std::sqrt(var), 3, 3 * 0.01);
  EXPECT_LT(std::fabs(cross), 5 / std::sqrt(1000.0));  // different seeds: uncorrelated
}

TEST(Gain, ComputesOutputAndIsDirectFeedthrough) {
  // y_k = k·u_k: the output of a step reads the input of the same step.
  auto y = RunPrimitive("Gain", {{"k", "-2"}}, {{1, 2, 3}}, 3);
  EXPECT_EQ(y[0], (std::vector<double>{-2, -4, -6}));
  // Declared so, and scheduled so: two gains in a ring are an algebraic loop.
  Model m = BuildXml(R"(<diagram name="g" rate="1" duration="1">
      <block name="g" type="Gain"><param name="k" value="2"/></block></diagram>)");
  EXPECT_EQ(m.blocks[0].block->outputs()[0].reads, (std::vector<int>{0}));
  EXPECT_THROW(BuildXml(R"(<diagram name="g" rate="1" duration="1">
      <block name="a" type="Gain"><param name="k" value="2"/></block>
      <block name="b" type="Gain"><param name="k" value="2"/></block>
      <connect from="a.out" to="b.in"/><connect from="b.out" to="a.in"/></diagram>)"),
               DiagramError);
}

TEST(Sum, TakesOneInputPerSign) {
  auto y = RunPrimitive("Sum", {{"signs", "+-+"}}, {{1, 1}, {2, 5}, {10, 20}}, 2);
  EXPECT_EQ(y[0], (std::vector<double>{9, 16}));
}

TEST(Product, ComputesOutput) {
  auto y = RunPrimitive("Product", {}, {{2, 3}, {4, -1}}, 2);
  EXPECT_EQ(y[0], (std::vector<double>{8, -3}));
}

TEST(Threshold, RisesAtOnFallsBelowOffAndHoldsInTheBand) {
  // on = 2, off = 1: the band [1, 2) keeps the last state.
  const std::vector<double> in{0, 1.5, 2, 1.5, 1, 0.999, 1.5, 2.5, 1, 0};
  auto y = RunPrimitive("Threshold", {{"on", "2"}, {"off", "1"}, {"high", "5"}, {"low", "-1"}},
                        {in}, in.size());
  EXPECT_EQ(y[0], (std::vector<double>{-1, -1, 5, 5, 5, -1, -1, 5, 5, -1}));
  // Started high, the band holds it high; without `off` there is no band.
  auto h =
      RunPrimitive("Threshold", {{"on", "2"}, {"off", "1"}, {"initial", "high"}}, {{1.5, 0.5}}, 2);
  EXPECT_EQ(h[0], (std::vector<double>{1, 0}));
  auto n = RunPrimitive("Threshold", {{"on", "2"}}, {{1.999, 2, 1.999}}, 3);
  EXPECT_EQ(n[0], (std::vector<double>{0, 1, 0}));
}

TEST(Switch, PassesIn2FromTheThresholdOn) {
  auto y = RunPrimitive("Switch", {{"threshold", "0.5"}},
                        {{1, 2, 3, 4}, {10, 20, 30, 40}, {0, 0.5, 0.4999, 7}}, 4);
  EXPECT_EQ(y[0], (std::vector<double>{1, 20, 3, 40}));
}

TEST(Saturation, ClampsToTheRange) {
  auto y = RunPrimitive("Saturation", {{"limit", "2"}}, {{-3, -2, 0.5, 2, 7}}, 5);
  EXPECT_EQ(y[0], (std::vector<double>{-2, -2, 0.5, 2, 2}));
  auto a = RunPrimitive("Saturation", {{"lower", "-1"}, {"upper", "3"}}, {{-5, 4, 1}}, 3);
  EXPECT_EQ(a[0], (std::vector<double>{-1, 3, 1}));
  // A NaN is not clipped into range: it reaches the run's check of signals.
  EXPECT_THROW(RunPrimitive("Saturation", {{"limit", "1"}}, {{0, NAN}}, 2), RunError);
}

TEST(Matrix, ComputesEachRow) {
  auto y = RunPrimitive("Matrix", {{"rows", "1 1 1; 1 -1 0"}}, {{1}, {2}, {4}}, 1);
  ASSERT_EQ(y.size(), 2u);
  EXPECT_EQ(y[0][0], 7);
  EXPECT_EQ(y[1][0], -1);
}

TEST(Delay, DelaysBySamplesWithInitialValue) {
  auto y = RunPrimitive("Delay", {{"samples", "3"}, {"initial", "9"}}, {{1, 2, 3, 4, 5, 6}}, 6);
  EXPECT_EQ(y[0], (std::vector<double>{9, 9, 9, 1, 2, 3}));
}

TEST(FileSource, ReadsOneRowPerStepByNameOrIndex) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/data.csv") << "t,a,b\n0,1,10\n1,2,20\n2,3,30\n";
  std::ofstream(dir + "/d.xml") << R"(<diagram name="f" rate="1" duration="3">
      <block name="a" type="FileSource"><param name="file" value="data.csv"/>
        <param name="column" value="a"/></block>
      <block name="b" type="FileSource"><param name="file" value="data.csv"/>
        <param name="column" value="3"/></block>
      <probe name="a" signal="a.out"/><probe name="b" signal="b.out"/></diagram>)";
  Model m = LoadModel(dir + "/d.xml", StandardPrimitives());
  auto p = RunProbes(m);
  EXPECT_EQ(p["a"], (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(p["b"], (std::vector<double>{10, 20, 30}));
}

// The diagram of one sample instance of `type` (lit and seen, if optical)
// with `extra` parameters beside its sample's.
std::string SampleDiagram(const PrimitiveType& type, const std::string& csv,
                          const std::map<std::string, std::string>& extra = {}) {
  std::map<std::string, std::string> given(type.sample.begin(), type.sample.end());
  for (const auto& [name, value] : extra) given[name] = value;
  std::string params;
  for (const auto& [name, value] : given)
    params += "<param name=\"" + name + "\" value='" +
              (type.type == "FileSource" && name == "file" ? csv : value) + "'/>";
  // An optical component runs in a network: lit by a Laser, seen by a Photodiode.
  std::string light;
  const Surroundings around = LightAround(type, "b");
  for (const BlockDef& e : around.blocks)
    light += "<block name='" + e.name + "' type='" + e.type + "'/>";
  for (const ConnectDef& c : around.connects)
    light += "<connect from='" + c.from + "' to='" + c.to + "'/>";
  return "<diagram name='s' rate='16' duration='0.125'><block name='b' type='" + type.type + "'>" +
         params + "</block>" + light + "</diagram>";
}

TEST(Registry, TableIsSortedAndEveryTypeBuildsWithItsSample) {
  const auto& t = StandardPrimitives().types();
  ASSERT_GE(t.size(), 15u);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_LT(t[i - 1]->type, t[i]->type);
  // A table out of order is refused.
  EXPECT_THROW(Catalogue({t[1], t[0]}), std::logic_error);
  const std::string csv = WriteTemp("sample.csv", "a\n1\n2\n");
  for (const PrimitiveType* type : t) {
    SCOPED_TRACE(type->type);
    EXPECT_FALSE(type->summary.empty());
    EXPECT_EQ(StandardPrimitives().Find(type->type), type);
    Model m = BuildXml(SampleDiagram(*type, csv));
    const Block& b = *m.blocks[0].block;
    EXPECT_FALSE(b.outputs().empty());
    // Every output's direct inputs are among the declared inputs.
    for (const PortSpec& o : b.outputs())
      for (int i : o.reads) EXPECT_LT(i, static_cast<int>(b.inputs().size())) << o.name;
    // A sample runs.
    EXPECT_NO_THROW(RunProbes(m));
  }
}

// A parameter's declared range or words (engine/core/Params.h) are checked
// by the loader for every type, before the type's own build sees the value:
// a value just outside is refused at its line, naming the parameter and the
// range; and every default lies inside its own declaration.
TEST(Registry, EveryDeclaredRangeIsCheckedBeforeTheTypeBuilds) {
  const std::string csv = WriteTemp("sample.csv", "a\n1\n2\n");
  int checked = 0;
  for (const PrimitiveType* type : StandardPrimitives().types()) {
    for (const ParamSpec& spec : type->params) {
      SCOPED_TRACE(type->type + "." + spec.name);
      if (!spec.default_value.empty() && spec.range) {
        char* end = nullptr;
        const double v = std::strtod(spec.default_value.c_str(), &end);
        if (*end == '\0') {
          EXPECT_EQ(spec.Refuses(v), "") << "default " << spec.default_value;
        }
      }
      if (!spec.default_value.empty() && !spec.choices.empty()) {
        EXPECT_EQ(spec.Refuses(spec.default_value), "");
      }
      std::string outside, says;
      if (spec.range) {
        const ParamRange& r = *spec.range;
        const double v =
            std::isfinite(r.lo) ? (r.lo_open ? r.lo : r.lo - 1) : (r.hi_open ? r.hi : r.hi + 1);
        outside = fmt::format("{:.12g}", v);
        says = spec.name + " is " + outside + ", outside its range " + r.text;
      } else if (!spec.choices.empty()) {
        outside = "no-such-word";
        says = spec.name + " must be \"" + spec.choices[0];
      } else {
        continue;
      }
      try {
        BuildXml(SampleDiagram(*type, csv, {{spec.name, outside}}));
        ADD_FAILURE() << spec.name << "=" << outside << " was accepted";
      } catch (const DiagramError& e) {
        EXPECT_NE(std::string(e.what()).find("block 'b' (" + type->type + "): " + says),
                  std::string::npos)
            << e.what();
        EXPECT_GT(e.where().line, 0) << e.what();
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 60);  // the declarations that replaced the hand-written checks
}

}  // namespace e2e::test
