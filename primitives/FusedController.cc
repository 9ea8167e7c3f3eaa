#include "primitives/FusedController.h"

namespace e2e {

namespace {
std::vector<FilterStage> Stages(const std::vector<Section>& sections) {
  std::vector<FilterStage> stages(sections.size());
  for (size_t j = 0; j < sections.size(); ++j) static_cast<Section&>(stages[j]) = sections[j];
  return stages;
}
}  // namespace

FusedController::FusedController(std::vector<double> input, std::vector<Channel> channels,
                                 const std::vector<Section>& sections, std::vector<double> output,
                                 const std::vector<std::string>& input_names,
                                 const std::vector<std::string>& output_names,
                                 const std::vector<std::string>& state_names)
    : inputs_(static_cast<int>(input_names.size())),
      channels_(static_cast<int>(channels.size())),
      outputs_(static_cast<int>(output_names.size())),
      input_kernel_(DenseKernelFor(channels_, inputs_)),
      output_kernel_(DenseKernelFor(outputs_, channels_)),
      input_(input),
      channel_(channels),
      stages_(Stages(sections)),
      output_(output) {
  for (const std::string& n : input_names) AddInput(n, "");
  for (const std::string& n : output_names) AddOutput(n, "", true);
  for (const std::string& n : state_names) AddState(n);
}

void FusedController::Output(const double* const* in, double* out, const double* x, Tick) {
  double c[kMax];
  Inputs(in, c);
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    c[k] = ApplyLimit(
        h.gain * RunSections(stages_.data() + h.first, h.count, c[k] + h.offset, x + 2 * h.first),
        h.limit);
  }
  output_kernel_(output_.data(), c, out, outputs_, channels_);
}

void FusedController::Update(const double* const*, double* x, Tick) {
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    CommitSections(stages_.data() + h.first, h.count, x + 2 * h.first);
  }
}

void FusedController::OutputAndUpdate(const double* const* in, double* out, double* x, Tick) {
  double c[kMax];
  Inputs(in, c);
  for (int k = 0; k < channels_; ++k) {
    const Channel& h = channel_[k];
    c[k] = ApplyLimit(h.gain * RunAndCommitSections(stages_.data() + h.first, h.count,
                                                    c[k] + h.offset, x + 2 * h.first),
                      h.limit);
  }
  output_kernel_(output_.data(), c, out, outputs_, channels_);
}

bool FusedController::IsLinear() const {
  for (int k = 0; k < channels_; ++k)
    if (channel_[k].limit > 0) return false;
  return true;
}

}  // namespace e2e
