#include "engine/Block.h"

#include <algorithm>
#include <filesystem>

namespace e2e {

std::string BuildContext::Resolve(const std::string& name) const {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : std::filesystem::path(dir) / p).string();
}

Block::Block() : meta_(std::make_unique<Meta>()) {}
Block::Block(const Block& other) : meta_(std::make_unique<Meta>(*other.meta_)) {}
Block::~Block() = default;

bool Block::HasFeedthrough() const {
  return std::any_of(meta_->outputs.begin(), meta_->outputs.end(),
                     [](const PortSpec& p) { return p.feedthrough; });
}

void Block::InitialState(double* x) const { std::fill(x, x + meta_->state_names.size(), 0.0); }

void Block::Update(const double* const*, double*, Tick) {}

void Block::AddInput(std::string name, std::string unit) {
  meta_->inputs.push_back({std::move(name), std::move(unit), false});
}

void Block::AddOutput(std::string name, std::string unit, bool feedthrough) {
  meta_->outputs.push_back({std::move(name), std::move(unit), feedthrough});
}

void Block::AddState(std::string name) { meta_->state_names.push_back(std::move(name)); }

}  // namespace e2e
