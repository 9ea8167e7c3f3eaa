// e2esim loop: open a loop at a connection and report its gain and margins.
#include "engine/analysis/Loop.h"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "engine/analysis/Linearize.h"
#include "engine/io/Json.h"
#include "tools/cli/Common.h"

namespace e2e {

int LoopCommand(const LoopArgs& a) {
  if (a.open.empty()) throw DiagramError({}, "loop needs --open BLOCK.INPUT: where to open it");
  if (a.points < kMinLoopPoints || a.points > kMaxLoopPoints)
    throw DiagramError(
        {}, fmt::format("--points must be from {} to {}", kMinLoopPoints, kMaxLoopPoints));
  Model m = LoadWithStandardPrimitives(a.diagram, AnalysisOptions(a.sets, a.rate));
  // The closed loop's stability, from the diagram as written.
  const Eigenvalue::Stability closed = Stability(Eigenvalues(Linearize(m, {}, {})));
  const auto [fmin, fmax] = FrequencyBand(a.fmin, a.fmax, 0.01, m.rate / 2, m.rate);
  LoopPoint p;
  try {
    p = OpenLoopAt(m, a.open);
  } catch (const std::invalid_argument& e) {
    throw DiagramError({}, std::string("--open: ") + e.what());
  }
  const std::string driver = m.SignalName(p.driver);
  const LoopMargins margins = Margins(m, p, fmin, fmax, a.points);
  bool any = false;
  for (const auto& v : LoopGain(m, p, {fmin, std::sqrt(fmin * fmax), fmax}))
    any = any || std::abs(v) > 0;
  if (!any)
    throw DiagramError({}, fmt::format("--open {}: {} does not depend on what enters {}: there "
                                       "is no loop through this connection",
                                       a.open, driver, a.open));
  if (!a.output.empty()) {
    std::vector<double> f(a.points);
    for (int i = 0; i < a.points; ++i)
      f[i] = fmin * std::pow(fmax / fmin, i / double(a.points - 1));
    const auto l = LoopGain(m, p, f);
    std::string out = "f,L_mag,L_phase_deg,S_mag,S_phase_deg,T_mag,T_phase_deg\n";
    auto deg = [](std::complex<double> v) { return std::arg(v) * 180 / M_PI; };
    for (size_t j = 0; j < f.size(); ++j) {
      const std::complex<double> s = 1.0 / (1.0 + l[j]), t = l[j] * s;
      out += fmt::format("{},{},{},{},{},{},{}\n", Number(f[j]), Number(std::abs(l[j])),
                         Number(deg(l[j])), Number(std::abs(s)), Number(deg(s)),
                         Number(std::abs(t)), Number(deg(t)));
    }
    WriteOut(a.output, out);
  }
  if (a.json) {
    std::string j =
        fmt::format("{{\"open\":{},\"driver\":{},\"fmin\":{},\"fmax\":{},\"unity_gain\":[",
                    JsonString(a.open), JsonString(driver), JsonNumber(fmin), JsonNumber(fmax));
    for (size_t i = 0; i < margins.unity_gain.size(); ++i)
      j += fmt::format("{}{{\"f_hz\":{},\"phase_margin_deg\":{},\"phase_deg\":{}}}", i ? "," : "",
                       JsonNumber(margins.unity_gain[i].f_hz),
                       JsonNumber(margins.unity_gain[i].margin),
                       JsonNumber(margins.unity_gain[i].phase_deg));
    j += "],\"phase_crossover\":[";
    for (size_t i = 0; i < margins.phase_crossover.size(); ++i)
      j += fmt::format("{}{{\"f_hz\":{},\"gain_margin_db\":{}}}", i ? "," : "",
                       JsonNumber(margins.phase_crossover[i].f_hz),
                       JsonNumber(margins.phase_crossover[i].margin));
    j += fmt::format("],\"closed_loop\":{}}}\n", JsonString(StabilityName(closed)));
    std::cout << j;
    return 0;
  }
  std::cout << fmt::format(
      "loop opened at {} (driven by {}): L = -{}/(what enters {}), {:g} to {:g} Hz\n", a.open,
      driver, driver, a.open, fmin, fmax);
  for (const LoopCrossing& c : margins.unity_gain)
    std::cout << fmt::format(
        "  unity-gain frequency {:.9g} Hz: phase margin {:.6g} deg (the phase of L {:.6g} deg)\n",
        c.f_hz, c.margin, c.phase_deg);
  for (const LoopCrossing& c : margins.phase_crossover)
    std::cout << fmt::format("  phase crossover {:.9g} Hz: gain margin {:.6g} dB\n", c.f_hz,
                             c.margin);
  if (margins.unity_gain.empty()) std::cout << "  no unity-gain frequency in this band\n";
  if (margins.phase_crossover.empty()) std::cout << "  no phase crossover in this band\n";
  std::cout << fmt::format("  the closed loop (the diagram as written) is {}\n",
                           StabilityName(closed));
  return 0;
}

}  // namespace e2e
