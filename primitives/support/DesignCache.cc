#include "primitives/support/DesignCache.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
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

// v2: the file ends in a checksum of all before it (v1 files had none and
// are designed again).
constexpr const char* kHeader = "e2esim shaping filter v2";
constexpr off_t kMaxFileSize = 1 << 20;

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

// The file's text if it is a regular file of a sane size: a FIFO, a device
// or a folder in its place is never opened for reading (a FIFO would wait
// for a writer for ever).
std::optional<std::string> ReadRegular(const fs::path& file) {
  const int fd = open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  std::optional<std::string> text;
  if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size <= kMaxFileSize) {
    std::string buf(static_cast<size_t>(st.st_size), '\0');
    size_t got = 0;
    while (got < buf.size()) {
      const ssize_t r = read(fd, buf.data() + got, buf.size() - got);
      if (r <= 0) break;
      got += static_cast<size_t>(r);
    }
    if (got == buf.size()) text = std::move(buf);
  }
  close(fd);
  return text;
}

// Every pole of the cascade inside the unit circle: for δ² + d1·δ + d0
// (δ = z − 1), |1 + δ| < 1 is −2·Re δ − |δ|² > 0 — for a complex pair
// d1 − d0 > 0, for a real root −2 < δ < 0 — written so that poles near
// z = 1 are judged without cancellation.
bool Stable(const Cascade& c) {
  for (const Section& s : c.sections) {
    const double disc = s.d1 * s.d1 - 4 * s.d0;
    if (disc < 0) {
      if (!(s.d1 - s.d0 > 0)) return false;
      continue;
    }
    const double r = std::sqrt(disc);
    for (double delta : {(-s.d1 - r) / 2, (-s.d1 + r) / 2})
      if (!(delta > -2 && delta < 0)) return false;
  }
  return true;
}

}  // namespace

std::optional<ShapingFilter> CachedShapingFilter(const std::string& key) {
  const auto file = FileOf(key);
  if (!file) return std::nullopt;
  const std::optional<std::string> text = ReadRegular(*file);
  if (!text) return std::nullopt;
  // The checksum: the last line, of everything before it.
  const size_t last = text->rfind("\ncheck ");
  if (last == std::string::npos ||
      text->substr(last + 1) != fmt::format("check {:016x}\n", Fnv1a(text->substr(0, last + 1))))
    return std::nullopt;
  std::istringstream in(text->substr(0, last + 1));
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
  if (!(in >> word) || word != "end" || !Stable(f.cascade)) return std::nullopt;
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
  text << fmt::format("check {:016x}\n", Fnv1a(text.str()));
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
