#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/core/ParamScope.h"
#include "tests/Harness.h"

namespace e2e::test {

TEST(ParamScope, ExpressionsSeeNamesAndFunctions) {
  ParamScope globals;
  globals.Define("Rm", "0.085", {"f", 1});
  globals.Define("k", "2*Rm", {"f", 2});
  ParamScope box(&globals);
  box.Define("g", "k^2 + sqrt(4) + abs(-1) + log(exp(1)) + cos(pi)", {"f", 3});
  EXPECT_DOUBLE_EQ(box.Number("g", {"f", 4}), 0.17 * 0.17 + 2 + 1 + 1 - 1);
  EXPECT_EQ(box.Matrix("1 -2 k", {"f", 5})[0], (std::vector<double>{1, -2, 0.17}));
  EXPECT_EQ(box.Matrix("1 1; 1 -1", {"f", 6}).size(), 2u);
}

TEST(ParamScope, UndefinedNameAndSelfReferenceAreErrors) {
  ParamScope s;
  s.Define("a", "b + 1", {"f", 1});
  s.Define("b", "a", {"f", 2});
  EXPECT_THROW(s.Number("a", {"f", 3}), DiagramError);
  try {
    s.Number("zz + 1", {"f", 9});
    FAIL();
  } catch (const DiagramError& e) {
    EXPECT_EQ(std::string(e.what()), "f:9: error: undefined name 'zz' in expression 'zz + 1'");
  }
}

const char* kLibrary = R"(<library name="lib">
  <box name="Inner">
    <param name="k" value="2"/>
    <input name="in"/><output name="out"/>
    <block name="g" type="Gain"><param name="k" value="k*scale"/></block>
    <connect from="in" to="g.in"/>
    <connect from="g.out" to="out"/>
    <probe name="mid" signal="g.out"/>
  </box>
  <box name="Outer">
    <param name="k" value="5"/>
    <input name="in"/><output name="out"/><output name="through"/>
    <block name="a" type="Inner"><param name="k" value="k + 1"/></block>
    <block name="b" type="Inner"/>
    <connect from="in" to="a.in"/>
    <connect from="a.out" to="b.in"/>
    <connect from="b.out" to="out"/>
    <connect from="in" to="through"/>
  </box>
</library>)";

// `rate` is the diagram's rate in every expression (a box's too, and an
// event's time), so that a noise can be written per √Hz by hand: sigma =
// asd·√(rate/2) is WhiteNoise's own asd= at any rate. A parameter of the
// diagram named `rate` is the diagram's own; `set rate` is refused.
TEST(Expressions, RateIsTheDiagramsRate) {
  for (const char* rate : {"2048", "16384"}) {
    SCOPED_TRACE(rate);
    auto diagram = [&](const std::string& noise) {
      return std::string("<diagram name=\"r\" rate=\"") + rate +
             "\" duration=\"0.05\"><box name=\"B\"><output name=\"y\"/>"
             "<block name=\"n\" type=\"WhiteNoise\">" +
             noise +
             "</block><connect from=\"n.out\" to=\"y\"/></box>"
             "<block name=\"b\" type=\"B\"/><block name=\"c\" type=\"Constant\">"
             "<param name=\"value\" value=\"rate\"/></block>"
             "<event time=\"100/rate\" set=\"c.value=2*rate\"/>"
             "<probe name=\"y\" signal=\"b.y\"/><probe name=\"c\" signal=\"c.out\"/></diagram>";
    };
    const auto by_hand = RunProbes(BuildXml(diagram(
        "<param name=\"sigma\" value=\"3e-9*sqrt(rate/2)\"/><param name=\"seed\" value=\"4\"/>")));
    const auto by_asd = RunProbes(BuildXml(
        diagram("<param name=\"asd\" value=\"3e-9\"/><param name=\"seed\" value=\"4\"/>")));
    EXPECT_EQ(by_hand.at("y"), by_asd.at("y"));
    EXPECT_EQ(by_hand.at("c")[99], std::stod(rate));
    EXPECT_EQ(by_hand.at("c")[100], 2 * std::stod(rate));
  }
  const Model own = BuildXml(R"(<diagram name="r" rate="1024" duration="0.01">
    <param name="rate" value="7"/>
    <block name="c" type="Constant"><param name="value" value="rate"/></block>
    <probe name="c" signal="c.out"/></diagram>)");
  EXPECT_EQ(RunProbes(own).at("c")[0], 7);
  ModelOptions set;
  set.sets["rate"] = "8";
  try {
    BuildXml(
        "<diagram name=\"r\" rate=\"1024\" duration=\"0.01\"><block name=\"c\" "
        "type=\"Constant\"/></diagram>",
        set);
    ADD_FAILURE() << "set rate was accepted";
  } catch (const DiagramError& e) {
    EXPECT_EQ(e.where().setting, "set rate");
    EXPECT_NE(e.message().find("'rate' is the run's rate"), std::string::npos) << e.what();
  }
}

TEST(Hierarchy, BoxesNestOverrideAndFlattenToDottedPaths) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/lib.xml") << kLibrary;
  std::ofstream(dir + "/d.xml") << R"(<diagram name="d" rate="1" duration="1">
    <include file="lib.xml"/>
    <param name="scale" value="10"/>
    <block name="c" type="Constant"><param name="value" value="1"/></block>
    <block name="o" type="Outer"><param name="k" value="3"/></block>
    <connect from="c.out" to="o.in"/>
    <probe name="out" signal="o.out"/>
    <probe name="through" signal="o.through"/>
    <probe name="deep" signal="o.a.g.out"/>
  </diagram>)";
  Model m = LoadModel(dir + "/d.xml", StandardPrimitives());
  EXPECT_GE(m.FindBlock("o.a.g"), 0);
  EXPECT_GE(m.FindBlock("o.b.g"), 0);
  auto p = RunProbes(m);
  // o.a: k = 3 + 1 = 4 (given in Outer's scope), gain 4·scale = 40; o.b: default 2 → 20.
  EXPECT_EQ(p["deep"][0], 40);
  EXPECT_EQ(p["out"][0], 800);
  EXPECT_EQ(p["through"][0], 1);
  EXPECT_EQ(p["o.a.mid"][0], 40);  // a box's probes are named by the instance path
}

TEST(Hierarchy, SetOverridesBlockAndBoxParametersByPath) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/lib.xml") << kLibrary;
  std::ofstream(dir + "/d.xml") << R"(<diagram name="d" rate="1" duration="1">
    <include file="lib.xml"/>
    <param name="scale" value="1"/>
    <block name="c" type="Constant"/>
    <block name="o" type="Outer"/>
    <connect from="c.out" to="o.in"/>
    <probe name="out" signal="o.out"/>
  </diagram>)";
  ModelOptions opts;
  opts.sets = {{"o.b.g.k", "0.5"}, {"o.a.k", "1"}, {"scale", "2"}};
  Model m = LoadModel(dir + "/d.xml", StandardPrimitives(), opts);
  EXPECT_EQ(RunProbes(m)["out"][0], 1 * 2 * 0.5);
}

TEST(Hierarchy, IncludeIsFoundThroughTheBoxPath) {
  const std::string libdir = TempDir();
  std::ofstream(libdir + "/mylib.xml") << kLibrary;
  setenv("E2ESIM_BOX_PATH", libdir.c_str(), 1);
  Model m = BuildXml(R"(<diagram name="d" rate="1" duration="1">
    <include file="mylib.xml"/><param name="scale" value="1"/>
    <block name="i" type="Inner"/></diagram>)");
  unsetenv("E2ESIM_BOX_PATH");
  EXPECT_GE(m.FindBlock("i.g"), 0);
}

}  // namespace e2e::test

namespace e2e::test {

// A box of the library written without its include: the message names the
// file to include.
TEST(Hierarchy, ABoxNotIncludedIsNamedWithItsLibraryFile) {
  try {
    LoadModel(WriteTemp("notincluded.xml",
                        "<diagram name=\"d\" rate=\"16384\" duration=\"1\">\n"
                        "  <block name=\"q\" type=\"QuadTestMass\"/>\n</diagram>\n"),
              StandardPrimitives());
    ADD_FAILURE();
  } catch (const DiagramError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("'QuadTestMass': a box of the library's optics.xml, "
                                         "which this diagram does not include (add <include "
                                         "file=\"optics.xml\"/>)"),
              std::string::npos)
        << e.what();
  }
}

// type="{name}": a box's parameter selects its parts — the arm's two test
// masses are whichever suspension box its `suspension` names.
TEST(Hierarchy, ABoxsParameterSelectsTheTypeOfItsParts) {
  ModelOptions o;
  o.need_duration = false;
  const Model los = LoadModel(E2ESIM_EXAMPLES "/arm_lock.xml", StandardPrimitives(), o);
  EXPECT_EQ(los.box_types.at("arm.itm"), "SuspensionLOS");
  o.sets = {{"arm.suspension", "SuspensionSOS"}};
  const Model sos = LoadModel(E2ESIM_EXAMPLES "/arm_lock.xml", StandardPrimitives(), o);
  EXPECT_EQ(sos.box_types.at("arm.itm"), "SuspensionSOS");
  EXPECT_EQ(sos.box_types.at("arm.etm"), "SuspensionSOS");
  // The mirrors are the SOS's, not the LOS's: their characteristic numbers differ.
  EXPECT_NE(los.blocks[los.FindBlock("arm.itm.sus.mirror")].block->Describe(),
            sos.blocks[sos.FindBlock("arm.itm.sus.mirror")].block->Describe());
  for (const auto& [value, says] : std::vector<std::pair<std::string, std::string>>{
           {"SuspensionSOSS",
            "names 'SuspensionSOSS', which is no block type (did you mean "
            "'SuspensionSOS'?)"},
           // A box of the library that the arm's file does not include:
           // named with its file, not as a type that does not exist.
           {"QuadSuspension",
            "names 'QuadSuspension', a box of the library's multistage.xml, which this "
            "diagram does not include (add <include file=\"multistage.xml\"/>)"}}) {
    o.sets = {{"arm.suspension", value}};
    try {
      LoadModel(E2ESIM_EXAMPLES "/arm_lock.xml", StandardPrimitives(), o);
      ADD_FAILURE() << value;
    } catch (const DiagramError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  // A type from a parameter that is not there.
  try {
    BuildXml(R"(<diagram name="t" rate="64" duration="1">
      <block name="g" type="{kind}"/></diagram>)",
             o);
    ADD_FAILURE();
  } catch (const DiagramError& e) {
    EXPECT_NE(std::string(e.what()).find("takes its type from the parameter 'kind'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace e2e::test
