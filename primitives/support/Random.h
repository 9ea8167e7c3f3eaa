// Gaussian samples that are the same on every machine, from a generator
// whose whole state is six 64-bit words, so that it lives in a run's
// discrete state (engine/core/Block.h: words) and a run can be saved and
// restored bit for bit.
//
// Uniform bits: xoshiro256** (Blackman and Vigna), seeded through splitmix64
// so that seeds 0, 1, 2 give unrelated streams. Normal deviates: the
// Box–Muller transform, written here rather than std::normal_distribution,
// whose algorithm differs between libraries; each pair of uniforms gives
// two deviates, the second kept as the spare.
//
// Words: s0 s1 s2 s3 (the generator), the spare's bits, whether there is one.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/core/Number.h"

namespace e2e {

constexpr int kGaussianWords = 6;

inline std::uint64_t SplitMix64(std::uint64_t& z) {
  std::uint64_t r = (z += 0x9E3779B97F4A7C15ull);
  r = (r ^ (r >> 30)) * 0xBF58476D1CE4E5B9ull;
  r = (r ^ (r >> 27)) * 0x94D049BB133111EBull;
  return r ^ (r >> 31);
}

inline void SeedGaussian(std::uint64_t* w, std::uint64_t seed) {
  std::uint64_t z = seed;
  for (int i = 0; i < 4; ++i) w[i] = SplitMix64(z);
  w[4] = w[5] = 0;
}

// xoshiro256** on the words s[0..3]: one generator (U a word) or one per
// lane (U a vector of words); returns the next 64 bits of each.
template <class U>
E2E_INLINE U NextBitsOf(U* s) {
  auto rotl = [](U x, int k) { return (x << k) | (x >> (64 - k)); };
  const U result = rotl(s[1] * 5, 7) * 9;
  const U t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

// The Box–Muller transform's functions, written with + − × ÷ only, so that
// lanes compute them as vectors and to the bit of the scalar engine (and
// of every machine; a library's log, sin and cos differ by an ulp between
// versions). Both are within a few ulp of the true values.
//
// ln x for x in [2^-53, 1]: x = 2^e·m with m in [√2/2, √2]; with
// s = (m − 1)/(m + 1), ln m = 2·atanh s = 2s·(1 + s²/3 + s⁴/5 + …), |s| ≤
// 0.172, the series to s^24 (the next term below 1e-18 of the sum); e·ln 2
// in two parts, the first exact for |e| < 2^20.
template <class T, class U>
E2E_INLINE T LogOfUniform(T x) {
  const U bits = BitsOf<U>(x);
  T e = WordToDouble<T>(bits >> 52) - 1023.0;
  T m = FromBits<T>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
  const auto big = m > 1.4142135623730951;
  m = Select(big, m * 0.5, m);
  e = Select(big, e + 1.0, e);
  const T f = m - 1.0;
  const T s = f / (f + 2.0);
  const T z = s * s;
  T p = T{} + 1.0 / 25;
  for (int k = 11; k >= 1; --k) p = p * z + 1.0 / (2 * k + 1);
  const T two_s = s + s;
  return e * 0x1.62e42feep-1 + (two_s + (two_s * z * p + e * 1.9082149292705877e-10));
}

// sin and cos of 2π·b·2^-53 for a 53-bit integer b: the nearest quarter
// turn q taken off exactly, the rest a (|a| ≤ π/4) by the Taylor series to
// a^19 and a^20 (the next terms below 1e-19), turned by q.
template <class T, class U>
E2E_INLINE void SinCosOfTurn(U b, T* sine, T* cosine) {
  const U half_quarter = U{} + (1ull << 50);
  const U q = (b + half_quarter) >> 51;
  const T r = (WordToDouble<T>(b - (q << 51) + half_quarter) - 1125899906842624.0) * 0x1.0p-53;
  const T a = r * 6.283185307179586;
  const T a2 = a * a;
  // 1/n!, exact integers below 2^53 · 2^k, so each constant is rounded once.
  constexpr double kInverseFactorial[21] = {1.0,
                                            1.0,
                                            1.0 / 2,
                                            1.0 / 6,
                                            1.0 / 24,
                                            1.0 / 120,
                                            1.0 / 720,
                                            1.0 / 5040,
                                            1.0 / 40320,
                                            1.0 / 362880,
                                            1.0 / 3628800,
                                            1.0 / 39916800,
                                            1.0 / 479001600,
                                            1.0 / 6227020800.0,
                                            1.0 / 87178291200.0,
                                            1.0 / 1307674368000.0,
                                            1.0 / 20922789888000.0,
                                            1.0 / 355687428096000.0,
                                            1.0 / 6402373705728000.0,
                                            1.0 / 121645100408832000.0,
                                            1.0 / 2432902008176640000.0};
  T ps = T{} - kInverseFactorial[19], pc = T{} + kInverseFactorial[20];
  for (int k = 8; k >= 0; --k)
    ps = ps * a2 + ((k % 2) ? -kInverseFactorial[2 * k + 1] : kInverseFactorial[2 * k + 1]);
  for (int k = 9; k >= 0; --k)
    pc = pc * a2 + ((k % 2) ? -kInverseFactorial[2 * k] : kInverseFactorial[2 * k]);
  const T s = a * ps, c = pc;
  const U k = q & 3ull;
  const auto swap = (k & 1ull) != 0ull;
  const T sn = Select(swap, c, s), cs = Select(swap, s, c);
  *sine = Select((k & 2ull) != 0ull, -sn, sn);
  *cosine = Select(((k + 1ull) & 2ull) != 0ull, -cs, cs);
}

// The next deviate of six words (Words: get(i), set(i, v) of a U), for one
// generator or for lanes, each lane with its own words. Lanes that hold a
// spare return it and keep their generator as it is.
template <class T, class U, class Words>
E2E_INLINE T NextGaussianOf(const Words& w) {
  const U flag = w.get(5), spare_bits = w.get(4);
  const auto has = flag != 0ull;
  if (All(has)) {
    w.set(5, U{});
    return FromBits<T>(spare_bits);
  }
  U s[4] = {w.get(0), w.get(1), w.get(2), w.get(3)};
  const U b1 = NextBitsOf(s) >> 11, b2 = NextBitsOf(s) >> 11;
  // u1 in (0, 1], from 53 random bits; the angle from 53 more.
  const T u1 = (WordToDouble<T>(b1) + 1.0) * 0x1.0p-53;
  const T r = Sqrt(-2.0 * LogOfUniform<T, U>(u1));
  T sine, cosine;
  SinCosOfTurn<T, U>(b2, &sine, &cosine);
  const T spare = r * sine, sample = r * cosine;
  if (Any(has)) {
    for (int i = 0; i < 4; ++i) w.set(i, Select(has, w.get(i), s[i]));
    w.set(4, Select(has, spare_bits, BitsOf<U>(spare)));
    w.set(5, Select(has, U{}, U(U{} + 1ull)));
    return Select(has, FromBits<T>(spare_bits), sample);
  }
  for (int i = 0; i < 4; ++i) w.set(i, s[i]);
  w.set(4, BitsOf<U>(spare));
  w.set(5, U(U{} + 1ull));
  return sample;
}

// Six words in memory, one after another.
struct WordArray {
  std::uint64_t* w;
  std::uint64_t get(int i) const { return w[i]; }
  void set(int i, std::uint64_t v) const { w[i] = v; }
};

// The words of an evaluation (engine/core/Body.h) from `first` on.
template <class E>
struct WordsOf {
  const E& e;
  int first;
  E2E_INLINE typename E::U get(int i) const { return e.word(first + i); }
  E2E_INLINE void set(int i, typename E::U v) const { e.set_word(first + i, v); }
};

inline double NextGaussian(std::uint64_t* w) {
  return NextGaussianOf<double, std::uint64_t>(WordArray{w});
}

// The same generator holding its own words, for code outside a run.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed = 0) { Seed(seed); }
  void Seed(std::uint64_t seed) { SeedGaussian(words_, seed); }
  double Next() { return NextGaussian(words_); }

 private:
  std::uint64_t words_[kGaussianWords];
};

}  // namespace e2e
