#include "engine/compile/Fused.h"

#include <fmt/format.h>

namespace e2e {

namespace {
Signature MatrixSignature(int cols, const std::vector<std::string>& outputs) {
  Signature s;
  for (int j = 0; j < cols; ++j) s.In(fmt::format("in{}", j + 1));
  for (const std::string& name : outputs) s.Out(name, "", Through::All);
  return s.Linear();
}

Signature ControllerSignature(const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs,
                              const std::vector<std::string>& states, int sections, bool linear) {
  Signature s;
  for (const std::string& n : inputs) s.In(n);
  for (const std::string& n : outputs) s.Out(n, "", Through::All);
  for (const std::string& n : states) s.State(n);
  return s.Scratch(sections).Linear(linear);
}
}  // namespace

FusedMatrix::FusedMatrix(int cols, std::vector<double> a, const std::vector<std::string>& outputs)
    : Primitive(MatrixSignature(cols, outputs)),
      rows_(static_cast<int>(outputs.size())),
      cols_(cols),
      kernel_(GatherKernelFor(rows_, cols)),
      entries_(a),
      a_(std::move(a)) {}

void FusedMatrix::Output(const Frame& f, Tick) const {
  kernel_(entries_.data(), f.in, f.out, rows_, cols_);
}

FusedController::FusedController(std::vector<double> input, std::vector<Channel> channels,
                                 const std::vector<Section>& sections, std::vector<double> output,
                                 const std::vector<std::string>& input_names,
                                 const std::vector<std::string>& output_names,
                                 const std::vector<std::string>& state_names, bool linear)
    : Primitive(ControllerSignature(input_names, output_names, state_names,
                                    static_cast<int>(sections.size()), linear)),
      inputs_(static_cast<int>(input_names.size())),
      channels_(static_cast<int>(channels.size())),
      outputs_(static_cast<int>(output_names.size())),
      input_kernel_(DenseKernelFor(channels_, inputs_)),
      output_kernel_(DenseKernelFor(outputs_, channels_)),
      input_(input),
      channel_(channels),
      sections_(sections),
      output_(output) {}

void FusedController::Output(const Frame& f, Tick) const {
  double c[kMax];
  Inputs(f.in, c);
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    c[k] = ApplyLimit(h.gain * RunSections(sections_.data() + h.first, h.count, c[k] + h.offset,
                                           f.x + 2 * h.first, f.scratch + h.first),
                      h.limit);
  }
  output_kernel_(output_.data(), c, f.out, outputs_, channels_);
}

void FusedController::Update(const Frame& f, Tick) const {
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    CommitSections(sections_.data() + h.first, h.count, f.scratch + h.first, f.x + 2 * h.first);
  }
}

void FusedController::OutputAndUpdate(const Frame& f, Tick) const {
  double c[kMax];
  Inputs(f.in, c);
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    c[k] = ApplyLimit(h.gain * RunAndCommitSections(sections_.data() + h.first, h.count,
                                                    c[k] + h.offset, f.x + 2 * h.first),
                      h.limit);
  }
  output_kernel_(output_.data(), c, f.out, outputs_, channels_);
}

}  // namespace e2e
