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
};

// Adds an excitation at each of `targets` (primitive inputs): the input then
// reads its driver plus *value. The model is rescheduled.
void AddExcitation(Model& model, const std::vector<std::pair<int, int>>& targets,
                   const double* value);

std::vector<std::complex<double>> MeasureTransferFunction(
    Model& model, const std::vector<std::pair<int, int>>& input, SignalRef output,
    const std::vector<double>& frequencies, const MeasureOptions& options);

std::vector<double> LogSpaced(double from, double to, int points);

}  // namespace e2e
