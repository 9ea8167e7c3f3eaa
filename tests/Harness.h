// Small helpers for tests: build a model from XML text, run it and collect
// the probes, run a single primitive on given inputs, and run the e2esim
// executable to check exit statuses and messages.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/compile/Compile.h"
#include "engine/model/Model.h"
#include "primitives/Registry.h"

namespace e2e::test {

// Writes `xml` to a fresh temporary file (in its own folder) and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text);
std::string TempDir();

Model BuildXml(const std::string& xml, ModelOptions options = {});
// Compiled as built: no fusion, no batches (the blocks and their layout
// those of the model, so that a state solved on the model fits the program).
CompileOptions AsBuilt();
// Runs the model for all its steps (compiled AsBuilt, engine/run/Run.h) and returns each probe's
// recorded values.
std::map<std::string, std::vector<double>> RunProbes(const Model& model);

// One primitive of `type` with `params`, its inputs fed from `inputs[j][k]`
// (one series per input port, in port order); returns the outputs
// [port][k] for `steps` steps at `rate`.
std::vector<std::vector<double>> RunPrimitive(const std::string& type,
                                              const std::map<std::string, std::string>& params,
                                              const std::vector<std::vector<double>>& inputs,
                                              long steps, double rate = 1000);

// What lights a sample of an optical component named `name` (a block with
// optical ports, which runs only inside its network): a Laser at its first
// optical port and a Photodiode at its second (the Laser itself: a
// Photodiode at its output), as blocks and connections to add to the
// diagram. Empty for a type without optical ports.
struct Surroundings {
  std::vector<BlockDef> blocks;
  std::vector<ConnectDef> connects;
};
Surroundings LightAround(const PrimitiveType& type, const std::string& name);

struct CliResult {
  int status;
  std::string out;
  std::string err;
};
CliResult RunCli(const std::string& args);

}  // namespace e2e::test
