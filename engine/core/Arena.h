// Memory for a run plan: its blocks, their frames and their constants in
// one run of memory, in execution order, so that a step reads them front to
// back (engine/compile/Plan.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

namespace e2e {

// Bump allocation in 1 MiB chunks, 16-byte aligned (what Eigen's fixed-size
// members need); freed all at once with the arena. While an Arena is active
// on a thread (Arena::Active), ArenaArrays copied on that thread place their
// elements in it.
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  void* Allocate(std::size_t size, std::size_t align = 16);

  struct Active {
    explicit Active(Arena* a);
    ~Active();
    Arena* previous;
  };
  static Arena* current();

 private:
  std::vector<std::unique_ptr<char[]>> chunks_;
  char* next_ = nullptr;
  std::size_t left_ = 0;
};

// Constants of a block whose size is known only at run time (matrices,
// filter sections). A copy made while an Arena is active (as the plan copies
// its blocks) is placed in it, right after the block; otherwise on the heap.
// For trivially copyable T.
template <class T>
class ArenaArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  ArenaArray() = default;
  explicit ArenaArray(const std::vector<T>& v) { Assign(v.data(), v.size()); }
  ArenaArray(const ArenaArray& other) { Assign(other.data_, other.size_); }
  ArenaArray& operator=(const ArenaArray&) = delete;
  ~ArenaArray() {
    if (heap_) delete[] data_;
  }
  // New contents (a block's constructor that computes them).
  void Reset(const std::vector<T>& v) {
    if (heap_) delete[] data_;
    data_ = nullptr;
    heap_ = false;
    Assign(v.data(), v.size());
  }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  void Assign(const T* first, std::size_t n) {
    size_ = static_cast<std::uint32_t>(n);
    if (n == 0) return;
    if (Arena* a = Arena::current()) {
      data_ = static_cast<T*>(a->Allocate(n * sizeof(T), alignof(T)));
    } else {
      data_ = new T[n];
      heap_ = true;
    }
    std::copy(first, first + n, data_);
  }
  T* data_ = nullptr;
  std::uint32_t size_ = 0;
  bool heap_ = false;
};

}  // namespace e2e
