#include "engine/core/Arena.h"

namespace e2e {

namespace {
thread_local Arena* active_arena = nullptr;
constexpr std::size_t kChunk = std::size_t{1} << 20;
}  // namespace

void* Arena::Allocate(std::size_t size, std::size_t align) {
  align = std::max<std::size_t>(align, 16);
  auto aligned = [&](char* p) {
    return reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(p) + align - 1) &
                                   ~(std::uintptr_t{align} - 1));
  };
  size = (size + 15) & ~std::size_t{15};
  if (next_ == nullptr || aligned(next_) + size > next_ + left_) {
    const std::size_t chunk = std::max(size + align + 64, kChunk);
    chunks_.push_back(std::make_unique<char[]>(chunk));
    char* start = chunks_.back().get();
    // The first block of a chunk starts a cache line.
    next_ = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(start) + 63) &
                                    ~std::uintptr_t{63});
    left_ = chunk - (next_ - start);
  }
  char* p = aligned(next_);
  left_ -= (p - next_) + size;
  next_ = p + size;
  return p;
}

Arena::Active::Active(Arena* a) : previous(active_arena) { active_arena = a; }
Arena::Active::~Active() { active_arena = previous; }
Arena* Arena::current() { return active_arena; }

}  // namespace e2e
