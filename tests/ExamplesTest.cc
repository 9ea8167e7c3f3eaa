// Every diagram in examples/ runs; the first two also match their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/Csv.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace fs = std::filesystem;

TEST(Examples, EveryExampleRuns) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(E2ESIM_EXAMPLES)) {
    if (entry.path().extension() != ".xml") continue;
    const std::string out = TempDir() + "/out.csv";
    const CliResult r = RunCli("run " + entry.path().string() + " --quiet --duration 2 -o " + out);
    EXPECT_EQ(r.status, 0) << entry.path() << ": " << r.err;
    EXPECT_TRUE(fs::exists(out)) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(Examples, FeedbackDelayMatchesItsClosedForm) {
  const std::string out = TempDir() + "/fb.csv";
  ASSERT_EQ(RunCli(std::string("run ") + E2ESIM_EXAMPLES + "/feedback_delay.xml -o " + out).status,
            0);
  const CsvTable t = ReadCsv(out, true);
  const int y = t.Find("y");
  ASSERT_EQ(t.rows(), 100u);
  for (size_t k = 0; k < t.rows(); ++k)
    EXPECT_NEAR(t.columns[y][k], (1 - std::pow(0.75, k + 1)) / 0.25, 1e-14);
}

TEST(Examples, HierarchyMatchesItsClosedForm) {
  const std::string out = TempDir() + "/h.csv";
  ASSERT_EQ(RunCli(std::string("run ") + E2ESIM_EXAMPLES + "/hierarchy.xml -o " + out).status, 0);
  const CsvTable t = ReadCsv(out, true);
  for (size_t k = 0; k < t.rows(); ++k)
    EXPECT_EQ(t.columns[t.Find("out")][k], 3 * (1 - std::pow(0.25, k + 1)) / 0.75);
}

}  // namespace e2e::test

namespace e2e::test {

TEST(Docs, CatalogueIsTheOutputOfList) {
  std::ifstream in(std::string(E2ESIM_SOURCE_DIR) + "/docs/catalogue.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const auto open = doc.find("```\n");
  const auto close = doc.rfind("```");
  ASSERT_NE(open, std::string::npos);
  const CliResult r = RunCli("list");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(doc.substr(open + 4, close - open - 4), r.out)
      << "docs/catalogue.md is out of date: run tools/catalogue";
}

}  // namespace e2e::test
