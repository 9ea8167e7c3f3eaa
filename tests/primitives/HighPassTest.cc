#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "engine/core/Error.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {
const double kRate = 1024, kFc = 3;
const double kW = 2 * M_PI * kFc;
}  // namespace

// A unit step held from t = 0: out_k = exp(−ω_c·kT), the analog response at
// the samples (a held step is exactly what the hold assumes).
TEST(HighPass, StepResponseIsTheAnalogOneAtTheSamples) {
  const long n = 2048;
  const auto y =
      RunPrimitive("HighPass", {{"f_c", "3"}}, {std::vector<double>(n, 1.0)}, n, kRate)[0];
  for (long k = 0; k < n; ++k) EXPECT_NEAR(y[k], std::exp(-kW * k / kRate), 1e-14) << k;
}

// A sine at f_c, after the transient: amplitude and phase are those of the
// held system (z − 1)/(z − a), which at f_c << rate is the analog 1/√2 at
// 45° to within ω_c·T (the hold of a sine is not the sine).
TEST(HighPass, ASineAtTheCornerHasTheHeldResponse) {
  const long n = 16 * 1024;  // 16 s: the transient (τ = 53 ms) long gone
  std::vector<double> u(n);
  for (long k = 0; k < n; ++k) u[k] = std::sin(kW * k / kRate);
  const auto y = RunPrimitive("HighPass", {{"f_c", "3"}}, {u}, n, kRate)[0];
  // Project the last 12 s (36 whole periods) on sin and cos.
  double s = 0, c = 0;
  const long first = n - 12 * 1024;
  for (long k = first; k < n; ++k) {
    s += y[k] * std::sin(kW * k / kRate);
    c += y[k] * std::cos(kW * k / kRate);
  }
  const std::complex<double> measured = 2.0 / (n - first) * std::complex<double>(s, c);
  const std::complex<double> z = std::polar(1.0, kW / kRate);
  const std::complex<double> held = (z - 1.0) / (z - std::exp(-kW / kRate));
  EXPECT_NEAR(std::abs(measured - held), 0, 1e-6);
  EXPECT_NEAR(std::abs(held), 1 / std::sqrt(2.0), kW / kRate);
  EXPECT_NEAR(std::arg(held), M_PI / 4, kW / kRate);
}

// Two in series are one continuous system (s/(s + ω))²: its held step
// response is (1 − ω·t)·exp(−ω·t) at the samples. Two sampled separately
// would give the discrete cascade instead, which differs by O(ω·T).
TEST(HighPass, TwoInSeriesAreOneContinuousSystem) {
  Model m = BuildXml(R"(<diagram name="h" rate="1024" duration="1">
      <block name="one" type="Constant"/>
      <block name="a" type="HighPass"><param name="f_c" value="3"/></block>
      <block name="b" type="HighPass"><param name="f_c" value="3"/></block>
      <connect from="one.out" to="a.in"/><connect from="a.out" to="b.in"/>
      <probe name="y" signal="b.out"/></diagram>)");
  ASSERT_EQ(m.groups.size(), 1u);
  const auto y = RunProbes(m)["y"];
  ASSERT_EQ(y.size(), 1024u);
  double off = 0;
  const double a = std::exp(-kW / kRate);
  for (size_t k = 0; k < y.size(); ++k) {
    const double t = k / kRate;
    EXPECT_NEAR(y[k], (1 - kW * t) * std::exp(-kW * t), 1e-13) << k;
    // The discrete cascade: out_k = a^k·(1 − k·(1 − a)/a), for a step.
    off = std::max(off, std::fabs(y[k] - std::pow(a, k) * (1 - k * (1 - a) / a)));
  }
  EXPECT_GT(off, 1e-4);
}

TEST(HighPass, ACornerThatIsNotAPositiveFrequencyIsAnError) {
  for (const char* f : {"0", "-2"}) {
    try {
      BuildXml(std::string(R"(<diagram name="h" rate="1024" duration="1">
          <block name="a" type="HighPass"><param name="f_c" value=")") +
               f + R"("/></block></diagram>)");
      FAIL() << f;
    } catch (const DiagramError& e) {
      EXPECT_NE(std::string(e.what()).find("f_c"), std::string::npos) << e.what();
    }
  }
}

}  // namespace e2e::test
