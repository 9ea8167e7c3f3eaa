// e2esim budget: every noise source of a diagram propagated to one signal.
#include "engine/analysis/Budget.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "engine/analysis/Measure.h"
#include "engine/analysis/Spectrum.h"
#include "engine/compile/Compile.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

// The run's ASD of `out` (Welch's estimate, the run compiled as `run`
// compiles it; --start rest: no batches), at its frequencies in [fmin, fmax]:
// into f and asd.
void SimulatedAsd(const BudgetArgs& a, const Model& m, double fmin, double fmax,
                  std::vector<double>* f, std::vector<double>* asd) {
  Model running = m.Copy();
  running.probes.clear();
  CompileOptions compile;
  compile.probes = {a.out};
  compile.probe_setting = "out";
  if (a.start == "rest") compile.batching = CompileOptions::Batching::kOff;
  const Program program = Compile(std::move(running), compile);
  Simulator sim(program);
  MemorySink memory(program);
  const std::optional<RunState> rest = StartState(a.start, program.model());
  RunControl control;
  control.start = rest ? &*rest : nullptr;
  Run(program, sim, {&memory}, control);
  WelchOptions w;
  w.segment = static_cast<size_t>(a.segment);
  Spectrum s;
  try {
    s = WelchAsd(memory.series()[0], m.rate, w);
  } catch (const std::invalid_argument& e) {
    throw DiagramError(AtSetting("segment"), e.what());
  }
  for (size_t j = 1; j < s.f.size(); ++j)
    if (s.f[j] >= fmin && s.f[j] <= fmax) {
      f->push_back(s.f[j]);
      asd->push_back(s.asd[j]);
    }
  if (f->empty())
    throw DiagramError(AtSetting("segment"),
                       fmt::format("no frequency of the run's spectrum ({:g} Hz apart) lies "
                                   "between {:g} and {:g} Hz",
                                   s.f.size() > 1 ? s.f[1] : 0.0, fmin, fmax));
}

// f, each term, the total (and the run's ASD) as CSV.
std::string BudgetCsv(const std::vector<double>& f, const NoiseBudgetResult& b,
                      const std::vector<double>* simulated) {
  std::string text = "f";
  for (const BudgetTerm& t : b.terms) text += "," + t.name;
  text += ",total";
  if (simulated) text += ",simulated";
  text += "\n";
  for (size_t j = 0; j < f.size(); ++j) {
    text += Number(f[j]);
    for (const BudgetTerm& t : b.terms) text += "," + Number(t.asd[j]);
    text += "," + Number(b.total[j]);
    if (simulated) text += "," + Number((*simulated)[j]);
    text += "\n";
  }
  return text;
}

}  // namespace

int BudgetCommand(const BudgetArgs& a) {
  if (a.out.empty()) throw DiagramError({}, "budget needs --out SIGNAL: the signal budgeted");
  const int points = a.points.value_or(200);
  if (points < 1 || points > 1000000)
    throw DiagramError(AtSetting("points"), "must be from 1 to 1000000");
  if (a.simulate && a.points)
    throw DiagramError(AtSetting("points"),
                       "with --simulate the budget is evaluated at the run's own frequencies, "
                       "its Welch estimate's (--segment sets how many); leave --points out");
  if (a.segment < 0)
    throw DiagramError(AtSetting("segment"), "must be a positive number of samples");
  CheckStart(a.start);
  ModelOptions o = AnalysisOptions(a.sets, a.rate);
  if (a.simulate) {
    o.need_duration = true;
    o.duration = a.duration;
  }
  Model m = LoadWithStandardPrimitives(a.diagram, o);
  // One frequency: --points 1 with --fmin equal to --fmax.
  const bool one = points == 1 && a.fmin && a.fmax && *a.fmin == *a.fmax;
  const auto [fmin, fmax] =
      one ? FrequencyBand(a.fmin, std::optional<double>(), 0.1, m.rate / 2, m.rate)
          : FrequencyBand(a.fmin, a.fmax, 0.1, std::min(100.0, m.rate / 2), m.rate);
  SignalRef out;
  try {
    out = RequireOutput(m, a.out);
  } catch (const std::invalid_argument& e) {
    throw DiagramError({}, std::string("--out: ") + e.what());
  }
  std::vector<double> f, simulated;
  if (a.simulate)
    SimulatedAsd(a, m, fmin, fmax, &f, &simulated);
  else
    f = LogSpaced(fmin, one ? fmin : fmax, points);
  NoiseBudgetResult b;
  try {
    b = NoiseBudget(m, out, f);
  } catch (const std::invalid_argument& e) {
    throw DiagramError({a.diagram, 0}, e.what());
  }
  WriteOut(a.output, BudgetCsv(f, b, a.simulate ? &simulated : nullptr));
  return 0;
}

}  // namespace e2e
