// Counts heap allocations in a benchmark binary (replaces global new).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace e2e::bench {
inline std::atomic<long> allocations{0};
}

inline void* CountedAlloc(std::size_t n) {
  e2e::bench::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n) { return CountedAlloc(n); }
void* operator new[](std::size_t n) { return CountedAlloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
