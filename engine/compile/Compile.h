// What a model goes through between loading and running: the one call that
// `run`, `check`, `sweep` and the Python module make, so that each runs the
// same diagram the same way.
//
//   1. probes named on the command line (or in a call) join the diagram's
//      (engine/model/Model.h, AddProbes);
//   2. linear chains and controllers are folded (engine/compile/Fuse.h);
//   3. identical box instances become batches of lanes
//      (engine/compile/Batch.h), unless batching is off.
//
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
};

struct CompileReport {
  int fused = 0;  // blocks removed by fusion
  BatchReport batches;
};

// Reads "exact", "fast" or "off"; throws std::invalid_argument otherwise.
CompileOptions::Batching ParseBatching(const std::string& text);

// Prepares `model` for a run as described above. Throws DiagramError for a
// probe pattern that names nothing.
CompileReport CompileForRun(Model& model, const CompileOptions& options);

}  // namespace e2e
