// The storage a run owns: every value that changes while a diagram runs.
// Blocks are constants (engine/core/Block.h); a run plan binds each block's
// Frame to its places here (engine/compile/Plan.h).
#pragma once

#include <cstdint>
#include <vector>

namespace e2e {

// What a run carries from one step to the next: all of it, so a run copied
// out with Simulator::Save and put into another simulator of the same model
// with Restore continues bit for bit.
struct RunState {
  long step = 0;
  std::vector<double> x;             // continuous states, in Model order
  std::vector<std::uint64_t> words;  // discrete states (random generators)
  std::vector<double> held;          // multi-rate: every signal (slow outputs hold); else empty
};

struct Context {
  std::vector<double> signals;        // every output port, then one 0 for unconnected inputs
  std::vector<double> x;              // every state
  std::vector<std::uint64_t> words;   // every discrete state
  std::vector<double> scratch;        // values noted from Output to Update of one step
  std::vector<const double*> inputs;  // each block's input pointers, one after another
};

}  // namespace e2e
