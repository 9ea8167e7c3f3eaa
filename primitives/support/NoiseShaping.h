// The shaping filter of SeismicNoise: a minimum-phase digital filter whose
// magnitude follows a target ASD, so that unit white noise through it has
// that ASD.
//
// Why a fitted IIR filter. The band of a suspension study runs from 0.01 Hz
// to a quarter of rates up to 16384 Hz: six decades. Block FFT synthesis at
// the full rate would need ~10⁶-point blocks to resolve 0.01 Hz, and
// multirate synthesis needs interpolation filters whose images must stay
// below spectra that fall by 100 dB across the band. A cascade of
// second-order sections instead runs at the full rate with a fixed, small
// cost per sample, keeps every frequency exactly where the design put it, and
// the delta-form sections (FilterDesign.h) stay accurate with poles at 1 mHz
// and 16384 Hz. The filter is designed in the frequency axis warped by the
// bilinear transform, f_a = (rate/π)·tan(π·f/rate), so the digital response
// at f equals the analog design at f_a exactly.
//
// The design: corners are first placed by tracking the target's log-log
// slope (a pole where the integrated slope excess passes a threshold, a zero
// where it falls below it); they are paired into second-order factors
// (f0, Q), Q ≤ 1/2 for two real roots, and all (log f0, log Q) and the gain
// are then refined by Levenberg–Marquardt on the log-magnitude error, which
// lets pairs become resonant where the target has sharp knees or peaks.
#pragma once

#include <functional>

#include "primitives/support/FilterDesign.h"

namespace e2e {

// Raised whenever DesignShapingFilter's result can change: designs kept
// between runs (DesignCache.h) carry it in their key.
constexpr int kShapingDesignVersion = 1;

struct ShapingFilter {
  Cascade cascade;
  double max_error_db = 0;  // over [3·fmin, rate/4], where the design is accurate
  double fmin = 0, fmax = 0;
};

// `target(f)` in units/√Hz; below fmin it is held at target(fmin).
ShapingFilter DesignShapingFilter(const std::function<double(double)>& target, double rate,
                                  double fmin);

// Stationary covariance of the cascade's state driven by unit white noise,
// as its symmetric square root: x = root·n with n standard normal is a draw
// from the stationary distribution.
std::vector<double> StationaryStateRoot(const Cascade& cascade);

}  // namespace e2e
