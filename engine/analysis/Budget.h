// Noise budgets: every noise source of a diagram (each block that declares
// its spectrum, Block::NoiseAsd: a SeismicNoise, a WhiteNoise — the
// sensor, actuator and ground noises of the box library) propagated to one
// signal through the linearized diagram, exactly:
//
//   ASD_j(f) = |T_j(f)|·ASD of source j,
//
// T_j the transfer function from the source's output (added at every input
// it drives) to the signal, as `tf` evaluates it. The sources are
// independent, so the total is their quadrature sum.
#pragma once

#include <string>
#include <vector>

#include "engine/model/Model.h"

namespace e2e {

struct BudgetTerm {
  std::string name;  // the source's output, "ground.out"
  std::vector<double> asd;
};

struct NoiseBudgetResult {
  std::vector<double> f;
  std::vector<BudgetTerm> terms;  // in the diagram's block order
  std::vector<double> total;      // √Σ ASD_j²
};

// Throws std::invalid_argument when the diagram has no noise source.
NoiseBudgetResult NoiseBudget(const Model& model, SignalRef out,
                              const std::vector<double>& frequencies);

}  // namespace e2e
