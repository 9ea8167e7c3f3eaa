// A continuous group's step against the loop a careful engineer would write
// by hand for the same system. LIGO's quadruple (boxes/multistage.xml,
// QuadPendulum: 24 states, one continuous group), driven at its suspension
// point by a sine, stepped by the engine; beside it the hand-written exact
// hold of the same system with fixed-size Eigen matrices, x ← Ad·x + bd·u
// with only the driven input's column (Ad and bd taken from the engine's
// linearization: the same numbers). The ratio engine/hand is the cost of
// the engine's generality (all 36 inputs tested, the schedule).
//
// BM_Quads/N: N such quadruples, each driven by its own sine, as `run`
// steps them (--batch off, exact, fast: the groups as lanes of one batch),
// per quadruple and step; beside it N times the hand-written loop.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>

#include "engine/analysis/Linearize.h"
#include "engine/compile/Compile.h"
#include "engine/diagram/Diagram.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Registry.h"

namespace {

const char* kQuad = R"(<diagram name="quad" rate="16384">
  <include file="multistage.xml"/>
  <block name="ground" type="Sine"><param name="amplitude" value="1e-6"/>
    <param name="frequency" value="0.3"/></block>
  <block name="sus" type="QuadPendulum"/>
  <connect from="ground.out" to="sus.x_sp"/>
</diagram>)";

e2e::Model Quad() {
  e2e::ModelOptions options;
  options.duration = 1e6;
  return e2e::BuildModel(e2e::LoadDiagramText(kQuad, "quad.xml"), "quad.xml",
                         e2e::StandardPrimitives(), options);
}

void BM_QuadEngine(benchmark::State& state) {
  e2e::Model model = Quad();
  e2e::Simulator sim(model);
  for (auto _ : state) sim.Step();
  state.counters["states"] = 24;
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / model.rate, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_QuadEngine)->MinTime(2);

void BM_QuadHand(benchmark::State& state) {
  e2e::Model model = Quad();
  const e2e::LinearModel lin = e2e::Linearize(model, {e2e::RequireInput(model, "sus.x_sp")}, {});
  const Eigen::Matrix<double, 24, 24> ad = lin.A;
  const Eigen::Matrix<double, 24, 1> bd = lin.B.col(0);
  Eigen::Matrix<double, 24, 1> x = Eigen::Matrix<double, 24, 1>::Zero();
  const double w = 2 * M_PI * 0.3 / model.rate;
  long k = 0;
  for (auto _ : state) {
    const double u = 1e-6 * std::sin(w * static_cast<double>(k++));
    x = ad * x + bd * u;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / model.rate, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_QuadHand)->MinTime(2);

// N quadruples, each driven at its suspension point by its own sine.
e2e::Model Quads(int n) {
  std::string text = R"(<diagram name="quads" rate="16384"><include file="multistage.xml"/>)";
  for (int i = 0; i < n; ++i) {
    const std::string s = std::to_string(i);
    text += "<block name=\"g" + s + "\" type=\"Sine\"><param name=\"amplitude\" value=\"1e-6\"/>" +
            "<param name=\"frequency\" value=\"" + std::to_string(0.3 + 0.001 * i) +
            "\"/></block>" + "<block name=\"s" + s + "\" type=\"QuadPendulum\"/><connect from=\"g" +
            s + ".out\" to=\"s" + s + ".x_sp\"/>";
  }
  text += "</diagram>";
  e2e::ModelOptions options;
  options.duration = 1e6;
  return e2e::BuildModel(e2e::LoadDiagramText(text, "quads.xml"), "quads.xml",
                         e2e::StandardPrimitives(), options);
}

void Quads(benchmark::State& state, e2e::CompileOptions::Batching batching) {
  const int n = static_cast<int>(state.range(0));
  e2e::CompileOptions options;
  options.batching = batching;
  const e2e::Program program = e2e::Compile(Quads(n), options);
  if ((batching != e2e::CompileOptions::Batching::kOff) !=
      !program.report().batches.batched.empty())
    state.SkipWithError("the quadruples are not batched as expected");
  e2e::Simulator sim(program);
  for (auto _ : state) sim.Step();
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_quad"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_QuadsOff(benchmark::State& s) { Quads(s, e2e::CompileOptions::Batching::kOff); }
void BM_QuadsExact(benchmark::State& s) { Quads(s, e2e::CompileOptions::Batching::kExact); }
void BM_QuadsFast(benchmark::State& s) { Quads(s, e2e::CompileOptions::Batching::kFast); }
BENCHMARK(BM_QuadsOff)->Arg(8)->Arg(64)->MinTime(1);
BENCHMARK(BM_QuadsExact)->Arg(8)->Arg(64)->MinTime(1);
BENCHMARK(BM_QuadsFast)->Arg(8)->Arg(64)->MinTime(1);

}  // namespace

BENCHMARK_MAIN();
