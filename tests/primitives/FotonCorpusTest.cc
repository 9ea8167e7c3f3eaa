// The real filter files of tests/data/foton: every design string that e2esim
// reads must give what foton stored beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "primitives/support/FilterDesign.h"
#include "primitives/support/Foton.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace fs = std::filesystem;

// The largest relative difference of two responses from 0.01 Hz to 0.4 × rate,
// each point's difference relative to max(|want|, peak·1e-3): 60 dB below
// the peak counts as the floor.
double Difference(const Cascade& got, const Cascade& want, double rate) {
  std::vector<double> f;
  for (double u = -2; u <= std::log10(0.4 * rate); u += 0.005) f.push_back(std::pow(10.0, u));
  double peak = 0;
  for (double x : f) peak = std::max(peak, std::abs(want.Response(x, rate)));
  double worst = 0;
  if (peak == 0) {  // gain(0): both must be zero
    for (double x : f) worst = std::max(worst, std::abs(got.Response(x, rate)));
    return worst;
  }
  for (double x : f) {
    const Complex w = want.Response(x, rate);
    worst =
        std::max(worst, std::abs(got.Response(x, rate) - w) / std::max(std::abs(w), 1e-3 * peak));
  }
  return worst;
}

TEST(FotonCorpus, EveryDesignThatIsReadGivesFotonsCoefficients) {
  const fs::path dir = fs::path(E2ESIM_SOURCE_DIR) / "tests" / "data" / "foton";
  int designs = 0, matched = 0;
  std::vector<std::string> refused;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".txt") continue;
    const FotonFile file = ReadFoton(e.path().string());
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
        EXPECT_LT(d, 1e-6);
        matched += d < 1e-6;
      }
  }
  // The functions not read yet (ellip, rpoly) are the only refusals.
  for (const std::string& r : refused)
    EXPECT_TRUE(r.find("ellip") != std::string::npos || r.find("rpoly") != std::string::npos) << r;
  EXPECT_GE(designs, 25);
  RecordProperty("designs", designs);
  RecordProperty("matched", matched);
  std::printf("foton corpus: %d of %d designs match within 1e-6; %zu refused\n", matched, designs,
              refused.size());
}

}  // namespace e2e::test
