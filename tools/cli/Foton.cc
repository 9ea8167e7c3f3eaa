// e2esim foton FILE…: does e2esim read each design string of a CDS filter
// file as foton did? Every section's design is parsed and discretized at
// the file's rate (its module's, where the file gives one) and its response
// compared, from 0.01 Hz to 0.4 × the rate, with the coefficients foton
// stored beside it (docs/filters.md, "Checking a filter file").
#include "primitives/support/Foton.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "primitives/support/FilterDesign.h"
#include "tools/cli/Commands.h"

namespace e2e {

namespace {

// One ulp of |x| (0 for 0: a coefficient stored as 0 is exact).
double Ulp(double x) {
  const double a = std::abs(x);
  return a == 0 ? 0.0 : std::nextafter(a, INFINITY) - a;
}

// How a design's response compares with the sections foton stored: the
// largest difference, each point relative to max(|stored|, 1e-3 × the
// stored response's peak) (60 dB below the peak counts as the floor); and
// whether it is everywhere within tolerance·that + B(f), B the first-order
// worst-case change of the stored response when each stored coefficient
// (the gain, and a1 a2 b1 b2 of every section) moves by one ulp:
//   B = |H|·(ulp(g)/|g| + Σ (ulp(b1) + ulp(b2))/|N| + (ulp(a1) + ulp(a2))/|D|),
// N = 1 + b1/z + b2/z², D = 1 + a1/z + a2/z², each formed about z = 1
// (1 + b1 + b2 first) so that a root near DC is not lost in forming it.
struct Comparison {
  double worst = 0;
  bool within_rounding = false;
};
Comparison Compare(const Cascade& mine, const FotonSection& stored, double rate, double tolerance,
                   double written = 0) {
  const Cascade kept = stored.ToCascade();
  std::vector<double> f;
  for (double u = -2; u <= std::log10(0.4 * rate); u += 0.005) f.push_back(std::pow(10.0, u));
  std::vector<Complex> a, b;
  std::vector<double> bound;
  double peak = 0;
  for (double x : f) {
    a.push_back(mine.Response(x, rate));
    b.push_back(kept.Response(x, rate));
    peak = std::max(peak, std::abs(b.back()));
    const double w = 2 * M_PI * x / rate, half = std::sin(w / 2);
    const Complex e(-2 * half * half, -std::sin(w));  // 1/z − 1
    double sum = stored.gain != 0 ? Ulp(stored.gain) / std::abs(stored.gain) : 0.0;
    auto u = [&](double v) { return std::max(Ulp(v), written); };
    for (const auto& [a1, a2, b1, b2] : stored.coefficients) {
      const Complex n = ((1 + b1) + b2) + (b1 + 2 * b2) * e + b2 * e * e;
      const Complex d = ((1 + a1) + a2) + (a1 + 2 * a2) * e + a2 * e * e;
      sum += (u(b1) + u(b2)) / std::abs(n) + (u(a1) + u(a2)) / std::abs(d);
    }
    bound.push_back(std::abs(b.back()) * sum);
  }
  Comparison c;
  c.within_rounding = true;
  for (size_t j = 0; j < f.size(); ++j) {
    const double scale = peak == 0 ? 1.0 : std::max(std::abs(b[j]), 1e-3 * peak);
    const double diff = std::abs(a[j] - b[j]);
    c.worst = std::max(c.worst, diff / scale);
    if (!(diff <= tolerance * scale + bound[j])) c.within_rounding = false;
  }
  return c;
}

// A design that is foton's own sections written out, sos(g,[…]): its
// coefficients carry only the digits written (foton writes 14 decimals), so
// half a unit of the last is their rounding; 0 for any other design.
double WrittenRounding(const std::string& design) {
  if (design.rfind("sos(", 0) != 0 || design.find(")", 4) + 1 < design.size()) return 0;
  const size_t open = design.find('['), close = design.find(']');
  if (open == std::string::npos || close == std::string::npos) return 0;
  int fewest = -1;
  for (size_t i = open + 1; i < close;) {
    const size_t end = std::min(design.find(';', i), close);
    const std::string item = design.substr(i, end - i);
    const size_t dot = item.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(item.size() - dot - 1);
    if (!item.empty() && item.find_first_of("eE") == std::string::npos)
      fewest = fewest < 0 ? decimals : std::min(fewest, decimals);
    i = end + 1;
  }
  return fewest < 0 ? 0 : 0.5 * std::pow(10.0, -fewest);
}

// The class of a refusal: its message up to the first quote or colon.
std::string ClassOf(const std::string& message) {
  const size_t cut = message.find_first_of("'\":(");
  std::string c = message.substr(0, cut == std::string::npos ? message.size() : cut);
  while (!c.empty() && (c.back() == ' ' || c.back() == ',')) c.pop_back();
  return c.empty() ? message : c;
}

}  // namespace

int FotonCommand(const FotonArgs& args) {
  long designs = 0, same = 0, rounding = 0, differ = 0, refused = 0;
  std::map<std::string, long> reasons, lenient;
  for (const std::string& path : args.files) {
    const FotonFile file = ReadFoton(path);  // DiagramError at the file's line
    long d = 0, s = 0, w = 0, x = 0, r = 0;
    for (const auto& [module, sections] : file.modules) {
      const auto it = file.module_rate.find(module);
      const double rate = it != file.module_rate.end() ? it->second.hz : file.rate;
      for (size_t j = 0; j < sections.size(); ++j) {
        const FotonSection& section = sections[j];
        if (!section.defined || section.design.empty()) continue;
        ++d;
        const std::string where =
            fmt::format("{}:{}: {} FM{} '{}'", path, section.line, module, j + 1, section.design);
        if (!(rate > 0)) {
          ++r;
          ++reasons["no sampling rate"];
          if (args.verbose) fmt::print("  refused {}: the file gives no sampling rate\n", where);
          continue;
        }
        try {
          std::vector<std::string> notes;
          const AnalogZpk zpk = ParseDesign(section.design, rate, {}, &notes);
          const Cascade mine = Bilinear(zpk, rate);
          for (const std::string& n : notes) {
            ++lenient[ClassOf(n)];
            if (args.verbose) fmt::print("  warning {}: {}\n", where, n);
          }
          Comparison c =
              Compare(mine, section, rate, args.tolerance, WrittenRounding(section.design));
          // The design formed in foton's own arithmetic (each section's
          // direct form in plain double) where the exact one is not within
          // tolerance: foton's stored sections are often those to the bit.
          if (!(c.worst < args.tolerance)) {
            const Comparison f = Compare(BilinearInFotonsArithmetic(zpk, rate), section, rate,
                                         args.tolerance, WrittenRounding(section.design));
            if (f.worst < c.worst) c = f;
          }
          if (c.worst < args.tolerance) {
            ++s;
          } else if (c.within_rounding) {
            ++w;
            if (args.verbose) fmt::print("  within rounding, by {:.2g}: {}\n", c.worst, where);
          } else {
            ++x;
            if (args.verbose) fmt::print("  differs by {:.2g}: {}\n", c.worst, where);
          }
        } catch (const std::bad_alloc&) {
          throw;
        } catch (const std::exception& e) {
          // A design string refused (DesignError) or one that cannot be
          // discretized (a root at or above the rate, a gain out of range):
          // that design is refused at its line, and the file goes on.
          ++r;
          ++reasons[ClassOf(e.what())];
          if (args.verbose) fmt::print("  refused {}: {}\n", where, e.what());
        }
      }
    }
    fmt::print(
        "{}: {} designs: {} as foton stored them, {} within rounding of them, {} differ, "
        "{} refused\n",
        path, d, s, w, x, r);
    designs += d, same += s, rounding += w, differ += x, refused += r;
  }
  auto percent = [&](long n) {
    return designs ? 100.0 * static_cast<double>(n) / static_cast<double>(designs) : 0.0;
  };
  if (args.files.size() > 1)
    fmt::print(
        "all {} files: {} designs: {} as foton stored them ({:.1f}%), {} within rounding of them "
        "({:.2f}% together), {} differ, {} refused\n",
        args.files.size(), designs, same, percent(same), rounding, percent(same + rounding), differ,
        refused);
  for (const auto& [reason, n] : reasons) fmt::print("  refused {}×: {}\n", n, reason);
  for (const auto& [note, n] : lenient)
    fmt::print("  read as foton does, warned {}×: {}\n", n, note);
  return 0;
}

}  // namespace e2e
