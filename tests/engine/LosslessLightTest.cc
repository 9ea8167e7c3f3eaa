// A loop of light that loses nothing (both mirrors of a cavity with T = 0
// and no loss) has no steady field and rings for ever: refused at the line of
// the mirror where the light is stored — once "refl.P became NaN at step 0"
// and modes of |z| = 8.8e252. A loop that loses a little is a cavity.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "engine/core/Error.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

std::string Cavity(const std::string& t_in, const std::string& loss_end, double length) {
  return fmt::format(R"(<diagram name="c" rate="16384" duration="0.002">
  <block name="laser" type="Laser"/>
  <block name="refl" type="Photodiode"/>
  <block name="itm" type="Mirror"><param name="T" value="{}"/></block>
  <block name="arm" type="Space"><param name="length" value="{}"/></block>
  <block name="etm" type="Mirror"><param name="T" value="0"/><param name="loss" value="{}"/></block>
  <connect from="laser.out" to="refl.out"/>
  <connect from="refl.in" to="itm.back"/>
  <connect from="itm.front" to="arm.a"/>
  <connect from="arm.b" to="etm.front"/>
  <probe name="P" signal="refl.P"/>
</diagram>)",
                     t_in, length, loss_end);
}

}  // namespace

TEST(LosslessLight, ALoopThatLosesNothingIsRefusedAtItsMirror) {
  // On resonance (3990 m is 7.5e9 half-waves of 1064 nm) and off it: a
  // lossless loop is lossless at every detuning.
  for (double length : {3990.0, 4000.0})
    for (const char* t_in : {"0", "0e-3"}) {
      try {
        BuildXml(Cavity(t_in, "0", length));
        FAIL() << "a lossless cavity was built";
      } catch (const DiagramError& e) {
        EXPECT_EQ(e.where().line, 4) << e.what();
        EXPECT_NE(e.message().find("the light stored at 'itm.front' goes round a loop that loses "
                                   "none of it"),
                  std::string::npos)
            << e.what();
      }
    }
}

TEST(LosslessLight, ACavityThatLosesALittleIsACavity) {
  // Closed, with 1e-6 lost at the end mirror: no light enters and none is
  // made, so the reflection is the laser's 1 W, and it is finite.
  Model closed = BuildXml(Cavity("0", "1e-6", 3990));
  const auto runs = RunProbes(closed);
  for (double p : runs.at("P")) EXPECT_NEAR(p, 1.0, 1e-12);
  // Open at the input, lossless at the end: all the light comes back.
  Model open = BuildXml(Cavity("0.014", "0", 3990));
  const auto back = RunProbes(open);
  EXPECT_NEAR(back.at("P").back(), 1.0, 1e-9);
}

}  // namespace e2e::test
