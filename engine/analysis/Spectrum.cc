#include "engine/analysis/Spectrum.h"

#include <fftw3.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace e2e {

namespace {
std::mutex planner_mutex;  // FFTW's planner is not thread-safe
}

size_t WelchSegment(size_t samples, const WelchOptions& o) {
  size_t n = o.segment;
  if (n == 0) {
    n = 16;
    while (n * 2 * 4.5 <= samples) n *= 2;  // about 8 segments at 50 % overlap
  }
  return n;
}

Spectrum WelchAsd(const std::vector<double>& x, double rate, const WelchOptions& o) {
  const size_t n = WelchSegment(x.size(), o);
  if (n < 4) throw std::invalid_argument("a segment needs at least 4 samples");
  if (n > x.size())
    throw std::invalid_argument("the segment (" + std::to_string(n) +
                                " samples) is longer than the data (" + std::to_string(x.size()) +
                                " samples)");
  if (!(o.overlap >= 0 && o.overlap < 1))
    throw std::invalid_argument("overlap must be at least 0 and below 1");
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) {
    const double p = 2 * M_PI * i / n;  // periodic windows, as for spectral estimation
    if (o.window == "hann")
      w[i] = 0.5 - 0.5 * std::cos(p);
    else if (o.window == "hamming")
      w[i] = 0.54 - 0.46 * std::cos(p);
    else if (o.window == "blackman")
      w[i] = 0.42 - 0.5 * std::cos(p) + 0.08 * std::cos(2 * p);
    else if (o.window == "rect")
      w[i] = 1;
    else
      throw std::invalid_argument("unknown window '" + o.window +
                                  "' (hann, hamming, blackman, rect)");
  }
  double w2 = 0;
  for (double v : w) w2 += v * v;
  const size_t step = std::max<size_t>(1, static_cast<size_t>(std::lround(n * (1 - o.overlap))));

  double* in = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  }
  std::vector<double> psd(n / 2 + 1, 0.0);
  size_t count = 0;
  for (size_t start = 0; start + n <= x.size(); start += step, ++count) {
    double mean = 0;
    for (size_t i = 0; i < n; ++i) mean += x[start + i];
    mean /= n;
    for (size_t i = 0; i < n; ++i) in[i] = (x[start + i] - mean) * w[i];
    fftw_execute(plan);
    for (size_t j = 0; j <= n / 2; ++j) psd[j] += out[j][0] * out[j][0] + out[j][1] * out[j][1];
  }
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    fftw_destroy_plan(plan);
  }
  fftw_free(in);
  fftw_free(out);
  Spectrum s;
  s.segments = count;
  for (size_t j = 0; j <= n / 2; ++j) {
    const double one_sided = (j == 0 || (n % 2 == 0 && j == n / 2)) ? 1.0 : 2.0;
    s.f.push_back(j * rate / n);
    s.asd.push_back(std::sqrt(one_sided * psd[j] / (count * rate * w2)));
  }
  return s;
}

}  // namespace e2e
