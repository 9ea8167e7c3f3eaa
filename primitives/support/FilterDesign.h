// Digital IIR filters as LIGO specifies them: s-plane zeros and poles (the
// planes of foton), second-order sections, and foton design strings; all
// discretized into one cascade of second-order sections.
//
// The section form. A biquad whose poles lie far below the sample rate has
// z-plane roots within ~1e-6 of z = 1 (a 0.01 Hz pole at 16384 Hz sits at
// 1 − 3.8e-6). The direct-form coefficients a1 = −(r1 + r2) ≈ −2 and
// a2 = r1·r2 ≈ 1 then hold the filter only in their last digits: the DC gain
// depends on 1 + a1 + a2 = (1 − r1)(1 − r2) ≈ 1e-11, which rounding of a1 and
// a2 spoils at the 1e-5 level. So each section is kept in delta form, in the
// variable δ = z − 1:
//
//   H(z) = b0 + (c0 + c1·δ) / (δ² + d1·δ + d0),   d1 = e1 + e2,  d0 = e1·e2,
//   e_i = 1 − r_i computed straight from the s-plane roots (1 − r = −sT/(1 − sT/2)),
//
// and realized as  y = b0·u + c0·x1 + c1·x2,  x1 ← x1 + x2,
// x2 ← x2 + (u − d0·x1 − d1·x2): every coefficient is small and exact, and
// every state update is an increment, so nothing cancels.
#pragma once

#include <array>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/kernels/Sections.h"

namespace e2e {

// H(s) = gain · Π(s − zeros) / Π(s − poles), roots in rad/s.
struct AnalogZpk {
  std::vector<Complex> zeros, poles;
  double gain = 1;
  Complex Response(double f_hz) const;
  void Append(const AnalogZpk& other);  // series connection
};

class DesignError : public std::runtime_error {
 public:
  DesignError(size_t position, const std::string& message)
      : std::runtime_error(message), position_(position) {}
  size_t position() const { return position_; }

 private:
  size_t position_;
};

// Roots written in a foton plane ("s", "f" or "n") to an s-plane zpk.
//   s: roots in rad/s;                H = gain·Π(s − z)/Π(s − p)
//   f: a root r in Hz is s = 2πr;     H = gain·Π(s − 2πz)/Π(s − 2πp)
//   n: a root r in Hz is s = −2πr, each factor normalized by |2πr|,
//      (s + 2πr)/|2πr|, so `gain` is the DC gain of stable roots; a root at
//      0 cannot be normalized and keeps its factor s/2π.
// Complex roots must come with their conjugates. Throws std::invalid_argument.
AnalogZpk ZpkFromRoots(const std::vector<Complex>& zeros, const std::vector<Complex>& poles,
                       double gain, const std::string& plane);

// The bilinear transform s = c·(z − 1)/(z + 1) at `rate`:
//   prewarp_hz = kPrewarpEachRoot (0, the default): as foton does it — every
//     root is first moved along its ray to the magnitude 2·rate·tan(|s|/(2·rate)),
//     whose image is its own frequency, and the gain with them so that the DC
//     value stays; c = 2·rate;
//   prewarp_hz > 0: exact at that one frequency, c = 2πF/tan(πF/rate);
//   prewarp_hz = kPrewarpNone: the plain transform, c = 2·rate.
// Throws std::invalid_argument for an improper filter (more zeros than poles).
constexpr double kPrewarpEachRoot = 0;
constexpr double kPrewarpNone = -1;
Cascade Bilinear(const AnalogZpk& zpk, double rate, double prewarp_hz = kPrewarpEachRoot);
// The same for the filter 10^log10_scale · zpk, whose gain may lie outside
// the range of a double (many roots far from 1 rad/s).
Cascade BilinearScaled(const AnalogZpk& zpk, double rate, double prewarp_hz, double log10_scale);
// As Bilinear with foton's prewarp, but each section's direct-form
// coefficients formed in plain double from the roots' images, as foton forms
// and stores them (`e2esim foton` compares designs both ways; a Filter keeps
// the exact design).
Cascade BilinearInFotonsArithmetic(const AnalogZpk& zpk, double rate);

// Sections b0 b1 b2 a0 a1 a2, used as given.
Cascade FromSos(const std::vector<std::array<double, 6>>& sos);

// A foton design string: products of zpk(...), gain(...), pole(...),
// zero(...), resgain(f,Q,h), notch(f,Q,depth). Throws DesignError.
// `rate` (Hz), when known, lets the designs that foton discretizes at their
// band edge (butter, cheby1, ellip) come out as foton computes them.
// `names`, when given, evaluates an argument that is not a plain number
// (a parameter's name, an expression such as 2*f0) — a diagram's Filter
// passes its scope; without it such an argument is refused.
// `notes`, when given, receives a sentence for each lenient form read as
// foton reads it (an empty argument skipped, …): what a Filter warns of.
using DesignNames = std::function<double(const std::string& expression)>;
AnalogZpk ParseDesign(const std::string& text, double rate = 0, const DesignNames& names = {},
                      std::vector<std::string>* notes = nullptr);

// Parses a complex number "a", "a+bi", "a-bi", "a+i*b", "bi".
bool ParseComplex(const std::string& text, Complex* value);

}  // namespace e2e
