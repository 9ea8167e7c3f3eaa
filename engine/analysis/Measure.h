// Transfer functions measured in the time domain: the diagram runs with a
// sine added at the input, and the output is demodulated against it
// (stepped sine), one frequency at a time.
#pragma once

#include <complex>
#include <vector>

#include "engine/model/Model.h"

namespace e2e {

struct MeasureOptions {
  double amplitude = 1;  // of the excitation sine
  double settle = 10;    // s before demodulating (at least 5 periods)
  double cycles = 20;    // periods demodulated (at least 10 s)
  // Random sources (blocks whose Signature says Noise) stay on; by default
  // their consumers read 0 during the measurement.
  bool noise = false;
};

// One frequency of a stepped-sine measurement. The demodulated window is
// cut into 8 segments of whole periods; with Y_i, E_i the phasors of the
// output and the excitation over segment i — each the sinusoid of a
// least-squares fit of a line plus the sinusoid, so that a drift (slow
// ground motion, a decaying transient), which would demodulate alike in
// every segment, neither biases H nor passes for coherence —
//   H = Σ Y_i / Σ E_i,   coherence = |Σ Y_i·E_i*|² / (Σ |Y_i|² · Σ |E_i|²),
// which is 1 for a noiseless linear response and falls as noise or
// nonlinearity makes the segments disagree. An output that runs slower than
// the diagram is read at its own steps only (a measurement in its own
// real-time model), not as the held signal between them.
struct Measured {
  std::complex<double> h;
  double coherence;
};

// Adds an excitation at each of `targets` (primitive inputs): the input then
// reads its driver plus *value. The model is rescheduled.
void AddExcitation(Model& model, const std::vector<std::pair<int, int>>& targets,
                   const double* value);

std::vector<Measured> MeasureTransferFunction(Model& model,
                                              const std::vector<std::pair<int, int>>& input,
                                              SignalRef output,
                                              const std::vector<double>& frequencies,
                                              const MeasureOptions& options);

std::vector<double> LogSpaced(double from, double to, int points);

}  // namespace e2e
