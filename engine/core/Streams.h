// Which random stream each block draws.
//
// A block that draws random numbers (WhiteNoise, SeismicNoise) seeds its
// generator at the start of every run from Frame::stream, a 64-bit value the
// run derives from the run's seed and the block's dotted path, and mixes in
// the block's own `seed` parameter:
//
//   stream  = H(kDomain, seed, path)          one per block and run
//   initial = H(stream, own seed)             what seeds the generator
//
// H is a hash-based seed sequence: each 64-bit word is absorbed by
// h ← fmix64(h ⊕ w) + φ (fmix64 is MurmurHash3's finalizer, a bijection with
// full avalanche; φ = 2^64/golden ratio), the path 8 bytes at a time and
// then its length. Every absorbing step is a bijection of h for a fixed
// word, so two inputs that differ anywhere give seeds that collide only by
// chance (2^-64), and a seed is a function of its own block's path alone:
// adding, removing or renaming other blocks changes no other stream, two
// instances of one box draw different streams, and seeds 0, 1, 2 … of a
// run are unrelated (before, --seed was added to each block's seed, so
// --seed 1's first source repeated --seed 0's second).
//
// A sweep (docs/sweeps.md) runs realization j of its `--seeds N` with run
// seed base + j: `e2esim run --seed base+j` reproduces any of its members.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>

namespace e2e {

class SeedHash {
 public:
  explicit SeedHash(std::uint64_t domain = 0x6a09e667f3bcc908ull) : h_(domain) {}
  SeedHash& Add(std::uint64_t w) {
    h_ = Fmix(h_ ^ w) + 0x9E3779B97F4A7C15ull;
    return *this;
  }
  SeedHash& Add(std::string_view text) {
    for (size_t i = 0; i < text.size(); i += 8) {
      std::uint64_t w = 0;
      for (size_t j = 0; j < 8 && i + j < text.size(); ++j)
        w |= std::uint64_t{static_cast<unsigned char>(text[i + j])} << (8 * j);
      Add(w);
    }
    return Add(static_cast<std::uint64_t>(text.size()));
  }
  std::uint64_t value() const { return Fmix(h_); }

  static std::uint64_t Fmix(std::uint64_t h) {
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return h;
  }

 private:
  std::uint64_t h_;
};

// The run's stream for the block at `path`.
inline std::uint64_t BlockStream(std::uint64_t run_seed, std::string_view path) {
  return SeedHash().Add(run_seed).Add(path).value();
}

// What seeds a block's generator: its stream and its own seed parameter.
inline std::uint64_t GeneratorSeed(std::uint64_t stream, std::uint64_t own_seed) {
  return SeedHash(stream).Add(own_seed).value();
}

}  // namespace e2e
