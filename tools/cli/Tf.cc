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

namespace {

std::string Candidates(const Model& m, bool inputs, const std::string& near) {
  std::vector<std::string> names;
  for (const FlatBlock& fb : m.blocks)
    for (const PortSpec& p : inputs ? fb.block->inputs() : fb.block->outputs())
      names.push_back(fb.path + "." + p.name);
  for (const auto& [n, t] :
       inputs ? m.box_inputs : std::map<std::string, std::vector<std::pair<int, int>>>{})
    names.push_back(n);
  if (!inputs)
    for (const auto& [n, s] : m.box_outputs) names.push_back(n);
  const std::string best = NearestName(near, names);
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace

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
  Model m = LoadWithStandardPrimitives(a.diagram, AnalysisOptions(a.sets));
  if (a.fmax > m.rate / 2)
    throw DiagramError({}, fmt::format("--fmax {:g} Hz is above Nyquist ({:g} Hz at the diagram's "
                                       "rate)",
                                       a.fmax, m.rate / 2));
  const auto input = m.FindInputs(a.in);
  if (input.empty()) {
    if (m.FindAnyOutput(a.in))
      throw DiagramError({}, "'" + a.in + "' is an output; --in needs an input port");
    throw DiagramError({}, "no input port '" + a.in + "'" + Candidates(m, true, a.in));
  }
  const auto output = m.FindAnyOutput(a.out);
  if (!output) {
    if (!m.FindInputs(a.out).empty())
      throw DiagramError({}, "'" + a.out + "' is an input; --out needs an output port");
    throw DiagramError({}, "no output port '" + a.out + "'" + Candidates(m, false, a.out));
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
    for (const Measured& r : MeasureTransferFunction(m, input, *output, f, o)) {
      h.push_back(r.h);
      coherence.push_back(r.coherence);
    }
  } else {
    h = FrequencyResponse(m, input, *output, f);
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
