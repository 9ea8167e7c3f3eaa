#include "primitives/support/DesignCache.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace e2e {

namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader = "e2esim shaping filter v1";

std::optional<fs::path> Folder() {
  if (const char* e = std::getenv("E2ESIM_CACHE")) {
    if (std::string(e) == "off" || *e == '\0') return std::nullopt;
    return fs::path(e);
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "e2esim";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "e2esim";
  return std::nullopt;
}

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The key on one line: its newlines and backslashes escaped.
std::string OneLine(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

std::optional<fs::path> FileOf(const std::string& key) {
  const auto folder = Folder();
  if (!folder) return std::nullopt;
  return *folder / fmt::format("shaping-{:016x}.txt", Fnv1a(key));
}

}  // namespace

std::optional<ShapingFilter> CachedShapingFilter(const std::string& key) {
  const auto file = FileOf(key);
  if (!file) return std::nullopt;
  std::ifstream in(*file);
  if (!in) return std::nullopt;
  std::string header, key_line;
  if (!std::getline(in, header) || header != kHeader) return std::nullopt;
  if (!std::getline(in, key_line) || key_line != "key " + OneLine(key)) return std::nullopt;
  ShapingFilter f;
  size_t n = 0;
  std::string word;
  if (!(in >> word) || word != "fmin" || !(in >> f.fmin) || !(in >> word) || word != "fmax" ||
      !(in >> f.fmax) || !(in >> word) || word != "max_error_db" || !(in >> f.max_error_db) ||
      !(in >> word) || word != "sections" || !(in >> n) || n == 0 || n > 10000)
    return std::nullopt;
  for (size_t i = 0; i < n; ++i) {
    Section s;
    if (!(in >> s.b0 >> s.c0 >> s.c1 >> s.d0 >> s.d1)) return std::nullopt;
    for (double v : {s.b0, s.c0, s.c1, s.d0, s.d1})
      if (!std::isfinite(v)) return std::nullopt;
    f.cascade.sections.push_back(s);
  }
  if (!(in >> word) || word != "end") return std::nullopt;
  return f;
}

void CacheShapingFilter(const std::string& key, const ShapingFilter& filter) {
  const auto file = FileOf(key);
  if (!file) return;
  std::error_code ec;
  fs::create_directories(file->parent_path(), ec);
  if (ec) return;
  std::ostringstream text;
  text << kHeader << "\nkey " << OneLine(key) << "\n"
       << fmt::format("fmin {:.17g}\nfmax {:.17g}\nmax_error_db {:.17g}\nsections {}\n",
                      filter.fmin, filter.fmax, filter.max_error_db,
                      filter.cascade.sections.size());
  for (const Section& s : filter.cascade.sections)
    text << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", s.b0, s.c0, s.c1, s.d0, s.d1);
  text << "end\n";
  const fs::path tmp = file->string() + fmt::format(".{}.tmp", static_cast<long>(getpid()));
  {
    std::ofstream out(tmp);
    if (!out) return;
    out << text.str();
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, *file, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace e2e
