// What a controller costs at its own rate: 16 filter modules of 8 sections
// (a suspension's damping and alignment banks, roughly) driven by a 16384 Hz
// signal, run at 16384 Hz and at rate="2048" (the same diagram, the box
// instance at an eighth of the rate). Time per 16384 Hz step; the goal of
// the multi-rate issue: about 1/8 at 2048 Hz (#34: at most 1/7). A third
// case is the signal alone (what both pay regardless). Medians of 9, the
// repetitions of the three shuffled together (a drift of the machine's
// speed would otherwise go into the ratio); then the controller's cost at
// 2048 Hz as a fraction of its cost at 16384 Hz, the signal taken off.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/Interleaved.h"
#include "engine/compile/Fuse.h"
#include "engine/diagram/Diagram.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Registry.h"

namespace {

std::string Diagram(const std::string& rate_attribute, int banks) {
  std::string x = R"(<diagram name="c" rate="16384">
    <box name="Controller"><input name="in"/><output name="out"/>
      <block name="sum" type="Sum"><param name="signs" value=")" +
                  std::string(banks, '+') + R"("/></block>)";
  for (int i = 0; i < banks; ++i) {
    const std::string n = "f" + std::to_string(i);
    x += "<block name=\"" + n +
         "\" type=\"FilterBank\"><param name=\"design\" value=\"zpk([1;2;3;4;5;6;7;8],"
         "[10;20;30;40;50;60;70;80],1,&quot;n&quot;)\"/></block>"
         "<connect from=\"in\" to=\"" +
         n + ".in\"/><connect from=\"" + n + ".out\" to=\"sum.in" + std::to_string(i + 1) + "\"/>";
  }
  x += R"(<connect from="sum.out" to="out"/></box>
    <block name="s" type="Sine"><param name="frequency" value="3"/></block>)";
  // The controller's output is read (probed, as a DAC would read it), so
  // that its sum is computed at either rate.
  if (banks > 0)
    x += "<block name=\"ctrl\" type=\"Controller\"" + rate_attribute +
         "/><connect from=\"s.out\" to=\"ctrl.in\"/><probe signal=\"ctrl.out\"/>";
  return x + "</diagram>";
}

void Run(benchmark::State& state, const std::string& xml) {
  e2e::ModelOptions options;
  options.duration = 1e6;
  e2e::Model model = e2e::BuildModel(e2e::LoadDiagramText(xml, "bench.xml"), "bench",
                                     e2e::StandardPrimitives(), options);
  e2e::FuseLinearBlocks(model);
  e2e::Simulator sim(model);
  for (auto _ : state) sim.Step();
}

void BM_ControllerAt16384(benchmark::State& s) { Run(s, Diagram("", 16)); }
void BM_ControllerAt2048(benchmark::State& s) { Run(s, Diagram(" rate=\"2048\"", 16)); }
void BM_SignalAlone(benchmark::State& s) { Run(s, Diagram("", 0)); }
// A small controller (three modules of 8 sections and their sum), whose
// own cost is nearer the multi-rate step's per-step dispatch.
void BM_SmallAt16384(benchmark::State& s) { Run(s, Diagram("", 3)); }
void BM_SmallAt2048(benchmark::State& s) { Run(s, Diagram(" rate=\"2048\"", 3)); }
BENCHMARK(BM_ControllerAt16384)->MinTime(2);
BENCHMARK(BM_ControllerAt2048)->MinTime(2);
BENCHMARK(BM_SignalAlone)->MinTime(1);
BENCHMARK(BM_SmallAt16384)->MinTime(1);
BENCHMARK(BM_SmallAt2048)->MinTime(1);

class Ratio : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        const std::string name = r.benchmark_name();
        median_[name.substr(0, name.find('/'))] = r.GetAdjustedRealTime();
      }
  }
  void Print() const {
    const auto at = [&](const char* n) {
      const auto i = median_.find(n);
      return i == median_.end() ? 0.0 : i->second;
    };
    const double signal = at("BM_SignalAlone");
    const auto print = [&](const char* what, double fast, double slow) {
      if (fast > 0 && slow > 0 && signal > 0)
        std::printf(
            "%s at 2048 Hz costs 1/%.2f of its cost at 16384 Hz "
            "((%.1f - %.1f) / (%.1f - %.1f) ns per 16384 Hz step, medians)\n",
            what, (fast - signal) / (slow - signal), fast, signal, slow, signal);
    };
    std::printf("\n");
    print("the controller (16 modules)", at("BM_ControllerAt16384"), at("BM_ControllerAt2048"));
    print("the small controller (3 modules)", at("BM_SmallAt16384"), at("BM_SmallAt2048"));
  }

 private:
  std::map<std::string, double> median_;
};

}  // namespace

int main(int argc, char** argv) {
  e2e::bench::InitializeInterleaved(argc, argv, 9);
  Ratio ratio;
  benchmark::RunSpecifiedBenchmarks(&ratio);
  ratio.Print();
  return 0;
}
