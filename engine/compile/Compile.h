// From a model to the program that runs it. A Model (engine/model/Model.h)
// is the diagram as physics: flattened, wired, scheduled, and never changed
// afterwards — the analyses read it. Compiling gives a Program: a model of
// its own, changed for running only:
//
//   1. probes named by the front end (a command line's --probe, Python's
//      probes=…) join the diagram's (Model::MatchProbes), and are named as
//      drawn before anything moves them;
//   2. linear chains and controllers are folded (engine/compile/Fuse.h);
//   3. identical box instances become batches of lanes
//      (engine/compile/Batch.h), unless batching is off.
//
// Every front end (`run`, `check`, `sweep`, `budget --simulate`, Python, the
// tests' harness) compiles through Compile and runs the program with
// engine/run/Run.h, so that each runs the same diagram the same way.
// Continuous groups (engine/model/Continuous.h) are formed earlier, when the
// model is built: they change the physics the model stands for, so the
// analyses see them too; these passes change only how a run computes it.
#pragma once

#include <string>
#include <vector>

#include "engine/compile/Batch.h"
#include "engine/model/Model.h"

namespace e2e {

struct CompileOptions {
  std::vector<std::string> probes;      // patterns to probe (Model::MatchProbes)
  std::string probe_setting = "probe";  // the setting messages name them by
  enum class Batching { kExact, kFast, kOff } batching = Batching::kExact;
  // Off only where one block is to be seen as built (the tests' harness).
  bool fuse = true;
};

struct CompileReport {
  int fused = 0;  // blocks removed by fusion
  BatchReport batches;
};

// Reads "exact", "fast" or "off"; throws std::invalid_argument otherwise.
CompileOptions::Batching ParseBatching(const std::string& text);

// What runs: the compiled model, its probes in the order sinks receive
// them, and what compiling did. Nothing changes it once made; simulators
// (engine/run/Simulator.h) of one program may run at once, each in its own
// thread.
class Program {
 public:
  const Model& model() const { return model_; }
  const std::vector<Probe>& probes() const { return model_.probes; }
  const CompileReport& report() const { return report_; }
  double rate() const { return model_.rate; }
  long steps() const { return model_.steps; }

 private:
  friend Program Compile(Model&& model, const CompileOptions& options);
  Program(Model&& model) : model_(std::move(model)) {}
  Model model_;
  CompileReport report_;
};

// Compiles as described above: `model` is taken (a front end that keeps
// its model for analyses passes model.Copy()). Throws DiagramError for a
// probe pattern that names nothing.
Program Compile(Model&& model, const CompileOptions& options);
inline Program Compile(const Model& model, const CompileOptions& options) {
  return Compile(model.Copy(), options);
}

}  // namespace e2e
