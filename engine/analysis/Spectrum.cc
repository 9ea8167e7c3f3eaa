#include "engine/analysis/Spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace e2e {

namespace {

std::mutex planner_mutex;  // FFTW's planner is not thread-safe

std::vector<double> Window(const std::string& name, size_t n) {
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) {
    const double p = 2 * M_PI * i / n;  // periodic windows, as for spectral estimation
    if (name == "hann")
      w[i] = 0.5 - 0.5 * std::cos(p);
    else if (name == "hamming")
      w[i] = 0.54 - 0.46 * std::cos(p);
    else if (name == "blackman")
      w[i] = 0.42 - 0.5 * std::cos(p) + 0.08 * std::cos(2 * p);
    else
      w[i] = 1;
  }
  return w;
}

// The segment's detrended, windowed samples into `in`.
void Prepare(const double* x, size_t n, const std::vector<double>& w, const std::string& detrend,
             double* in) {
  if (detrend == "none") {
    for (size_t i = 0; i < n; ++i) in[i] = x[i] * w[i];
    return;
  }
  double mean = 0;
  for (size_t i = 0; i < n; ++i) mean += x[i];
  mean /= n;
  double slope = 0;
  const double mid = 0.5 * (n - 1.0);
  if (detrend == "linear") {
    double num = 0, den = 0;
    for (size_t i = 0; i < n; ++i) {
      num += (i - mid) * (x[i] - mean);
      den += (i - mid) * (i - mid);
    }
    slope = num / den;
  }
  for (size_t i = 0; i < n; ++i) in[i] = (x[i] - mean - slope * (i - mid)) * w[i];
}

// scipy's median bias of n values: the median of n χ²₂ variables over their mean.
double MedianBias(size_t n) {
  double b = 1;
  for (size_t k = 1; k <= (n - 1) / 2; ++k) b += 1.0 / (2.0 * k + 1) - 1.0 / (2.0 * k);
  return b;
}

double Median(std::vector<double>& v) {
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  const double upper = v[h];
  if (v.size() % 2) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + h) + upper);
}

}  // namespace

void CheckWelchOptions(const WelchOptions& o) {
  if (!(o.overlap >= 0 && o.overlap < 1))
    throw std::invalid_argument("overlap must be at least 0 and below 1");
  if (o.window != "hann" && o.window != "hamming" && o.window != "blackman" && o.window != "rect")
    throw std::invalid_argument("unknown window '" + o.window +
                                "' (hann, hamming, blackman, rect)");
  if (o.average != "mean" && o.average != "median")
    throw std::invalid_argument("unknown average '" + o.average + "' (mean, median)");
  if (o.detrend != "constant" && o.detrend != "linear" && o.detrend != "none")
    throw std::invalid_argument("unknown detrend '" + o.detrend + "' (constant, linear, none)");
}

size_t WelchSegment(size_t samples, const WelchOptions& o) {
  size_t n = o.segment;
  if (n == 0) {
    n = 16;
    while (n * 2 * 4.5 <= samples) n *= 2;  // about 8 segments at 50 % overlap
  }
  return n;
}

CrossSpectrum WelchCsd(const std::vector<double>& x, const std::vector<double>& y, double rate,
                       const WelchOptions& o) {
  CheckWelchOptions(o);
  if (x.size() != y.size())
    throw std::invalid_argument("the two series differ in length (" + std::to_string(x.size()) +
                                " and " + std::to_string(y.size()) + " samples)");
  const bool same = &x == &y;
  const size_t n = WelchSegment(x.size(), o);
  if (n < 4) throw std::invalid_argument("a segment needs at least 4 samples");
  if (n > x.size())
    throw std::invalid_argument("the segment (" + std::to_string(n) +
                                " samples) is longer than the data (" + std::to_string(x.size()) +
                                " samples)");
  const std::vector<double> w = Window(o.window, n);
  double w2 = 0;
  for (double v : w) w2 += v * v;
  const size_t step = std::max<size_t>(1, static_cast<size_t>(std::lround(n * (1 - o.overlap))));
  const size_t bins = n / 2 + 1;

  double* in = fftw_alloc_real(n);
  fftw_complex* fx = fftw_alloc_complex(bins);
  fftw_complex* fy = fftw_alloc_complex(bins);
  fftw_plan px, py;
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    px = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, fx, FFTW_ESTIMATE);
    py = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, fy, FFTW_ESTIMATE);
  }
  const bool median = o.average == "median";
  std::vector<std::complex<double>> sum(bins, 0.0);
  std::vector<std::vector<double>> re, im;  // per bin, every segment's (median)
  if (median) re.assign(bins, {}), im.assign(bins, {});
  size_t count = 0;
  for (size_t start = 0; start + n <= x.size(); start += step, ++count) {
    Prepare(x.data() + start, n, w, o.detrend, in);
    fftw_execute(px);
    if (!same) {
      Prepare(y.data() + start, n, w, o.detrend, in);
      fftw_execute(py);
    }
    const fftw_complex* yy = same ? fx : fy;
    for (size_t j = 0; j < bins; ++j) {
      // conj(X)·Y
      const std::complex<double> v(fx[j][0] * yy[j][0] + fx[j][1] * yy[j][1],
                                   same ? 0.0 : fx[j][0] * yy[j][1] - fx[j][1] * yy[j][0]);
      if (median) {
        re[j].push_back(v.real());
        im[j].push_back(v.imag());
      } else {
        sum[j] += v;
      }
    }
  }
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    fftw_destroy_plan(px);
    fftw_destroy_plan(py);
  }
  fftw_free(in);
  fftw_free(fx);
  fftw_free(fy);
  CrossSpectrum s;
  s.segments = count;
  const double bias = median ? MedianBias(count) : 1.0;
  for (size_t j = 0; j < bins; ++j) {
    const double one_sided = (j == 0 || (n % 2 == 0 && j == n / 2)) ? 1.0 : 2.0;
    const double scale = one_sided / (rate * w2);
    std::complex<double> p;
    if (median)
      p = std::complex<double>(Median(re[j]), same ? 0.0 : Median(im[j])) * scale / bias;
    else
      p = sum[j] * scale / static_cast<double>(count);
    s.f.push_back(j * rate / n);
    s.p.push_back(p);
  }
  return s;
}

Spectrum WelchAsd(const std::vector<double>& x, double rate, const WelchOptions& o) {
  const CrossSpectrum c = WelchCsd(x, x, rate, o);
  Spectrum s;
  s.f = c.f;
  s.segments = c.segments;
  for (const auto& p : c.p) s.asd.push_back(std::sqrt(p.real()));
  return s;
}

}  // namespace e2e
