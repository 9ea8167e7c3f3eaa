#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/Harness.h"

namespace e2e::test {

namespace {
std::vector<double> Ramp(long n, double rate, double slope = 1) {
  std::vector<double> u(n);
  for (long k = 0; k < n; ++k) u[k] = slope * k / rate;
  return u;
}
}  // namespace

// Forward Euler of u = t: y_k = T·Σ_{j<k} jT = T²·k(k−1)/2, one step late.
TEST(Integrator, EulerOfARampIsTheLeftRiemannSum) {
  const double rate = 1024;  // T a power of two: every value is exact
  const long n = 300;
  const auto y = RunPrimitive("Integrator", {}, {Ramp(n, rate)}, n, rate)[0];
  const double T = 1 / rate;
  for (long k = 0; k < n; ++k) EXPECT_EQ(y[k], T * T * k * (k - 1) / 2) << k;
}

// The trapezoid rule integrates a ramp exactly: y_k = (kT)²/2, and an initial value adds.
TEST(Integrator, TrapezoidOfARampIsExactAndHasFeedthrough) {
  const double rate = 1024;
  const long n = 300;
  const auto y = RunPrimitive("Integrator", {{"method", "trapezoid"}, {"initial", "0.5"}},
                              {Ramp(n, rate)}, n, rate)[0];
  for (long k = 0; k < n; ++k) {
    const double t = k / rate;
    EXPECT_NEAR(y[k], 0.5 + t * t / 2, 1e-15) << k;
  }
  Model m = BuildXml(R"(<diagram name="i" rate="10" duration="1">
      <block name="e" type="Integrator"/>
      <block name="t" type="Integrator"><param name="method" value="trapezoid"/></block>
    </diagram>)");
  EXPECT_FALSE(m.blocks[0].block->HasFeedthrough());
  EXPECT_TRUE(m.blocks[1].block->HasFeedthrough());
  EXPECT_TRUE(m.blocks[0].block->linear());
}

// With a limit the output stops at it, and the state does not wind up: when
// the input turns, the output leaves the limit at once. Input +1 for 20
// steps, then −1, at T = 1/8, limit 1:
//   euler      y_k = clamp(k/8) up to k = 20, then clamp(1 − (k − 20)/8)
//   trapezoid  y_k = clamp((2k + 1)/16) for k < 20, then clamp(1 − (2(k − 20) + 1)/16)
// (a wound-up integrator would hold 1 until its state, 2.5, came back down).
TEST(Integrator, LimitClampsAndDoesNotWindUp) {
  const double rate = 8;
  std::vector<double> u(40, 1.0);
  for (int k = 20; k < 40; ++k) u[k] = -1.0;
  auto clamp = [](double v) { return std::clamp(v, -1.0, 1.0); };
  const auto euler = RunPrimitive("Integrator", {{"limit", "1"}}, {u}, 40, rate)[0];
  const auto trap =
      RunPrimitive("Integrator", {{"method", "trapezoid"}, {"limit", "1"}}, {u}, 40, rate)[0];
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(euler[k], clamp(k <= 20 ? k / 8.0 : 1 - (k - 20) / 8.0)) << k;
    EXPECT_EQ(trap[k], clamp(k < 20 ? (2 * k + 1) / 16.0 : 1 - (2 * (k - 20) + 1) / 16.0)) << k;
  }
  Model m = BuildXml(R"(<diagram name="i" rate="10" duration="1">
      <block name="e" type="Integrator"><param name="limit" value="2"/></block></diagram>)");
  EXPECT_FALSE(m.blocks[0].block->linear());
}

TEST(Integrator, BadParametersAreRefusedAtTheirLine) {
  for (const char* params :
       {R"(<param name="method" value="rk4"/>)", R"(<param name="limit" value="-1"/>)",
        R"(<param name="limit" value="1"/><param name="initial" value="2"/>)"}) {
    const std::string path = WriteTemp("bad.xml", std::string(
                                                      R"(<diagram name="i" rate="10" duration="1">
  <block name="e" type="Integrator">)") + params + "</block></diagram>");
    const CliResult r = RunCli("check " + path);
    EXPECT_EQ(r.status, 2) << params;
    EXPECT_NE(r.err.find("bad.xml:2: error: block 'e' (Integrator)"), std::string::npos) << r.err;
  }
}

}  // namespace e2e::test
