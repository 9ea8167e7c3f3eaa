// e2esim tf: a transfer function, linearized or measured in the time domain.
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

int TfCommand(const TfArgs& a) {
  if (a.in.empty() || a.out.empty())
    throw DiagramError({}, "tf needs --in BLOCK.INPUT and --out BLOCK.OUTPUT");
  if (!(a.fmin > 0) || !(a.fmax > 0) || !std::isfinite(a.fmax))
    throw DiagramError({}, "--fmin and --fmax must be positive frequencies");
  if (a.fmin >= a.fmax) throw DiagramError({}, "--fmin must be below --fmax");
  if (a.points < 1 || a.points > 1000000)
    throw DiagramError({}, "--points must be from 1 to 1000000");
  if (a.measure && !(a.amplitude > 0 && std::isfinite(a.amplitude)))
    throw DiagramError({}, "--amplitude must be a positive, finite number");
  if (a.measure && !(a.settle >= 0 && a.settle < 1e6))
    throw DiagramError({}, "--settle must be from 0 to 1e6 s");
  if (a.measure && !(a.cycles >= 1 && a.cycles < 1e6))
    throw DiagramError({}, "--cycles must be from 1 to 1e6");
  Model m = LoadWithStandardPrimitives(a.diagram, AnalysisOptions(a.sets, a.rate));
  if (a.fmax > m.rate / 2)
    throw DiagramError({}, fmt::format("--fmax {:g} Hz is above Nyquist ({:g} Hz at the diagram's "
                                       "rate)",
                                       a.fmax, m.rate / 2));
  std::vector<std::pair<int, int>> input;
  SignalRef output;
  try {
    input = RequireInput(m, a.in);
  } catch (const std::invalid_argument& e) {
    throw DiagramError({}, std::string("--in: ") + e.what());
  }
  try {
    output = RequireOutput(m, a.out);
  } catch (const std::invalid_argument& e) {
    throw DiagramError({}, std::string("--out: ") + e.what());
  }
  if (!a.measure) {
    // The linearized response of an unstable diagram is not what a
    // measurement shows: say so.
    const auto eig = Eigenvalues(Linearize(m, {}, {}));
    if (Stability(eig) == Eigenvalue::kUnstable) {
      const Eigenvalue* worst = &eig[0];
      for (const Eigenvalue& e : eig)
        if (std::abs(e.z) > std::abs(worst->z)) worst = &e;
      std::cerr << fmt::format(
          "e2esim: warning: the linearized diagram is unstable (an eigenvalue at s = "
          "{:.4g}{:+.4g}i "
          "1/s, |z| = {:.6g}); its transfer function is not what a measurement shows\n",
          worst->s.real(), worst->s.imag(), std::abs(worst->z));
    }
  }
  const std::vector<double> f = LogSpaced(a.fmin, a.fmax, a.points);
  std::vector<std::complex<double>> h;
  std::vector<double> coherence;
  if (a.measure) {
    MeasureOptions o;
    o.amplitude = a.amplitude;
    o.settle = a.settle;
    o.cycles = a.cycles;
    o.noise = a.noise;
    for (const Measured& r : MeasureTransferFunction(m, input, output, f, o)) {
      h.push_back(r.h);
      coherence.push_back(r.coherence);
    }
  } else {
    h = FrequencyResponse(m, input, output, f);
  }
  std::string out = a.measure ? "f,mag,phase_deg,re,im,coherence\n" : "f,mag,phase_deg,re,im\n";
  for (size_t j = 0; j < f.size(); ++j) {
    out +=
        fmt::format("{},{},{},{},{}", Number(f[j]), Number(std::abs(h[j])),
                    Number(std::arg(h[j]) * 180 / M_PI), Number(h[j].real()), Number(h[j].imag()));
    out += a.measure ? "," + Number(coherence[j]) + "\n" : "\n";
  }
  WriteOut(a.output, out);
  return 0;
}

}  // namespace e2e
