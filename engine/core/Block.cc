#include "engine/core/Block.h"

#include <algorithm>
#include <utility>

namespace e2e {

const double kOpenInput = 0.0;

std::unique_ptr<const Block> Block::Clone() const {
  // Allocated as `new T` would be, so that deleting the copy (T's own
  // deleting destructor) gives the memory back the way it was taken.
  const bool aligned = Align() > __STDCPP_DEFAULT_NEW_ALIGNMENT__;
  void* memory =
      aligned ? ::operator new(Size(), std::align_val_t(Align())) : ::operator new(Size());
  try {
    return std::unique_ptr<const Block>(CopyInto(memory));
  } catch (...) {
    if (aligned)
      ::operator delete(memory, std::align_val_t(Align()));
    else
      ::operator delete(memory);
    throw;
  }
}

Signature& Signature::In(std::string name, std::string unit) {
  inputs.push_back({std::move(name), std::move(unit), {}});
  return *this;
}

Signature& Signature::In(std::string name, std::string unit, double difference_step) {
  inputs.push_back({std::move(name), std::move(unit), {}, difference_step});
  return *this;
}

Signature& Signature::OptionalIn(std::string name, std::string unit) {
  inputs.push_back({std::move(name), std::move(unit), {}});
  inputs.back().optional = true;
  return *this;
}

Signature& Signature::Out(std::string name, std::string unit, Through through) {
  outputs.push_back({std::move(name), std::move(unit), {}});
  all_inputs_.push_back(through == Through::All);
  return *this;
}

Signature& Signature::Out(std::string name, std::string unit, std::vector<int> reads) {
  outputs.push_back({std::move(name), std::move(unit), std::move(reads)});
  all_inputs_.push_back(false);
  return *this;
}

Signature& Signature::State(std::string name, double difference_step) {
  states.push_back(std::move(name));
  state_steps.push_back(difference_step);
  return *this;
}

Signature& Signature::Words(int count) {
  words = count;
  return *this;
}

Signature& Signature::Scratch(int count) {
  scratch = count;
  return *this;
}

Signature& Signature::Linear(bool l) {
  linear = l;
  return *this;
}

Signature& Signature::Samples() {
  samples = true;
  return *this;
}

Signature& Signature::Optical(std::string name) {
  optical.push_back(std::move(name));
  return *this;
}

Signature& Signature::Noise() {
  noise = true;
  return *this;
}

Signature& Signature::Decimates(long factor) {
  decimates = factor;
  return *this;
}

Signature& Signature::Upsamples(long factor) {
  upsamples = factor;
  return *this;
}

void Signature::Resolve() {
  for (size_t o = 0; o < outputs.size(); ++o)
    if (all_inputs_[o]) {
      outputs[o].reads.clear();
      for (size_t i = 0; i < inputs.size(); ++i) outputs[o].reads.push_back(static_cast<int>(i));
    }
  all_inputs_.clear();
}

Block::Block(Signature signature) {
  signature.Resolve();
  signature_ = std::make_shared<const Signature>(std::move(signature));
}

bool Block::HasFeedthrough() const {
  return std::any_of(outputs().begin(), outputs().end(),
                     [](const PortSpec& p) { return p.feedthrough(); });
}

bool Block::ReadsDirectly(int input) const {
  for (const PortSpec& p : outputs())
    if (std::find(p.reads.begin(), p.reads.end(), input) != p.reads.end()) return true;
  return false;
}

void Block::Initialize(const Frame& f) const {
  std::fill(f.x, f.x + state_names().size(), 0.0);
  std::fill(f.words, f.words + signature().words, std::uint64_t{0});
}

void Block::Update(const Frame&, Tick) const {}

}  // namespace e2e
