#include "primitives/support/Foton.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/core/Error.h"
#include "engine/core/ParamScope.h"
#include "engine/io/ReadFile.h"

namespace e2e {

// Each stored biquad (1 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) in delta
// form, the module's gain g on the first. The sums are formed from the stored
// numbers before the gain multiplies them — d0 = (1 + a1) + a2,
// c0 = g·(((1 + b1) + b2) − d0), c1 = g·((2 + b1) − d1) — and for the
// coefficients foton stores (a1, b1 near −2, a2, b2 near 1) every sum but
// the last is exact (Sterbenz), so each constant is the stored filter's
// to one rounding. Multiplying g into b1 and b2 first, as FromSos does for
// arbitrary rows, lost up to 1.1e-5 of the response where zeros sit near
// z = 1 (K1VISPRM PRM_TM_DAMP_Y FM10 at 0.153 Hz).
Cascade FotonSection::ToCascade() const {
  Cascade out;
  for (size_t i = 0; i < coefficients.size(); ++i) {
    const auto& [a1, a2, b1, b2] = coefficients[i];
    for (double v : coefficients[i])
      if (!std::isfinite(v)) throw std::invalid_argument("a coefficient is not finite");
    const double g = i == 0 ? gain : 1.0;
    if (!std::isfinite(g)) throw std::invalid_argument("a coefficient is not finite");
    Section s;
    s.b0 = g;
    s.d1 = 2 + a1;
    s.d0 = (1 + a1) + a2;
    s.c1 = g * ((2 + b1) - s.d1);
    s.c0 = g * (((1 + b1) + b2) - s.d0);
    out.sections.push_back(s);
  }
  return out;
}

namespace {

bool ToNumber(const std::string& s, double* v) {
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && errno != ERANGE;
}

}  // namespace

FotonFile ReadFoton(const std::string& path) { return ParseFoton(ReadInputFile(path, {}), path); }

namespace {
// A module by name; one missing from # MODULES is taken, with a warning, as
// foton and the real-time code take it.
std::map<std::string, std::array<FotonSection, 10>>::iterator Module(FotonFile& f,
                                                                     const std::string& name,
                                                                     size_t line) {
  auto it = f.modules.find(name);
  if (it != f.modules.end()) return it;
  f.warnings.push_back({{f.path, static_cast<int>(line + 1)},
                        "module '" + name + "' is not listed in # MODULES; read all the same"});
  return f.modules.emplace(name, std::array<FotonSection, 10>{}).first;
}
}  // namespace

namespace {

// The lines of one file, read into a FotonFile; each method takes line i
// (and may consume the lines that continue it).
struct FotonParser {
  const std::string& path;
  std::vector<std::string> lines;
  FotonFile f;

  [[noreturn]] void fail(size_t i, const std::string& msg) const {
    throw DiagramError({path, static_cast<int>(i + 1)}, msg);
  }
  std::array<double, 4> numbers(size_t i, const std::vector<std::string>& w, size_t from,
                                size_t count) const {
    std::array<double, 4> c{};
    for (size_t j = 0; j < count; ++j) {
      if (from + j >= w.size()) fail(i, "expected 4 coefficients a1 a2 b1 b2");
      if (!ToNumber(w[from + j], &c[j]) || !std::isfinite(c[j]))
        fail(i, "'" + w[from + j] + "' is not a finite number");
    }
    return c;
  }

  // A comment line: # MODULES, # SAMPLING, # DESIGN (others are ignored).
  void Header(size_t& i, const std::vector<std::string>& h) {
    if (h[0] == "MODULES") {
      for (size_t j = 1; j < h.size(); ++j) f.modules[h[j]];
    } else if (h[0] == "SAMPLING") {
      // "# SAMPLING RATE 16384" is the file's; "# SAMPLING MODULE 2048" one module's.
      double rate = 0;
      if (h.size() < 3 || !ToNumber(h.back(), &rate) || !(rate > 0) || !std::isfinite(rate))
        fail(i,
             "bad sampling rate line (expected # SAMPLING RATE <Hz> or # SAMPLING <module> "
             "<Hz>)");
      if (h[1] == "RATE") {
        f.rate = rate;
        f.rate_line = static_cast<int>(i + 1);
      } else {
        f.module_rate[h[1]] = {rate, static_cast<int>(i + 1)};
      }
    } else if (h[0] == "DESIGN" && h.size() >= 3) {
      auto it = Module(f, h[1], i);
      double index;
      if (!ToNumber(h[2], &index) || index < 0 || index > 9 || index != static_cast<int>(index))
        fail(i, "section index '" + h[2] + "' must be 0–9");
      std::string design;
      for (size_t j = 3; j < h.size(); ++j) design += h[j];
      while (!design.empty() && design.back() == '\\' && i + 1 < lines.size()) {
        design.pop_back();
        std::string next = Trim(lines[++i]);
        if (!next.empty() && next[0] == '#') next = Trim(next.substr(1));
        for (const auto& part : SplitWords(next)) design += part;
      }
      it->second[static_cast<int>(index)].design = design;
    }
  }

  // A filter's line: module, index, type, sections, ramp, timeout, name,
  // gain and its first section's a1 a2 b1 b2; then its other sections.
  void Coefficients(size_t& i, const std::vector<std::string>& w) {
    if (w.size() < 12)
      fail(i,
           "a coefficient line needs 12 fields (module, index, type, sections, ramp, "
           "timeout, name, gain, a1 a2 b1 b2); this one has " +
               std::to_string(w.size()));
    auto it = Module(f, w[0], i);
    double index, count, gain;
    if (!ToNumber(w[1], &index) || index < 0 || index > 9 || index != static_cast<int>(index))
      fail(i, "section index '" + w[1] + "' must be 0–9");
    if (!ToNumber(w[3], &count) || count < 1 || count > 10 || count != static_cast<int>(count))
      fail(i, "the number of sections '" + w[3] + "' must be 1–10");
    if (!ToNumber(w[7], &gain) || !std::isfinite(gain)) fail(i, "bad gain '" + w[7] + "'");
    double type, ramp, timeout;
    if (!ToNumber(w[2], &type) || !(type >= 0 && type <= 99) || type != std::floor(type))
      fail(i, "the switching type '" + w[2] +
                  "' must be a whole number from 0 to 99 (10·input + output)");
    if (!ToNumber(w[4], &ramp) || !std::isfinite(ramp) || ramp < 0)
      fail(i, "the ramp '" + w[4] + "' must be a number from 0 up");
    // The timeout is a count of samples (at 65536 Hz, 1e9 is over four hours).
    if (!ToNumber(w[5], &timeout) || !(timeout >= 0 && timeout <= 1e9))
      fail(i, "the timeout '" + w[5] + "' must be a number of samples from 0 to 1e9");
    FotonSection& s = it->second[static_cast<int>(index)];
    if (s.defined)
      fail(i, "FM" + std::to_string(static_cast<int>(index) + 1) + " of '" + w[0] +
                  "' is defined twice (first at line " + std::to_string(s.line) + ")");
    s.defined = true;
    s.name = w[6];
    s.gain = gain;
    s.type = static_cast<int>(type);
    s.ramp = ramp;
    s.timeout = timeout;
    s.line = static_cast<int>(i + 1);
    s.coefficients.push_back(numbers(i, w, 8, 4));
    if (w.size() > 12) fail(i, "extra fields after the coefficients");
    for (int k = 1; k < static_cast<int>(count); ++k) {
      if (++i >= lines.size()) fail(i - 1, "the file ends inside a filter's sections");
      const auto more = SplitWords(lines[i]);
      if (more.size() != 4)
        fail(i, "expected the 4 coefficients a1 a2 b1 b2 of section " + std::to_string(k + 1));
      s.coefficients.push_back(numbers(i, more, 0, 4));
    }
  }
};

}  // namespace

FotonFile ParseFoton(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  FotonParser p{path, {}, {}};
  p.f.path = path;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    p.lines.push_back(line);
  }
  for (size_t i = 0; i < p.lines.size(); ++i) {
    const std::vector<std::string> w = SplitWords(p.lines[i]);
    if (w.empty()) continue;
    if (w[0][0] != '#') {
      p.Coefficients(i, w);
      continue;
    }
    std::vector<std::string> h = w;
    if (h[0] == "#")
      h.erase(h.begin());
    else
      h[0] = h[0].substr(1);
    if (!h.empty()) p.Header(i, h);
  }
  return p.f;
}

}  // namespace e2e
