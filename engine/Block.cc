#include "engine/Block.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <utility>

namespace e2e {

std::string BuildContext::Resolve(const std::string& name) const {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : std::filesystem::path(dir) / p).string();
}

namespace {
thread_local BlockArena* active_arena = nullptr;
constexpr std::size_t kAlign = 16;  // what Eigen's fixed-size members need
constexpr std::size_t kChunk = std::size_t{1} << 20;

// The memory of every live arena, for Block::operator delete.
std::mutex chunks_mutex;
std::vector<std::pair<const char*, const char*>>& LiveChunks() {
  static std::vector<std::pair<const char*, const char*>> chunks;
  return chunks;
}
}  // namespace

BlockArena::~BlockArena() {
  const std::lock_guard<std::mutex> lock(chunks_mutex);
  auto& live = LiveChunks();
  for (const auto& c : chunks_)
    live.erase(
        std::remove_if(live.begin(), live.end(), [&](const auto& r) { return r.first == c.get(); }),
        live.end());
}

void* BlockArena::Allocate(std::size_t size) {
  size = (size + kAlign - 1) & ~(kAlign - 1);
  if (size > left_) {
    const std::size_t chunk = std::max(size + 64, kChunk);
    chunks_.push_back(std::make_unique<char[]>(chunk));
    char* start = chunks_.back().get();
    {
      const std::lock_guard<std::mutex> lock(chunks_mutex);
      LiveChunks().emplace_back(start, start + chunk);
    }
    // The first block of a chunk starts a cache line.
    next_ = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(start) + 63) &
                                    ~std::uintptr_t{63});
    left_ = chunk - (next_ - start);
  }
  void* p = next_;
  next_ += size;
  left_ -= size;
  return p;
}

bool BlockArena::Holds(const void* p) {
  const char* c = static_cast<const char*>(p);
  const std::lock_guard<std::mutex> lock(chunks_mutex);
  for (const auto& [begin, end] : LiveChunks())
    if (c >= begin && c < end) return true;
  return false;
}

BlockArena::Active::Active(BlockArena* a) : previous(active_arena) { active_arena = a; }
BlockArena::Active::~Active() { active_arena = previous; }
BlockArena* BlockArena::current() { return active_arena; }

void* Block::operator new(std::size_t size) {
  return active_arena ? active_arena->Allocate(size) : ::operator new(size);
}

void Block::operator delete(void* p) {
  if (p && !BlockArena::Holds(p)) ::operator delete(p);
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
