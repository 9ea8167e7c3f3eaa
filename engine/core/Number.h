// The number types a primitive's body (engine/core/Body.h) is written over,
// and the operations a body may use on them besides + − × ÷ and comparisons:
//
//   double           the scalar engine (exact mode)
//   lanes::VecOf<W>  W lanes of a batch at once (GCC vector extensions:
//                    the IEEE operation of each lane, as the scalar one)
//   Dual             a value and its derivative along one direction: the
//                    linearization's exact Jacobians (forward mode)
//
// A body never branches on a value (lanes differ); it selects:
// Select(c, a, b) is c ? a : b per lane, for a comparison c of the same
// type. Every function here is written once for all types, so a lane
// computes what the scalar engine computes, to the bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

// A function a body calls: inlined wherever it is used, so that in a lane
// kernel it is compiled for the kernel's instruction set (engine/core/
// LaneMath.h); a helper of a primitive's body is declared so too.
#define E2E_INLINE inline __attribute__((always_inline))

namespace e2e {

namespace lanes {

// Vectors of W doubles and of W 64-bit words. (Spelled out per width: GCC
// drops an attribute of an alias template.)
template <int W>
struct VecType;
// The `unaligned_` types are the same vectors at any address of a double
// or a word: loads and stores through them are typed (a store of doubles
// cannot change an int or a pointer, so the compiler keeps a frame's
// strides and pointers in registers across them, where a memcpy may alias
// anything).
template <>
struct VecType<4> {
  typedef double type __attribute__((vector_size(4 * sizeof(double))));
  typedef std::uint64_t words __attribute__((vector_size(4 * sizeof(std::uint64_t))));
  typedef double unaligned_type __attribute__((vector_size(4 * sizeof(double)), aligned(8)));
  typedef std::uint64_t unaligned_words
      __attribute__((vector_size(4 * sizeof(std::uint64_t)), aligned(8)));
};
template <>
struct VecType<8> {
  typedef double type __attribute__((vector_size(8 * sizeof(double))));
  typedef std::uint64_t words __attribute__((vector_size(8 * sizeof(std::uint64_t))));
  typedef double unaligned_type __attribute__((vector_size(8 * sizeof(double)), aligned(8)));
  typedef std::uint64_t unaligned_words
      __attribute__((vector_size(8 * sizeof(std::uint64_t)), aligned(8)));
};
template <int W>
using VecOf = typename VecType<W>::type;
template <int W>
using WordsOf = typename VecType<W>::words;

// A vector of doubles or of words at p (any address of its element type),
// and a store there.
template <class T, class P>
E2E_INLINE T LoadAt(const P* p) {
  constexpr int w = sizeof(T) / sizeof(P);
  if constexpr (std::is_same_v<P, double>) {
    return *reinterpret_cast<const typename VecType<w>::unaligned_type*>(p);
  } else {
    return *reinterpret_cast<const typename VecType<w>::unaligned_words*>(p);
  }
}
template <class T, class P>
E2E_INLINE void StoreAt(P* p, T v) {
  constexpr int w = sizeof(T) / sizeof(P);
  if constexpr (std::is_same_v<P, double>) {
    *reinterpret_cast<typename VecType<w>::unaligned_type*>(p) = v;
  } else {
    *reinterpret_cast<typename VecType<w>::unaligned_words*>(p) = v;
  }
}

}  // namespace lanes

// A value with its derivative along one direction.
struct Dual {
  double v = 0, d = 0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: a constant, derivative 0
  Dual(double value, double derivative) : v(value), d(derivative) {}
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual operator+(Dual a, double b) { return {a.v + b, a.d}; }
inline Dual operator+(double a, Dual b) { return {a + b.v, b.d}; }
inline Dual operator-(Dual a, double b) { return {a.v - b, a.d}; }
inline Dual operator-(double a, Dual b) { return {a - b.v, -b.d}; }
inline Dual operator*(Dual a, double b) { return {a.v * b, a.d * b}; }
inline Dual operator*(double a, Dual b) { return {a * b.v, a * b.d}; }
inline Dual operator/(Dual a, double b) { return {a.v / b, a.d / b}; }
inline Dual& operator+=(Dual& a, Dual b) { return a = a + b; }
inline Dual& operator-=(Dual& a, Dual b) { return a = a - b; }
inline Dual& operator*=(Dual& a, Dual b) { return a = a * b; }
inline bool operator<(Dual a, Dual b) { return a.v < b.v; }
inline bool operator>(Dual a, Dual b) { return a.v > b.v; }
inline bool operator<=(Dual a, Dual b) { return a.v <= b.v; }
inline bool operator>=(Dual a, Dual b) { return a.v >= b.v; }
inline bool operator==(Dual a, Dual b) { return a.v == b.v; }
inline bool operator!=(Dual a, Dual b) { return a.v != b.v; }

// c ? a : b, per lane.
template <class C, class T>
E2E_INLINE T Select(C c, T a, T b) {
  return c ? a : b;
}

// Whether a comparison holds in every lane, in some lane.
E2E_INLINE bool All(bool c) { return c; }
E2E_INLINE bool Any(bool c) { return c; }
// (For vectors of 4 and 8, the lanes folded by halves — three shuffles
// and three operations — rather than a test and a branch per lane.)
template <class M>
E2E_INLINE M FoldLanes(M m, bool with_and) {
  constexpr int n = sizeof m / sizeof m[0];
  auto op = [with_and](M a, M b) { return with_and ? (a & b) : (a | b); };
  if constexpr (n == 8) {
    m = op(m, __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3));
    m = op(m, __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5));
    return op(m, __builtin_shufflevector(m, m, 1, 0, 3, 2, 5, 4, 7, 6));
  } else {
    static_assert(n == 4, "masks of 4 or 8 lanes");
    m = op(m, __builtin_shufflevector(m, m, 2, 3, 0, 1));
    return op(m, __builtin_shufflevector(m, m, 1, 0, 3, 2));
  }
}
template <class M>
E2E_INLINE bool All(M m) {
  return FoldLanes(m, true)[0] != 0;
}
template <class M>
E2E_INLINE bool Any(M m) {
  return FoldLanes(m, false)[0] != 0;
}

template <class T>
E2E_INLINE T Min(T a, T b) {
  return Select(b < a, b, a);
}
template <class T>
E2E_INLINE T Max(T a, T b) {
  return Select(a < b, b, a);
}
// y clamped to [lo, hi].
template <class T>
E2E_INLINE T Clamp(T y, T lo, T hi) {
  return Select(y < lo, lo, Select(hi < y, hi, y));
}
// A limit as filter modules and integrators apply it: y clamped to ±limit,
// or y when limit is 0.
template <class T, class K>
E2E_INLINE T LimitOf(T y, K limit) {
  const T hi = limit - T{}, lo = -hi;  // limit − 0 is limit: no operation
  return Select(limit > 0, Select(y < lo, lo, Select(hi < y, hi, y)), y);
}
template <class T>
E2E_INLINE T Abs(T a) {
  return Select(a < T{}, -a, a);
}

// Functions of one value: the scalar function per lane (the same bits as
// the scalar engine), and the chain rule for a Dual.
#define E2E_NUMBER_FUNCTION(Name, f, derivative)                          \
  inline double Name(double a) { return f(a); }                           \
  inline Dual Name(Dual a) { return {f(a.v), (derivative)*a.d}; }         \
  template <class V>                                                      \
  E2E_INLINE V Name(V a) {                                                \
    for (int i = 0; i < int(sizeof a / sizeof a[0]); ++i) a[i] = f(a[i]); \
    return a;                                                             \
  }
E2E_NUMBER_FUNCTION(Sqrt, std::sqrt, 0.5 / std::sqrt(a.v))
E2E_NUMBER_FUNCTION(Sin, std::sin, std::cos(a.v))
E2E_NUMBER_FUNCTION(Cos, std::cos, -std::sin(a.v))
E2E_NUMBER_FUNCTION(Exp, std::exp, std::exp(a.v))
E2E_NUMBER_FUNCTION(Log, std::log, 1 / a.v)
E2E_NUMBER_FUNCTION(Floor, std::floor, 0.0)
E2E_NUMBER_FUNCTION(Ceil, std::ceil, 0.0)
// A phase reduced to [−π, π] (std::remainder by 2π, exact).
inline double RemainderTwoPi(double a) { return std::remainder(a, 2 * M_PI); }
E2E_NUMBER_FUNCTION(WrapPhase, RemainderTwoPi, 1.0)
#undef E2E_NUMBER_FUNCTION

// Bits: a double's 64 bits as a word and back (scalar or lanes).
// (A Dual's bits are its value's; from bits, a constant.)
template <class U, class T>
E2E_INLINE U BitsOf(T x) {
  static_assert(sizeof(U) == sizeof(T));
  U u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
template <class U>
E2E_INLINE U BitsOf(Dual x) {
  return BitsOf<U>(x.v);
}
template <class T, class U>
E2E_INLINE T FromBits(U u) {
  if constexpr (std::is_same_v<T, Dual>) {
    return Dual(FromBits<double>(u));
  } else {
    static_assert(sizeof(U) == sizeof(T));
    T x;
    std::memcpy(&x, &u, sizeof x);
    return x;
  }
}

// A word below 2^53 as a double, exactly: its two halves through the
// exponent of 2^52 (the same operations for a scalar and for lanes).
template <class T, class U>
E2E_INLINE T WordToDouble(U v) {
  const U magic = U{} + 0x4330000000000000ull;  // the bits of 2^52
  const T two52 = T{} + 4503599627370496.0;
  const T lo = FromBits<T>((v & 0xffffffffull) | magic) - two52;
  const T hi = FromBits<T>((v >> 32) | magic) - two52;
  return hi * 4294967296.0 + lo;
}

}  // namespace e2e
