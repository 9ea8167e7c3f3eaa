// FusedController: the input matrix, filter banks and output matrix of a
// controller as one block, made by load-time fusion (engine/Fuse.h), never
// written in a diagram.
//
//   inputs in1..inN, outputs out1..outM
//   c_k = clamp(gain_k · F_k(Σ_j I_kj·in_j + offset_k), ±limit_k)   channel k
//   out_i = Σ_k O_ik·c_k
//
// It does exactly the arithmetic of the Matrix, FilterBank (or Filter) and
// Matrix blocks it replaces, in the same order, so the numbers are the same
// to the bit; a step makes one call instead of one per block, and the
// matrices, the channels and their sections lie in one run of memory. Every
// channel's filter has direct feedthrough (fusion leaves others alone), so
// every output does.
#pragma once

#include <string>
#include <vector>

#include "engine/Block.h"
#include "primitives/Filter.h"
#include "primitives/Matrix.h"

namespace e2e {

class FusedController : public Block {
 public:
  E2E_CLONEABLE(FusedController)
  struct Channel {
    double offset = 0, gain = 1, limit = 0;  // limit 0: no limit
    int first = 0, count = 0;                // its sections, and states 2·first…
  };
  static constexpr int kMax = 64;  // inputs, channels or outputs

  // input: rows = channels.size(), row-major, columns = input_names.size();
  // output: rows = output_names.size(), columns = channels.size();
  // sections: those of every channel, one after another.
  FusedController(std::vector<double> input, std::vector<Channel> channels,
                  const std::vector<Section>& sections, std::vector<double> output,
                  const std::vector<std::string>& input_names,
                  const std::vector<std::string>& output_names,
                  const std::vector<std::string>& state_names);

  void Output(const double* const* in, double* out, const double* x, Tick) override;
  void Update(const double* const* in, double* x, Tick) override;
  void OutputAndUpdate(const double* const* in, double* out, double* x, Tick) override;
  bool IsLinear() const override;

 private:
  // Σ_j I_kj·in_j for every channel k.
  void Inputs(const double* const* in, double* c) const {
    double u[kMax];
    for (int j = 0; j < inputs_; ++j) u[j] = *in[j];
    input_kernel_(input_.data(), u, c, channels_, inputs_);
  }

  // In the order a step reads them (a copy in an arena places them so).
  int inputs_, channels_, outputs_;
  DenseKernel input_kernel_, output_kernel_;
  ArenaArray<double> input_;
  ArenaArray<Channel> channel_;
  ArenaArray<FilterStage> stages_;
  ArenaArray<double> output_;
};

}  // namespace e2e
