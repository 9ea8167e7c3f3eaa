// The layering of docs/architecture.md, checked on the sources themselves.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

namespace e2e::test {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Architecture, TheEngineIncludesNoHeaderOfThePrimitives) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(E2ESIM_SOURCE_DIR) / "engine")) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    ++files;
    std::istringstream text(Slurp(e.path()));
    int line = 0;
    for (std::string l; std::getline(text, l);) {
      ++line;
      EXPECT_EQ(l.rfind("#include \"primitives/", 0), std::string::npos)
          << e.path().string() << ":" << line << ": " << l;
    }
  }
  EXPECT_GT(files, 30);
  // And the engine's library is built without the primitives' sources.
  const std::string cmake = Slurp(fs::path(E2ESIM_SOURCE_DIR) / "engine" / "CMakeLists.txt");
  EXPECT_EQ(cmake.find("primitives"), cmake.find("primitives/ is a library on top of it"));
}

TEST(Architecture, EveryPrimitiveSourceIsInTheRegistryTable) {
  const std::string table = Slurp(fs::path(E2ESIM_SOURCE_DIR) / "primitives" / "Registry.cc");
  for (const auto& e : fs::directory_iterator(fs::path(E2ESIM_SOURCE_DIR) / "primitives")) {
    const std::string name = e.path().stem().string();
    if (e.path().extension() != ".cc" || name == "Registry") continue;
    const std::string text = Slurp(e.path());
    // Each file declares the types it defines as `extern const PrimitiveType kName`.
    for (size_t at = 0;
         (at = text.find("extern const PrimitiveType k", at)) != std::string::npos;) {
      at += std::string("extern const PrimitiveType k").size();
      const std::string type = text.substr(at, text.find_first_of("{ ;", at) - at);
      EXPECT_NE(table.find("X(" + type + ")"), std::string::npos) << type << " in " << name;
    }
  }
}

// The folders of engine/ include one another without a cycle: each stage
// can be read and tested knowing only those below it.
TEST(Architecture, EngineFoldersIncludeOneAnotherWithoutACycle) {
  std::map<std::string, std::set<std::string>> uses;
  const std::string include = "#include \"engine/";
  for (const auto& e : fs::recursive_directory_iterator(fs::path(E2ESIM_SOURCE_DIR) / "engine")) {
    if (!e.is_regular_file()) continue;
    const std::string folder = e.path().parent_path().filename().string();
    const std::string text = Slurp(e.path());
    for (size_t at = 0; (at = text.find(include, at)) != std::string::npos;) {
      at += include.size();
      const std::string used = text.substr(at, text.find('/', at) - at);
      if (used != folder) uses[folder].insert(used);
    }
  }
  EXPECT_GE(uses.size(), 7u);
  EXPECT_TRUE(uses["core"].empty());
  // Depth-first search for a way back.
  std::map<std::string, int> state;  // 1 on the path, 2 done
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& f) {
    state[f] = 1;
    path.push_back(f);
    for (const std::string& g : uses[f]) {
      if (state[g] == 1) {
        std::string cycle;
        for (const std::string& p : path) cycle += p + " → ";
        ADD_FAILURE() << "include cycle: " << cycle << g;
      } else if (state[g] == 0) {
        visit(g);
      }
    }
    path.pop_back();
    state[f] = 2;
  };
  for (const auto& [f, _] : uses)
    if (state[f] == 0) visit(f);
}

// A primitive is its declarations and its body: no header of the compile
// stage (fusion, batches, plans) and no SIMD intrinsics — lanes come from
// the body (engine/core/Body.h).
TEST(Architecture, PrimitivesIncludeNoCompileHeaderAndNoIntrinsics) {
  int files = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(E2ESIM_SOURCE_DIR) / "primitives")) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
    ++files;
    const std::string text = Slurp(e.path());
    for (const char* banned : {"#include \"engine/compile/", "immintrin.h", "_mm256_", "_mm512_",
                               "_mm_", "__m256", "__m512", "xmmintrin.h"})
      EXPECT_EQ(text.find(banned), std::string::npos) << e.path().string() << ": " << banned;
  }
  EXPECT_GT(files, 25);
}

}  // namespace e2e::test

namespace e2e::test {

// tools/: the front ends do not include each other's insides. The editor's
// server includes nothing of the command line (what both need — reading a
// run's series, a primitive's sample instance — lives in engine/ and
// primitives/); the command line includes only the server's entry point,
// to start it.
// Calls line(path, number, text) for every line of the .h and .cc files
// under `folder`; returns how many files it read.
int ForEachSourceLine(const fs::path& folder,
                      const std::function<void(const fs::path&, int, const std::string&)>& line) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
    ++files;
    std::istringstream text(Slurp(e.path()));
    int n = 0;
    for (std::string l; std::getline(text, l);) line(e.path(), ++n, l);
  }
  return files;
}

TEST(Architecture, TheFrontEndsDoNotIncludeEachOther) {
  const fs::path tools = fs::path(E2ESIM_SOURCE_DIR) / "tools";
  int files = 0;
  for (const auto& [folder, forbidden, allowed] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"serve", "#include \"tools/cli/", ""},
           {"cli", "#include \"tools/serve/", "#include \"tools/serve/Serve.h\""}})
    files += ForEachSourceLine(tools / folder, [&](const fs::path& p, int n, const std::string& l) {
      if (l.rfind(forbidden, 0) == 0 && (allowed.empty() || l.rfind(allowed, 0) != 0))
        ADD_FAILURE() << p.string() << ":" << n << ": " << l;
    });
  EXPECT_GT(files, 20);
}

}  // namespace e2e::test

namespace e2e::test {

// The engine speaks no front end's language: no command-line option text
// ("--set", "--rate", …) in engine/ — a mistake in a setting of the run is
// at AtSetting("set NAME"), which each front end words (Error.h).
TEST(Architecture, TheEngineHoldsNoOptionText) {
  const int files = ForEachSourceLine(
      fs::path(E2ESIM_SOURCE_DIR) / "engine", [](const fs::path& p, int n, const std::string& l) {
        // Error.cc words a setting for the command line, the one place that may.
        if (l.find("\"--") != std::string::npos &&
            l.find("the command line's words for it") == std::string::npos)
          ADD_FAILURE() << p.string() << ":" << n << ": " << l;
      });
  EXPECT_GT(files, 30);
}

// One place builds the run pipeline and one records probes: the front ends
// (tools/, the sweeps, the analyses, the tests' harness) compile with
// Compile and run with Run (engine/run/Run.h); none calls a compile pass
// or reads probe values itself.
TEST(Architecture, FrontEndsCompileAndRunThroughTheEngine) {
  const std::vector<std::string> passes = {"FuseLinearBlocks(", "BatchInstances(", "AddProbes(",
                                           "ProbeValues", "Plan("};
  const fs::path root(E2ESIM_SOURCE_DIR);
  int files = 0;
  for (const fs::path& dir :
       {root / "tools", root / "engine" / "sweep", root / "engine" / "analysis"})
    files += ForEachSourceLine(dir, [&](const fs::path& p, int n, const std::string& l) {
      for (const std::string& pass : passes)
        if (l.find(pass) != std::string::npos)
          ADD_FAILURE() << p.string() << ":" << n << ": a front end calls " << pass << ": " << l;
    });
  for (const char* harness : {"Harness.cc", "Harness.h"}) {
    std::istringstream text(Slurp(root / "tests" / harness));
    int n = 0;
    for (std::string l; std::getline(text, l);) {
      ++n;
      for (const std::string& pass : passes)
        if (l.find(pass) != std::string::npos) ADD_FAILURE() << harness << ":" << n << ": " << l;
    }
    ++files;
  }
  EXPECT_GT(files, 40);
  // ProbeValues and the step loop live in engine/run alone.
  ForEachSourceLine(root / "engine", [&](const fs::path& p, int n, const std::string& l) {
    const std::string folder = p.parent_path().filename().string();
    if (folder != "run" && l.find("ProbeValues") != std::string::npos)
      ADD_FAILURE() << p.string() << ":" << n << ": " << l;
  });
}

}  // namespace e2e::test
