// The real filter files of tests/data/foton: every design string that e2esim
// reads must give what foton stored beside it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/analysis/Linearize.h"
#include "primitives/support/FilterDesign.h"
#include "primitives/support/Foton.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace fs = std::filesystem;

std::vector<double> Frequencies(double rate) {
  std::vector<double> f;
  for (double u = -2; u <= std::log10(0.4 * rate); u += 0.005) f.push_back(std::pow(10.0, u));
  return f;
}

// The largest relative difference of two responses, each point's difference
// relative to max(|want|, peak·1e-3): 60 dB below the peak counts as the
// floor.
double Difference(const std::vector<Complex>& got, const std::vector<Complex>& want) {
  double peak = 0;
  for (const Complex& w : want) peak = std::max(peak, std::abs(w));
  double worst = 0;
  for (size_t j = 0; j < want.size(); ++j)
    worst = std::max(
        worst, peak == 0 ? std::abs(got[j])  // gain(0): both must be zero
                         : std::abs(got[j] - want[j]) / std::max(std::abs(want[j]), 1e-3 * peak));
  return worst;
}

std::vector<Complex> Response(const Cascade& c, const std::vector<double>& f, double rate) {
  std::vector<Complex> h;
  for (double x : f) h.push_back(c.Response(x, rate));
  return h;
}

// From 0.01 Hz to 0.4 × rate.
double Difference(const Cascade& got, const Cascade& want, double rate) {
  const auto f = Frequencies(rate);
  return Difference(Response(got, f, rate), Response(want, f, rate));
}

std::vector<fs::path> CorpusFiles() {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(E2ESIM_SOURCE_DIR) / "tests" / "data" / "foton";
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".txt") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FotonCorpus, EveryDesignThatIsReadGivesFotonsCoefficients) {
  int designs = 0, matched = 0;
  std::vector<std::string> refused;
  for (const fs::path& path : CorpusFiles()) {
    const FotonFile file = ReadFoton(path.string());
    ASSERT_GT(file.rate, 0);
    for (const auto& [module, sections] : file.modules)
      for (size_t j = 0; j < sections.size(); ++j) {
        const FotonSection& s = sections[j];
        if (s.design.empty() || !s.defined) continue;
        ++designs;
        SCOPED_TRACE(module + " FM" + std::to_string(j + 1) + ": " + s.design);
        Cascade mine;
        try {
          mine = Bilinear(ParseDesign(s.design, file.rate), file.rate);
        } catch (const DesignError& err) {
          refused.push_back(module + " FM" + std::to_string(j + 1) + " (" + err.what() + ")");
          continue;
        }
        const double d = Difference(mine, s.ToCascade(), file.rate);
        // Three designs are within the rounding of what foton stored, not
        // within 1e-6 (the next test and docs/filters.md): foton's own
        // sections are a few ulp from the exact design where the
        // conditioning makes ulps into 1e-6 of response, or the design
        // string holds 14 decimals of the sections.
        const bool rounding = module == "KEYAKI_LPF" || module == "HAM4_DAMP_X" ||
                              module == "HAM8_BLND_X_SUPERSENS6_INERT_HI";
        EXPECT_LT(d, rounding ? 2e-5 : 1e-6);
        matched += d < 1e-6;
      }
  }
  for (const std::string& r : refused) ADD_FAILURE() << "refused: " << r;
  EXPECT_GE(designs, 100);
  RecordProperty("designs", designs);
  RecordProperty("matched", matched);
  std::printf("foton corpus: %d of %d designs match within 1e-6; %zu refused\n", matched, designs,
              refused.size());
}

// Every module of the corpus, loaded into a diagram's Filter with all its
// sections engaged: `tf` (the engine's FrequencyResponse) gives the product
// of the sections foton stored, within 1e-6.
TEST(FotonCorpus, EveryModuleLoadsAndItsTransferFunctionIsTheProductOfItsSections) {
  int modules = 0;
  double worst = 0;
  for (const fs::path& path : CorpusFiles()) {
    const FotonFile file = ReadFoton(path.string());
    for (const auto& [module, sections] : file.modules) {
      std::string engaged;
      const auto f = Frequencies(file.rate);
      // The stored coefficients evaluated as written, in long double:
      // gain·Π (1 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²).
      std::vector<std::complex<long double>> want(f.size(), 1.0L);
      for (size_t j = 0; j < sections.size(); ++j) {
        if (!sections[j].defined) continue;
        engaged += (engaged.empty() ? "" : " ") + std::to_string(j + 1);
        for (size_t k = 0; k < f.size(); ++k) {
          const std::complex<long double> zi =
              std::polar(1.0L, -2.0L * static_cast<long double>(M_PI) * f[k] / file.rate);
          want[k] *= static_cast<long double>(sections[j].gain);
          for (const auto& [a1, a2, b1, b2] : sections[j].coefficients)
            want[k] *= (1.0L + (long double)b1 * zi + (long double)b2 * zi * zi) /
                       (1.0L + (long double)a1 * zi + (long double)a2 * zi * zi);
        }
      }
      if (engaged.empty()) continue;
      ++modules;
      SCOPED_TRACE(path.filename().string() + " " + module + " sections " + engaged);
      const double rate = file.rate;
      ModelOptions o;
      o.need_duration = false;
      const Model m =
          BuildXml("<diagram name=\"m\" rate=\"" + fmt::format("{:g}", rate) +
                       "\"><block name=\"f\" type=\"Filter\"><param name=\"foton\" "
                       "value=\"" +
                       path.string() + "\"/><param name=\"module\" value=\"" + module +
                       "\"/><param name=\"sections\" value=\"" + engaged + "\"/></block></diagram>",
                   o);
      const auto h = FrequencyResponse(m, m.FindInputs("f.in"), *m.FindOutput("f.out"), f);
      std::vector<Complex> w;
      for (const auto& x : want) w.push_back(Complex(double(x.real()), double(x.imag())));
      const double d = Difference(h, w);
      EXPECT_LT(d, 1e-6);
      worst = std::max(worst, d);
    }
  }
  EXPECT_GE(modules, 15);
  std::printf("foton corpus: %d modules load; tf against their stored sections: worst %.2g\n",
              modules, worst);
}

}  // namespace e2e::test

namespace e2e::test {

// `e2esim foton` reports the corpus as the tests above find it, file by
// file; -v lists what differs at its line; a file it cannot read is one
// error at that file's line (exit 2).
TEST(FotonCorpus, TheFotonCommandComparesEveryDesignWithItsStoredSections) {
  std::string args;
  for (const fs::path& p : CorpusFiles()) args += " " + p.string();
  const CliResult r = RunCli("foton" + args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(fmt::format("all {} files: 242 designs: 240 as foton stored them (99.2%), "
                                   "2 within rounding of them (100.00% together), 0 differ, 0 "
                                   "refused",
                                   CorpusFiles().size())),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("K1VISPRM_excerpt.txt: 2 designs: 2 as foton stored them"),
            std::string::npos)
      << r.out;
  // What foton's stored sections show about odd numbers, read as foton did
  // and said: a root '.1' (L1LSC), five numbers with a second dot
  // (K1VISETMYT).
  EXPECT_NE(r.out.find("read as foton does, warned 1×: a root written"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("read as foton does, warned 5×: a number with a second dot"),
            std::string::npos)
      << r.out;
  // ETMX_IP_ACCINF_H3's empty argument is read as foton reads it, and said.
  EXPECT_NE(r.out.find("read as foton does, warned 1×: an empty argument of zpk"),
            std::string::npos)
      << r.out;
  // One design changed: it differs, and -v says where.
  const fs::path one = CorpusFiles().front();
  std::ifstream in(one);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("# DESIGN");
  const size_t end = text.find('\n', at);
  const std::string line = text.substr(at, end - at);
  const std::string changed =
      WriteTemp("changed.txt", text.substr(0, at) + line + "gain(1.01)" + text.substr(end));
  const CliResult v = RunCli("foton -v " + changed);
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_NE(v.out.find("differs by 0.01"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find(" differ, 0 refused"), std::string::npos) << v.out;
  const std::string bad =
      WriteTemp("bad.txt", "# MODULES M\n# SAMPLING RATE 2048\nM 0 21 1 0 0 a 1 x\n");
  const CliResult b = RunCli("foton " + bad);
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(b.err.rfind(bad + ":3: error: ", 0), 0u) << b.err;
}

// A design that parses but cannot be discretized — a root at or above the
// rate, a gain of 7000 dB, a thousand poles — is one design refused at its
// line; the file goes on and its good designs are reported (once each
// aborted the whole file, exit 1, with no line). A tolerance that is not a
// positive number is refused.
TEST(FotonCorpus, ADesignThatCannotBeDiscretizedIsRefusedAtItsLineAndTheFileGoesOn) {
  const fs::path one = CorpusFiles().front();
  std::ifstream in(one);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("# DESIGN");
  const size_t end = text.find('\n', at);
  const CliResult whole = RunCli("foton " + one.string());
  ASSERT_EQ(whole.status, 0) << whole.err;
  std::string thousand;
  for (int i = 0; i < 1000; ++i) thousand += i ? ";1" : "1";
  for (const auto& [design, why] : std::vector<std::pair<std::string, std::string>>{
           {"zpk([40000],[1],1,\"n\")", "is at or above the sampling rate"},
           {"gain(7000,\"dB\")", "the overall gain is out of the range of a double"},
           {"zpk([],[" + thousand + "],1,\"n\")", "the overall gain is out of the range"}}) {
    // The first design replaced (its stored sections stay).
    // "# DESIGN   NAME 0 design": all up to the design kept.
    std::string label = text.substr(at, end - at);
    size_t cut = 1;
    for (int word = 0; word < 3; ++word) {  // DESIGN, NAME, 0
      cut = label.find_first_not_of(' ', cut);
      cut = label.find(' ', cut);
    }
    label = label.substr(0, cut + 1);
    const std::string changed =
        WriteTemp("undiscretizable.txt", text.substr(0, at) + label + design + text.substr(end));
    const CliResult v = RunCli("foton -v " + changed);
    ASSERT_EQ(v.status, 0) << v.err;
    EXPECT_TRUE(v.err.empty()) << v.err;
    // At the line of the module's stored sections, as every refusal.
    EXPECT_NE(v.out.find(fmt::format("  refused {}:", changed)), std::string::npos) << v.out;
    EXPECT_NE(v.out.find(fmt::format("FM1 '{}': ", design)), std::string::npos) << v.out;
    EXPECT_NE(v.out.find(why), std::string::npos) << v.out;
    EXPECT_NE(v.out.find(" 1 refused"), std::string::npos) << v.out;
  }
  for (const char* bad : {"nan", "inf", "0", "-1", "1e-6x"}) {
    const CliResult t = RunCli(fmt::format("foton --tolerance {} {}", bad, one.string()));
    EXPECT_EQ(t.status, 2) << bad;
    EXPECT_NE(t.err.find("--tolerance: the tolerance must be a positive finite number"),
              std::string::npos)
        << t.err;
  }
}

}  // namespace e2e::test

namespace e2e::test {

// The stored sections as a FilterBank and `e2esim foton` read them: each
// stored biquad's response (the module's gain with the first) against the
// biquad evaluated directly in long double (g·Π (1 + b1 w + b2 w²)/(1 + a1 w + a2 w²), w =
// e^{−iω}), on 400 frequencies from 1e-4 Hz to 0.49 × the rate — within 4e-7 of the response (or of
// 1e-6 of its largest, where it is smaller). K1VISPRM PRM_TM_DAMP_Y FM10 (zeros at 0.153 Hz beside
// poles at 0.156 Hz) was 1.1e-5 off when the gain was multiplied into b1 and b2 before the sums
// were formed.
TEST(FotonCorpus, StoredSectionsAreReadWithoutLoss) {
  using LC = std::complex<long double>;
  double worst = 0;
  std::string where;
  int modules = 0;
  for (const fs::path& path : CorpusFiles()) {
    const FotonFile file = ReadFoton(path.string());
    for (const auto& [module, sections] : file.modules) {
      const auto it = file.module_rate.find(module);
      const double rate = it != file.module_rate.end() ? it->second.hz : file.rate;
      for (size_t j = 0; j < sections.size(); ++j) {
        const FotonSection& s = sections[j];
        if (!s.defined || s.coefficients.empty()) continue;
        ++modules;
        for (size_t row = 0; row < s.coefficients.size(); ++row) {
          FotonSection one = s;  // each stored biquad on its own (the gain with the first)
          one.coefficients = {s.coefficients[row]};
          if (row > 0) one.gain = 1;
          const Cascade c = one.ToCascade();
          std::vector<long double> exact, magnitude;
          long double top = 0;
          for (int k = 0; k < 400; ++k) {
            const double f = 1e-4 * std::pow(0.49 * rate / 1e-4, k / 399.0);
            const long double w = -2 * 3.14159265358979323846264338327950288L * f / rate;
            const LC z1(std::cos(w), std::sin(w));
            LC h = one.gain;
            for (const auto& q : one.coefficients) {
              const long double a1 = q[0], a2 = q[1], b1 = q[2], b2 = q[3];
              // About z = 1 (e = 1/z − 1), the sums 1 + b1 + b2 exact in long
              // double: a zero pair at 1e-5 Hz is not lost in forming N.
              const long double sh = std::sin(w / 2);
              const LC e(-2 * sh * sh, std::sin(w));  // z1 − 1 without cancellation
              h *= ((1.0L + b1 + b2) + (b1 + 2 * b2) * e + b2 * e * e) /
                   ((1.0L + a1 + a2) + (a1 + 2 * a2) * e + a2 * e * e);
            }
            // The sections read, evaluated in long double too: what is
            // measured is the reading, not double arithmetic near a resonance.
            const long double half = std::sin(w / 2);
            const LC delta(-2 * half * half, -std::sin(w));  // z − 1, z = e^{iω}
            LC read = 1;
            for (const Section& q : c.sections)
              read *= static_cast<long double>(q.b0) +
                      (static_cast<long double>(q.c0) + static_cast<long double>(q.c1) * delta) /
                          (delta * delta + static_cast<long double>(q.d1) * delta +
                           static_cast<long double>(q.d0));
            top = std::max(top, std::abs(h));
            exact.push_back(std::abs(read - h));
            magnitude.push_back(std::abs(h));
          }
          // Relative to the response, or to 1e-6 of its largest where it is
          // smaller (a high-pass far below its corner, a notch: there the
          // delta form's own b0 − c0/d0 cancels, whatever the reading).
          for (size_t k = 0; k < exact.size(); ++k) exact[k] /= std::max(magnitude[k], 1e-6L * top);
          for (long double e : exact)
            if (e > worst) {
              worst = static_cast<double>(e);
              where = fmt::format("{} {} FM{} section {}", path.filename().string(), module, j + 1,
                                  row + 1);
            }
        }
      }
    }
  }
  EXPECT_GT(modules, 150);
  EXPECT_LT(worst, 4e-7) << where;
}

}  // namespace e2e::test
