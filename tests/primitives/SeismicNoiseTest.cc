#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "engine/analysis/Spectrum.h"
#include "engine/run/Simulator.h"
#include "primitives/support/AsdTarget.h"
#include "primitives/support/NoiseShaping.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

std::vector<double> Noise(const std::map<std::string, std::string>& params, double rate,
                          double seconds) {
  return RunPrimitive("SeismicNoise", params, {}, static_cast<long>(rate * seconds), rate)[0];
}

// The Welch ASD averaged over ±10 % around f, against the target averaged
// over the same bins, in dB. The series is first differenced `d` times
// (prewhitening: steep spectra would otherwise leak through the window's
// sidelobes) and the estimate divided by |2·sin(πf/rate)|^(2d).
void ExpectFollows(std::vector<double> x, double rate, size_t segment,
                   const std::function<double(double)>& target, double f_from, double f_to,
                   double tolerance_db, int d = 0) {
  for (int i = 0; i < d; ++i) {
    for (size_t k = x.size() - 1; k > 0; --k) x[k] -= x[k - 1];
    x.erase(x.begin());
  }
  const Spectrum s = WelchAsd(x, rate, {segment, 0.5, "hann"});
  for (double f = f_from; f <= f_to * 1.0001; f *= std::pow(10.0, 0.2)) {
    double power = 0, want = 0;
    int bins = 0;
    for (size_t j = 1; j < s.f.size(); ++j)
      if (s.f[j] >= 0.9 * f && s.f[j] <= 1.1 * f) {
        power += s.asd[j] * s.asd[j] / std::pow(2 * std::sin(M_PI * s.f[j] / rate), 2 * d);
        want += std::pow(target(s.f[j]), 2);
        ++bins;
      }
    ASSERT_GT(bins, 0) << f;
    const double db = 10 * std::log10(power / want);
    EXPECT_LT(std::fabs(db), tolerance_db) << "at " << f << " Hz: " << db << " dB";
  }
}

}  // namespace

TEST(SeismicNoise, SteepTargetIsFollowedWithin1dBFrom10mHzToAQuarterOfTheRate) {
  // ASD ∝ f⁻² over four decades.
  const auto target = AsdTarget::FromPoints({{0.01, 1e-4}, {100, 1e-12}});
  const std::map<std::string, std::string> p{{"asd", "0.01:1e-4 100:1e-12"}, {"seed", "1"}};
  // Low band at 8 Hz: 1024 s segments, ~117 of them.
  ExpectFollows(Noise(p, 8, 60000), 8, 8192, target, 0.01, 2, 1.0, 1);
  // High band at LIGO's 16384 Hz: 1 s segments up to rate/4.
  ExpectFollows(Noise(p, 16384, 100), 16384, 16384, target, 2, 4096, 1.0, 2);
}

TEST(SeismicNoise, NlnmIsFollowedWithin1dB) {
  const auto target = AsdTarget::Peterson("NLNM");
  const std::map<std::string, std::string> p{{"model", "NLNM"}, {"seed", "2"}};
  ExpectFollows(Noise(p, 8, 60000), 8, 8192, target, 0.01, 2, 1.0, 1);
  ExpectFollows(Noise(p, 16384, 100), 16384, 16384, target, 2, 4096, 1.0, 3);
}

TEST(SeismicNoise, RmsMatchesTheIntegralOfTheTargetPsd) {
  // A peaked target: rising as f² to 1 Hz, falling as f⁻³ beyond.
  const std::string asd = "0.1:1e-9 1:1e-7 10:1e-10";
  const auto target = AsdTarget::FromPoints({{0.1, 1e-9}, {1, 1e-7}, {10, 1e-10}});
  const double rate = 64;
  double integral = 0;  // ∫₀^{rate/2} ASD² df, trapezoids in log f (below 1e-4: negligible)
  for (double u = -4; u < std::log10(rate / 2); u += 1e-4) {
    const double f0 = std::pow(10.0, u), f1 = std::pow(10.0, u + 1e-4);
    integral += 0.5 * (std::pow(target(f0), 2) + std::pow(target(f1), 2)) * (f1 - f0);
  }
  const auto x = Noise({{"asd", asd}, {"seed", "3"}}, rate, 40000);
  const double ms = std::inner_product(x.begin(), x.end(), x.begin(), 0.0) / x.size();
  EXPECT_NEAR(std::sqrt(ms) / std::sqrt(integral), 1.0, 0.04);
}

TEST(SeismicNoise, SeedsReproduceAndDecorrelate) {
  const std::map<std::string, std::string> a{{"asd", "0.1:1 10:1"}, {"seed", "5"}};
  const std::map<std::string, std::string> b{{"asd", "0.1:1 10:1"}, {"seed", "6"}};
  const auto x1 = Noise(a, 256, 200), x2 = Noise(a, 256, 200), y = Noise(b, 256, 200);
  EXPECT_EQ(x1, x2);
  double xy = 0, xx = 0, yy = 0;
  for (size_t k = 0; k < x1.size(); ++k) xy += x1[k] * y[k], xx += x1[k] * x1[k], yy += y[k] * y[k];
  EXPECT_LT(std::fabs(xy / std::sqrt(xx * yy)), 5 / std::sqrt(double(x1.size()) / 10));
}

TEST(SeismicNoise, IsStationaryFromTheFirstStep) {
  // Over many seeds, the first sample has the variance of the long run.
  const std::string asd = "0.01:1e-6 1:1e-8";  // dominated by slow motion
  double first = 0;
  const int seeds = 300;
  for (int s = 0; s < seeds; ++s) {
    const auto x = Noise({{"asd", asd}, {"seed", std::to_string(s)}}, 16, 1);
    first += x[0] * x[0] / seeds;
  }
  const auto longrun = Noise({{"asd", asd}, {"seed", "999"}}, 16, 200000);
  const double var =
      std::inner_product(longrun.begin(), longrun.end(), longrun.begin(), 0.0) / longrun.size();
  EXPECT_NEAR(first / var, 1.0, 0.25);  // 300 samples: ±8 % standard error
}

// origin="start": the same motion, less where it starts — out(0) = 0, and
// out − out(0) of the default run at every step (the same stream, the
// constant exact to rounding of the one subtraction); a suspension hung at
// rest at t = 0 sees no step. Any other origin is refused at its line.
TEST(SeismicNoise, FromTheStartIsTheMotionLessItsFirstValue) {
  const std::map<std::string, std::string> mean{{"model", "NLNM"}, {"seed", "3"}};
  std::map<std::string, std::string> start = mean;
  start["origin"] = "start";
  const auto x = Noise(mean, 2048, 20), y = Noise(start, 2048, 20);
  ASSERT_EQ(x.size(), y.size());
  EXPECT_EQ(y[0], 0.0);
  EXPECT_GT(std::fabs(x[0]), 1e-9);  // micrometres about the mean: a step no lock survives
  for (size_t k = 0; k < x.size(); ++k)
    ASSERT_NEAR(y[k], x[k] - x[0], 1e-15 * std::fabs(x[0])) << k;
  const std::string path = WriteTemp("origin.xml", R"(<diagram name="s" rate="512" duration="1">
  <block name="g" type="SeismicNoise"><param name="model" value="NLNM"/>
    <param name="origin" value="zero"/></block>
  <probe name="g" signal="g.out"/></diagram>)");
  const CliResult r = RunCli("run " + path + " -o " + TempDir() + "/o.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("origin.xml:3: error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"mean\" or \"start\""), std::string::npos) << r.err;
}

TEST(SeismicNoise, MemoryStaysFlatOverALongRun) {
  Model m = BuildXml(R"(<diagram name="s" rate="16384" duration="1000">
      <block name="n" type="SeismicNoise"><param name="model" value="NLNM"/></block></diagram>)");
  Simulator sim(m);
  auto rss = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;  // KiB
  };
  for (long k = 0; k < 100000; ++k) sim.Step();
  const long before = rss();
  for (long k = 0; k < 8000000; ++k) sim.Step();
  EXPECT_LT(rss() - before, 1024);  // < 1 MiB more over 8·10⁶ steps (488 s at 16384 Hz)
  sim.CheckFinite();
}

}  // namespace e2e::test

namespace e2e::test {

// Real LIGO rates above 50 kHz design too: the shaping filter's gain,
// the product of some thirty pairs of roots at up to 60 × the rate, is
// carried in logarithms. The design's own error over its band stays small.
TEST(SeismicNoise, DesignsAtRatesAbove50kHz) {
  const AsdTarget nlnm = AsdTarget::Peterson("NLNM");
  for (const double rate : {65536.0, 131072.0}) {
    const ShapingFilter f = DesignShapingFilter([&](double x) { return nlnm(x); }, rate, 1e-3);
    EXPECT_GT(f.cascade.sections.size(), 10u) << rate;
    EXPECT_LT(f.max_error_db, 1.0) << rate;
  }
  // And the block runs there.
  const auto x = Noise({{"model", "NLNM"}}, 65536, 0.5);
  for (double v : x) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(std::fabs(x.back()), 0);
}

// A target no filter can follow is refused with a message, never an empty
// filter: 86 decades over less than one.
TEST(SeismicNoise, AnImpossibleTargetIsRefusedOrFollowedNeverEmpty) {
  const AsdTarget steep = AsdTarget::FromPoints({{1, 1e-300}, {1.01, 1e-9}});
  try {
    DesignShapingFilter([&](double x) { return steep(x); }, 510, 1e-3);
    ADD_FAILURE() << "designed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("decades per decade"), std::string::npos) << e.what();
  }
  const std::string path = WriteTemp("steep.xml", R"(<diagram name="s" rate="510" duration="1">
  <block name="g" type="SeismicNoise"><param name="asd" value="1:1e-95 6.5:1e-9"/></block>
  <probe name="g" signal="g.out"/></diagram>)");
  const CliResult r = RunCli("run " + path + " -o " + TempDir() + "/o.csv");
  EXPECT_TRUE(r.status == 0 || r.status == 2) << r.status << r.err;
}

}  // namespace e2e::test

namespace e2e::test {

// A shaping filter's design is kept between runs (E2ESIM_CACHE): the second
// run reads it back to the bit; a damaged file is designed again and
// rewritten; "off" keeps nothing.
TEST(SeismicNoise, ADesignKeptBetweenRunsIsTheDesignToTheBit) {
  namespace fs = std::filesystem;
  const std::string d = WriteTemp("ground.xml", R"(<diagram name="g" rate="512" duration="0.5">
    <block name="ground" type="SeismicNoise"><param name="model" value="NHNM"/>
      <param name="fmin" value="0.05"/></block>
    <probe name="x" signal="ground.out"/></diagram>)");
  const fs::path cache = fs::path(d).parent_path() / "design-cache";
  fs::remove_all(cache);
  // RunCli's environment is this process's. Designed with no cache at all:
  ASSERT_EQ(setenv("E2ESIM_CACHE", "off", 1), 0);
  const CliResult first = RunCli("run " + d + " --quiet -o -");
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_EQ(setenv("E2ESIM_CACHE", cache.string().c_str(), 1), 0);
  const CliResult designed = RunCli("run " + d + " --quiet -o -");
  ASSERT_EQ(designed.status, 0) << designed.err;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  std::ifstream in(files[0]);
  std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(whole.rfind("e2esim shaping filter v2\nkey shaping design", 0), 0u) << whole;
  EXPECT_NE(whole.find("model=NHNM"), std::string::npos) << whole;
  const CliResult read = RunCli("run " + d + " --quiet -o -");
  EXPECT_EQ(read.out, designed.out);
  EXPECT_EQ(read.out, first.out);  // as designed without the cache
  // Damaged (cut short): designed again, the same, and the file whole again.
  std::ofstream(files[0]) << whole.substr(0, whole.size() / 2);
  const CliResult again = RunCli("run " + d + " --quiet -o -");
  EXPECT_EQ(again.out, first.out);
  std::ifstream back(files[0]);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(back)), std::istreambuf_iterator<char>()),
            whole);
  auto reads_back_whole = [&] {
    std::ifstream f(files[0]);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>()) ==
           whole;
  };
  // One coefficient scaled by 1.1 (the checksum no longer holds): designed
  // again, not read — once it changed the noise silently.
  const size_t sections = whole.find("\nsections ");
  const size_t row = whole.find('\n', sections + 1) + 1;
  const size_t end_of_first = whole.find(' ', row);
  const double b0 = std::stod(whole.substr(row, end_of_first - row));
  const std::string scaled =
      whole.substr(0, row) + fmt::format("{:.17g}", 1.1 * b0) + whole.substr(end_of_first);
  std::ofstream(files[0]) << scaled;
  EXPECT_EQ(RunCli("run " + d + " --quiet -o -").out, first.out);
  EXPECT_TRUE(reads_back_whole());
  // An unstable design with a checksum that holds (d0 of the first section
  // negated: a real pole outside the unit circle) — once "ground.out became
  // NaN at step 0" — is designed again too.
  {
    std::vector<std::string> words;
    const size_t row_end = whole.find('\n', row);
    std::istringstream first_row(whole.substr(row, row_end - row));
    for (std::string w; first_row >> w;) words.push_back(w);
    ASSERT_EQ(words.size(), 5u);
    words[3] = fmt::format("{:.17g}", -std::abs(std::stod(words[3])) - 1e-3);
    std::string body = whole.substr(0, row) + fmt::format("{}", fmt::join(words, " ")) +
                       whole.substr(row_end, whole.rfind("check ") - row_end);
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
    std::ofstream(files[0]) << body << fmt::format("check {:016x}\n", h);
  }
  EXPECT_EQ(RunCli("run " + d + " --quiet -o -").out, first.out);
  EXPECT_TRUE(reads_back_whole());
  // A FIFO where the entry is: never opened to wait on (it hung every run),
  // designed again and replaced by the file.
  fs::remove(files[0]);
  ASSERT_EQ(mkfifo(files[0].c_str(), 0600), 0);
  EXPECT_EQ(RunCli("run " + d + " --quiet -o -").out, first.out);
  EXPECT_TRUE(fs::is_regular_file(files[0]));
  EXPECT_TRUE(reads_back_whole());
  // off: nothing is kept.
  fs::remove_all(cache);
  ASSERT_EQ(setenv("E2ESIM_CACHE", "off", 1), 0);
  EXPECT_EQ(RunCli("run " + d + " --quiet -o -").out, first.out);
  EXPECT_FALSE(fs::exists(cache));
  unsetenv("E2ESIM_CACHE");
}

}  // namespace e2e::test
