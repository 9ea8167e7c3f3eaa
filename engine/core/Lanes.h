// Lanes: K copies of one block stepped at once (engine/compile/Batch.h).
//
// A primitive's body (engine/core/Body.h) gives a LaneKernel for a list of
// blocks of its type with one structure (any parameter values).
// The kernel keeps their constants as structure of arrays and steps a run
// of lanes in groups of kLaneGroup, each group one pass over the lanes'
// values side by side, so the compiler makes one SIMD instruction of the
// same operation on 4 (AVX2) or 2 (SSE2) lanes.
//
// Values during a run, for lanes [0, n) of a call (n a multiple of
// kLaneGroup; the pointers already placed at the call's first lane):
//
//   in[i]     input i of lane l at in[i][l]; kOpenLanes: 0 in every lane
//             (nothing drives it), and the kernel may skip its terms
//   out       output j of lane l at out[j·stride + l]
//   x         state s of lane l at x[s·stride_x + l]
//   scratch   scratch s of lane l at scratch[s·stride_scratch + l]
//   words     lane l's words, one lane after another (words + l·count):
//             random generators stay scalar per lane; or, for a kernel
//             whose WordsByRow(), as rows: word i of lane l at
//             words[i·stride_x + l] (vector generators)
//   first_lane  the call's first lane in the batch, where a kernel's
//             per-lane constants start (LaneConstants::For)
//
// Exact arithmetic (LaneOptions::fma false): each lane computes what the
// block's own Output and Update compute, the same operations in the same
// order, so a batch gives the scalar engine's numbers (equal as numbers: a
// skipped term b·0 can only change the sign of a zero). With fma, a·b + c
// is one rounding (fused multiply-add) where the hardware has it: each
// such sum differs from the exact mode by at most half an ulp per term.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <vector>

#include "engine/core/Block.h"

namespace e2e {

constexpr int kLaneGroup = 8;

// Where the inputs nothing drives point: zeros for the lanes of any call
// (a call runs at most kMaxCallLanes), so that reading an input is one
// load whether or not anything drives it.
constexpr int kMaxCallLanes = 256;
alignas(64) inline constexpr double kOpenLanes[kMaxCallLanes] = {};

struct LaneOptions {
  bool fma = false;  // fused multiply-adds (and vector random numbers): not bit for bit
  // With fma, on a machine with AVX-512: vectors of 8 lanes (else 4). The
  // same operations per lane either way.
  bool wide = true;
  // Per output of the blocks: whether anything reads it (a block, a probe)
  // in any lane; empty: all are. A kernel may leave an unread output unwritten.
  std::vector<bool> read;
  bool Read(int output) const { return read.empty() || read[output]; }
};

struct LaneFrame {
  const double* const* in;
  double* out;
  int stride;  // of out
  double* x;
  double* scratch;
  int stride_x;  // of x (and of words kept as rows)
  std::uint64_t* words;
  int first_lane;      // the batch's lane at index 0 of the pointers above
  int stride_scratch;  // of scratch
};

class LaneKernel {
 public:
  virtual ~LaneKernel() = default;
  // lanes [0, n) of the frame; n % kLaneGroup == 0. Lanes past the batch's
  // last (padding) have zero constants and may compute anything finite.
  virtual void Output(const LaneFrame& f, int n, Tick tick) const = 0;
  virtual void Update(const LaneFrame&, int, Tick) const {}
  virtual void OutputAndUpdate(const LaneFrame& f, int n, Tick tick) const {
    Output(f, n, tick);
    Update(f, n, tick);
  }
  // Whether the kernel draws random numbers per lane from words (it then
  // runs only real lanes: words of padding lanes are not there).
  virtual bool Random() const { return false; }
  // Whether it keeps its words as rows (see LaneFrame above).
  virtual bool WordsByRow() const { return false; }
};

// Memory on 64-byte cache lines (vectors of 8 doubles load from one line).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}  // NOLINT: rebinding
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const {
    return false;
  }
};

// Constants per lane, structure of arrays: value i of lane l at
// data[i·stride + l]; or, when every lane has the same values, once per
// vector lane (stride 0): value i at data[i·kUniformWidth + w] for every
// w < kUniformWidth, so that a step loads a constant as a vector (folded
// into the operation that uses it) rather than loading and broadcasting
// it (measured: the filters' constants took two instructions each).
class LaneConstants {
 public:
  static constexpr int kUniformWidth = 8;  // the widest vector (AVX-512)
  LaneConstants() = default;
  // values[l] is lane l's list; all of one length. `lanes` ≥ values.size(),
  // a multiple of kLaneGroup; padding lanes get zeros.
  LaneConstants(const std::vector<std::vector<double>>& values, int lanes);
  bool uniform() const { return stride_ == 0; }
  // The constants from the call's first lane on.
  const double* For(const LaneFrame& f) const {
    return data_.data() + (stride_ == 0 ? 0 : f.first_lane);
  }
  int stride() const { return stride_; }

 private:
  std::vector<double, CacheLineAllocator<double>> data_;
  int stride_ = 0;
};

// How kernels pick their instruction set: AVX2 (and FMA) when the machine
// has them, else the compiler's baseline (SSE2 on x86-64).
bool HaveAvx2();
bool HaveFma();
bool HaveAvx512();  // F, DQ and VL

}  // namespace e2e

// Functions compiled for AVX2, or AVX2 with FMA, within a generic build; a
// kernel's body is a template forced inline into each of them.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define E2E_LANES_X86 1
#define E2E_TARGET_AVX2 __attribute__((target("avx2")))
#define E2E_TARGET_FMA __attribute__((target("avx2,fma")))
#define E2E_TARGET_AVX512 __attribute__((target("avx2,fma,avx512f,avx512dq,avx512vl")))
#else
#define E2E_LANES_X86 0
#define E2E_TARGET_AVX2
#define E2E_TARGET_FMA
#define E2E_TARGET_AVX512
#endif
#define E2E_LANE_INLINE inline __attribute__((always_inline))
#define E2E_LANE_FLATTEN __attribute__((flatten))
#define E2E_LANE_INLINE_LAMBDA __attribute__((always_inline))
