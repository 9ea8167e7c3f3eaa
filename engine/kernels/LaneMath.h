// The arithmetic of lane kernels (engine/compile/Lanes.h): loops over a
// group of kLaneGroup lanes that the compiler turns into SIMD instructions,
// in the two modes — exact (the scalar engine's operations in its order)
// and fused multiply-add — and the choice of instruction set at run time.
#pragma once

#include "engine/compile/Lanes.h"

// The vectors below never cross a call (every function is forced inline),
// so GCC's note that their calling convention depends on the target is
// moot (silenced with -Wno-psabi in CMakeLists.txt).

namespace e2e::lanes {

// Lanes per vector: one AVX2 register (two SSE2 registers); kLaneGroup is
// a multiple.
constexpr int G = 4;
static_assert(kLaneGroup % G == 0, "groups of whole vectors");

// A vector of lanes: GCC's vector extension, which the compiler lowers to
// the target's registers. Each lane's operation is the IEEE operation of
// the scalar code: exact (see Madd for fused multiply-adds).
typedef double V __attribute__((vector_size(G * sizeof(double))));

E2E_LANE_INLINE V Load(const double* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
E2E_LANE_INLINE void Store(double* p, V v) { __builtin_memcpy(p, &v, sizeof v); }
E2E_LANE_INLINE V Splat(double x) { return V{} + x; }

// Constant i of the group starting at lane l: once for all lanes
// (kUniform) or per lane.
template <bool kUniform>
E2E_LANE_INLINE V At(const double* data, int stride, int i, int l) {
  if constexpr (kUniform) {
    return Splat(data[i]);
  } else {
    return Load(data + i * stride + l);
  }
}

// a·b + c. In the functions compiled for FMA (the kFma instantiations,
// E2E_TARGET_FMA) the compiler contracts it, and every other a·b ± c of
// the kernel, into one fused multiply-add (-ffp-contract=fast, set for the
// project); the exact ones are compiled for targets without FMA (AVX2,
// the x86-64 baseline), as the scalar engine is, so they keep two roundings.
template <bool kFma>
E2E_LANE_INLINE V Madd(V a, V b, V c) {
  return a * b + c;
}

// The scalar engine's limit (ApplyLimit, engine/kernels/Sections.h) per lane.
E2E_LANE_INLINE V Limit(V y, V limit) {
  const V lo = -limit;
  const V clamped = (y < lo) ? lo : ((limit < y) ? limit : y);
  return (limit > 0) ? clamped : y;
}

// One cascade of `count` sections for a group of lanes, as RunSections /
// RunAndCommitSections / CommitSections do for one. The sections'
// constants b0 c0 c1 d0 d1 are constants first + 5·j … first + 5·j + 4; the
// states of section j are rows 2j and 2j + 1 of x, its noted input row j of
// v (rows `stride` apart, the group at lane 0 of each, its constants at l0).
//   kOp 0: u ← the output, inputs noted in v;  kOp 2: output and states;
//   kOp 1: the states from v.
template <bool kFma, bool kUniform, int kOp>
E2E_LANE_INLINE V Cascade(const double* k, int ks, int first, int count, V u, double* x, double* v,
                          int stride, int l0) {
  for (int j = 0; j < count; ++j) {
    const int c = first + 5 * j;
    double* x1 = x + (2 * j) * stride;
    double* x2 = x + (2 * j + 1) * stride;
    const V a = Load(x1), b = Load(x2);
    const V in = kOp == 1 ? Load(v + j * stride) : u;
    if constexpr (kOp != 1) {
      u = Madd<kFma>(
          At<kUniform>(k, ks, c + 2, l0), b,
          Madd<kFma>(At<kUniform>(k, ks, c + 1, l0), a, At<kUniform>(k, ks, c, l0) * in));
      if constexpr (kOp == 0) Store(v + j * stride, in);
    }
    if constexpr (kOp != 0) {
      Store(x1, a + b);
      const V d0 = At<kUniform>(k, ks, c + 3, l0), d1 = At<kUniform>(k, ks, c + 4, l0);
      Store(x2, b + (in - d0 * a - d1 * b));
    }
  }
  return u;
}

// Picks K::Body<kFma, kUniform>(kernel, frame, n, op) for the machine:
// compiled for AVX2 with FMA (fast), AVX2 (exact) or the baseline.
template <class K>
struct Dispatch {
  using Fn = void (*)(const K&, const LaneFrame&, int, int);
  template <bool U>
  static void Base(const K& k, const LaneFrame& f, int n, int op) {
    K::template Body<false, U>(k, f, n, op);
  }
#if E2E_LANES_X86
  template <bool U>
  E2E_TARGET_AVX2 static void Avx2(const K& k, const LaneFrame& f, int n, int op) {
    K::template Body<false, U>(k, f, n, op);
  }
  template <bool U>
  E2E_TARGET_FMA static void Fma(const K& k, const LaneFrame& f, int n, int op) {
    K::template Body<true, U>(k, f, n, op);
  }
#endif
  static Fn Pick(bool fma, bool uniform) {
#if E2E_LANES_X86
    if (fma && HaveFma()) return uniform ? &Fma<true> : &Fma<false>;
    if (HaveAvx2()) return uniform ? &Avx2<true> : &Avx2<false>;
#endif
    (void)fma;
    return uniform ? &Base<true> : &Base<false>;
  }
};

}  // namespace e2e::lanes
