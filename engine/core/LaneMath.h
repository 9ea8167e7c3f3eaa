// The arithmetic of lane kernels (engine/core/Lanes.h): loops over a
// group of kLaneGroup lanes that the compiler turns into SIMD instructions,
// in the two modes — exact (the scalar engine's operations in its order)
// and fused multiply-add — and the choice of instruction set at run time.
#pragma once

#include "engine/core/Lanes.h"
#include "engine/core/Number.h"

// The vectors below never cross a call (every function is forced inline),
// so GCC's note that their calling convention depends on the target is
// moot (silenced with -Wno-psabi in CMakeLists.txt).

namespace e2e::lanes {

// Lanes per vector: one AVX2 register (two SSE2 registers); kLaneGroup is
// a multiple. The fast kernels on a machine with AVX-512 take vectors of
// 8 (kWide), one register each.
constexpr int G = 4;
constexpr int kWide = 8;
static_assert(kLaneGroup % G == 0 && kLaneGroup % kWide == 0, "groups of whole vectors");

// A vector of W lanes (engine/core/Number.h): GCC's vector extension, which
// the compiler lowers to the target's registers. Each lane's operation is
// the IEEE operation of the scalar code: exact (see Madd for fused
// multiply-adds).
using V = VecOf<G>;
static_assert(sizeof(VecOf<G>) == G * sizeof(double) &&
              sizeof(VecOf<kWide>) == kWide * sizeof(double));

template <class T = V>
E2E_LANE_INLINE T Load(const double* p) {
  T v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
E2E_LANE_INLINE void Store(double* p, T v) {
  __builtin_memcpy(p, &v, sizeof v);
}
template <class T = V>
E2E_LANE_INLINE T Splat(double x) {
  return T{} + x;
}

// Constant i of the group starting at lane l: once for all lanes
// (kUniform) or per lane.
template <bool kUniform, class T = V>
E2E_LANE_INLINE T At(const double* data, int stride, int i, int l) {
  if constexpr (kUniform) {
    return Splat<T>(data[i]);
  } else {
    return Load<T>(data + i * stride + l);
  }
}

// a·b + c. In the functions compiled for FMA (the kFma instantiations,
// E2E_TARGET_FMA and E2E_TARGET_AVX512) the compiler contracts it, and
// every other a·b ± c of the kernel, into one fused multiply-add
// (-ffp-contract=fast, set for the project); the exact ones are compiled
// for targets without FMA (AVX2, the x86-64 baseline), as the scalar
// engine is, so they keep two roundings.
template <bool kFma, class T>
E2E_LANE_INLINE T Madd(T a, T b, T c) {
  return a * b + c;
}

// The scalar engine's limit (ApplyLimit, engine/kernels/Sections.h) per lane.
template <class T>
E2E_LANE_INLINE T Limit(T y, T limit) {
  const T lo = -limit;
  const T clamped = (y < lo) ? lo : ((limit < y) ? limit : y);
  return (limit > 0) ? clamped : y;
}

// One cascade of `count` sections for a group of lanes, as RunSections /
// RunAndCommitSections / CommitSections do for one. The sections'
// constants b0 c0 c1 d0 d1 are constants first + 5·j … first + 5·j + 4; the
// states of section j are rows 2j and 2j + 1 of x, its noted input row j of
// v (rows `stride` apart, the group at lane 0 of each, its constants at l0).
//   kOp 0: u ← the output, inputs noted in v;  kOp 2: output and states;
//   kOp 1: the states from v.
template <bool kFma, bool kUniform, int kOp, class T>
E2E_LANE_INLINE T Cascade(const double* k, int ks, int first, int count, T u, double* x, double* v,
                          int stride, int l0) {
  for (int j = 0; j < count; ++j) {
    const int c = first + 5 * j;
    double* x1 = x + (2 * j) * stride;
    double* x2 = x + (2 * j + 1) * stride;
    const T a = Load<T>(x1), b = Load<T>(x2);
    const T in = kOp == 1 ? Load<T>(v + j * stride) : u;
    if constexpr (kOp != 1) {
      u = Madd<kFma>(
          At<kUniform, T>(k, ks, c + 2, l0), b,
          Madd<kFma>(At<kUniform, T>(k, ks, c + 1, l0), a, At<kUniform, T>(k, ks, c, l0) * in));
      if constexpr (kOp == 0) Store(v + j * stride, in);
    }
    if constexpr (kOp != 0) {
      Store(x1, a + b);
      const T d0 = At<kUniform, T>(k, ks, c + 3, l0), d1 = At<kUniform, T>(k, ks, c + 4, l0);
      Store(x2, b + (in - d0 * a - d1 * b));
    }
  }
  return u;
}

// Picks K::Body<kFma, kUniform, W>(kernel, frame, n, op) for the machine:
// each compiled with everything it calls inlined (flatten), so that a
// primitive's body, written without attributes, is compiled for the target
// of the function it runs in.
// compiled for AVX-512 with vectors of 8 (fast, where the machine has it),
// AVX2 with FMA (fast), AVX2 (exact) or the baseline, the last three with
// vectors of 4.
template <class K>
struct Dispatch {
  using Fn = void (*)(const K&, const LaneFrame&, int, int, Tick);
  template <bool U>
  E2E_LANE_FLATTEN static void Base(const K& k, const LaneFrame& f, int n, int op, Tick t) {
    K::template Body<false, U, G>(k, f, n, op, t);
  }
#if E2E_LANES_X86
  template <bool U>
  E2E_TARGET_AVX2 E2E_LANE_FLATTEN static void Avx2(const K& k, const LaneFrame& f, int n, int op,
                                                    Tick t) {
    K::template Body<false, U, G>(k, f, n, op, t);
  }
  template <bool U>
  E2E_TARGET_FMA E2E_LANE_FLATTEN static void Fma(const K& k, const LaneFrame& f, int n, int op,
                                                  Tick t) {
    K::template Body<true, U, G>(k, f, n, op, t);
  }
  template <bool U>
  E2E_TARGET_AVX512 E2E_LANE_FLATTEN static void Avx512(const K& k, const LaneFrame& f, int n,
                                                        int op, Tick t) {
    K::template Body<true, U, kWide>(k, f, n, op, t);
  }
#endif
  static Fn Pick(const LaneOptions& o, bool uniform) {
    const bool fma = o.fma;
#if E2E_LANES_X86
    if (fma && o.wide && HaveAvx512()) return uniform ? &Avx512<true> : &Avx512<false>;
    if (fma && HaveFma()) return uniform ? &Fma<true> : &Fma<false>;
    if (HaveAvx2()) return uniform ? &Avx2<true> : &Avx2<false>;
#endif
    (void)fma;
    return uniform ? &Base<true> : &Base<false>;
  }
};

}  // namespace e2e::lanes
