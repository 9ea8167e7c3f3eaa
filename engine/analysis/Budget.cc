#include "engine/analysis/Budget.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "engine/analysis/Linearize.h"

namespace e2e {

NoiseBudgetResult NoiseBudget(const Model& model, SignalRef out,
                              const std::vector<double>& frequencies) {
  NoiseBudgetResult r;
  r.f = frequencies;
  r.total.assign(frequencies.size(), 0.0);
  double probe = 0;
  std::unique_ptr<FrequencyResponder> response;  // made at the first source: Jacobians once
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    const Block& block = *model.blocks[b].block;
    for (size_t p = 0; p < block.outputs().size(); ++p) {
      if (!block.NoiseAsd(static_cast<int>(p), frequencies.empty() ? 1.0 : frequencies[0],
                          model.rate, &probe))
        continue;
      const SignalRef source{static_cast<int>(b), static_cast<int>(p)};
      BudgetTerm t;
      t.name = model.SignalName(source);
      // Where the source enters: every input it drives.
      std::vector<std::pair<int, int>> inputs;
      for (size_t d = 0; d < model.blocks.size(); ++d)
        for (size_t i = 0; i < model.blocks[d].drivers.size(); ++i)
          if (model.blocks[d].drivers[i].block == source.block &&
              model.blocks[d].drivers[i].port == source.port)
            inputs.push_back({static_cast<int>(d), static_cast<int>(i)});
      std::vector<std::complex<double>> h(frequencies.size(), 0.0);
      if (out.block == source.block && out.port == source.port)
        h.assign(frequencies.size(), 1.0);  // the signal is the source itself
      else if (!inputs.empty()) {
        if (!response) response = std::make_unique<FrequencyResponder>(model);
        h = (*response)(inputs, out, frequencies);
      }
      for (size_t j = 0; j < frequencies.size(); ++j) {
        double asd = 0;
        block.NoiseAsd(static_cast<int>(p), frequencies[j], model.rate, &asd);
        t.asd.push_back(std::abs(h[j]) * asd);
        r.total[j] += t.asd.back() * t.asd.back();
      }
      r.terms.push_back(std::move(t));
    }
  }
  if (r.terms.empty())
    throw std::invalid_argument(
        "the diagram has no noise source (a SeismicNoise, a WhiteNoise) to budget");
  for (double& v : r.total) v = std::sqrt(v);
  return r;
}

}  // namespace e2e
