// Isolator (primitives/Isolator.cc), a component declared by its
// description alone: a laser through it onto a mirror. Forward, the power
// P·t² reaches the mirror; what the mirror reflects comes back through the
// isolator to `reject` (P·t⁴·R), and the isolation's leak reaches the laser's
// side (P·t²·R·isolation); closed forms, each to 1e-12.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/Harness.h"

namespace e2e::test {

namespace {

std::string Bench(double loss, double isolation, double t_mirror) {
  return fmt::format(R"(<diagram name="iso" rate="16384" duration="0.001">
  <block name="laser" type="Laser"><param name="power" value="2"/></block>
  <block name="back" type="Photodiode"/>
  <block name="iso" type="Isolator"><param name="loss" value="{}"/>
    <param name="isolation" value="{}"/></block>
  <block name="gap" type="Space"><param name="length" value="3"/></block>
  <block name="m" type="Mirror"><param name="T" value="{}"/></block>
  <block name="trans" type="Photodiode"/>
  <block name="rejected" type="Photodiode"/>
  <connect from="laser.out" to="back.out"/>
  <connect from="back.in" to="iso.in"/>
  <connect from="iso.out" to="gap.a"/>
  <connect from="gap.b" to="m.front"/>
  <connect from="m.back" to="trans.in"/>
  <connect from="iso.reject" to="rejected.in"/>
  <probe name="back" signal="back.P"/><probe name="trans" signal="trans.P"/>
  <probe name="rejected" signal="rejected.P"/><probe name="F" signal="m.F"/>
</diagram>)",
                     loss, isolation, t_mirror);
}

}  // namespace

TEST(Isolator, PassesForwardRejectsBackAndLeaksItsIsolation) {
  constexpr double kP = 2, kC = 299792458.0;
  for (const auto& [loss, isolation, T] :
       {std::tuple{0.0, 1e-3, 0.1}, {0.02, 1e-5, 0.5}, {0.0, 1e-12, 1e-6}}) {
    Model m = BuildXml(Bench(loss, isolation, T));
    const auto y = RunProbes(m);
    const double t2 = 1 - loss, R = 1 - T;
    const double forward = kP * t2;
    EXPECT_NEAR(y.at("trans").back(), forward * T, 1e-12 * kP) << loss << " " << isolation;
    EXPECT_NEAR(y.at("rejected").back(), forward * R * (1 - loss - isolation), 1e-12 * kP);
    EXPECT_NEAR(y.at("back").back(), forward * R * isolation, 1e-12 * kP);
    // The mirror is pushed by the light arriving and leaving its front,
    // less what leaves its back: (P_in + P_refl − P_trans)/c.
    EXPECT_NEAR(y.at("F").back(), (forward + forward * R - forward * T) / kC, 1e-12 * kP / kC);
  }
}

TEST(Isolator, RefusesWhatIsNoIsolator) {
  // Perfect isolation: nothing reaches the laser's side, and a photodiode
  // there is told so.
  try {
    BuildXml(Bench(0, 0, 0.1));
    ADD_FAILURE() << "a photodiode behind a perfect isolator";
  } catch (const DiagramError& e) {
    EXPECT_NE(std::string(e.what()).find("'back.in' receives no light"), std::string::npos)
        << e.what();
  }
  for (const std::string& bad : {std::string(R"(<param name="loss" value="1"/>)"),
                                 std::string(R"(<param name="isolation" value="-1"/>)"),
                                 std::string(R"(<param name="loss" value="0.5"/>)"
                                             R"(<param name="isolation" value="0.6"/>)")}) {
    try {
      BuildXml(R"(<diagram name="b" rate="16384" duration="1"><block name="i" type="Isolator">)" +
               bad + "</block></diagram>");
      ADD_FAILURE() << bad;
    } catch (const DiagramError& e) {
      EXPECT_NE(std::string(e.what()).find(":1: error: "), std::string::npos) << e.what();
    }
  }
}

}  // namespace e2e::test
