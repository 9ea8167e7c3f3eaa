// Light across box boundaries (docs/optics.md, "Light across box
// boundaries"): a box's <optical> ports join a component's optical port
// inside to whatever the instance is joined to outside. A cavity whose
// mirrors are each inside a box — one nested two deep, one reached through a
// box that only passes light — runs bit for bit as the same cavity written
// flat; the errors are at their lines.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/Harness.h"

namespace e2e::test {

namespace {

constexpr const char* kComponents = R"(
  <block name="laser" type="Laser"><param name="power" value="2"/></block>
  <block name="refl" type="Photodiode"/>
  <block name="arm" type="Space"><param name="length" value="3994.5"/></block>
  <block name="trans" type="Photodiode"/>
  <block name="shake" type="Sine"><param name="amplitude" value="3e-11"/>
    <param name="frequency" value="37"/></block>
)";

std::string Flat() {
  return std::string(R"(<diagram name="flat" rate="16384" duration="0.02">)") + kComponents + R"(
  <block name="itm" type="Mirror"><param name="T" value="0.014"/></block>
  <block name="etm" type="Mirror"><param name="T" value="5e-6"/></block>
  <connect from="laser.out" to="refl.out"/>
  <connect from="refl.in" to="itm.back"/>
  <connect from="itm.front" to="arm.a"/>
  <connect from="arm.b" to="etm.front"/>
  <connect from="etm.back" to="trans.in"/>
  <connect from="shake.out" to="etm.x"/>
  <probe name="P_refl" signal="refl.P"/><probe name="P_trans" signal="trans.P"/>
  <probe name="F" signal="etm.F"/>
</diagram>)";
}

// The same cavity: the ITM a box of its own, the ETM inside a box inside a
// box, and the arm reached through a box that holds nothing but a join of
// its two optical ports.
std::string Boxed(const std::string& extra_box = "", const std::string& extra = "") {
  return std::string(R"(<diagram name="boxed" rate="16384" duration="0.02">
  <box name="Optic">
    <param name="T" value="0.5"/>
    <input name="x"/><output name="F"/>
    <optical name="front"/><optical name="back"/>
    <block name="m" type="Mirror"><param name="T" value="T"/></block>
    <connect from="front" to="m.front"/>
    <connect from="m.back" to="back"/>
    <connect from="x" to="m.x"/><connect from="m.F" to="F"/>
  </box>
  <box name="Suspended">
    <input name="x"/><output name="F"/>
    <optical name="hr"/><optical name="ar"/>
    <block name="optic" type="Optic"><param name="T" value="5e-6"/></block>
    <connect from="hr" to="optic.front"/>
    <connect from="optic.back" to="ar"/>
    <connect from="x" to="optic.x"/><connect from="optic.F" to="F"/>
  </box>
  <box name="Pass">
    <optical name="in"/><optical name="out"/>
    <connect from="in" to="out"/>
  </box>)") +
         extra_box + kComponents + R"(
  <block name="itm" type="Optic"><param name="T" value="0.014"/></block>
  <block name="etm" type="Suspended"/>
  <block name="pass" type="Pass"/>
  <connect from="laser.out" to="refl.out"/>
  <connect from="refl.in" to="itm.back"/>
  <connect from="itm.front" to="pass.in"/>
  <connect from="pass.out" to="arm.a"/>
  <connect from="arm.b" to="etm.hr"/>
  <connect from="etm.ar" to="trans.in"/>
  <connect from="shake.out" to="etm.x"/>
  <probe name="P_refl" signal="refl.P"/><probe name="P_trans" signal="trans.P"/>
  <probe name="F" signal="etm.F"/>)" +
         extra + R"(
</diagram>)";
}

std::string ErrorOf(const std::string& xml) {
  try {
    BuildXml(xml);
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(OpticalBox, ACavityOfBoxedMirrorsRunsAsTheFlatOne) {
  Model flat = BuildXml(Flat()), boxed = BuildXml(Boxed());
  const auto a = RunProbes(flat), b = RunProbes(boxed);
  ASSERT_EQ(a.size(), 3u);
  for (const auto& [name, series] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(series, b.at(name)) << name;  // bit for bit
  }
  // The light did something: the cavity is lit and the end mirror pushed.
  EXPECT_GT(a.at("P_trans").back(), 1e-3);
  EXPECT_GT(a.at("F").back(), 0);
}

TEST(OpticalBox, ErrorsAreAtTheirLines) {
  // An optical box port joined to a signal.
  EXPECT_NE(ErrorOf(Boxed("", R"(<block name="g" type="Gain"><param name="k" value="1"/></block>
  <connect from="g.out" to="itm.front"/>)"))
                .find("is not: light connects only to another optical port"),
            std::string::npos);
  // Joined to nothing inside.
  const std::string hollow = Boxed(R"(
  <box name="Hollow"><optical name="in"/></box>)",
                                   R"(<block name="h" type="Hollow"/>
  <block name="l2" type="Laser"/><connect from="l2.out" to="h.in"/>)");
  const std::string open = ErrorOf(hollow);
  EXPECT_NE(
      open.find("optical port 'in' of box 'Hollow' (instance 'h') is joined to nothing inside"),
      std::string::npos)
      << open;
  const auto at = hollow.find("<box name=\"Hollow\">");
  const int line = 1 + static_cast<int>(std::count(hollow.begin(), hollow.begin() + at, '\n'));
  EXPECT_NE(open.find(fmt::format(":{}: error:", line)), std::string::npos) << open;  // <optical>
  // Joined twice, outside and inside.
  const std::string twice = ErrorOf(Boxed("", R"(<connect from="etm.ar" to="refl.in"/>)"));
  EXPECT_NE(twice.find("optical port 'etm.ar' is connected twice"), std::string::npos) << twice;
  const std::string inside = ErrorOf(Boxed(R"(
  <box name="Double"><optical name="in"/>
    <block name="a" type="Photodiode"/><block name="b" type="Photodiode"/>
    <connect from="in" to="a.in"/><connect from="in" to="b.in"/>
  </box>)",
                                           R"(<block name="dd" type="Double"/>
  <block name="l3" type="Laser"/><connect from="l3.out" to="dd.in"/>)"));
  EXPECT_NE(inside.find("optical port 'in' is connected twice"), std::string::npos) << inside;
  // A port name used twice in one box.
  const std::string same = ErrorOf(R"(<diagram name="d" rate="16384" duration="1">
  <box name="B"><input name="x"/><optical name="x"/></box></diagram>)");
  EXPECT_NE(same.find("has a port 'x' already"), std::string::npos) << same;
}

}  // namespace e2e::test

namespace e2e::test {

namespace {

// An arm of two quad test masses (boxes/optics.xml), each driven — the
// ETM at its PUM and UIM, OSEM noise at the ITM's top mass — on moving
// ground, beside the same arm written out of the primitives and
// multistage.xml's stages.
constexpr const char* kDrives = R"(
  <block name="laser" type="Laser"><param name="power" value="5"/></block>
  <block name="refl" type="Photodiode"/>
  <block name="arm" type="Space"><param name="length" value="3994.5"/></block>
  <block name="trans" type="Photodiode"/>
  <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/>
    <param name="seed" value="5"/><param name="origin" value="start"/></block>
  <block name="pum" type="Sine"><param name="amplitude" value="1e-4"/><param name="frequency" value="13"/></block>
  <block name="uim" type="Sine"><param name="amplitude" value="1e-3"/><param name="frequency" value="3"/></block>
  <block name="osem" type="WhiteNoise"><param name="sigma" value="1e-10"/><param name="seed" value="9"/></block>
  <connect from="laser.out" to="refl.out"/>
  <probe name="P_trans" signal="trans.P"/><probe name="P_refl" signal="refl.P"/>
)";

std::string QuadArmFromBoxes() {
  return std::string(R"(<diagram name="quads" rate="16384" duration="0.25">
  <include file="optics.xml"/>)") +
         kDrives + R"(
  <block name="itm" type="QuadTestMass"><param name="T" value="0.014"/></block>
  <block name="etm" type="QuadTestMass"><param name="T" value="5e-6"/></block>
  <connect from="refl.in" to="itm.back"/>
  <connect from="itm.front" to="arm.a"/>
  <connect from="arm.b" to="etm.front"/>
  <connect from="etm.back" to="trans.in"/>
  <connect from="ground.out" to="itm.x_sp"/> <connect from="ground.out" to="etm.x_sp"/>
  <connect from="pum.out" to="etm.F_pum"/> <connect from="uim.out" to="etm.F_uim"/>
  <connect from="osem.out" to="itm.n_x"/>
  <probe name="x_itm" signal="itm.x"/><probe name="x_etm" signal="etm.x"/>
  <probe name="osem_x" signal="itm.osem_x"/><probe name="F_etm" signal="etm.F_light"/>
</diagram>)";
}

std::string QuadArmFlat() {
  std::string quad;
  for (const auto& [name, t] :
       {std::pair<std::string, std::string>{"itm", "0.014"}, {"etm", "5e-6"}})
    quad += fmt::format(R"(
  <block name="{0}_sus" type="QuadPendulum"/>
  <block name="{0}_damp" type="TopMassDamping"><param name="c_x" value="200"/>
    <param name="c_pitch" value="0.5"/><param name="c_yaw" value="4"/></block>
  <block name="{0}_sx" type="Sum"/> <block name="{0}_sp" type="Sum"/> <block name="{0}_sy" type="Sum"/>
  <block name="{0}_m" type="Mirror"><param name="T" value="{1}"/></block>
  <block name="{0}_f" type="Sum"/>
  <connect from="ground.out" to="{0}_sus.x_sp"/>
  <connect from="{0}_m.F" to="{0}_f.in2"/> <connect from="{0}_f.out" to="{0}_sus.F_tm"/>
  <connect from="{0}_sus.x_top" to="{0}_sx.in1"/> <connect from="{0}_sus.pitch_top" to="{0}_sp.in1"/>
  <connect from="{0}_sus.yaw_top" to="{0}_sy.in1"/>
  <connect from="{0}_sx.out" to="{0}_damp.x"/> <connect from="{0}_sp.out" to="{0}_damp.pitch"/>
  <connect from="{0}_sy.out" to="{0}_damp.yaw"/>
  <connect from="{0}_damp.F_x" to="{0}_sus.F_top"/> <connect from="{0}_damp.tau_pitch" to="{0}_sus.tau_pitch_top"/>
  <connect from="{0}_damp.tau_yaw" to="{0}_sus.tau_yaw_top"/>
  <connect from="{0}_sus.x_tm" to="{0}_m.x"/>)",
                        name, t);
  return std::string(R"(<diagram name="flat" rate="16384" duration="0.25">
  <include file="multistage.xml"/>)") +
         kDrives + quad + R"(
  <connect from="refl.in" to="itm_m.back"/>
  <connect from="itm_m.front" to="arm.a"/>
  <connect from="arm.b" to="etm_m.front"/>
  <connect from="etm_m.back" to="trans.in"/>
  <connect from="pum.out" to="etm_sus.F_pum"/> <connect from="uim.out" to="etm_sus.F_uim"/>
  <connect from="osem.out" to="itm_sx.in2"/>
  <probe name="x_itm" signal="itm_sus.x_tm"/><probe name="x_etm" signal="etm_sus.x_tm"/>
  <probe name="osem_x" signal="itm_sx.out"/><probe name="F_etm" signal="etm_m.F"/>
</diagram>)";
}

}  // namespace

TEST(OpticalBox, AnArmOfQuadTestMassesIsTheArmWrittenFlat) {
  Model boxed = BuildXml(QuadArmFromBoxes()), flat = BuildXml(QuadArmFlat());
  const auto a = RunProbes(boxed), b = RunProbes(flat);
  ASSERT_EQ(a.size(), 6u);
  for (const auto& [name, series] : b) {
    ASSERT_TRUE(a.count(name)) << name;
    ASSERT_EQ(series.size(), a.at(name).size());
    double worst = 0, scale = 0;
    for (size_t k = 0; k < series.size(); ++k) {
      worst = std::max(worst, std::fabs(series[k] - a.at(name)[k]));
      scale = std::max(scale, std::fabs(series[k]));
    }
    EXPECT_LE(worst, 1e-12 * scale) << name;  // the same model, grouped alike
    EXPECT_GT(scale, 0) << name;
  }
  // The drives reach the test mass: its motion is the PUM's and UIM's
  // doing far above the ground's, and the light's push is there.
  EXPECT_GT(a.at("F_etm").back(), 1e-9);
}

// SuspendedArm (boxes/optics.xml): its `suspension` takes any of the
// suspended optics. Lit at the start, each arm holds the Airy formula's
// light (5 W, resonant: P_trans = P·T_itm·T_etm/(1 − r_itm·r_etm)²) and
// the ETM's push from it; its `length` is x_itm + x_etm at every step while
// the ground moves both; and with quads it is the arm written of two
// QuadTestMass boxes, to 1e-12.
TEST(OpticalBox, ASuspendedArmTakesAnyOfTheSuspendedOptics) {
  const std::string drives = R"(
  <block name="laser" type="Laser"><param name="power" value="5"/></block>
  <block name="refl" type="Photodiode"/> <block name="trans" type="Photodiode"/>
  <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/>
    <param name="seed" value="5"/><param name="origin" value="start"/></block>
  <connect from="laser.out" to="refl.out"/>
  <probe name="P_trans" signal="trans.P"/><probe name="P_refl" signal="refl.P"/>)";
  const double t1 = 0.014, t2 = 5e-6, r1 = std::sqrt(1 - t1), r2 = std::sqrt(1 - t2);
  const double circ = 5 * t1 / ((1 - r1 * r2) * (1 - r1 * r2));
  for (const std::string sus : {"QuadTestMass", "TripleOptic", "PendulumOptic"}) {
    SCOPED_TRACE(sus);
    Model m = BuildXml(R"(<diagram name="arm" rate="16384" duration="0.25">
  <include file="optics.xml"/>)" +
                       drives +
                       R"(
  <block name="arm" type="SuspendedArm"><param name="suspension" value=")" +
                       sus + R"("/></block>
  <connect from="refl.in" to="arm.in"/> <connect from="arm.trans" to="trans.in"/>
  <connect from="ground.out" to="arm.ground_itm"/> <connect from="ground.out" to="arm.ground_etm"/>
  <probe name="x_itm" signal="arm.x_itm"/><probe name="x_etm" signal="arm.x_etm"/>
  <probe name="length" signal="arm.length"/><probe name="F_etm" signal="arm.F_light_etm"/>
</diagram>)");
    EXPECT_EQ(m.box_types.at("arm.itm"), sus);
    const auto a = RunProbes(m);
    EXPECT_NEAR(a.at("P_trans")[0], circ * t2, 1e-10 * circ * t2);
    EXPECT_NEAR(a.at("F_etm")[0], circ * (2 - 2 * t2) / 299792458.0, 1e-10 * circ / 3e8);
    double moved = 0;
    for (size_t k = 0; k < a.at("length").size(); ++k) {
      EXPECT_EQ(a.at("length")[k], a.at("x_itm")[k] + a.at("x_etm")[k]);
      moved = std::max(moved, std::fabs(a.at("x_etm")[k]));
    }
    EXPECT_GT(moved, 1e-12);  // the ground moved the optics
    if (sus != "QuadTestMass") continue;
    Model pair = BuildXml(R"(<diagram name="pair" rate="16384" duration="0.25">
  <include file="optics.xml"/>)" +
                          drives +
                          R"(
  <block name="itm" type="QuadTestMass"><param name="T" value="0.014"/></block>
  <block name="etm" type="QuadTestMass"><param name="T" value="5e-6"/></block>
  <block name="space" type="Space"><param name="length" value="3994.5"/></block>
  <connect from="refl.in" to="itm.back"/> <connect from="itm.front" to="space.a"/>
  <connect from="space.b" to="etm.front"/> <connect from="etm.back" to="trans.in"/>
  <connect from="ground.out" to="itm.x_sp"/> <connect from="ground.out" to="etm.x_sp"/>
  <probe name="x_itm" signal="itm.x"/><probe name="x_etm" signal="etm.x"/>
  <probe name="F_etm" signal="etm.F_light"/>
</diagram>)");
    const auto b = RunProbes(pair);
    for (const std::string name : {"P_trans", "P_refl", "x_itm", "x_etm", "F_etm"}) {
      double worst = 0, scale = 0;
      for (size_t k = 0; k < b.at(name).size(); ++k) {
        worst = std::max(worst, std::fabs(b.at(name)[k] - a.at(name)[k]));
        scale = std::max(scale, std::fabs(b.at(name)[k]));
      }
      EXPECT_LE(worst, 1e-12 * scale) << name;
    }
  }
}

}  // namespace e2e::test
