// Counts heap allocations in a benchmark binary (replaces global new).
#pragma once

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace e2e::bench {
inline std::atomic<long> allocations{0};
inline std::atomic<long> bytes{0};  // live heap bytes
}  // namespace e2e::bench

inline void* CountedAlloc(std::size_t n) {
  e2e::bench::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) {
    e2e::bench::bytes.fetch_add(static_cast<long>(malloc_usable_size(p)),
                                std::memory_order_relaxed);
    return p;
  }
  throw std::bad_alloc();
}
inline void CountedFree(void* p) {
  if (p)
    e2e::bench::bytes.fetch_sub(static_cast<long>(malloc_usable_size(p)),
                                std::memory_order_relaxed);
  std::free(p);
}
void* operator new(std::size_t n) { return CountedAlloc(n); }
void* operator new[](std::size_t n) { return CountedAlloc(n); }
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t) noexcept { CountedFree(p); }
