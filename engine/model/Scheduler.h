// The execution order: a block whose outputs depend directly on its inputs
// (feedthrough) runs after the blocks that drive those inputs. Edges exist
// only into feedthrough blocks, so a Delay, a RigidBody or a strictly proper
// Filter breaks a loop. A cycle of feedthrough connections is an algebraic
// loop and is reported with every block and port on it. Feedthrough is
// taken output by output: only outputs something reads (a block's input, a
// probe) order a block after its drivers, so that a continuous group whose
// coupling inside reads a digital controller's output (a Sum of forces)
// makes no loop of it; a probe added later needs the order made again.
#pragma once

#include <vector>

#include "engine/model/Model.h"

namespace e2e {

class AlgebraicLoopError : public DiagramError {
 public:
  using DiagramError::DiagramError;
};

std::vector<int> ScheduleOrder(const Model& model);

}  // namespace e2e
