#include <gtest/gtest.h>

#include "engine/model/Scheduler.h"
#include "tests/Harness.h"

namespace e2e::test {

TEST(Scheduler, FeedthroughBlocksRunAfterTheirDrivers) {
  Model m = BuildXml(R"(<diagram name="o" rate="1" duration="1">
      <block name="c" type="Gain"><param name="k" value="1"/></block>
      <block name="b" type="Gain"><param name="k" value="1"/></block>
      <block name="a" type="Constant"/>
      <connect from="a.out" to="b.in"/>
      <connect from="b.out" to="c.in"/>
    </diagram>)");
  std::vector<std::string> order;
  for (int b : m.order) order.push_back(m.blocks[b].path);
  EXPECT_EQ(order, (std::vector<std::string>{"a", "b", "c"}));
}

TEST(Scheduler, AlgebraicLoopNamesEveryBlockAndPort) {
  try {
    BuildXml(R"(<diagram name="loop" rate="1" duration="1">
        <block name="a" type="Gain"><param name="k" value="1"/></block>
        <block name="b" type="Sum"/>
        <block name="c" type="Gain"><param name="k" value="1"/></block>
        <connect from="a.out" to="b.in1"/>
        <connect from="b.out" to="c.in"/>
        <connect from="c.out" to="a.in"/>
      </diagram>)");
    FAIL() << "no error";
  } catch (const AlgebraicLoopError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("algebraic loop"), std::string::npos);
    for (const char* s : {"a.out → b.in1", "b.out → c.in", "c.out → a.in", "Delay"})
      EXPECT_NE(msg.find(s), std::string::npos) << msg << " lacks " << s;
  }
}

TEST(Scheduler, ADelayBreaksTheLoop) {
  EXPECT_NO_THROW(BuildXml(R"(<diagram name="ok" rate="1" duration="1">
      <block name="a" type="Gain"><param name="k" value="1"/></block>
      <block name="d" type="Delay"/>
      <connect from="a.out" to="d.in"/>
      <connect from="d.out" to="a.in"/>
    </diagram>)"));
}

}  // namespace e2e::test
