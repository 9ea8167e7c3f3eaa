// Every input kept in tests/fuzz/regressions/ (what fuzzing found) and
// tests/fuzz/seeds/ runs through its target again: no crash, no exception
// beyond a refusal. Sanitizer builds of the suite check the rest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "tests/fuzz/Targets.h"

namespace e2e::test {

namespace fs = std::filesystem;

TEST(Fuzz, KeptInputsRunThroughTheirTargets) {
  const std::map<std::string, std::function<void(const std::string&)>> targets = {
      {"diagram", fuzz::Diagram},
      {"expression", fuzz::Expression},
      {"foton", fuzz::Foton},
      {"design", fuzz::Design},
      {"csv", fuzz::Csv},
      {"sweep", fuzz::Sweep},
      {"continuous", fuzz::Continuous},
      {"light", fuzz::Light}};
  int inputs = 0;
  auto run = [&](const fs::path& file, const std::function<void(const std::string&)>& target) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(target(s.str()));
    ++inputs;
  };
  // The seed corpus: the examples, the box library and the filter files.
  const fs::path source(E2ESIM_SOURCE_DIR);
  for (const fs::path& dir : {source / "examples", source / "boxes", source / "examples" / "lib"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".xml") run(e.path(), fuzz::Diagram);
  for (const auto& e : fs::directory_iterator(source / "examples" / "filters"))
    run(e.path(), fuzz::Foton);
  for (const char* kind : {"regressions", "seeds"}) {
    const fs::path root = fs::path(E2ESIM_SOURCE_DIR) / "tests" / "fuzz" / kind;
    for (const auto& [name, target] : targets) {
      if (!fs::is_directory(root / name)) continue;
      for (const auto& e : fs::directory_iterator(root / name))
        if (e.is_regular_file()) run(e.path(), target);
    }
  }
  EXPECT_GT(inputs, 10);
}

// The structured targets on inputs of a fixed random stream: a short fuzz of
// continuous groups and optical networks in every run of the suite (and
// under the sanitizers in CI); tools/fuzz runs them for as long as asked.
TEST(Fuzz, StructuredTargetsTakeRandomDiagrams) {
  std::mt19937_64 random(46);
  for (const auto& target : {fuzz::Continuous, fuzz::Light})
    for (int i = 0; i < 400; ++i) {
      std::string bytes(8 + random() % 56, '\0');
      for (char& b : bytes) b = static_cast<char>(random());
      SCOPED_TRACE(i);
      EXPECT_NO_THROW(target(bytes));
    }
}

}  // namespace e2e::test
