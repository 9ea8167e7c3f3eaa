#include "engine/model/Replace.h"

#include <utility>

namespace e2e {

// The innermost box instance that holds both dotted paths ("" for the top level).
std::string CommonBox(const std::string& a, const std::string& b) {
  size_t end = 0;
  for (size_t i = 0; i < a.size() && i < b.size() && a[i] == b[i]; ++i)
    if (a[i] == '.') end = i;
  if (a == b) end = a.rfind('.') == std::string::npos ? 0 : a.rfind('.');
  return a.substr(0, end);
}

void ReplaceBlocks(Model& m, const std::vector<Placement>& place, std::vector<FlatBlock> made) {
  const int n = static_cast<int>(m.blocks.size());
  std::vector<int> index(n, -1);
  std::vector<int> group_index(made.size(), -1);
  std::vector<FlatBlock> blocks;
  for (int b = 0; b < n; ++b) {
    if (place[b].group < 0) {
      index[b] = static_cast<int>(blocks.size());
      blocks.push_back(std::move(m.blocks[b]));
    } else if (group_index[place[b].group] < 0) {
      group_index[place[b].group] = static_cast<int>(blocks.size());
      blocks.push_back(std::move(made[place[b].group]));
    }
  }
  auto output = [&](SignalRef s) {
    if (!s.connected()) return s;
    const Placement& p = place[s.block];
    if (p.group < 0) return SignalRef{index[s.block], s.port};
    return SignalRef{group_index[p.group], p.y + s.port};
  };
  for (FlatBlock& fb : blocks)
    for (SignalRef& d : fb.drivers) d = output(d);
  for (Probe& p : m.probes) {
    if (p.is_state()) {
      const Placement& pl = place[p.signal.block];
      if (pl.group >= 0) {
        p.state += pl.x;
        p.signal.block = group_index[pl.group];
      } else {
        p.signal.block = index[p.signal.block];
      }
    } else {
      p.signal = output(p.signal);
    }
  }
  for (auto& [name, fed] : m.box_inputs)
    for (auto& [b, i] : fed) {
      const Placement& pl = place[b];
      if (pl.group >= 0)
        b = group_index[pl.group], i += pl.u;
      else
        b = index[b];
    }
  for (auto& [name, s] : m.box_outputs) s = output(s);
  m.blocks = std::move(blocks);
}

}  // namespace e2e
