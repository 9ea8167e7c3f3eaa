// What the passes that put several blocks into one (continuous groups,
// engine/model/Continuous.h; optical networks, engine/model/Optics.h) share:
// where each member's ports went, and the model rebuilt around the new
// blocks.
#pragma once

#include <string>
#include <vector>

#include "engine/model/Model.h"

namespace e2e {

// Where block b's outputs, inputs and states went: the new block (an index
// into the blocks made, or −1: the block stays) and its first row there.
struct Placement {
  int group = -1, y = 0, u = 0, x = 0;
};

// The model's blocks with the members replaced by the blocks made (each
// where its first member was), every driver, probe and box port remapped.
void ReplaceBlocks(Model& m, const std::vector<Placement>& place, std::vector<FlatBlock> made);

// The innermost box instance that holds both dotted paths ("" for the top
// level).
std::string CommonBox(const std::string& a, const std::string& b);

}  // namespace e2e
