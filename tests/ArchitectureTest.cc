// The layering of docs/architecture.md, checked on the sources themselves.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace e2e::test
