#include "engine/Block.h"

#include <algorithm>

namespace e2e {

bool Block::HasFeedthrough() const {
  return std::any_of(outputs_.begin(), outputs_.end(),
                     [](const PortSpec& p) { return p.feedthrough; });
}

void Block::InitialState(double* x) const { std::fill(x, x + state_names_.size(), 0.0); }

void Block::Update(const double* const*, double*, Tick) {}

void Block::AddInput(std::string name, std::string unit) {
  inputs_.push_back({std::move(name), std::move(unit), false});
}

void Block::AddOutput(std::string name, std::string unit, bool feedthrough) {
  outputs_.push_back({std::move(name), std::move(unit), feedthrough});
}

void Block::AddState(std::string name) { state_names_.push_back(std::move(name)); }

}  // namespace e2e
