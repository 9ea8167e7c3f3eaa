#include "engine/core/Lanes.h"

#include <algorithm>
#include <stdexcept>

namespace e2e {

LaneConstants::LaneConstants(const std::vector<std::vector<double>>& values, int lanes) {
  const size_t count = values.empty() ? 0 : values[0].size();
  bool same = true;
  for (const auto& v : values) {
    if (v.size() != count) throw std::logic_error("LaneConstants: lanes of different lengths");
    same = same && std::equal(v.begin(), v.end(), values[0].begin(),
                              [](double a, double b) { return a == b || (a != a && b != b); });
  }
  if (same) {
    stride_ = 0;
    data_.assign(count * kUniformWidth, 0.0);
    for (size_t i = 0; i < count; ++i)
      std::fill_n(data_.begin() + static_cast<long>(i) * kUniformWidth, kUniformWidth,
                  values[0][i]);
    return;
  }
  stride_ = lanes;
  data_.assign(count * lanes, 0.0);
  for (size_t l = 0; l < values.size(); ++l)
    for (size_t i = 0; i < count; ++i) data_[i * lanes + l] = values[l][i];
}

bool HaveAvx2() {
#if E2E_LANES_X86
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}

bool HaveFma() {
#if E2E_LANES_X86
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
#else
  return false;
#endif
}

bool HaveAvx512() {
#if E2E_LANES_X86
  static const bool yes = HaveFma() && __builtin_cpu_supports("avx512f") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  return yes;
#else
  return false;
#endif
}

}  // namespace e2e
