#include "engine/compile/Capabilities.h"

#include "engine/core/Body.h"

namespace e2e {

std::optional<std::vector<double>> MatrixForm(const Block& block) {
  if (!block.linear() || !MemorylessBody(block) || block.inputs().empty()) return std::nullopt;
  for (double y : OutputsAtZero(block))
    if (y != 0) return std::nullopt;
  const std::vector<double> zeros(block.inputs().size(), 0.0);
  return block.body()->jacobians(block, nullptr, zeros.data(), nullptr, Tick{0, 0.0}).d;
}

std::shared_ptr<const LaneKernel> LanesOf(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options) {
  if (lanes.empty() || !lanes[0]->body()) return nullptr;
  return lanes[0]->body()->lanes(lanes, options);
}

}  // namespace e2e
