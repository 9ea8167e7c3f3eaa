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
// the IEEE operation of the scalar code: exact. (In the functions compiled
// for FMA — the kFma instantiations, E2E_TARGET_FMA and E2E_TARGET_AVX512 —
// the compiler contracts every a·b ± c into one fused multiply-add,
// -ffp-contract=fast; the exact ones are compiled for targets without
// FMA, as the scalar engine is, so they keep two roundings.)
using V = VecOf<G>;
static_assert(sizeof(VecOf<G>) == G * sizeof(double) &&
              sizeof(VecOf<kWide>) == kWide * sizeof(double));
static_assert(kWide <= LaneConstants::kUniformWidth, "a uniform constant fills a vector");

template <class T = V>
E2E_LANE_INLINE T Load(const double* p) {
  return LoadAt<T>(p);
}
template <class T>
E2E_LANE_INLINE void Store(double* p, T v) {
  StoreAt(p, v);
}
// Constant i of the group starting at lane l: the same in every lane
// (kUniform: stored once per vector lane, LaneConstants) or per lane.
template <bool kUniform, class T = V>
E2E_LANE_INLINE T At(const double* data, int stride, int i, int l) {
  if constexpr (kUniform) {
    return Load<T>(data + i * LaneConstants::kUniformWidth);
  } else {
    return Load<T>(data + i * stride + l);
  }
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
