#include "tests/Harness.h"

#include <stdlib.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "engine/diagram/Diagram.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "primitives/Registry.h"

namespace e2e::test {

namespace fs = std::filesystem;

// A new, empty folder each call (mkdtemp: a process id can come back, and
// with it the name of an older test's folder).
std::string TempDir() {
  std::string pattern = (fs::temp_directory_path() / "e2esim-test-XXXXXX").string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (!::mkdtemp(name.data())) throw std::runtime_error("mkdtemp failed");
  return name.data();
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Model BuildXml(const std::string& xml, ModelOptions options) {
  return LoadModel(WriteTemp("diagram.xml", xml), StandardPrimitives(), options);
}

Surroundings LightAround(const PrimitiveType& type, const std::string& name) {
  Diagram d;
  d.top.name = "sample";
  BlockDef b;
  b.name = name;
  b.type = type.type;
  b.dir = ".";
  for (const auto& [param, value] : type.sample) b.params.push_back({param, value, {}, {}});
  d.top.blocks.push_back(b);
  ModelOptions options;
  options.need_duration = false;
  options.optics = false;
  std::vector<std::string> ports;
  try {
    ports =
        BuildModel(d, "sample", StandardPrimitives(), options).blocks[0].block->signature().optical;
  } catch (const std::exception&) {
    return {};
  }
  if (ports.empty()) return {};
  Surroundings s;
  auto add = [&](const std::string& n, const std::string& t) {
    BlockDef e;
    e.name = n;
    e.type = t;
    e.dir = ".";
    s.blocks.push_back(e);
  };
  const bool laser = type.type == "Laser";
  if (!laser) {
    add("light", "Laser");
    s.connects.push_back({"light.out", name + "." + ports[0], {}});
  }
  if (laser || ports.size() > 1) {
    add("seen", "Photodiode");
    s.connects.push_back({name + "." + ports[laser ? 0 : 1], "seen.in", {}});
  }
  return s;
}

CompileOptions AsBuilt() {
  CompileOptions o;
  o.batching = CompileOptions::Batching::kOff;
  o.fuse = false;
  return o;
}

std::map<std::string, std::vector<double>> RunProbes(const Model& model) {
  const Program program = Compile(model, AsBuilt());
  Simulator sim(program);
  MemorySink memory(program);
  Run(program, sim, {&memory});
  std::map<std::string, std::vector<double>> out;
  for (size_t i = 0; i < program.probes().size(); ++i)
    out[program.probes()[i].name] = std::move(memory.series()[i]);
  return out;
}

namespace {
// A Block that replays given samples, to feed a primitive under test.
class Replay final : public Primitive<Replay> {
 public:
  explicit Replay(const std::vector<double>* v)
      : Primitive(Signature().Out("out", "", Through::None)), v_(v) {}
  void Output(const Frame& f, Tick t) const override {
    f.out[0] = t.k < static_cast<long>(v_->size()) ? (*v_)[t.k] : 0.0;
  }

 private:
  const std::vector<double>* v_;
};
}  // namespace

std::vector<std::vector<double>> RunPrimitive(const std::string& type,
                                              const std::map<std::string, std::string>& params,
                                              const std::vector<std::vector<double>>& inputs,
                                              long steps, double rate) {
  Diagram d;
  d.top.name = "harness";
  d.top.dir = ".";
  BlockDef b{"dut", type, {}, {"harness", 1}, ".", ""};
  for (const auto& [k, v] : params) b.params.push_back({k, v, {"harness", 1}, {}});
  d.top.blocks.push_back(b);
  ModelOptions options;
  options.rate = rate;
  options.duration = steps / rate;
  Model m = BuildModel(d, "harness", StandardPrimitives(), options);
  // Feed the inputs from Replay blocks.
  for (size_t j = 0; j < inputs.size(); ++j) {
    FlatBlock fb;
    fb.path = "src" + std::to_string(j);
    fb.type = "Replay";
    fb.block = std::make_unique<Replay>(&inputs[j]);
    m.blocks.push_back(std::move(fb));
    m.blocks[0].drivers.at(j) = {static_cast<int>(m.blocks.size() - 1), 0};
  }
  m.order.clear();
  for (size_t i = 1; i < m.blocks.size(); ++i) m.order.push_back(static_cast<int>(i));
  m.order.push_back(0);
  m.steps = steps;
  // Every output of the primitive probed, each step.
  for (size_t p = 0; p < m.blocks[0].block->outputs().size(); ++p) {
    Probe probe;
    probe.name = m.blocks[0].block->outputs()[p].name;
    probe.signal = {0, static_cast<int>(p)};
    m.probes.push_back(probe);
  }
  const Program program = Compile(std::move(m), AsBuilt());
  Simulator sim(program);
  MemorySink memory(program);
  Run(program, sim, {&memory});
  return std::move(memory.series());
}

CliResult RunCli(const std::string& args) {
  const std::string dir = TempDir();
  const std::string cmd =
      std::string(E2ESIM_EXE) + " " + args + " >" + dir + "/out 2>" + dir + "/err";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(dir + "/out");
  r.err = slurp(dir + "/err");
  return r;
}

}  // namespace e2e::test
