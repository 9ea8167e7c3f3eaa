// Welch's estimates of spectral densities (FFTW), as scipy.signal computes
// them: the series is cut into segments of `segment` samples overlapping by
// `overlap`, each is detrended and windowed, and the segments' periodograms
// are averaged (their mean, or their median with scipy's bias correction).
// One-sided densities, at f_j = j·rate/segment: every bin but DC and
// (for an even segment) Nyquist doubled; an ASD in units/√Hz.
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace e2e {

struct WelchOptions {
  size_t segment = 0;                // samples; 0: the longest power of two with ≥ 8 segments
  double overlap = 0.5;              // fraction of a segment
  std::string window = "hann";       // hann, hamming, blackman, rect (periodic, as get_window)
  std::string average = "mean";      // mean, or median (divided by scipy's median bias)
  std::string detrend = "constant";  // constant (the mean), linear (a least-squares line), none
};

// Throws std::invalid_argument naming the option, for a value none of the
// above.
void CheckWelchOptions(const WelchOptions& o);

// The segment length used for `samples` samples: o.segment, or when 0 the
// longest power of two (from 16) giving about 8 segments.
size_t WelchSegment(size_t samples, const WelchOptions& o);

struct Spectrum {
  std::vector<double> f;
  std::vector<double> asd;
  size_t segments = 0;
};

struct CrossSpectrum {
  std::vector<double> f;
  std::vector<std::complex<double>> p;  // the one-sided density of conj(X)·Y (scipy's csd(x, y))
  size_t segments = 0;
};

// Throws std::invalid_argument (segment longer than the data, bad options).
Spectrum WelchAsd(const std::vector<double>& x, double rate, const WelchOptions& options);
// x and y of one length; the same vector twice gives the power spectral
// density (real).
CrossSpectrum WelchCsd(const std::vector<double>& x, const std::vector<double>& y, double rate,
                       const WelchOptions& options);

}  // namespace e2e
