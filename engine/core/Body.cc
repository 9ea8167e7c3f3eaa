#include "engine/core/Body.h"

namespace e2e {

bool MemorylessBody(const Block& b) {
  const Signature& s = b.signature();
  return b.body() && s.states.empty() && s.words == 0 && s.scratch == 0 && !s.noise &&
         s.decimates == 0 && s.upsamples == 0 && !b.body()->reads_time(b);
}

std::vector<double> OutputsAtZero(const Block& b) {
  const Signature& s = b.signature();
  std::vector<double> zeros(s.inputs.size() + 1, 0.0), out(s.outputs.size() + 1, 0.0);
  std::vector<const double*> in(s.inputs.size() + 1, zeros.data());
  std::vector<double> x(s.states.size() + 1, 0.0), scratch(s.scratch + 1, 0.0);
  std::vector<std::uint64_t> words(s.words + 1, 0);
  const Frame f{in.data(), out.data(), x.data(), words.data(), scratch.data(), 0};
  b.Output(f, Tick{0, 0.0});
  out.pop_back();
  return out;
}

std::optional<double> ConstantValue(const Block& block) {
  if (!block.inputs().empty() || block.outputs().size() != 1 || !MemorylessBody(block))
    return std::nullopt;
  return OutputsAtZero(block)[0];
}

}  // namespace e2e
