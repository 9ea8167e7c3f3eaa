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
// aside); at each unity-gain frequency |L| = 1 the phase margin
// 180° + arg L, at each phase crossover (L real and negative) the gain margin
// −20·log10|L| dB. Whether the closed loop is stable is the closed
// diagram's eigenvalues' to say (Eigenvalues), not the margins'.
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
  // At a unity-gain frequency: the phase margin [deg], the distance of arg L
  // from −180° (0 to 180); at a phase crossover: the gain margin [dB].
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
