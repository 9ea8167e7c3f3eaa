// e2esim modes: the eigen-modes of the linearized diagram.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Measure.h"
#include "engine/analysis/Spectrum.h"
#include "engine/io/Csv.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

const char* ModeStability(const Mode& md) {
  return md.gamma > 0 ? "stable" : md.gamma == 0 ? "marginal" : "unstable";
}

// Eigenvectors scaled so that state `normalize` has component 1.
void Normalize(const LinearModel& lin, const std::string& normalize, std::vector<Mode>* modes) {
  const auto it = std::find(lin.state_names.begin(), lin.state_names.end(), normalize);
  if (it == lin.state_names.end()) {
    std::string names;
    for (const auto& s : lin.state_names) names += (names.empty() ? "" : ", ") + s;
    throw DiagramError({}, "--normalize: no state '" + normalize + "' (states: " + names + ")");
  }
  const size_t k = it - lin.state_names.begin();
  for (Mode& md : *modes) {
    const std::complex<double> scale = md.vector[k];
    if (std::abs(scale) > 1e-12)
      for (auto& c : md.vector) c /= scale;
  }
}

void PrintJson(const LinearModel& lin, const std::vector<Mode>& modes,
               const std::vector<Eigenvalue>& eig, Eigenvalue::Stability stability) {
  std::string out = "{\"modes\": [";
  for (size_t j = 0; j < modes.size(); ++j) {
    const Mode& md = modes[j];
    out += fmt::format(
        "{}\n  {{\"f_hz\": {}, \"q\": {}, \"gamma\": {}, \"stability\": \"{}\", "
        "\"uncertainty\": {}, \"vector\": {{",
        j ? "," : "", JsonNumber(md.f_hz),
        std::isinf(md.q) ? std::string("\"inf\"") : JsonNumber(md.q), JsonNumber(md.gamma),
        ModeStability(md), JsonNumber(md.uncertainty));
    for (size_t k = 0; k < md.vector.size(); ++k)
      out += fmt::format("{}{}: [{}, {}]", k ? ", " : "", JsonString(lin.state_names[k]),
                         JsonNumber(md.vector[k].real()), JsonNumber(md.vector[k].imag()));
    out += "}}";
  }
  out += fmt::format("\n], \"stability\": \"{}\", \"eigenvalues\": [", StabilityName(stability));
  for (size_t j = 0; j < eig.size(); ++j)
    out += fmt::format("{}\n  {{\"z\": [{}, {}], \"s\": [{}, {}], \"stability\": \"{}\"}}",
                       j ? "," : "", JsonNumber(eig[j].z.real()), JsonNumber(eig[j].z.imag()),
                       JsonNumber(eig[j].s.real()), JsonNumber(eig[j].s.imag()),
                       StabilityName(eig[j].stability));
  out += "\n]}\n";
  std::fputs(out.c_str(), stdout);
}

void PrintText(const Model& m, const LinearModel& lin, const std::vector<Mode>& modes, int other,
               const std::vector<Eigenvalue>& eig, Eigenvalue::Stability stability) {
  fmt::print("{}: {} states, {} oscillating modes, {} other eigenvalues; the diagram is {}\n",
             m.name, lin.state_names.size(), modes.size(), other,
             stability == Eigenvalue::kStable     ? "stable"
             : stability == Eigenvalue::kMarginal ? "marginally stable (|z| = 1)"
                                                  : "UNSTABLE");
  fmt::print("  {:>4}  {:>12}  {:>12}  {:>12}  {:>8}   largest components of the eigenvector\n",
             "mode", "f [Hz]", "Q", "gamma [1/s]", "");
  for (size_t j = 0; j < modes.size(); ++j) {
    const Mode& md = modes[j];
    std::vector<size_t> idx(md.vector.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return std::abs(md.vector[a]) > std::abs(md.vector[b]); });
    std::string parts;
    for (size_t k = 0; k < std::min<size_t>(4, idx.size()); ++k) {
      const auto c = md.vector[idx[k]];
      if (std::abs(c) < 1e-6) break;
      parts += fmt::format("{}{} {:.4g}∠{:.1f}°", parts.empty() ? "" : ", ",
                           lin.state_names[idx[k]], std::abs(c), std::arg(c) * 180 / M_PI);
    }
    fmt::print("  {:>4}  {:>12.6f}  {:>12.5g}  {:>12.5g}  {:>8}   {}\n", j + 1, md.f_hz, md.q,
               md.gamma, ModeStability(md), parts);
  }
  // Every eigenvalue, the real ones too (an integrator, a runaway).
  fmt::print("eigenvalues ({}):\n  {:>24}  {:>26}  {:>8}\n", eig.size(), "z", "s = rate·ln z [1/s]",
             "");
  for (const Eigenvalue& e : eig)
    fmt::print("  {:>11.8g} {:+11.8g}i  {:>12.6g} {:+12.6g}i  {:>8}\n", e.z.real(), e.z.imag(),
               e.s.real(), e.s.imag(), StabilityName(e.stability));
  for (const FlatBlock& fb : m.blocks) {
    const std::string d = fb.block->Describe();
    if (!d.empty()) fmt::print("{}: {}\n", fb.path, d);
  }
}

// Modes whose eigenvalues rounding moves by more than kWarn of |z − 1| are
// said (with the modes' numbers), and by more than kRefuse (not two digits
// right: a rate that puts them within rounding of z = 1) refused.
void CheckResolvedModes(const Model& m, const std::vector<Mode>& modes) {
  constexpr double kWarn = 1e-6, kRefuse = 1e-2;
  std::string which;
  const Mode* worst = nullptr;
  int count = 0;
  for (size_t j = 0; j < modes.size(); ++j)
    if (modes[j].uncertainty > kWarn) {
      ++count;
      which += (which.empty() ? "" : ", ") + std::to_string(j + 1);
      if (!worst || modes[j].uncertainty > worst->uncertainty) worst = &modes[j];
    }
  if (!worst) return;
  const std::string what = fmt::format(
      "the eigenvalues of {} mode{} ({}) are known only to {:.1e} relative (the worst at "
      "{:.6g} Hz)",
      count, count == 1 ? "" : "s", which, worst->uncertainty, worst->f_hz);
  if (worst->uncertainty > kRefuse)
    throw DiagramError(AtSetting("rate"),
                       fmt::format("at {:g} Hz {}: the rate puts them within rounding of z = 1; "
                                   "analyse at a lower rate",
                                   m.rate, what));
  std::cerr << fmt::format(
      "e2esim: warning: {}: modes repeated by identical parts, or a rate that puts them near "
      "z = 1; their f and Q hold to that\n",
      what);
}

}  // namespace

int ModesCommand(const std::string& diagram, const std::vector<std::string>& sets,
                 std::optional<double> rate, bool json, const std::string& normalize) {
  Model m = LoadWithStandardPrimitives(diagram, AnalysisOptions(sets, rate));
  const LinearModel lin = Linearize(m, {}, {});
  int other = 0;
  std::vector<Mode> modes = OscillatingModes(lin, &other);
  const std::vector<Eigenvalue> eig = Eigenvalues(lin);
  const Eigenvalue::Stability stability = Stability(eig);
  CheckResolvedModes(m, modes);
  if (!normalize.empty()) Normalize(lin, normalize, &modes);
  if (json)
    PrintJson(lin, modes, eig, stability);
  else
    PrintText(m, lin, modes, other, eig, stability);
  return 0;
}

}  // namespace e2e
