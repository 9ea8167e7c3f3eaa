// Loops opened at a connection, without editing the diagram (as a loop-opening
// point does in Simulink): the open-loop gain, its unity-gain frequencies and
// margins, and the closed-loop functions.
//
// Opening the loop at an input u that a signal y drives cuts that one
// connection: u then reads only an excitation d, and the loop's gain is
//
//   L(f) = −y/d     (negative feedback: the loop closed is 1/(1 + L)),
//
// evaluated exactly through the linearized diagram (FrequencyResponse). With
// it: the sensitivity S = 1/(1 + L), the complementary sensitivity
// T = L/(1 + L) (the closed loop from a reference at the cut to y, sign
// aside); at each unity-gain frequency |L| = 1 the phase margin, at each
// phase crossover (L real and negative) the gain margin. Whether the closed
// loop is stable is the closed diagram's eigenvalues' to say (Eigenvalues).
//
// Margins are signed. A margin's size is what would move its crossing onto
// −1: at a unity-gain frequency a change of phase (the shorter way round,
// |remainder(180° + arg L, 360°)|), at a phase crossover a change of gain
// (|20·log10|L|| dB: up where |L| < 1, down where |L| > 1). Moving a
// crossing through −1 changes the closed loop's count of unstable poles
// (Nyquist) by +2 or −2, by the way the curve crosses there: the margin is
// positive when reaching −1 would add unstable poles — the loop is stable
// at that crossing by that much — and negative when it would remove them.
// At the usual crossing, where |L| falls with frequency (or the phase falls
// through −180°), that is the familiar 180° + arg L (or −20·log10|L|);
// where |L| rises (a velocity damper's lower unity-gain frequency, phase
// +90°) or the phase rises through −180° the sign is turned: +90° for a
// damper that is stable there. A conditionally stable loop has crossings of
// both signs: the locked arm of examples/arm_lock.xml has +27.7 dB at
// 4.97 Hz and −63.7 dB at 1.02 Hz (|L| = 24 and 1531) — its gain lowered by
// more than 27.7 dB it is unstable, by more than 63.7 dB stable again.
#pragma once

#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/Linearize.h"
#include "engine/model/Model.h"

namespace e2e {

struct LoopPoint {
  std::string name;                         // the input, as given
  std::vector<std::pair<int, int>> inputs;  // the primitive inputs cut (a box input: several)
  SignalRef driver;                         // what drove them
};

// Cuts the connection into `dotted` ("BLOCK.INPUT", a primitive's or a box
// instance's input) in `model`. Throws std::invalid_argument, saying why,
// when there is no such input, nothing drives it, or it lies inside a
// continuous group (a physical coupling, not a loop of the diagram's
// controllers: open it where a controller reads or drives the group).
LoopPoint OpenLoopAt(Model& model, const std::string& dotted);

// L at each frequency (Hz) of a model opened at `p`.
std::vector<std::complex<double>> LoopGain(const Model& opened, const LoopPoint& p,
                                           const std::vector<double>& frequencies);
// The same through a responder of the opened model (its Jacobians taken once).
std::vector<std::complex<double>> LoopGain(const FrequencyResponder& opened, const LoopPoint& p,
                                           const std::vector<double>& frequencies);

struct LoopCrossing {
  double f_hz;
  // At a unity-gain frequency: the phase margin [deg], in (−180°, 180°]; at
  // a phase crossover: the gain margin [dB]; both signed as above.
  double margin;
  double phase_deg;  // arg L there, in (−180°, 180°]
};
struct LoopMargins {
  std::vector<LoopCrossing> unity_gain, phase_crossover;
};

// Every crossing between fmin and fmax: found on `points` log-spaced
// frequencies and refined by bisection to a relative 1e-13 in frequency.
// `points` log-spaced frequencies, from kMinLoopPoints to kMaxLoopPoints
// (every front end checks its own argument against these).
constexpr int kMinLoopPoints = 2, kMaxLoopPoints = 1000000;
LoopMargins Margins(const Model& opened, const LoopPoint& p, double fmin, double fmax, int points);

}  // namespace e2e
