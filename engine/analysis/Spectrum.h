// Welch's estimate of the amplitude spectral density (FFTW): the series is
// cut into segments of `segment` samples overlapping by `overlap`, each has
// its mean removed and is windowed, and the periodograms are averaged. The
// result is one-sided, in units/√Hz, at f_j = j·rate/segment.
#pragma once

#include <string>
#include <vector>

namespace e2e {

struct WelchOptions {
  size_t segment = 0;           // samples; 0: the longest power of two with ≥ 8 segments
  double overlap = 0.5;         // fraction of a segment
  std::string window = "hann";  // hann, hamming, blackman, rect
};

// The segment length WelchAsd uses for `samples` samples: o.segment, or
// when 0 the longest power of two (from 16) giving about 8 segments.
size_t WelchSegment(size_t samples, const WelchOptions& o);

struct Spectrum {
  std::vector<double> f;
  std::vector<double> asd;
  size_t segments = 0;
};

// Throws std::invalid_argument (segment longer than the data, bad options).
Spectrum WelchAsd(const std::vector<double>& x, double rate, const WelchOptions& options);

}  // namespace e2e
