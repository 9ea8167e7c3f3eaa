// e2esim foton FILE…: does e2esim read each design string of a CDS filter
// file as foton did? Every section's design is parsed and discretized at
// the file's rate (its module's, where the file gives one) and its response
// compared, from 0.01 Hz to 0.4 × the rate, with the coefficients foton
// stored beside it (docs/filters.md, "Checking a filter file").
#include "primitives/support/Foton.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "primitives/support/FilterDesign.h"
#include "tools/cli/Commands.h"

namespace e2e {

namespace {

// The largest difference of the two responses, each point relative to
// max(|stored|, 1e-3 × the stored response's peak): 60 dB below the peak
// counts as the floor.
double Difference(const Cascade& mine, const Cascade& stored, double rate) {
  std::vector<double> f;
  for (double u = -2; u <= std::log10(0.4 * rate); u += 0.005) f.push_back(std::pow(10.0, u));
  std::vector<Complex> a, b;
  double peak = 0;
  for (double x : f) {
    a.push_back(mine.Response(x, rate));
    b.push_back(stored.Response(x, rate));
    peak = std::max(peak, std::abs(b.back()));
  }
  double worst = 0;
  for (size_t j = 0; j < f.size(); ++j)
    worst =
        std::max(worst, peak == 0 ? std::abs(a[j])
                                  : std::abs(a[j] - b[j]) / std::max(std::abs(b[j]), 1e-3 * peak));
  return worst;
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
  long designs = 0, same = 0, differ = 0, refused = 0;
  std::map<std::string, long> reasons, lenient;
  for (const std::string& path : args.files) {
    const FotonFile file = ReadFoton(path);  // DiagramError at the file's line
    long d = 0, s = 0, x = 0, r = 0;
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
          const Cascade mine = Bilinear(ParseDesign(section.design, rate, {}, &notes), rate);
          for (const std::string& n : notes) {
            ++lenient[ClassOf(n)];
            if (args.verbose) fmt::print("  warning {}: {}\n", where, n);
          }
          const double diff = Difference(mine, section.ToCascade(), rate);
          if (diff < args.tolerance) {
            ++s;
          } else {
            ++x;
            if (args.verbose) fmt::print("  differs by {:.2g}: {}\n", diff, where);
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
    fmt::print("{}: {} designs: {} as foton stored them, {} differ, {} refused\n", path, d, s, x,
               r);
    designs += d, same += s, differ += x, refused += r;
  }
  if (args.files.size() > 1)
    fmt::print(
        "all {} files: {} designs: {} as foton stored them ({:.1f}%), {} differ, {} "
        "refused\n",
        args.files.size(), designs, same,
        designs ? 100.0 * static_cast<double>(same) / static_cast<double>(designs) : 0.0, differ,
        refused);
  for (const auto& [reason, n] : reasons) fmt::print("  refused {}×: {}\n", n, reason);
  for (const auto& [note, n] : lenient)
    fmt::print("  read as foton does, warned {}×: {}\n", n, note);
  return 0;
}

}  // namespace e2e
