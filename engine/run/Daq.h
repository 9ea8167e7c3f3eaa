// The anti-aliasing filter of a probe recorded as a DAQ channel is
// (<probe … decimate="N"/>): LIGO's data acquisition stores a channel at a
// lower rate than the model runs only after filtering it, so that what lies
// above the new Nyquist frequency does not fold into the band kept. A probe
// decimated by N is filtered at the model's rate by this filter and then
// recorded every N-th step (steps 0, N, 2N, … as every="N" records them);
// every="N" alone keeps the plain value of those steps, aliases and all.
//
// The filter: a 10th-order Butterworth low-pass (five biquads, zeros at
// z = −1), its corner at 0.75 of the new Nyquist frequency rate/(2N), by the
// bilinear transform prewarped at the corner; unity gain at DC. Relative to
// the new Nyquist frequency f_N: flat to 2e-6 up to 0.4·f_N, −3 dB at
// 0.75·f_N, −66 dB at 1.6·f_N (the lowest frequency that folds onto 0.4·f_N)
// and falling 60 dB per decade beyond. It starts at rest on the probe's
// first value (a constant is recorded as it is, to rounding, from the first
// sample). It delays, as every anti-aliasing filter does: at low
// frequencies by 6.39/ω_c (Σ 2·sin θ over its poles), ω_c = 2·rate·tan(π·f_c/
// rate) ≈ 2π·f_c, f_c = 0.75·f_N: about 2.7·N steps of the model.
#pragma once

#include <array>
#include <complex>

namespace e2e {

class DaqFilter {
 public:
  static constexpr int kSections = 5;
  // The filter for a decimation by `factor` ≥ 2 at `rate` Hz.
  DaqFilter(long factor, double rate);
  // Its state at rest on the constant x0.
  void Start(double x0);
  double Step(double x) {
    for (Section& s : sections_) {
      const double y = s.b0 * x + s.s1;
      s.s1 = s.b1 * x - s.a1 * y + s.s2;
      s.s2 = s.b2 * x - s.a2 * y;
      x = y;
    }
    return x;
  }
  // Its response at f Hz (for tests and docs).
  std::complex<double> Response(double f) const;
  double corner_hz() const { return corner_; }

 private:
  struct Section {
    double b0, b1, b2, a1, a2;
    double s1 = 0, s2 = 0;
  };
  std::array<Section, kSections> sections_;
  double rate_, corner_;
};

}  // namespace e2e
