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

inline std::uint64_t NextBits(std::uint64_t* s) {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

inline double NextGaussian(std::uint64_t* w) {
  double spare;
  if (w[5]) {
    w[5] = 0;
    std::memcpy(&spare, &w[4], sizeof spare);
    return spare;
  }
  // u1 in (0, 1], u2 in [0, 1), from 53 random bits each.
  const double u1 = (static_cast<double>(NextBits(w) >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(NextBits(w) >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare = r * std::sin(2.0 * M_PI * u2);
  std::memcpy(&w[4], &spare, sizeof spare);
  w[5] = 1;
  return r * std::cos(2.0 * M_PI * u2);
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
