#include "engine/Block.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>

namespace e2e {

std::string BuildContext::Resolve(const std::string& name) const {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : std::filesystem::path(dir) / p).string();
}

namespace {
thread_local BlockArena* active_arena = nullptr;
constexpr std::size_t kHeader = 16;  // keeps the object 16-byte aligned
}  // namespace

void* BlockArena::Allocate(std::size_t size) {
  size = (size + 63) & ~std::size_t{63};  // whole cache lines
  if (size > left_) {
    const std::size_t chunk = std::max<std::size_t>(size + 64, 1 << 20);
    chunks_.push_back(std::make_unique<char[]>(chunk));
    const auto start = reinterpret_cast<std::uintptr_t>(chunks_.back().get());
    next_ = reinterpret_cast<char*>((start + 63) & ~std::uintptr_t{63});
    left_ = chunk - (next_ - chunks_.back().get());
  }
  void* p = next_;
  next_ += size;
  left_ -= size;
  return p;
}

BlockArena::Active::Active(BlockArena* a) : previous(active_arena) { active_arena = a; }
BlockArena::Active::~Active() { active_arena = previous; }
BlockArena* BlockArena::current() { return active_arena; }

void* Block::operator new(std::size_t size) {
  char* p = active_arena ? static_cast<char*>(active_arena->Allocate(size + kHeader))
                         : static_cast<char*>(::operator new(size + kHeader));
  *reinterpret_cast<bool*>(p) = active_arena != nullptr;
  return p + kHeader;
}

void Block::operator delete(void* p) {
  if (!p) return;
  char* base = static_cast<char*>(p) - kHeader;
  if (!*reinterpret_cast<bool*>(base)) ::operator delete(base);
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
