// e2esim asd on a suspension driven by ground motion: with --prewhiten the
// test mass's ASD is |H|·the ground's, where a plain Welch estimate leaks.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/Linearize.h"
#include "engine/io/Csv.h"
#include "tests/Harness.h"

namespace e2e::test {

TEST(Spectra, PrewhiteningFollowsASteepSpectrumWhereWindowsLeak) {
  // An SOS mirror, its position damped (g_x = 2) so that every bin resolves
  // the response, on NLNM ground; 600 s at 1024 Hz, probes at every step.
  const std::string xml = fmt::format(R"(<diagram name="nlnm" rate="1024" duration="600">
    <include file="{}/boxes/suspension.xml"/>
    <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/>
      <param name="seed" value="1"/></block>
    <block name="sus" type="SuspensionSOS"><param name="g_x" value="2"/></block>
    <connect from="ground.out" to="sus.x_sp"/>
    <probe name="ground" signal="ground.out"/><probe name="x" signal="sus.x"/></diagram>)",
                                      E2ESIM_SOURCE_DIR);
  const std::string d = WriteTemp("nlnm.xml", xml);
  const std::string dir = d.substr(0, d.rfind('/'));
  ASSERT_EQ(RunCli("run " + d + " --quiet -o " + dir + "/nlnm.h5").status, 0);
  ModelOptions o;
  o.need_duration = false;
  Model m = LoadModel(d, StandardPrimitives(), o);
  std::string err;
  auto worst = [&](const std::string& options) {
    const std::string csv = dir + "/asd.csv";
    const CliResult r =
        RunCli("asd " + dir + "/nlnm.h5 --segment 32768 --settle 60 " + options + " -o " + csv);
    EXPECT_EQ(r.status, 0) << r.err;
    err = r.err;
    const CsvTable t = ReadCsv(csv);
    std::vector<double> f;
    std::vector<size_t> rows;
    for (size_t k = 0; k < t.rows(); ++k)
      if (t.columns[0][k] >= 0.3 && t.columns[0][k] <= 100) {
        f.push_back(t.columns[0][k]);
        rows.push_back(k);
      }
    const auto h = FrequencyResponse(m, m.FindInputs("sus.x_sp"), *m.FindAnyOutput("sus.x"), f);
    double far = 0;
    for (size_t j = 0; j < f.size(); ++j) {
      const double ratio =
          t.columns[t.Find("x")][rows[j]] / (std::abs(h[j]) * t.columns[t.Find("ground")][rows[j]]);
      far = std::max(far, std::fabs(std::log(ratio)));
    }
    EXPECT_GT(f.size(), 3000u);
    return std::exp(far);  // the largest factor either way
  };
  EXPECT_LT(worst("--prewhiten 2"), 1.05);  // within 5 % from 0.3 to 100 Hz
  EXPECT_EQ(err.find("leakage"), std::string::npos) << err;
  EXPECT_GT(worst(""), 3);  // the Hann window's leakage: many times too high
  // … and asd says so, naming the signal and the option that fixes it.
  EXPECT_NE(err.find("warning: 'x' from "), std::string::npos) << err;
  EXPECT_NE(err.find("is leakage-dominated"), std::string::npos) << err;
  EXPECT_NE(err.find("give --prewhiten 2"), std::string::npos) << err;
}

// White noise is not leakage-dominated: no warning, with or without
// prewhitening.
TEST(Spectra, AFlatSpectrumIsNotWarnedOfLeakage) {
  const std::string d = WriteTemp("white.xml", R"(<diagram name="w" rate="1024" duration="64">
    <block name="n" type="WhiteNoise"><param name="asd" value="1e-9"/></block>
    <probe name="n" signal="n.out"/></diagram>)");
  const std::string dir = d.substr(0, d.rfind('/'));
  ASSERT_EQ(RunCli("run " + d + " --quiet -o " + dir + "/w.csv").status, 0);
  for (const char* options : {"", "--prewhiten 2", "--segment 4096"}) {
    const CliResult r = RunCli("asd " + dir + "/w.csv " + options + " -o " + dir + "/a.csv");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("leakage"), std::string::npos) << options << ": " << r.err;
  }
}

}  // namespace e2e::test
