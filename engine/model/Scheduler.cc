#include "engine/model/Scheduler.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <functional>

namespace e2e {

namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS>;

// Which inputs of each block must be computed before it within a step.
class Feedthrough {
 public:
  explicit Feedthrough(const Model& m) : m_(m), read_(m.blocks.size()) {
    for (size_t b = 0; b < m.blocks.size(); ++b)
      read_[b].assign(m.blocks[b].block->outputs().size(), 0);
    for (const FlatBlock& fb : m.blocks)
      for (const SignalRef& d : fb.drivers)
        if (d.connected()) read_[d.block][d.port] = 1;
    for (const Probe& p : m.probes)
      if (!p.is_state() && p.signal.connected()) read_[p.signal.block][p.signal.port] = 1;
  }

  // Whether block v must run after the driver of its input i: an output of
  // v that something reads (a block, a probe) depends on input i directly.
  // Outputs nothing reads are left out (a continuous group's coupling read
  // only inside the group, say: `force.out` of a Sum of a spring's force and
  // a controller's), so that no loop is made of them; a block none of whose
  // outputs is read keeps every edge, which changes nothing since no loop
  // can pass through it.
  bool operator()(int v, int i) const {
    const FlatBlock& fb = m_.blocks[v];
    if (!fb.drivers[i].connected()) return false;
    const auto& outputs = fb.block->outputs();
    const bool any = std::find(read_[v].begin(), read_[v].end(), 1) != read_[v].end();
    for (size_t o = 0; o < outputs.size(); ++o)
      if ((read_[v][o] || !any) &&
          std::find(outputs[o].reads.begin(), outputs[o].reads.end(), i) != outputs[o].reads.end())
        return true;
    return false;
  }

 private:
  const Model& m_;
  std::vector<std::vector<char>> read_;
};

// A feedthrough edge u -> v: block v reads an output of u at an input that
// one of its read outputs depends on directly.
Graph FeedthroughGraph(const Model& m, const Feedthrough& through) {
  Graph g(m.blocks.size());
  for (size_t v = 0; v < m.blocks.size(); ++v) {
    const auto& drivers = m.blocks[v].drivers;
    for (size_t i = 0; i < drivers.size(); ++i)
      if (through(static_cast<int>(v), static_cast<int>(i)))
        boost::add_edge(drivers[i].block, v, g);
  }
  return g;
}

[[noreturn]] void ReportLoop(const Model& m, const Graph& g, const Feedthrough& through) {
  std::vector<int> component(m.blocks.size());
  boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, g)));
  // A cycle lies inside one strongly connected component with an edge in it.
  int start = -1;
  for (size_t v = 0; v < m.blocks.size() && start < 0; ++v) {
    const auto& drivers = m.blocks[v].drivers;
    for (size_t i = 0; i < drivers.size(); ++i)
      if (through(static_cast<int>(v), static_cast<int>(i)) &&
          component[drivers[i].block] == component[v]) {
        start = static_cast<int>(v);
        break;
      }
  }
  // Walk back along drivers inside the component until a block repeats.
  std::vector<int> path{start};
  std::vector<int> via;  // input index of path[i] used to reach its driver
  std::vector<int> seen(m.blocks.size(), -1);
  seen[start] = 0;
  int v = start;
  while (true) {
    int next = -1, input = -1;
    const auto& drivers = m.blocks[v].drivers;
    for (size_t i = 0; i < drivers.size(); ++i)
      if (through(v, static_cast<int>(i)) && component[drivers[i].block] == component[v]) {
        next = drivers[i].block;
        input = static_cast<int>(i);
        break;
      }
    via.push_back(input);
    if (seen[next] >= 0) {
      // The cycle is path[seen[next]] .. path.back(), read against the flow.
      std::vector<std::string> hops;
      SourceLocation where = m.blocks[v].driver_where[input];
      for (size_t i = path.size(); i-- > static_cast<size_t>(seen[next]);) {
        const FlatBlock& b = m.blocks[path[i]];
        const SignalRef d = b.drivers[via[i]];
        hops.push_back(m.SignalName(d) + " → " + (b.path.empty() ? "" : b.path + ".") +
                       b.block->inputs()[via[i]].name);
      }
      std::string text;
      for (const auto& h : hops) text += (text.empty() ? "" : ", ") + h;
      throw AlgebraicLoopError(where, "algebraic loop: " + text +
                                          "; every block on it has direct feedthrough. Break "
                                          "the loop with a Delay (or another block without "
                                          "feedthrough)");
    }
    seen[next] = static_cast<int>(path.size());
    path.push_back(next);
    v = next;
  }
}

}  // namespace

std::vector<int> ScheduleOrder(const Model& m) {
  const Feedthrough through(m);
  const Graph g = FeedthroughGraph(m, through);
  // Of all valid orders, the one closest to the order the blocks were
  // declared in (Kahn's algorithm taking the lowest index ready): the blocks
  // of one box instance then run together, which keeps a step's memory
  // traffic local when a model holds many copies of a box. Blocks left
  // over lie on or behind a cycle.
  const size_t n = m.blocks.size();
  std::vector<int> pending(n, 0);
  for (size_t v = 0; v < n; ++v) pending[v] = static_cast<int>(boost::in_degree(v, g));
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (size_t v = 0; v < n; ++v)
    if (pending[v] == 0) ready.push(static_cast<int>(v));
  std::vector<int> order;
  order.reserve(n);
  while (!ready.empty()) {
    const int v = ready.top();
    ready.pop();
    order.push_back(v);
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e)
      if (--pending[boost::target(*e, g)] == 0) ready.push(static_cast<int>(boost::target(*e, g)));
  }
  if (order.size() < n) ReportLoop(m, g, through);
  return order;
}

}  // namespace e2e
