// Long builds honour a request to stop (engine/core/Stop.h), and a network of
// light is bounded before it is built: three modulators of order 50 once
// made a million frequencies and built for ever, deaf to SIGTERM.
#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "engine/core/Error.h"
#include "engine/core/Stop.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

std::string Modulated(int orders, double f2) {
  return R"(<diagram name="m" rate="16384" duration="0.001">
  <block name="l" type="Laser"/>
  <block name="e1" type="Modulator"><param name="f_mod" value="1e6"/>
    <param name="depth" value="0.1"/><param name="order" value="50"/></block>
  <block name="e2" type="Modulator"><param name="f_mod" value=")" +
         std::to_string(f2) + R"("/>
    <param name="depth" value="0.1"/><param name="order" value=")" +
         std::to_string(orders) + R"("/></block>
  <block name="p" type="Photodiode"/>
  <connect from="l.out" to="e1.in"/><connect from="e1.out" to="e2.in"/>
  <connect from="e2.out" to="p.in"/><probe name="P" signal="p.P"/>
</diagram>)";
}

struct ClearAfter {
  ~ClearAfter() { ClearStopRequest(); }
};

}  // namespace

TEST(Stop, ABuildOfLightStopsWhenAsked) {
  const ClearAfter clear;
  RequestStop(SIGTERM);
  RequestStop(SIGINT);  // the first one asked for is kept
  try {
    BuildXml(Modulated(4, 3.14159e6));
    FAIL() << "built although asked to stop";
  } catch (const StopRequested& s) {
    EXPECT_EQ(s.signo, SIGTERM);
  }
  ClearStopRequest();
  Model m = BuildXml(Modulated(4, 3.14159e6));  // 101 × 9 lines, none shared: 909
  const auto runs = RunProbes(m);
  for (double p : runs.at("P")) EXPECT_NEAR(p, 1.0, 1e-9);  // phase modulation keeps power
}

TEST(Stop, TooManyFrequenciesAreRefusedAtTheModulatorThatMakesThem) {
  try {
    BuildXml(Modulated(5, 3.14159e6));  // 101 × 11 = 1111
    FAIL() << "accepted 1111 frequencies";
  } catch (const DiagramError& e) {
    EXPECT_EQ(e.where().line, 5) << e.what();  // e2, whose lines pass the bound
    EXPECT_NE(e.message().find("'e1' (101 lines) × 'e2' (11 lines) make 1111 frequencies, more "
                               "than the 1000"),
              std::string::npos)
        << e.what();
  }
  // Commensurate lines fall on each other: 101 × 11 at 2 MHz are 121.
  Model m = BuildXml(Modulated(5, 2e6));
  const auto runs = RunProbes(m);
  for (double p : runs.at("P")) EXPECT_NEAR(p, 1.0, 1e-9);
}

}  // namespace e2e::test
