// Load-time fusion of linear blocks, for running.
//
// Fusion knows no primitive: it reads what engine/compile/Capabilities.h
// derives from blocks' declarations and bodies — a memoryless linear map
// (MatrixForm), a constant output (ConstantValue) — and makes the
// FusedMatrix blocks of engine/compile/Fused.h.
//
// Blocks with a MatrixForm (Gain, Sum, Matrix) are maps out = M·in. Where a diagram chains them
// (OSEM sensors → input matrix; output matrix → coils → force sums), the
// chain is folded into one matrix, so a step makes one call and one small
// matrix product instead of several:
//   - columns fed by an unconnected input or a Constant 0 are dropped;
//   - rows nobody reads (no consumer, no probe) are dropped, and a block
//     with none left is removed;
//   - a block whose every row passes one input through unchanged is
//     bypassed: its consumers read that input's driver;
//   - a block whose outputs all feed one other linear block is multiplied
//     into it;
// Blocks are fused only with blocks of their own rate (the same period:
// the same sample hits), and what they become keeps that rate; a
// pass-through at a rate of its own is bypassed only where that changes
// nothing its readers see (its input made at its rate, or every reader at
// its rate and no probe). Probed signals are never fused away. The result differs from the unfused
// diagram only by rounding (products regrouped). Used by `run`; analyses
// work on the diagram as drawn, whose ports they address by name.
#pragma once

#include "engine/model/Model.h"

namespace e2e {

// Returns the number of blocks removed; reschedules the model.
int FuseLinearBlocks(Model& model);

}  // namespace e2e
