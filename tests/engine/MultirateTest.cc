// Several rates in one diagram (FlatBlock::period, engine/compile/Plan.h):
// sample-and-hold timing, instance rates, the lifted analyses against
// closed forms and against measurement, the converters and the real-time
// code's rate-change filters.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Measure.h"
#include "engine/run/Simulator.h"
#include "primitives/support/FilterDesign.h"
#include "tests/Harness.h"

namespace e2e {
bool RcgDecimationFilter(long factor, Cascade* out);
}

namespace e2e::test {
namespace {

using Cx = std::complex<double>;

// A signal read at a slower rate is sampled at the slow block's steps
// (k % P == 0) and held between them; one read at a faster rate is held.
TEST(Multirate, SlowBlocksSampleAndHold) {
  Model m = BuildXml(R"(<diagram name="m" rate="1024" duration="1">
      <block name="s" type="Sine"><param name="frequency" value="37"/></block>
      <block name="slow" type="Gain" rate="128"><param name="k" value="1"/></block>
      <block name="back" type="Gain"><param name="k" value="1"/></block>
      <block name="sl" type="Sine" rate="256"><param name="frequency" value="5"/></block>
      <block name="fast" type="Gain"><param name="k" value="1"/></block>
      <connect from="s.out" to="slow.in"/><connect from="slow.out" to="back.in"/>
      <connect from="sl.out" to="fast.in"/>
      <probe name="y" signal="back.out"/><probe name="z" signal="fast.out"/></diagram>)");
  auto r = RunProbes(m);
  ASSERT_EQ(r["y"].size(), 1024u);
  for (long k = 0; k < 1024; ++k) {
    const long held = 8 * (k / 8), held4 = 4 * (k / 4);
    EXPECT_EQ(r["y"][k], std::sin(2 * M_PI * 37 * (held / 1024.0))) << k;
    EXPECT_EQ(r["z"][k], std::sin(2 * M_PI * 5 * (held4 / 1024.0))) << k;
  }
  // The warning names both ends of the fast → slow read.
  bool warned = false;
  for (const auto& w : m.warnings)
    warned |=
        w.message.find("'slow' at 128 Hz samples 's.out' made at 1024 Hz") != std::string::npos;
  EXPECT_TRUE(warned);
}

// An instance's rate is its blocks'; a FileSource at 256 Hz reads one row
// per step of its own; a block may run slower than its instance, not faster.
TEST(Multirate, AnInstanceRateIsItsBlocksRate) {
  const std::string csv = WriteTemp("rows.csv", "v\n10\n11\n12\n13\n14\n15\n16\n17\n");
  std::string xml = R"(<diagram name="m" rate="1024" duration="0.03">
      <box name="B"><output name="out"/>
        <block name="f" type="FileSource"><param name="file" value="CSV"/>
          <param name="column" value="v"/></block>
        <connect from="f.out" to="out"/></box>
      <block name="b" type="B" rate="256"/>
      <probe name="y" signal="b.out"/></diagram>)";
  xml.replace(xml.find("CSV"), 3, csv);
  Model m = BuildXml(xml);
  EXPECT_EQ(m.blocks[m.FindBlock("b.f")].period, 4);
  auto r = RunProbes(m);
  ASSERT_EQ(r["y"].size(), 31u);
  for (size_t k = 0; k < r["y"].size(); ++k) EXPECT_EQ(r["y"][k], 10 + k / 4) << k;
  std::string inner = xml;
  inner.replace(inner.find("<block name=\"f\" type=\"FileSource\">"), 34,
                "<block name=\"f\" type=\"FileSource\" rate=\"512\">");
  EXPECT_THROW(BuildXml(inner), DiagramError);
}

// The fundamental of a sample-and-hold at P steps and a slow filter C:
// H(ω) = C(e^{iωP})·(1/P)·(1 − e^{−iωP})/(1 − e^{−iω}) — its phase the
// delay of (P − 1)/2 fast steps plus the filter's. The lifted analysis gives
// it to rounding, and a stepped-sine measurement agrees.
TEST(Multirate, TransferFunctionIsTheSampledSystemsFundamental) {
  ModelOptions o;
  o.need_duration = false;
  const std::string xml = R"(<diagram name="m" rate="16384">
      <block name="src" type="Constant"><param name="value" value="0"/></block>
      <block name="c" type="Filter" rate="2048"><param name="sos" value="1 0 0 1 -0.5 0"/></block>
      <block name="out" type="Gain"><param name="k" value="1"/></block>
      <connect from="src.out" to="c.in"/><connect from="c.out" to="out.in"/></diagram>)";
  Model m = BuildXml(xml, o);
  // (Not at the slow Nyquist frequency: there the image the hold makes,
  // at 2048 Hz − f, lies too close to f for the measurement to tell apart.)
  const std::vector<double> f = {1, 30, 300, 1000};
  const auto h = FrequencyResponse(m, m.FindInputs("c.in"), *m.FindAnyOutput("out.out"), f);
  MeasureOptions mo;
  mo.settle = 1;
  mo.cycles = 40;
  Model mm = BuildXml(xml, o);
  const auto measured =
      MeasureTransferFunction(mm, mm.FindInputs("c.in"), *mm.FindAnyOutput("out.out"), f, mo);
  for (size_t j = 0; j < f.size(); ++j) {
    const double w = 2 * M_PI * f[j] / 16384, P = 8;
    const Cx zs = std::exp(Cx(0, -w * P));
    const Cx c = 1.0 / (1.0 - 0.5 * zs);
    const Cx hold = (1.0 - zs) / (P * (1.0 - std::exp(Cx(0, -w))));
    EXPECT_LT(std::abs(h[j] / (c * hold) - 1.0), 1e-12) << f[j];
    EXPECT_LT(std::abs(measured[j].h / h[j] - 1.0), 1e-6) << f[j];
  }
}

// A loop across rates: a fast Delay fed back through a slow gain −a held
// for 4 steps. Over the period, x₄ = −a·x₀: the lifted model's eigenvalues
// are −a and 0 (the held output), at rate/4; the run decays as (−a)^j.
TEST(Multirate, ModesOfALoopAcrossRatesAreTheLiftedOnes) {
  ModelOptions o;
  o.need_duration = false;
  const std::string xml = R"(<diagram name="m" rate="1000" duration="0.04">
      <block name="d" type="Delay"><param name="initial" value="1"/></block>
      <block name="g" type="Gain" rate="250"><param name="k" value="-0.5"/></block>
      <connect from="d.out" to="g.in"/><connect from="g.out" to="d.in"/>
      <probe name="x" signal="d.out"/></diagram>)";
  Model m = BuildXml(xml, o);
  const LinearModel lin = Linearize(m, {}, {});
  EXPECT_EQ(lin.rate, 250);
  auto ev = Eigenvalues(lin);
  ASSERT_EQ(ev.size(), 2u);
  std::vector<double> z = {ev[0].z.real(), ev[1].z.real()};
  std::sort(z.begin(), z.end());
  EXPECT_NEAR(z[0], -0.5, 1e-15);
  EXPECT_NEAR(z[1], 0.0, 1e-15);
  Model run = BuildXml(xml);
  auto r = RunProbes(run);
  for (long j = 1; j < 10; ++j) EXPECT_EQ(r["x"][4 * j], std::pow(-0.5, j)) << j;
}

// ADC: counts = clamp(round(v·2^(b−1)/range), −2^(b−1), 2^(b−1) − 1); DAC:
// the counts rounded and clipped, times range/2^(b−1). Against a ramp
// through both ends of the range.
TEST(Multirate, ConvertersQuantizeAndClipAsTheirDefinitions) {
  const long n = 4001;
  std::vector<double> v(n);
  for (long k = 0; k < n; ++k) v[k] = -25 + 50.0 * k / (n - 1);
  const auto adc = RunPrimitive("ADC", {{"range", "10"}, {"bits", "4"}}, {v}, n)[0];
  const auto dac = RunPrimitive("DAC", {{"range", "10"}, {"bits", "4"}}, {v}, n)[0];
  const auto clipped =
      RunPrimitive("DAC", {{"range", "10"}, {"bits", "4"}, {"limit", "5"}}, {v}, n)[0];
  for (long k = 0; k < n; ++k) {
    const double c = std::round(v[k] * 8 / 10);  // std::round: halves away from zero
    EXPECT_EQ(adc[k], std::clamp(c, -8.0, 7.0)) << v[k];
    EXPECT_EQ(dac[k], std::clamp(std::round(v[k]), -7.0, 7.0) * 10 / 8) << v[k];
    EXPECT_EQ(clipped[k], std::clamp(std::round(v[k]), -5.0, 5.0) * 10 / 8) << v[k];
  }
  // Noise of 1 count RMS at 0 V: rounding adds 1/12 count² to the variance.
  const auto noisy =
      RunPrimitive("ADC", {{"noise", "1"}}, {std::vector<double>(200000, 0.0)}, 200000)[0];
  double var = 0;
  for (double c : noisy) var += c * c / noisy.size();
  EXPECT_NEAR(var, 1 + 1.0 / 12, 0.02);
}

// The real-time code's decimation filters: unit gain at DC (to 1e-4, as
// designed), and the 4x filter's response that of its listed coefficients
// evaluated here directly.
TEST(Multirate, TheRealTimeDecimationFiltersAreTheListedOnes) {
  for (long factor : {2, 4, 16, 32}) {
    Cascade c;
    ASSERT_TRUE(RcgDecimationFilter(factor, &c)) << factor;
    EXPECT_NEAR(std::abs(c.Response(1e-3, 65536)), 1.0, 2e-4) << factor;
    // Down by 20 dB or more at the Nyquist frequency of the slow rate's double.
    EXPECT_LT(std::abs(c.Response(65536.0 / factor, 65536)), 0.1) << factor;
  }
  Cascade c;
  RcgDecimationFilter(4, &c);
  const double g = 0.014805052402446;
  const double a[2][2] = {{-1.71662585474518, 0.78495484219691},
                          {-1.68385964238855, 0.93734519457266}};
  const double b[2][2] = {{-1.41346289716898, 0.99893884152400},
                          {0.00000127375260, 0.99819981588176}};
  for (double f : {10.0, 1000.0, 5000.0, 12000.0}) {
    const Cx z1 = std::exp(Cx(0, -2 * M_PI * f / 65536));
    Cx h = g;
    for (int s = 0; s < 2; ++s)
      h *= (1.0 + b[s][0] * z1 + b[s][1] * z1 * z1) / (1.0 + a[s][0] * z1 + a[s][1] * z1 * z1);
    EXPECT_LT(std::abs(c.Response(f, 65536) / h - 1.0), 1e-12) << f;
  }
}

// The real-time chain: a slow signal zero-padded into the anti-image filter
// times the factor: a constant comes out as itself.
TEST(Multirate, UpsampleZeroPadsAsTheRealTimeCode) {
  Model m = BuildXml(R"(<diagram name="m" rate="65536" duration="0.05">
      <block name="c" type="Constant" rate="16384"><param name="value" value="3"/></block>
      <block name="u" type="Upsample"><param name="factor" value="4"/></block>
      <block name="d" type="Decimate"><param name="factor" value="4"/></block>
      <block name="slow" type="Gain" rate="16384"><param name="k" value="1"/></block>
      <connect from="c.out" to="u.in"/><connect from="u.out" to="d.in"/>
      <connect from="d.out" to="slow.in"/>
      <probe name="u" signal="u.out"/><probe name="y" signal="slow.out"/></diagram>)");
  auto r = RunProbes(m);
  // The same chain written out here: the listed biquads in direct form,
  // the input zero-padded and multiplied by 4, filtered twice, sampled
  // every fourth step (the filter's residue at 16384 Hz aliases to DC, so
  // the result is not exactly 3).
  const double g = 0.014805052402446;
  const double a[2][2] = {{-1.71662585474518, 0.78495484219691},
                          {-1.68385964238855, 0.93734519457266}};
  const double b[2][2] = {{-1.41346289716898, 0.99893884152400},
                          {0.00000127375260, 0.99819981588176}};
  double w[2][2][2] = {};  // [filter][section][delay]
  auto filter = [&](int which, double x) {
    x *= g;
    for (int s = 0; s < 2; ++s) {
      double* d = w[which][s];
      const double v = x - a[s][0] * d[0] - a[s][1] * d[1];
      x = v + b[s][0] * d[0] + b[s][1] * d[1];
      d[1] = d[0];
      d[0] = v;
    }
    return x;
  };
  double sampled = 0;
  for (long k = 0; k < static_cast<long>(r["y"].size()); ++k) {
    const double y = filter(1, filter(0, k % 4 == 0 ? 12.0 : 0.0));
    if (k % 4 == 0) sampled = y;
    EXPECT_NEAR(r["y"][k], sampled, 1e-12) << k;
  }
  EXPECT_NEAR(r["y"].back(), 3, 1e-3);
  // At the start, only every fourth sample enters: the first output is
  // 4·3·(the filter's b0 = gain).
  EXPECT_DOUBLE_EQ(r["u"][0], 12 * 0.014805052402446);
}

}  // namespace
}  // namespace e2e::test
