#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>

#include "engine/model/Scheduler.h"
#include "primitives/Filter.h"
#include "primitives/support/FilterDesign.h"
#include "primitives/support/Foton.h"
#include "tests/Harness.h"

namespace e2e::test {

using C = std::complex<double>;

// Direct-form I recursion, written out independently of the engine.
std::vector<double> DirectForm(const std::vector<std::array<double, 6>>& sos,
                               std::vector<double> x) {
  for (const auto& s : sos) {
    std::vector<double> y(x.size());
    for (size_t n = 0; n < x.size(); ++n) {
      double v = s[0] * x[n];
      if (n >= 1) v += s[1] * x[n - 1] - s[4] * y[n - 1];
      if (n >= 2) v += s[2] * x[n - 2] - s[5] * y[n - 2];
      y[n] = v / s[3];
    }
    x = y;
  }
  return x;
}

TEST(Filter, ImpulseResponseOfGivenSectionsIsExact) {
  // Dyadic coefficients: both realizations compute exactly for many samples.
  const std::vector<std::array<double, 6>> sos = {{1, 0.5, 0.25, 1, -0.5, 0.125},
                                                  {0.5, -0.25, 0, 1, 0.25, 0}};
  std::vector<double> impulse(40, 0.0);
  impulse[0] = 1;
  const auto want = DirectForm(sos, impulse);
  const auto got = RunPrimitive(
      "Filter", {{"sos", "1 0.5 0.25 1 -0.5 0.125; 0.5 -0.25 0 1 0.25 0"}}, {impulse}, 40)[0];
  for (int n = 0; n < 12; ++n) EXPECT_EQ(got[n], want[n]) << n;
  for (int n = 12; n < 40; ++n) EXPECT_NEAR(got[n], want[n], 1e-15) << n;
}

TEST(Filter, ZpkResponseMatchesTheAnalogTransferFunction) {
  const double rate = 16384;
  Model m = BuildXml(R"(<diagram name="f" rate="16384" duration="1">
      <block name="f" type="Filter"><param name="zeros" value="1"/>
        <param name="poles" value="10 10"/><param name="gain" value="3"/></block></diagram>)");
  const auto& f = dynamic_cast<const Filter&>(*m.blocks[0].block);
  for (double hz = 0.01; hz <= rate / 100; hz *= 1.3) {
    const C s(0, 2 * M_PI * hz);
    const C analog = 3.0 * (1.0 + s / (2 * M_PI)) / std::pow(1.0 + s / (2 * M_PI * 10), 2);
    EXPECT_LT(std::abs(f.cascade().Response(hz, rate) / analog - 1.0), 1e-3) << hz;
  }
}

TEST(Filter, TimeDomainResponseToASineMatchesTheDesign) {
  // Drive a 2 Hz sine through a 1 Hz two-pole low-pass; after the transient,
  // demodulate the output against the input.
  const double rate = 2048, f0 = 2;
  const long n = static_cast<long>(rate * 40);
  std::vector<double> u(n);
  for (long k = 0; k < n; ++k) u[k] = std::sin(2 * M_PI * f0 * k / rate);
  const auto y = RunPrimitive("Filter", {{"design", "zpk([],[0.5+0.866i;0.5-0.866i],1,\"n\")"}},
                              {u}, n, rate)[0];
  C acc = 0;
  const long start = n / 2;
  for (long k = start; k < n; ++k) acc += y[k] * std::exp(C(0, -2 * M_PI * f0 * k / rate));
  const C measured = acc * 2.0 / double(n - start) * C(0, 1);  // sin = Im(e^{iωt})
  const C s(0, 2 * M_PI * f0);
  const C r = 2 * M_PI * C(0.5, 0.866), rc = std::conj(r);
  const C analog = 1.0 / ((1.0 + s / r) * (1.0 + s / rc));
  EXPECT_LT(std::abs(measured / analog - 1.0), 2e-3);
}

TEST(Filter, LowFrequencyPolesKeepDcGainAndResponse) {
  // LIGO's hard case: a 0.01 Hz pole, and a 0.01 Hz resonant pair, at 16384 Hz.
  const double rate = 16384;
  for (const char* poles : {"0.01", "0.002+0.01i 0.002-0.01i"}) {
    Model m = BuildXml(std::string(R"(<diagram name="f" rate="16384" duration="1">
      <block name="f" type="Filter"><param name="poles" value=")") +
                       poles + R"("/></block></diagram>)");
    const auto& f = dynamic_cast<const Filter&>(*m.blocks[0].block);
    EXPECT_NEAR(std::abs(f.cascade().Response(0, rate)), 1.0, 1e-6) << poles;
    const C s(0, 2 * M_PI * 0.1);
    C analog = 1;
    for (C r : std::vector<C>(std::string(poles) == "0.01"
                                  ? std::vector<C>{0.01}
                                  : std::vector<C>{C(0.002, 0.01), C(0.002, -0.01)}))
      analog /= 1.0 + s / (2 * M_PI * r);
    EXPECT_LT(std::abs(f.cascade().Response(0.1, rate) / analog - 1.0), 1e-6) << poles;
  }
  // In the time domain: the step response of the 0.01 Hz pole settles to 1
  // (20 time constants: the transient is e^-20 ≈ 2e-9).
  const double tau = 1 / (2 * M_PI * 0.01);
  const long n = static_cast<long>(20 * tau * rate);
  std::vector<double> one(n, 1.0);
  const auto y = RunPrimitive("Filter", {{"poles", "0.01"}}, {one}, n, rate)[0];
  EXPECT_NEAR(y.back(), 1.0, 1e-6);
  EXPECT_NEAR(y[static_cast<long>(tau * rate)], 1 - std::exp(-1.0), 1e-4);
}

TEST(Filter, PlanesFollowFotonConventions) {
  const double rate = 16384;
  auto response = [&](const std::string& params, double hz) {
    Model m = BuildXml(
        "<diagram name=\"f\" rate=\"16384\" duration=\"1\"><block name=\"f\" "
        "type=\"Filter\">" +
        params + "</block></diagram>");
    return dynamic_cast<const Filter&>(*m.blocks[0].block).cascade().Response(hz, rate);
  };
  // s: pole at −2π·10 rad/s, gain as given: H = 1/(s + 20π).
  const C s(0, 2 * M_PI * 1);
  EXPECT_LT(std::abs(response(R"(<param name="poles" value="-62.83185307179586"/>
      <param name="plane" value="s"/>)",
                              1) *
                         (s + 20 * M_PI) -
                     1.0),
            1e-6);
  // f: a root r is s = 2πr and the gain is the s-plane gain (foton's "f"):
  // poles="-10" is H = gain/(s + 20π), a stable low-pass.
  EXPECT_LT(
      std::abs(response(R"(<param name="poles" value="-10"/><param name="plane" value="f"/>)", 1) *
                   (s + 20 * M_PI) -
               1.0),
      1e-6);
  // n: s = −2πr, each factor normalized by |2πr|: DC gain 1 for a stable
  // root, −1 for a real root in the right half-plane; a zero at 0: s/2π.
  EXPECT_NEAR(response(R"(<param name="poles" value="-10"/>)", 0).real(), -1.0, 1e-9);
  EXPECT_NEAR(std::abs(response(R"(<param name="poles" value="10"/>)", 0)), 1.0, 1e-12);
  EXPECT_LT(
      std::abs(
          response(R"(<param name="zeros" value="0"/><param name="poles" value="10 1000"/>)", 1) /
              (s / (2 * M_PI) / ((1.0 + s / (20 * M_PI)) * (1.0 + s / (2000 * M_PI)))) -
          1.0),
      1e-3);
}

// Syntax foton accepts: products without '*', roots a+b*i, planes in single
// quotes, upper-case names, bare numbers.
TEST(Filter, DesignStringsInEveryFormFotonWrites) {
  const double rate = 16384;
  auto response = [&](const std::string& design, double hz) {
    return Bilinear(ParseDesign(design), rate).Response(hz, rate);
  };
  for (double hz : {0.1, 3.0, 50.0}) {
    const C want = response("zpk([1],[10;10],1,\"n\")*gain(2)", hz);
    EXPECT_LT(std::abs(response("zpk([1],[10;10],1,\"n\")gain(2)", hz) / want - 1.0), 1e-14);
    EXPECT_LT(std::abs(response("ZPK([1],[10;10],1,'n') * Gain(2)", hz) / want - 1.0), 1e-14);
    EXPECT_LT(std::abs(response("zpk([1],[10;10],1,\"n\") 2", hz) / want - 1.0), 1e-14);
    const C pair = response("zpk([],[-1+2*i;-1-2*i],1,\"f\")", hz);
    EXPECT_LT(std::abs(response("zpk([],[-1+2i;-1-2i],1,\"f\")", hz) / pair - 1.0), 1e-14);
    EXPECT_LT(std::abs(response("zpk([],[-1+i*2;-1-i*2],1,\"f\")", hz) / pair - 1.0), 1e-14);
  }
  // zpk([],[-1],1,"f") is 1/(s + 2π): stable, DC gain 1/2π.
  EXPECT_NEAR(response("zpk([],[-1],1,\"f\")", 0).real(), 1 / (2 * M_PI), 1e-12);
}

TEST(Filter, DesignStringsMatchTheirZpk) {
  const double rate = 16384;
  auto cascade = [&](const std::string& design) { return Bilinear(ParseDesign(design), rate); };
  const Cascade a = cascade("zpk([1],[10;10],1,\"n\")*gain(3)");
  const Cascade b = cascade("zero(1)*pole(10)*pole(10)*3");
  for (double hz : {0.1, 1.0, 10.0, 100.0})
    EXPECT_LT(std::abs(a.Response(hz, rate) / b.Response(hz, rate) - 1.0), 1e-12);
  EXPECT_NEAR(std::abs(cascade("resgain(5,30,20)").Response(5, rate)), 10.0, 1e-2);
  EXPECT_NEAR(std::abs(cascade("notch(60,10,40)").Response(60, rate)), 0.01, 1e-4);
  EXPECT_NEAR(std::abs(cascade("notch(60,10,40)").Response(0, rate)), 1.0, 1e-9);
  try {
    ParseDesign("zpk([1],[10],1,\"n\")*gian(2)");
    FAIL();
  } catch (const DesignError& e) {
    EXPECT_EQ(e.position(), 20u);  // the g of gian
  }
}

TEST(Filter, FotonFileReadBackRunsLikeTheSectionsApplied) {
  const std::string dir = TempDir();
  const char* a = "-1.9990234375 0.9990234375 -1.5 0.5";
  const char* b = "-0.5 0 0.25 0";
  {
    std::ofstream f(dir + "/filters.txt");
    f << "# FILTERS FOR ONLINE SYSTEM\n# MODULES SUS_PIT SUS_YAW\n# SAMPLING RATE 2048\n"
      << "# DESIGN SUS_PIT 0 zpk([1],[10],1,\"n\") \\\n#    *gain(2)\n"
      << "SUS_PIT 0 21 2 0 0 damp 2.5 " << a << "\n    " << b << "\n"
      << "SUS_PIT 2 21 1 0 0 boost 0.5 " << b << "\n";
  }
  const FotonFile file = ReadFoton(dir + "/filters.txt");
  EXPECT_EQ(file.rate, 2048);
  EXPECT_EQ(file.modules.at("SUS_PIT")[0].design, "zpk([1],[10],1,\"n\")*gain(2)");
  std::vector<double> u(500);
  for (size_t k = 0; k < u.size(); ++k) u[k] = std::sin(0.01 * k * k);
  std::ofstream(dir + "/d.xml") << "<diagram name=\"d\" rate=\"2048\" duration=\"1\">"
                                   "<block name=\"f\" type=\"Filter\"><param name=\"foton\" "
                                   "value=\"filters.txt\"/><param name=\"module\" "
                                   "value=\"SUS_PIT\"/><param name=\"sections\" value=\"1 3\"/>"
                                   "</block></diagram>";
  Model m = LoadModel(dir + "/d.xml", StandardPrimitives());
  const auto& viaFile = dynamic_cast<const Filter&>(*m.blocks[0].block).cascade();
  const auto direct = FromSos({{2.5, 2.5 * -1.5, 2.5 * 0.5, 1, -1.9990234375, 0.9990234375},
                               {1, 0.25, 0, 1, -0.5, 0},
                               {0.5, 0.5 * 0.25, 0, 1, -0.5, 0}});
  ASSERT_EQ(viaFile.sections.size(), 3u);
  std::vector<double> x1(6, 0.0), x2(6, 0.0);
  for (double v : u)
    EXPECT_EQ(RunAndCommitSections(viaFile.sections.data(), 3, v, x1.data()),
              RunAndCommitSections(direct.sections.data(), 3, v, x2.data()));
  // And against the direct-form recursion of the same numbers.
  const auto want = DirectForm({{2.5, 2.5 * -1.5, 2.5 * 0.5, 1, -1.9990234375, 0.9990234375},
                                {1, 0.25, 0, 1, -0.5, 0},
                                {0.5, 0.5 * 0.25, 0, 1, -0.5, 0}},
                               u);
  std::vector<double> x(6, 0.0);
  for (size_t k = 0; k < u.size(); ++k)
    EXPECT_NEAR(RunAndCommitSections(viaFile.sections.data(), 3, u[k], x.data()), want[k],
                1e-9 * (1 + std::fabs(want[k])));
}

TEST(Filter, StrictlyProperFilterBreaksALoopAProperOneDoesNot) {
  const std::string loop = R"(<diagram name="d" rate="100" duration="1">
      <block name="g" type="Gain"><param name="k" value="0.5"/></block>
      <block name="f" type="Filter">FILTER</block>
      <connect from="g.out" to="f.in"/><connect from="f.out" to="g.in"/></diagram>)";
  auto with = [&](const std::string& f) {
    std::string s = loop;
    s.replace(s.find("FILTER"), 6, f);
    return s;
  };
  EXPECT_NO_THROW(BuildXml(with(R"(<param name="sos" value="0 1 0 1 -0.5 0"/>)")));
  EXPECT_THROW(BuildXml(with(R"(<param name="poles" value="1"/>)")), AlgebraicLoopError);
}

TEST(FilterBank, AddsOffsetAppliesGainAndLimits) {
  // F = 1/(1 − 0.5 z⁻¹): DC gain 2. Input 1 + offset 1, gain 3 → 12, limited to 10.
  std::vector<double> one(200, 1.0);
  auto y = RunPrimitive(
      "FilterBank", {{"sos", "1 0 0 1 -0.5 0"}, {"offset", "1"}, {"gain", "3"}, {"limit", "10"}},
      {one}, 200)[0];
  EXPECT_EQ(y[0], 6);  // (1 + 1)·1·3
  EXPECT_EQ(y[1], 9);  // 2·1.5·3
  EXPECT_EQ(y.back(), 10);
  auto pass = RunPrimitive("FilterBank", {{"gain", "2"}}, {one}, 3)[0];
  EXPECT_EQ(pass, (std::vector<double>{2, 2, 2}));
}

}  // namespace e2e::test

namespace e2e::test {

// Files as real detectors have them: a module missing from # MODULES is read
// (with a warning), a module's own # SAMPLING line is its rate, a file with
// no rate is taken at the diagram's (with a warning); FM listed twice is an
// error, and an empty list engages nothing.
TEST(Foton, FilesAsTheRealTimeCodeReadsThem) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/f.txt") << "# MODULES A\n# SAMPLING RATE 16384\n# SAMPLING B 2048\n"
                                   "A 0 21 1 0 0 a 1 -0.5 0 0 0\n"
                                   "B 3 21 1 0 0 b 2 -0.5 0 0 0\n";
  std::ofstream(dir + "/norate.txt") << "# MODULES A\nA 0 21 1 0 0 a 1 -0.5 0 0 0\n";
  auto check = [&](const std::string& rate, const std::string& block) {
    std::ofstream(dir + "/d.xml") << "<diagram name=\"d\" rate=\"" << rate << "\" duration=\"1\">\n"
                                  << block << "\n<probe name=\"y\" signal=\"f.out\"/></diagram>\n";
    return RunCli("check " + dir + "/d.xml");
  };
  // B is not in # MODULES, and samples at 2048 Hz.
  const CliResult b =
      check("2048", R"(<block name="f" type="FilterBank"><param name="foton" value="f.txt"/>
    <param name="module" value="B"/><param name="sections" value="4"/></block>)");
  EXPECT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("f.txt:5: warning: module 'B' is not listed in # MODULES"),
            std::string::npos)
      << b.err;
  const CliResult a16 =
      check("16384", R"(<block name="f" type="FilterBank"><param name="foton" value="f.txt"/>
    <param name="module" value="A"/><param name="sections" value="1"/></block>)");
  EXPECT_EQ(a16.status, 0) << a16.err;
  const CliResult b16 =
      check("16384", R"(<block name="f" type="FilterBank"><param name="foton" value="f.txt"/>
    <param name="module" value="B"/><param name="sections" value="4"/></block>)");
  EXPECT_EQ(b16.status, 2);
  EXPECT_NE(b16.err.find("samples module 'B' at 2048 Hz"), std::string::npos) << b16.err;
  const CliResult none =
      check("512", R"(<block name="f" type="FilterBank"><param name="foton" value="norate.txt"/>
    <param name="module" value="A"/><param name="sections" value="1"/></block>)");
  EXPECT_EQ(none.status, 0) << none.err;
  EXPECT_NE(none.err.find("warning: no sampling rate for module 'A'"), std::string::npos)
      << none.err;
  const CliResult twice =
      check("16384", R"(<block name="f" type="FilterBank"><param name="foton" value="f.txt"/>
    <param name="module" value="A"/><param name="sections" value="1 1"/></block>)");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("FM1 is listed twice"), std::string::npos) << twice.err;
  // All off: the module is its gain.
  const auto y = RunPrimitive(
      "FilterBank", {{"foton", dir + "/f.txt"}, {"module", "A"}, {"sections", ""}, {"gain", "3"}},
      {{1, 2, 4}}, 3, 16384);
  EXPECT_EQ(y[0], (std::vector<double>{3, 6, 12}));
}

}  // namespace e2e::test

namespace e2e::test {

// butter, cheby1 and ellip against their defining properties, at the digital
// band edge (foton discretizes them exactly at the edge).
TEST(Filter, ClassicDesignsHaveTheirEdgesAndRipples) {
  const double rate = 16384;
  auto mag = [&](const std::string& design, double hz) {
    return std::abs(Bilinear(ParseDesign(design, rate), rate).Response(hz, rate));
  };
  // Butterworth: 1 at DC, 1/√2 at the edge, monotonic; HighPass mirrored.
  EXPECT_NEAR(mag("butter(\"LowPass\",4,100)", 1e-3), 1.0, 1e-12);
  EXPECT_NEAR(mag("butter(\"LowPass\",4,100)", 100), 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(mag("butter(\"HighPass\",3,20)", 20), 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(mag("butter(\"HighPass\",3,20)", 4000), 1.0, 1e-3);
  EXPECT_LT(mag("butter(\"HighPass\",3,20)", 0.2), 1.1e-6);  // (0.2/20)^3
  // Chebyshev I, 0.5 dB: the edge at −0.5 dB, the passband within [−0.5, 0] dB.
  for (int n : {3, 4}) {
    const std::string d = "cheby1(\"LowPass\"," + std::to_string(n) + ",0.5,50)";
    EXPECT_NEAR(20 * std::log10(mag(d, 50)), -0.5, 1e-9) << n;
    for (double f = 1; f < 50; f += 0.5) {
      const double db = 20 * std::log10(mag(d, f));
      EXPECT_LE(db, 1e-9);
      EXPECT_GE(db, -0.5 - 1e-9);
    }
  }
  // Elliptic, 1 dB / 40 dB: the edge at −1 dB, and −40 dB or less beyond
  // the stopband edge (for order 4 at 10 Hz: 10/k = 15.155 Hz, k the
  // selectivity of the degree equation).
  const std::string e = "ellip(\"LowPass\",4,1,40,10)";
  EXPECT_NEAR(20 * std::log10(mag(e, 10)), -1.0, 1e-9);
  for (double f = 15.16; f < 8000; f *= 1.05)
    EXPECT_LE(20 * std::log10(mag(e, f)), -40 + 1e-6) << f;
  for (double f = 0.1; f < 10; f += 0.1) EXPECT_GE(20 * std::log10(mag(e, f)), -1 - 1e-9) << f;
  // Chebyshev II, 40 dB at 30 Hz: 1 at DC, −40 dB at the edge and at most
  // that beyond; zeros on the axis (order 4: at the edge over cos(π/8) and
  // cos(3π/8), on the prewarped axis).
  const std::string c2 = "cheby2(\"LowPass\",4,40,30)";
  EXPECT_NEAR(mag(c2, 1e-3), 1.0, 1e-9);
  EXPECT_NEAR(20 * std::log10(mag(c2, 30)), -40, 1e-9);
  for (double f = 30; f < 8000; f *= 1.03) EXPECT_LE(20 * std::log10(mag(c2, f)), -40 + 1e-6) << f;
  {
    const double edge = 2 * rate * std::tan(M_PI * 30 / rate);  // prewarped, rad/s
    EXPECT_LT(mag(c2, rate / M_PI * std::atan(edge / std::cos(M_PI / 8) / (2 * rate))), 1e-9);
  }
  // The band types: order N gives 2N poles; BandPass is 1 at the geometric
  // centre, −3 dB (Butterworth) or −rp (elliptic) at both edges; BandStop
  // is 0 at the centre and −3 dB at both edges.
  EXPECT_NEAR(mag("butter(\"BandPass\",3,10,40)", 20), 1.0, 1e-9);
  EXPECT_NEAR(mag("butter(\"BandPass\",3,10,40)", 10), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(mag("butter(\"BandPass\",3,10,40)", 40), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(ParseDesign("butter(\"BandPass\",3,10,40)", rate).poles.size(), 6u);
  EXPECT_NEAR(mag("butter(\"BandStop\",2,1000,3000)", 1000), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(mag("butter(\"BandStop\",2,1000,3000)", 3000), 1 / std::sqrt(2.0), 1e-9);
  {
    // The zero sits at the centre of the prewarped edges, mapped back.
    auto warp = [&](double f) { return 2 * rate * std::tan(M_PI * f / rate); };
    const double centre = rate / M_PI * std::atan(std::sqrt(warp(1000) * warp(3000)) / (2 * rate));
    EXPECT_LT(mag("butter(\"BandStop\",2,1000,3000)", centre), 1e-9);
  }
  EXPECT_NEAR(mag("butter(\"BandStop\",2,1000,3000)", 1e-3), 1.0, 1e-9);
  EXPECT_NEAR(20 * std::log10(mag("ellip(\"BandPass\",2,1,40,10,20)", 10)), -1.0, 1e-9);
  EXPECT_NEAR(20 * std::log10(mag("ellip(\"BandPass\",2,1,40,10,20)", 20)), -1.0, 1e-9);
  EXPECT_NEAR(20 * std::log10(mag("cheby1(\"BandStop\",3,0.5,100,200)", 100)), -0.5, 1e-9);
  // Refused with the position: a bad order, edges out of order, no type.
  EXPECT_THROW(ParseDesign("butter(\"LowPass\",2.5,10)", rate), DesignError);
  EXPECT_THROW(ParseDesign("butter(\"BandPass\",2,20,10)", rate), DesignError);
  EXPECT_THROW(ParseDesign("butter(\"BandPass\",2,10)", rate), DesignError);
  EXPECT_THROW(ParseDesign("cheby2(4,40,30)", rate), DesignError);
  EXPECT_THROW(ParseDesign("butter(\"LowPass\",2,9000)", rate), DesignError);
}

// comb(f0, Q, amp, N), amp < 0: the product of N notches at the harmonics,
// each of depth −amp and the same Q (foton's stored coefficients say so:
// ../shared/foton.md; the corpus test checks real files' combs against
// them). Where no stored example shows foton's rule, it is refused.
TEST(Filter, CombIsTheProductOfNotchesAtTheHarmonics) {
  const double rate = 2048;
  const Cascade comb = Bilinear(ParseDesign("comb(60,50,-80,4)", rate), rate);
  const Cascade teeth = Bilinear(
      ParseDesign("notch(60,50,80)notch(120,50,80)notch(180,50,80)notch(240,50,80)", rate), rate);
  ASSERT_EQ(comb.sections.size(), 4u);
  for (double f = 0.01; f < 0.45 * rate; f *= 1.01)
    EXPECT_EQ(comb.Response(f, rate), teeth.Response(f, rate)) << f;
  for (int k = 1; k <= 4; ++k)
    EXPECT_LT(std::abs(comb.Response(60.0 * k, rate)), 1.1e-4) << k;  // −80 dB teeth
  EXPECT_NEAR(std::abs(comb.Response(0.01, rate)), 1.0, 1e-9);
  for (const char* refused : {"comb(60,50,80,4)", "comb(60,50,0,4)", "comb(60,50,-80)",
                              "comb(60,50,-80,2.5)", "comb(60,50,-80,0)", "comb(300,50,-80,4)",
                              "comb(-60,50,-80,4)", "comb(60,0.4,-80,4)", "comb(60,50,-80,4,1)"})
    EXPECT_THROW(ParseDesign(refused, rate), DesignError) << refused;
}

// foton's notch and resgain, against the Q foton's own coefficients give
// (real filter files; tests/data/foton): poles (Q/2)·√(1 − 2·10^(−d/10))·
// (8Q² − 2)/(8Q² − 1), zeros deeper by 10^(d/20); resgain the inverse.
TEST(Filter, NotchAndResgainAreFotons) {
  const double rate = 2048;
  auto q_of = [&](const Section& s, bool poles) {
    // The section's roots in z, back to s through the inverse transform.
    const Complex d1 = s.d1, d0 = s.d0;  // δ² + d1·δ + d0, δ = z − 1
    const Complex n1 = s.c1 / s.b0 + d1, n0 = s.c0 / s.b0 + d0;
    const Complex b = poles ? d1 : n1, c = poles ? d0 : n0;
    const Complex delta = (-b + std::sqrt(b * b - 4.0 * c)) / 2.0;
    const Complex z = 1.0 + delta;
    const Complex sv = 2 * rate * (z - 1.0) / (z + 1.0);
    return std::abs(sv) / (2 * std::fabs(sv.real()));
  };
  const Cascade n = Bilinear(ParseDesign("notch(52,2,30)", rate), rate);
  ASSERT_EQ(n.sections.size(), 1u);
  EXPECT_NEAR(q_of(n.sections[0], true), 0.96677371, 1e-8);  // foton's N52 (PR3_BF_DAMP_L FM4)
  EXPECT_NEAR(q_of(n.sections[0], false) / q_of(n.sections[0], true), std::pow(10, 1.5), 1e-9);
  EXPECT_NEAR(std::abs(n.Response(52, rate)), std::pow(10, -1.5), 1e-9);  // −30 dB at f
  EXPECT_NEAR(std::abs(n.Response(1e-3, rate)), 1.0, 1e-9);
  const Cascade r = Bilinear(ParseDesign("resgain(0.47,10,30)", rate), rate);
  EXPECT_NEAR(q_of(r.sections[0], false), 4.98874594, 1e-7);  // foton's RGs (PR3_BF_DAMP_R FM5)
  EXPECT_NEAR(std::abs(r.Response(0.47, rate)), std::pow(10, 1.5), 1e-6);
  // Where foton's formula has no meaning: refused, not a wrong filter.
  EXPECT_THROW(ParseDesign("notch(10,0.4,20)", rate), DesignError);
  EXPECT_THROW(ParseDesign("notch(10,5,2)", rate), DesignError);
}

// Every argument is read or refused: one that was dropped would be a filter
// the user did not write.
TEST(Filter, EveryArgumentIsReadOrRefused) {
  const double rate = 2048;
  auto dc = [&](const std::string& d) {
    return std::abs(Bilinear(ParseDesign(d, rate), rate).Response(1e-4, rate));
  };
  // pole2/zero2's optional gain is the gain at DC (the plane "n").
  EXPECT_NEAR(dc("pole2(10,5,2)"), 2.0, 1e-9);
  EXPECT_NEAR(dc("zero2(10,5,0.5,\"n\")"), 0.5, 1e-9);
  EXPECT_NEAR(dc("pole2(10,5)"), 1.0, 1e-9);
  // gain's format: "dB" or "scalar".
  EXPECT_NEAR(dc("gain(20,\"dB\")"), 10.0, 1e-12);
  EXPECT_EQ(dc("gain(20,\"scalar\")"), 20.0);
  // A low-pass's unused second edge of 0 is the same design.
  EXPECT_EQ(Bilinear(ParseDesign("butter(\"LowPass\",4,100,0)", rate), rate).Response(80, rate),
            Bilinear(ParseDesign("butter(\"LowPass\",4,100)", rate), rate).Response(80, rate));
  for (const std::string bad :
       {"gain(2,\"decibel\")", "gain(2,3)", "gain(2,\"dB\",1)", "pole(3,2,\"n\",1)", "pole(3,2,4)",
        "pole2(10,5,2,\"s\")", "pole2(10,5,2,\"n\",1)", "zero2(10,5,1,2,3)", "notch(60,10,40,7)",
        "resgain(60,10,40,1)", "zpk([1],[10],1,\"n\",5)", "zpk([1],[10],1,5)",
        "rpoly([1],[1;1],1,2)", "butter(\"LowPass\",4,100,200)", "ellip(\"HighPass\",4,1,40,5,7)",
        "cheby1(\"BandPass\",2,1,10,20,30)", "cheby2(\"LowPass\",2,40,10,0,1)"}) {
    SCOPED_TRACE(bad);
    try {
      ParseDesign(bad, rate);
      ADD_FAILURE() << "accepted";
    } catch (const DesignError& e) {
      // The position is the argument's, past the function's name.
      EXPECT_GT(e.position(), bad.find('(')) << e.what();
    }
  }
}

// What foton accepts beyond the plain forms, each read as foton's stored
// coefficients show (tests/data/foton), with a note for the lenient ones.
TEST(Filter, FotonsLenientAndDigitalFormsAreReadAsFotonDoes) {
  auto cascade = [](const std::string& d, double rate, std::vector<std::string>* notes = nullptr) {
    return Bilinear(ParseDesign(d, rate, {}, notes), rate);
  };
  // sos(g, [...], format): "s" is b1 b2 a1 a2, "o" a1 a2 b1 b2; each section
  // (1 + b1/z + b2/z²)/(1 + a1/z + a2/z²). Against the formula itself:
  const double rate = 16384;
  const double q[2][4] = {{-1.6, 0.68, -1.9, 0.905}, {1, 0, -0.5, 0}};  // b1 b2 a1 a2
  auto direct = [&](double hz) {
    const C zi = std::polar(1.0, -2 * M_PI * hz / rate);
    C h = 0.25;
    for (const auto& s : q)
      h *= (1.0 + s[0] * zi + s[1] * zi * zi) / (1.0 + s[2] * zi + s[3] * zi * zi);
    return h;
  };
  const Cascade standard = cascade("sos(0.25,[-1.6;0.68;-1.9;0.905;1;0;-0.5;0],\"s\")", rate);
  const Cascade online = cascade("sos(0.25,[-1.9;0.905;-1.6;0.68;-0.5;0;1;0],\"o\")", rate);
  const Cascade twice = cascade("sos(0.25,[-1.6;0.68;-1.9;0.905;1;0;-0.5;0])gain(2)", rate);
  for (double f = 0.1; f < 0.49 * rate; f *= 1.1) {
    const C h = direct(f);
    EXPECT_LT(std::abs(standard.Response(f, rate) - h), 1e-12 * std::abs(h)) << f;
    EXPECT_LT(std::abs(online.Response(f, rate) - h), 1e-12 * std::abs(h)) << f;
    EXPECT_LT(std::abs(twice.Response(f, rate) - 2.0 * h), 2e-12 * std::abs(h)) << f;
  }
  // A filter file's own line, as sos(..., "o"), is the design foton stored
  // it for: SR2_IP_TEST_L FM1 of K1VISSR2T (2048 Hz), zpk([0],[],1,"n").
  const Cascade line =
      cascade("sos(-3.969926181864479985961225e+02,[0.2179580984608620;0;-1;0],\"o\")", 2048);
  const Cascade derivative = cascade("zpk([0],[],1,\"n\")", 2048);
  for (double f = 0.01; f < 0.49 * 2048; f *= 1.2)
    EXPECT_LT(std::abs(line.Response(f, 2048) - derivative.Response(f, 2048)),
              1e-9 * std::abs(line.Response(f, 2048)))
        << f;
  // An odd excess of zeros is completed by −2·rate/(s + 2·rate): negative at
  // DC, as foton stores it; each factor of a product is completed alone.
  EXPECT_NEAR(cascade("zpk([1],[],1,\"n\")", 2048).Response(1e-3, 2048).real(), -1.0, 1e-6);
  const std::string zeros2 = "zpk([0.03+i*0.11619;0.03-i*0.11619],[],1,\"n\")";
  const Cascade product = cascade(zeros2 + "butter(\"LowPass\",4,1)", 2048);
  const Cascade a = cascade(zeros2, 2048), b = cascade("butter(\"LowPass\",4,1)", 2048);
  for (double f = 0.01; f < 900; f *= 1.3)
    EXPECT_LT(std::abs(product.Response(f, 2048) - a.Response(f, 2048) * b.Response(f, 2048)),
              1e-8 * std::abs(product.Response(f, 2048)))
        << f;
  // Imaginary parts with their own sign: -0.0025+i*-0.0125.
  C v;
  ASSERT_TRUE(ParseComplex("-0.0025+i*-0.0125", &v));
  EXPECT_EQ(v, C(-0.0025, -0.0125));
  ASSERT_TRUE(ParseComplex("1-i*-2", &v));
  EXPECT_EQ(v, C(1, 2));
  ASSERT_TRUE(ParseComplex("1+-2i", &v));
  EXPECT_EQ(v, C(1, -2));
  ASSERT_TRUE(ParseComplex("3e-3-4e-2i", &v));
  EXPECT_EQ(v, C(3e-3, -4e-2));
  // gain's unit in either case, and an empty argument skipped: each noted.
  std::vector<std::string> notes;
  EXPECT_NEAR(std::abs(cascade("gain(20,\"db\")", rate, &notes).Response(1, rate)), 10, 1e-12);
  EXPECT_NEAR(std::abs(cascade("gain(20,\"DB\")", rate, &notes).Response(1, rate)), 10, 1e-12);
  const Cascade empty = cascade("zpk([1],[10],1,,\"n\")", rate, &notes);
  const Cascade plain = cascade("zpk([1],[10],1,\"n\")", rate);
  EXPECT_EQ(empty.Response(3, rate), plain.Response(3, rate));
  ASSERT_EQ(notes.size(), 3u);
  EXPECT_NE(notes[0].find("\"db\" is read as \"dB\""), std::string::npos) << notes[0];
  EXPECT_NE(notes[2].find("empty argument"), std::string::npos) << notes[2];
  // Roots at Nyquist become zeros at z = −1 (foton prewarps and keeps them).
  notes.clear();
  const Cascade nyq = cascade("zpk([8192;-8192],[100;100],1,\"n\")", rate, &notes);
  EXPECT_EQ(notes.size(), 2u);
  // The right-half-plane root −8192 ("n") warps to s = +∞, beyond 2·rate:
  // its factor is +1 at DC, as foton stores such roots (the 2048;−2048
  // pairs at 4096 Hz of L1ISIHAM4_damp_x_excerpt.txt; docs/filters.md).
  EXPECT_NEAR(nyq.Response(1e-3, rate).real(), 1.0, 1e-9);
  EXPECT_LT(std::abs(nyq.Response(8191, rate)), 1e-6 * std::abs(nyq.Response(4000, rate)));
  // A section with a pole outside the unit circle is designed as written,
  // and said (foton stores such sections); an integrator (z = 1) silently.
  notes.clear();
  const Cascade unstable = cascade("sos(1,[0;0;-2.5;1.2])", rate, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("outside the unit circle: the filter is unstable"), std::string::npos);
  EXPECT_NEAR(std::abs(unstable.Response(1, rate)),
              std::abs(1.0 / (1.0 - 2.5 * std::polar(1.0, -2 * M_PI / rate) +
                              1.2 * std::polar(1.0, -4 * M_PI / rate))),
              1e-6);
  notes.clear();
  cascade("sos(1,[0;0;-1.5;0.5])", rate, &notes);  // (1 − 1/z)(1 − 0.5/z)
  EXPECT_TRUE(notes.empty());
  for (const char* refused : {"sos(1,[1;2;3])", "sos(1,[0;0;0;0],\"x\")", "sos([1],[0;0;0;0])",
                              "zpk([16384],[1],1,\"n\")", "zpk(,[1],1)"})
    EXPECT_THROW(cascade(refused, rate), std::exception) << refused;
  EXPECT_THROW(ParseDesign("sos(1,[0;0;0;0])"), DesignError);  // no rate: not digital
}

}  // namespace e2e::test

namespace e2e::test {

// Names of the diagram's parameters inside a design call are read in the
// diagram's scope: notch(f_line,30,40) is notch(60,30,40) where f_line = 60;
// an unknown name is an error at the design's own line.
TEST(Filter, DesignCallsReadTheDiagramsNames) {
  ModelOptions o;
  o.need_duration = false;
  auto cascade_of = [&](const std::string& design) {
    const Model m = BuildXml(
        "<diagram name=\"d\" rate=\"2048\"><param name=\"f_line\" value=\"60\"/>"
        "<param name=\"q\" value=\"15\"/><block name=\"f\" type=\"Filter\"><param "
        "name=\"design\" value=\"" +
            design + "\"/></block></diagram>",
        o);
    return dynamic_cast<const Filter&>(*m.blocks[m.FindBlock("f")].block).cascade();
  };
  const Cascade named = cascade_of("notch(f_line,2*q,40)zpk([],[f_line/6],1,&quot;n&quot;)");
  const Cascade plain = cascade_of("notch(60,30,40)zpk([],[10],1,&quot;n&quot;)");
  for (double hz : {0.1, 10.0, 59.0, 60.0, 300.0})
    EXPECT_EQ(named.Response(hz, 2048), plain.Response(hz, 2048)) << hz;
  try {
    cascade_of("notch(f_lin,30,40)");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("f_lin"), std::string::npos) << e.what();
  }
  // Without a diagram (a foton file) a name is refused with its position.
  EXPECT_THROW(ParseDesign("notch(f_line,30,40)", 2048), DesignError);
}

}  // namespace e2e::test
