#include "engine/compile/Fuse.h"

#include <algorithm>
#include <optional>

#include "engine/compile/Capabilities.h"
#include "engine/compile/Fused.h"
#include "engine/model/Scheduler.h"

namespace e2e {

namespace {

struct Use {
  int block, input;
};

bool SameSignal(SignalRef a, SignalRef b) { return a.block == b.block && a.port == b.port; }

class Fuser {
 public:
  explicit Fuser(Model& m)
      : m_(m),
        dead_(m.blocks.size(), false),
        matrices_(m.blocks.size()),
        found_(m.blocks.size(), false),
        pinned_(EventTargets(m)) {}

  int Run() {
    while (Pass()) {
    }
    return Compact();
  }

 private:
  void CollectUses() {
    const size_t n = m_.blocks.size();
    uses_.assign(n, {});
    probed_.assign(n, {});
    for (size_t b = 0; b < n; ++b) {
      uses_[b].resize(m_.blocks[b].block->outputs().size());
      probed_[b].assign(m_.blocks[b].block->outputs().size(), false);
    }
    for (size_t b = 0; b < n; ++b) {
      if (dead_[b]) continue;
      const auto& d = m_.blocks[b].drivers;
      for (size_t i = 0; i < d.size(); ++i)
        if (d[i].connected()) uses_[d[i].block][d[i].port].push_back({int(b), int(i)});
    }
    for (const Probe& p : m_.probes) {
      if (p.is_state())  // a probed state keeps its block as drawn: every output counts as probed
        probed_[p.signal.block].assign(probed_[p.signal.block].size(), true);
      else
        probed_[p.signal.block][p.signal.port] = true;
    }
  }

  bool ZeroSource(SignalRef s) const {
    if (!s.connected()) return true;
    if (pinned_[s.block]) return false;  // an event may change it
    const auto v = ConstantValue(*m_.blocks[s.block].block);
    return v && *v == 0.0;
  }

  // The matrix of a memoryless linear block, or nullptr (found once per block).
  const std::vector<double>* MatrixOf(int b) {
    if (pinned_[b]) return nullptr;  // an event changes it: kept as drawn
    if (!found_[b]) matrices_[b] = MatrixForm(*m_.blocks[b].block), found_[b] = true;
    return matrices_[b] ? &*matrices_[b] : nullptr;
  }

  // Blocks are fused only with neighbours of their own rate: a block at a
  // rate of its own fused into a faster or slower neighbour would run at the
  // neighbour's rate. Two blocks of one period have the same sample hits, so
  // the one reading the other directly computes what it would have read.
  long Period(int b) const { return m_.blocks[b].period; }
  bool ConsumersAtPeriod(int b, long period) const {
    for (const auto& row : uses_[b])
      for (const Use& u : row)
        if (Period(u.block) != period) return false;
    return true;
  }

  // Replaces block b by a Matrix of the given entries and drivers.
  // The matrix keeps the names of the outputs it computes (`rows` of the
  // block's outputs), so that messages name the diagram's signals.
  void Replace(int b, const std::vector<int>& rows, const std::vector<SignalRef>& drivers,
               std::vector<double> a) {
    FlatBlock& fb = m_.blocks[b];
    std::vector<std::string> names;
    for (int r : rows) names.push_back(fb.block->outputs()[r].name);
    fb.block = std::make_unique<FusedMatrix>(static_cast<int>(drivers.size()), std::move(a), names);
    found_[b] = false;
    fb.type = "FusedMatrix";
    fb.drivers = drivers;
    fb.driver_where.assign(drivers.size(), fb.where);
  }

  // One pass over the blocks; whether anything changed. A block changed in
  // this pass, or next to one that did, waits for the next.
  bool Pass() {
    CollectUses();
    touched_.assign(m_.blocks.size(), false);
    changed_ = false;
    for (int b = 0; b < static_cast<int>(m_.blocks.size()); ++b) {
      if (dead_[b] || touched_[b]) continue;
      if (!pinned_[b] && ConstantValue(*m_.blocks[b].block) && uses_[b][0].empty() &&
          !probed_[b][0]) {
        dead_[b] = true;  // a constant nobody reads any more
        changed_ = true;
        continue;
      }
      if (!MatrixOf(b) || Busy(b)) continue;
      const std::vector<double> a = *MatrixOf(b);
      if (!Trim(b, a) && !Bypass(b, a)) MultiplyIntoConsumer(b, a);
    }
    return changed_;
  }

  // A neighbour already changed in this pass.
  bool Busy(int b) const {
    bool busy = false;
    for (const auto& row : uses_[b])
      for (const Use& u : row) busy |= touched_[u.block];
    for (const SignalRef& d : m_.blocks[b].drivers) busy |= d.connected() && touched_[d.block];
    return busy;
  }

  void Touch(int b) {
    touched_[b] = true;
    for (const auto& row : uses_[b])
      for (const Use& u : row) touched_[u.block] = true;
    changed_ = true;
  }

  // Drops the rows nobody reads and the columns fed by nothing (or a 0).
  bool Trim(int b, const std::vector<double>& a) {
    const FlatBlock& fb = m_.blocks[b];
    const int rows = static_cast<int>(fb.block->outputs().size());
    const int cols = static_cast<int>(fb.drivers.size());
    std::vector<int> keep_rows, keep_cols;
    for (int r = 0; r < rows; ++r)
      if (!uses_[b][r].empty() || probed_[b][r]) keep_rows.push_back(r);
    for (int c = 0; c < cols; ++c)
      if (!ZeroSource(fb.drivers[c])) keep_cols.push_back(c);
    if (keep_rows.empty()) {
      dead_[b] = true;
      Touch(b);
      return true;
    }
    if (static_cast<int>(keep_rows.size()) == rows && static_cast<int>(keep_cols.size()) == cols)
      return false;
    std::vector<double> na;
    std::vector<SignalRef> nd;
    for (int c : keep_cols) nd.push_back(fb.drivers[c]);
    for (int r : keep_rows)
      for (int c : keep_cols) na.push_back(a[r * cols + c]);
    for (size_t nr = 0; nr < keep_rows.size(); ++nr)
      for (const Use& u : uses_[b][keep_rows[nr]])
        m_.blocks[u.block].drivers[u.input].port = static_cast<int>(nr);
    for (Probe& p : m_.probes)
      if (p.signal.block == b && !p.is_state())
        p.signal.port = static_cast<int>(
            std::find(keep_rows.begin(), keep_rows.end(), p.signal.port) - keep_rows.begin());
    Replace(b, keep_rows, nd, std::move(na));
    Touch(b);
    return true;
  }

  // A pass-through (each row copies one input) is bypassed: each output is
  // its input as its readers see it — the same when the input is made at
  // this block's rate, or when every reader (and no probe) samples it at
  // this rate.
  bool Bypass(int b, const std::vector<double>& a) {
    const FlatBlock& fb = m_.blocks[b];
    const int rows = static_cast<int>(fb.block->outputs().size());
    const int cols = static_cast<int>(fb.drivers.size());
    std::vector<int> source(rows, -1);
    bool identity = true;
    for (int r = 0; r < rows && identity; ++r)
      for (int c = 0; c < cols; ++c) {
        const double v = a[r * cols + c];
        if (v == 0) continue;
        if (v != 1 || source[r] >= 0) identity = false;
        source[r] = c;
      }
    for (int r = 0; r < rows; ++r) identity &= source[r] >= 0;
    for (int r = 0; r < rows && identity && Period(b) != 1; ++r) {
      const SignalRef in = fb.drivers[source[r]];
      if (in.connected() && Period(in.block) == Period(b)) continue;
      identity = ConsumersAtPeriod(b, Period(b)) && !probed_[b][r];
    }
    if (!identity) return false;
    for (int r = 0; r < rows; ++r) {
      const SignalRef through = fb.drivers[source[r]];
      for (const Use& u : uses_[b][r]) m_.blocks[u.block].drivers[u.input] = through;
      for (Probe& p : m_.probes)
        if (!p.is_state() && SameSignal(p.signal, {b, r})) p.signal = through;
    }
    dead_[b] = true;
    Touch(b);
    return true;
  }

  // All outputs feed one linear consumer of this rate: multiplied into it.
  bool MultiplyIntoConsumer(int b, const std::vector<double>& a) {
    const FlatBlock& fb = m_.blocks[b];
    const int rows = static_cast<int>(fb.block->outputs().size());
    const int cols = static_cast<int>(fb.drivers.size());
    int consumer = -1;
    bool single = true;
    for (int r = 0; r < rows; ++r) {
      if (probed_[b][r]) single = false;
      for (const Use& u : uses_[b][r]) {
        if (consumer >= 0 && u.block != consumer) single = false;
        consumer = u.block;
      }
    }
    if (!single || consumer < 0 || consumer == b || touched_[consumer] || !MatrixOf(consumer) ||
        Period(consumer) != Period(b))
      return false;
    const std::vector<double> ca = *MatrixOf(consumer);
    const FlatBlock& cb = m_.blocks[consumer];
    const int crows = static_cast<int>(cb.block->outputs().size());
    const int ccols = static_cast<int>(cb.drivers.size());
    std::vector<SignalRef> nd;
    auto column = [&](SignalRef s) {
      for (size_t k = 0; k < nd.size(); ++k)
        if (SameSignal(nd[k], s)) return static_cast<int>(k);
      nd.push_back(s);
      return static_cast<int>(nd.size() - 1);
    };
    std::vector<std::vector<std::pair<int, double>>> terms(crows);
    for (int j = 0; j < ccols; ++j) {
      const SignalRef d = cb.drivers[j];
      for (int i = 0; i < crows; ++i) {
        const double cij = ca[i * ccols + j];
        if (d.connected() && d.block == b) {
          for (int k = 0; k < cols; ++k)
            terms[i].push_back({column(fb.drivers[k]), cij * a[d.port * cols + k]});
        } else {
          terms[i].push_back({column(d), cij});
        }
      }
    }
    std::vector<double> na(crows * nd.size(), 0.0);
    for (int i = 0; i < crows; ++i)
      for (const auto& [k, v] : terms[i]) na[i * nd.size() + k] += v;
    std::vector<int> all_rows(crows);
    for (int r = 0; r < crows; ++r) all_rows[r] = r;
    Replace(consumer, all_rows, nd, std::move(na));
    dead_[b] = true;
    touched_[consumer] = true;
    Touch(b);
    return true;
  }

  int Compact() {
    std::vector<int> index(m_.blocks.size(), -1);
    std::vector<FlatBlock> live;
    for (size_t b = 0; b < m_.blocks.size(); ++b)
      if (!dead_[b]) {
        index[b] = static_cast<int>(live.size());
        live.push_back(std::move(m_.blocks[b]));
      }
    const int removed = static_cast<int>(m_.blocks.size() - live.size());
    for (FlatBlock& fb : live)
      for (SignalRef& d : fb.drivers)
        if (d.connected()) d.block = index[d.block];
    for (Probe& p : m_.probes) p.signal.block = index[p.signal.block];
    m_.blocks = std::move(live);
    m_.box_inputs.clear();  // the fused model is for running, not for port look-ups
    m_.box_outputs.clear();
    m_.order = ScheduleOrder(m_);
    return removed;
  }

  Model& m_;
  std::vector<bool> dead_;
  std::vector<std::vector<std::vector<Use>>> uses_;
  std::vector<std::vector<bool>> probed_;
  std::vector<std::optional<std::vector<double>>> matrices_;  // per block, once found_
  std::vector<bool> found_;
  std::vector<bool> touched_;  // in this pass
  std::vector<bool> pinned_;   // changed by an event
  bool changed_ = false;
};

}  // namespace

int FuseLinearBlocks(Model& model) {
  // The blocks events change stay as drawn (the simulator swaps them by
  // path at each event); the rest fuse around them.
  return Fuser(model).Run();
}

}  // namespace e2e
