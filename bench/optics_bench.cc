// Optical networks (docs/optics.md, "Interferometers from components") on
// one core at 16384 Hz: the PRFPMI of boxes/interferometers.xml alone, its
// end mirrors swinging by picometres; examples/prfpmi_lock.xml, the same
// interferometer on its six suspensions and seismic ground with its four
// length loops closed (its probes not recorded), and built from boxes of
// suspended optics (examples/prfpmi_boxes.xml); the dual-recycled
// interferometer alone and locked (examples/drfpmi_lock.xml); and a 4 km arm made of components
// beside the same arm as one FabryPerot (the numbers of examples/
// cavity_sweep.xml). Reports the time per step and the real-time factor
// (simulated seconds per second, printed "/s").
#include <benchmark/benchmark.h>

#include <string>

#include "engine/diagram/Diagram.h"
#include "engine/model/Model.h"
#include "engine/run/Simulator.h"
#include "primitives/Registry.h"

namespace {

void Run(benchmark::State& state, const e2e::Diagram& diagram) {
  e2e::ModelOptions options;
  options.duration = 1e6;  // the run is as long as the benchmark wants
  e2e::Model model = e2e::BuildModel(diagram, "bench", e2e::StandardPrimitives(), options);
  e2e::Simulator sim(model);
  for (auto _ : state) sim.Step();
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / model.rate, benchmark::Counter::kIsRate);
}

void Run(benchmark::State& state, const char* xml) {
  Run(state, e2e::LoadDiagramText(xml, E2ESIM_SOURCE_DIR "/bench/x.xml"));
}

// An interferometer box of boxes/interferometers.xml alone, its ETMX
// swinging by a picometre at 3 Hz.
void RunAlone(benchmark::State& state, const std::string& box) {
  const std::string xml = R"(<diagram name="alone" rate="16384">
    <include file="interferometers.xml"/>
    <block name="ifo" type=")" +
                          box + R"("/>
    <block name="swing" type="Sine"><param name="amplitude" value="1e-12"/>
      <param name="frequency" value="3"/></block>
    <connect from="swing.out" to="ifo.x_etmx"/></diagram>)";
  Run(state, xml.c_str());
}

void BM_Prfpmi(benchmark::State& state) { RunAlone(state, "PRFPMI"); }
BENCHMARK(BM_Prfpmi)->MinTime(3);

void BM_PrfpmiLocked(benchmark::State& state) {
  Run(state, e2e::LoadDiagram(E2ESIM_SOURCE_DIR "/examples/prfpmi_lock.xml"));
}
BENCHMARK(BM_PrfpmiLocked)->MinTime(5);

// examples/prfpmi_boxes.xml: the same, built from boxes/optics.xml's
// suspended optics (the light through each optic's box).
void BM_PrfpmiBoxes(benchmark::State& state) {
  Run(state, e2e::LoadDiagram(E2ESIM_SOURCE_DIR "/examples/prfpmi_boxes.xml"));
}
BENCHMARK(BM_PrfpmiBoxes)->MinTime(5);

// The dual-recycled interferometer (DRFPMI of boxes/interferometers.xml:
// two modulators, nine frequencies) alone, its end mirror swinging; and
// examples/drfpmi_lock.xml, the same on its seven suspensions (four quads,
// three triples) and seismic ground with its five length loops closed.
void BM_Drfpmi(benchmark::State& state) { RunAlone(state, "DRFPMI"); }
BENCHMARK(BM_Drfpmi)->MinTime(3);

void BM_DrfpmiLocked(benchmark::State& state) {
  Run(state, e2e::LoadDiagram(E2ESIM_SOURCE_DIR "/examples/drfpmi_lock.xml"));
}
BENCHMARK(BM_DrfpmiLocked)->MinTime(5);

void BM_ArmOfComponents(benchmark::State& state) {
  Run(state, R"(<diagram name="a" rate="16384">
    <block name="laser" type="Laser"/>
    <block name="eom" type="Modulator"><param name="f_mod" value="9.1e6"/>
      <param name="depth" value="0.3"/><param name="order" value="1"/></block>
    <block name="refl" type="Photodiode"><param name="f_demod" value="9.1e6"/></block>
    <block name="itm" type="Mirror"><param name="T" value="0.014"/></block>
    <block name="arm" type="Space"><param name="length" value="4000"/></block>
    <block name="etm" type="Mirror"><param name="T" value="5e-6"/></block>
    <block name="trans" type="Photodiode"/>
    <block name="swing" type="Sine"><param name="amplitude" value="1e-6"/>
      <param name="frequency" value="0.5"/></block>
    <connect from="laser.out" to="eom.in"/> <connect from="eom.out" to="refl.out"/>
    <connect from="refl.in" to="itm.back"/> <connect from="itm.front" to="arm.a"/>
    <connect from="arm.b" to="etm.front"/> <connect from="etm.back" to="trans.in"/>
    <connect from="swing.out" to="etm.x"/></diagram>)");
}
BENCHMARK(BM_ArmOfComponents)->MinTime(2);

void BM_ArmAsFabryPerot(benchmark::State& state) {
  Run(state, R"(<diagram name="fp" rate="16384">
    <block name="swing" type="Sine"><param name="amplitude" value="1e-6"/>
      <param name="frequency" value="0.5"/></block>
    <block name="arm" type="FabryPerot"><param name="length" value="4000"/>
      <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
      <param name="f_mod" value="9.1e6"/><param name="mod_depth" value="0.3"/></block>
    <connect from="swing.out" to="arm.x_end"/></diagram>)");
}
BENCHMARK(BM_ArmAsFabryPerot)->MinTime(2);

}  // namespace

BENCHMARK_MAIN();
