// The blocks that load-time fusion makes (engine/compile/Fuse.h); never
// written in a diagram.
//
// FusedMatrix: out = M·in, a chain of linear memoryless blocks folded into
// one matrix (ports in1…inN, and the outputs of the block it replaces, all
// with feedthrough).
//
// FusedController: the input matrix, filter modules and output matrix of a
// controller as one block.
//
//   inputs in1..inN, outputs out1..outM
//   c_k = clamp(gain_k · F_k(Σ_j I_kj·in_j + offset_k), ±limit_k)   channel k
//   out_i = Σ_k O_ik·c_k
//
// It does exactly the arithmetic of the blocks it replaces, in the same
// order, so the numbers are the same to the bit; a step makes one call
// instead of one per block, and the matrices, the channels and their
// sections lie in one run of memory. Every channel's filter has direct
// feedthrough (fusion leaves others alone), so every output does.
#pragma once

#include <string>
#include <vector>

#include "engine/compile/Arena.h"
#include "engine/core/Block.h"
#include "engine/kernels/Dense.h"
#include "engine/kernels/Sections.h"

namespace e2e {

class FusedMatrix final : public Primitive<FusedMatrix> {
 public:
  FusedMatrix(int cols, std::vector<double> row_major, const std::vector<std::string>& outputs);
  void Output(const Frame& f, Tick) const override;
  const std::vector<double>* MatrixForm() const override { return &a_; }
  std::shared_ptr<const LaneKernel> Lanes(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options) const override;

 private:
  int rows_, cols_;
  GatherKernel kernel_;
  ArenaArray<double> entries_;  // read every step
  std::vector<double> a_;
};

class FusedController final : public Primitive<FusedController> {
 public:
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
                  const std::vector<std::string>& state_names, bool linear);

  void Output(const Frame& f, Tick) const override;
  void Update(const Frame& f, Tick) const override;
  void OutputAndUpdate(const Frame& f, Tick) const override;
  std::shared_ptr<const LaneKernel> Lanes(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options) const override;

 private:
  // Σ_j I_kj·in_j for every channel k.
  void Inputs(const double* const* in, double* c) const {
    double u[kMax];
    for (int j = 0; j < inputs_; ++j) u[j] = *in[j];
    input_kernel_(input_.data(), u, c, channels_, inputs_);
  }

  // In the order a step reads them (the plan's copy places them so).
  int inputs_, channels_, outputs_;
  DenseKernel input_kernel_, output_kernel_;
  ArenaArray<double> input_;
  ArenaArray<Channel> channel_;
  ArenaArray<Section> sections_;
  ArenaArray<double> output_;
};

}  // namespace e2e
