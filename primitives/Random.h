// Gaussian samples that are the same on every machine: the 64-bit Mersenne
// Twister is fully specified by the C++ standard, and the normal deviates are
// made here by the Box–Muller transform rather than by
// std::normal_distribution, whose algorithm differs between libraries.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace e2e {

class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed = 0) { Seed(seed); }
  void Seed(std::uint64_t seed) {
    // Spread small seeds apart (splitmix64) so seeds 0, 1, 2 give unrelated streams.
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    engine_.seed(z ^ (z >> 31));
    has_spare_ = false;
  }
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1), from 53 random bits each.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace e2e
