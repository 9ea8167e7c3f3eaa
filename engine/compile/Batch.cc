#include "engine/compile/Batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "engine/compile/Capabilities.h"
#include "engine/core/Error.h"
#include "engine/core/Streams.h"
#include "engine/model/Scheduler.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace e2e {

// ---- The batch block -------------------------------------------------------------

namespace {

constexpr int kChunk = 128;  // lanes per chunk
static_assert(kChunk <= kMaxCallLanes, "a call's open inputs read kOpenLanes");
// Chunks a batch needs before its lanes are shared among threads: below,
// a step's share is shorter than handing it over (about a microsecond).
constexpr int kChunksToShare = 8;
constexpr int kMaxInputs = 256;  // of one block in a batch
constexpr int kZeroSource = INT_MIN;
constexpr int kInternal = INT_MIN + 1;  // while wiring: another block of the instance

struct Position {
  std::shared_ptr<const LaneKernel> kernel;
  std::vector<std::shared_ptr<const Block>> lanes;  // the scalar blocks, for Initialize
  std::vector<std::string> paths;                   // each lane's block path: its stream
  int outputs = 0, states = 0, words = 0, scratch = 0;
  int out_row = 0, x_row = 0, scratch_row = 0;
  long word_base = 0;        // in words: lane l's at word_base + l·words (or by rows)
  std::vector<int> sources;  // per input: internal row ≥ 0, external −1 − e, or kZeroSource
  bool for_outputs = false;  // needed by the batch's outputs (Output phase)
};

struct Op {
  int position;
  int kind;  // 0 Output, 1 Update, 2 both
};

struct BatchImpl {
  int lanes = 0, stride = 0;  // K and K rounded up to kLaneGroup
  std::vector<Position> positions;
  std::vector<Op> output_phase, update_phase, both_phase;
  int internal_rows = 0, externals = 0, scratch_rows = 0;
  std::vector<bool> external_feedthrough;
  std::vector<int> exported_rows;  // the batch's output o of lane l is row exported_rows[o]
  // Some input reads one of the batch's own outputs (another lane's): all
  // lanes' outputs must be out before any lane's input is read.
  bool self_driven = false;
};

// One call of a batch: each thread runs its share of the chunks with it.
struct Job {
  const BatchImpl* impl;
  const Frame* frame;
  const std::vector<Op>* ops;
  int phase;  // 0 output, 1 update, 2 both
  Tick tick;
  int chunks, threads;
};

}  // namespace

class BatchBlock final : public Primitive<BatchBlock> {
 public:
  BatchBlock(Signature s, std::shared_ptr<const BatchImpl> impl)
      : Primitive(std::move(s)), impl_(std::move(impl)) {}

  void Initialize(const Frame& f) const override {
    const BatchImpl& b = *impl_;
    std::vector<double> x;
    std::vector<std::uint64_t> words;
    std::fill(f.x, f.x + TotalStates(), 0.0);
    for (const Position& p : b.positions)
      for (int l = 0; l < b.lanes; ++l) {
        x.assign(p.states + 1, 0.0);
        words.assign(p.words + 1, 0);
        const Frame one{nullptr,      nullptr, x.data(),
                        words.data(), nullptr, BlockStream(f.run_seed, p.paths[l]),
                        f.run_seed};
        p.lanes[l]->Initialize(one);
        for (int s = 0; s < p.states; ++s)
          f.x[static_cast<size_t>(p.x_row + s) * b.stride + l] = x[s];
        if (p.kernel->WordsByRow()) {
          for (int i = 0; i < p.words; ++i)
            f.words[p.word_base + static_cast<long>(i) * b.stride + l] = words[i];
        } else {
          std::copy(words.begin(), words.begin() + p.words,
                    f.words + p.word_base + static_cast<long>(l) * p.words);
        }
      }
  }
  void Output(const Frame& f, Tick tick) const override { Run(f, 0, tick); }
  void Update(const Frame& f, Tick tick) const override { Run(f, 1, tick); }
  void OutputAndUpdate(const Frame& f, Tick tick) const override {
    if (impl_->self_driven) {
      Run(f, 0, tick);
      Run(f, 1, tick);
    } else {
      Run(f, 2, tick);
    }
  }
  void SetTeam(LaneTeam* team) { team_ = team; }

 private:
  size_t TotalStates() const {
    size_t n = 0;
    for (const Position& p : impl_->positions) n += static_cast<size_t>(p.states);
    return n * impl_->stride;
  }

  void Run(const Frame& f, int phase, Tick tick) const {
    const BatchImpl& b = *impl_;
    const std::vector<Op>& ops =
        phase == 0 ? b.output_phase : (phase == 1 ? b.update_phase : b.both_phase);
    const int chunks = (b.stride + kChunk - 1) / kChunk;
    const int threads = team_ ? team_->size() : 1;
    const Job job{&b, &f, &ops, phase, tick, chunks, threads};
    if (threads > 1 && chunks >= kChunksToShare) {
      team_->Run(&RunShare, &job);
    } else {
      for (int c = 0; c < chunks; ++c) RunChunk(job, c);
    }
  }

  static void RunShare(const void* context, int t) {
    const Job& job = *static_cast<const Job*>(context);
    const int threads = job.threads;
    const int first = static_cast<int>(static_cast<long>(job.chunks) * t / threads);
    const int last = static_cast<int>(static_cast<long>(job.chunks) * (t + 1) / threads);
    for (int c = first; c < last; ++c) RunChunk(job, c);
  }

  // Where one chunk's signals live. When one call does the whole step (both
  // phases), the signals between positions, the gathered inputs and the
  // kernels' scratch live only while this chunk runs, in a buffer of this
  // thread's of kChunk lanes a row that stays in the cache, not in rows over
  // every lane (which for many instances do not fit it: 10000 suspensions
  // then stream 23 rows less through the caches each step); otherwise in
  // the batch's scratch, from the Output phase to the Update phase.
  struct ChunkRows {
    int c0, n, real;  // the chunk's first lane, its lanes, those not padding
    size_t stride, at;
    double* signals;
    double* gathered;
    double* Row(int r) const { return signals + static_cast<size_t>(r) * stride + at; }
  };

  static ChunkRows RowsOf(const Job& job, int chunk) {
    const BatchImpl& b = *job.impl;
    ChunkRows r;
    r.c0 = chunk * kChunk;
    r.n = std::min(kChunk, b.stride - r.c0);
    r.real = std::max(0, std::min(r.n, b.lanes - r.c0));
    const bool local = job.phase == 2;
    r.stride = local ? kChunk : b.stride;
    r.at = local ? 0 : r.c0;
    r.signals = job.frame->scratch;
    if (local) {
      thread_local std::vector<double> buffer;
      const size_t rows = static_cast<size_t>(b.scratch_rows);
      if (buffer.size() < rows * kChunk + 8) buffer.resize(rows * kChunk + 8);
      const auto address = reinterpret_cast<std::uintptr_t>(buffer.data());
      r.signals = buffer.data() + ((64 - address % 64) % 64) / sizeof(double);  // a cache line
    }
    r.gathered = r.signals + static_cast<size_t>(b.internal_rows) * r.stride;
    return r;
  }

  // The inputs from outside, gathered into rows (those the phase may read:
  // the Output phase only those its outputs read directly).
  static void Gather(const Job& job, const ChunkRows& r) {
    const BatchImpl& b = *job.impl;
    for (int e = 0; e < b.externals; ++e) {
      if (job.phase == 0 && !b.external_feedthrough[e]) continue;
      double* row = r.gathered + static_cast<size_t>(e) * r.stride + r.at;
      const double* const* in = job.frame->in + static_cast<size_t>(e) * b.lanes + r.c0;
      for (int l = 0; l < r.real; ++l) row[l] = *in[l];
      for (int l = r.real; l < r.n; ++l) row[l] = 0;
    }
  }

  static void RunOps(const Job& job, const ChunkRows& r) {
    const BatchImpl& b = *job.impl;
    const Frame& f = *job.frame;
    const double* ins[kMaxInputs];
    for (const Op& op : *job.ops) {
      const Position& p = b.positions[op.position];
      for (size_t i = 0; i < p.sources.size(); ++i) {
        const int s = p.sources[i];
        ins[i] =
            s == kZeroSource
                ? kOpenLanes
                : (s >= 0 ? r.Row(s) : r.gathered + static_cast<size_t>(-1 - s) * r.stride + r.at);
      }
      const LaneFrame lf{
          ins,
          r.Row(p.out_row),
          static_cast<int>(r.stride),
          f.x + static_cast<size_t>(p.x_row) * b.stride + r.c0,
          r.Row(p.scratch_row),
          b.stride,
          f.words + p.word_base + static_cast<long>(r.c0) * (p.kernel->WordsByRow() ? 1 : p.words),
          r.c0,
          static_cast<int>(r.stride)};
      const int count = p.kernel->Random() ? r.real : r.n;
      if (count == 0) continue;
      switch (op.kind) {
        case 0:
          p.kernel->Output(lf, count, job.tick);
          break;
        case 1:
          p.kernel->Update(lf, count, job.tick);
          break;
        default:
          p.kernel->OutputAndUpdate(lf, count, job.tick);
      }
    }
  }

  // Padding lanes: uniform constants (LaneConstants) run them as a copy of
  // the batch with zero inputs; an offset could still drive them away. They
  // are kept at zero, and so finite.
  static void ZeroPadding(const Job& job, const ChunkRows& r) {
    const BatchImpl& b = *job.impl;
    for (const Op& op : *job.ops) {
      const Position& p = b.positions[op.position];
      for (int s = 0; s < p.states; ++s) {
        double* row = job.frame->x + static_cast<size_t>(p.x_row + s) * b.stride + r.c0;
        std::fill(row + r.real, row + r.n, 0.0);
      }
      for (int o = 0; o < p.outputs; ++o) {
        double* row = r.Row(p.out_row + o);
        std::fill(row + r.real, row + r.n, 0.0);
      }
    }
  }

  static void RunChunk(const Job& job, int chunk) {
    const ChunkRows r = RowsOf(job, chunk);
    Gather(job, r);
    RunOps(job, r);
    if (r.real < r.n) ZeroPadding(job, r);
    if (job.phase == 1) return;
    const BatchImpl& b = *job.impl;
    for (size_t o = 0; o < b.exported_rows.size(); ++o) {
      const double* row = r.Row(b.exported_rows[o]);
      double* out = job.frame->out + o * b.lanes + r.c0;
      for (int l = 0; l < r.real; ++l) out[l] = row[l];
    }
  }

  std::shared_ptr<const BatchImpl> impl_;
  LaneTeam* team_ = nullptr;
  friend void UseTeam(const std::vector<Block*>&, LaneTeam*);
};

bool IsBatch(const Block& block) { return dynamic_cast<const BatchBlock*>(&block) != nullptr; }

void UseTeam(const std::vector<Block*>& copies, LaneTeam* team) {
  for (Block* b : copies)
    if (auto* batch = dynamic_cast<BatchBlock*>(b)) batch->SetTeam(team);
}

// ---- The team --------------------------------------------------------------------

namespace {
inline void Pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}
}  // namespace

LaneTeam::LaneTeam(int threads) {
  try {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { Work(t); });
  } catch (const std::system_error& e) {
    // Those started are stopped and joined (a vector of running threads
    // must not be destroyed): the run fails saying why, not deadlocked.
    const int started = static_cast<int>(workers_.size()) + 1;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
    for (std::thread& w : workers_) w.join();
    throw RunError(fmt::format("cannot start {} threads (the machine gave {}): {}", threads,
                               started, e.what()));
  }
}

LaneTeam::~LaneTeam() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void LaneTeam::Run(void (*job)(const void*, int), const void* context) {
  job_ = job;
  context_ = context;
#if defined(__SSE2__)
  csr_ = _mm_getcsr();  // the caller's arithmetic mode (flushing subnormals: `run` does)
#endif
  pending_.store(size() - 1, std::memory_order_relaxed);
  // Posted, then sleepers counted (both sequentially consistent, as the
  // worker's count then read): a worker either sees the job or is counted.
  generation_.fetch_add(1);
  if (sleeping_.load() > 0) {
    { const std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_all();
  }
  job(context, 0);
  while (pending_.load(std::memory_order_acquire) != 0) Pause();
}

void LaneTeam::Work(int t) {
  long seen = 0;
  for (;;) {
    long g;
    int spins = 0;
    auto idle_since = std::chrono::steady_clock::now();
    while ((g = generation_.load(std::memory_order_acquire)) == seen) {
      if (stop_.load(std::memory_order_acquire)) return;
      Pause();
      // Spin for 2 ms (the clock read every 1024 turns: PAUSE takes a few
      // cycles on some processors and a hundred on others).
      if ((++spins & 1023) != 0 ||
          std::chrono::steady_clock::now() - idle_since < std::chrono::milliseconds(2))
        continue;
      // Long idle: sleep. The count is raised before the generation is read
      // again under the lock, so a job posted meanwhile is not missed.
      std::unique_lock<std::mutex> lock(mutex_);
      sleeping_.fetch_add(1);
      wake_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
      sleeping_.fetch_sub(1);
      idle_since = std::chrono::steady_clock::now();
    }
    seen = g;
#if defined(__SSE2__)
    if (_mm_getcsr() != csr_) _mm_setcsr(csr_);
#endif
    job_(context_, t);
    pending_.fetch_sub(1, std::memory_order_release);
  }
}

// ---- Forming batches ---------------------------------------------------------------

namespace {

int Depth(const std::string& path) {
  return static_cast<int>(std::count(path.begin(), path.end(), '.'));
}

std::string Parent(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

struct Instance {
  std::string path;
  std::vector<int> blocks;  // by position (sorted relative path)
};

struct Group {
  std::string box;
  std::vector<Instance> lanes;
  std::string key;
};

class Batcher {
 public:
  Batcher(Model& m, const LaneOptions& options)
      : m_(m), options_(options), pinned_(EventTargets(m)) {
    owner_.assign(m.blocks.size(), -1);
  }

  BatchReport Run(int min_instances) {
    FindGroups(min_instances);
    if (groups_.empty()) return report_;
    Exported();
    DropLoops();
    if (groups_.empty()) return report_;
    Rebuild();
    return report_;
  }

 private:
  // The instances of each box type, outermost first, grouped by structure.
  void FindGroups(int min_instances) {
    std::vector<std::pair<std::string, std::string>> instances(m_.box_types.begin(),
                                                               m_.box_types.end());
    std::stable_sort(instances.begin(), instances.end(),
                     [](const auto& a, const auto& b) { return Depth(a.first) < Depth(b.first); });
    // Which blocks each instance holds: by walking each block's path up.
    std::map<std::string, std::vector<int>> held;
    for (size_t b = 0; b < m_.blocks.size(); ++b) {
      std::string p = m_.blocks[b].path;
      for (;;) {
        if (m_.box_types.count(p)) held[p].push_back(static_cast<int>(b));
        if (p.empty()) break;
        p = Parent(p);
      }
    }
    std::vector<bool> taken(m_.blocks.size(), false);
    std::map<std::string, std::map<std::string, std::vector<Instance>>> by_type;
    std::vector<std::string> type_order;
    int depth = -1;
    auto flush = [&] {
      for (const std::string& type : type_order) {
        for (auto& [key, list] : by_type[type]) {
          if (static_cast<int>(list.size()) < min_instances) continue;
          std::string why;
          if (!Kernels(list, &why)) {
            report_.scalar.emplace_back(type, why);
            continue;
          }
          for (const Instance& in : list)
            for (int b : in.blocks) taken[b] = true;
          groups_.push_back({type, std::move(list), key});
        }
        if (by_type[type].size() > 1) {
          size_t big = 0;
          for (auto& kv : by_type[type]) big += kv.second.size() >= size_t(min_instances);
          if (big != by_type[type].size())
            report_.scalar.emplace_back(type, "its instances differ in structure");
        }
      }
      by_type.clear();
      type_order.clear();
    };
    for (const auto& [path, type] : instances) {
      if (Depth(path) != depth) {
        flush();
        depth = Depth(path);
      }
      const auto it = held.find(path);
      if (it == held.end() || it->second.empty()) continue;
      Instance in{path, it->second};
      bool free = true, rate = true;
      for (int b : in.blocks) {
        free = free && !taken[b] && !pinned_[b];
        rate = rate && m_.blocks[b].period == 1;
      }
      if (!free || !rate) continue;
      std::sort(in.blocks.begin(), in.blocks.end(),
                [&](int a, int b) { return m_.blocks[a].path < m_.blocks[b].path; });
      if (!by_type.count(type)) type_order.push_back(type);
      by_type[type][Key(in)].push_back(std::move(in));
    }
    flush();
    Own();
  }

  // Each grouped block's group, lane and position.
  void Own() {
    owner_.assign(m_.blocks.size(), -1);
    lane_.assign(m_.blocks.size(), -1);
    position_.assign(m_.blocks.size(), -1);
    for (size_t g = 0; g < groups_.size(); ++g)
      for (size_t l = 0; l < groups_[g].lanes.size(); ++l) {
        const auto& blocks = groups_[g].lanes[l].blocks;
        for (size_t p = 0; p < blocks.size(); ++p) {
          owner_[blocks[p]] = static_cast<int>(g);
          lane_[blocks[p]] = static_cast<int>(l);
          position_[blocks[p]] = static_cast<int>(p);
        }
      }
  }

  // An instance's structure: each block's relative path, type, counts, and
  // where each of its inputs comes from (another block of the instance by
  // position and port, or outside).
  std::string Key(const Instance& in) const {
    std::map<int, int> position;
    for (size_t i = 0; i < in.blocks.size(); ++i) position[in.blocks[i]] = static_cast<int>(i);
    std::string key;
    for (int b : in.blocks) {
      const FlatBlock& fb = m_.blocks[b];
      const Block& k = *fb.block;
      key += fmt::format("{}|{}|{}|{}|{}|{}|{}:", fb.path.substr(in.path.size()), fb.type,
                         k.inputs().size(), k.outputs().size(), k.state_names().size(),
                         k.signature().words, k.signature().scratch);
      for (const SignalRef& d : fb.drivers) {
        const auto p = d.connected() ? position.find(d.block) : position.end();
        key += p == position.end() ? std::string("e,") : fmt::format("{}.{},", p->second, d.port);
      }
      key += ";";
    }
    return key;
  }

  // Whether a block or a probe reads the output.
  bool Read(SignalRef s) {
    if (read_.empty()) {
      for (const FlatBlock& fb : m_.blocks)
        for (const SignalRef& d : fb.drivers)
          if (d.connected()) read_.insert({d.block, d.port});
      for (const Probe& pr : m_.probes)
        if (pr.is_state())
          for (size_t o = 0; o < m_.blocks[pr.signal.block].block->outputs().size(); ++o)
            read_.insert({pr.signal.block, static_cast<int>(o)});
        else
          read_.insert({pr.signal.block, pr.signal.port});
      read_.insert({-1, -1});  // filled
    }
    return read_.count({s.block, s.port}) > 0;
  }

  bool Kernels(const std::vector<Instance>& list, std::string* why) {
    const size_t n = list[0].blocks.size();
    std::vector<std::shared_ptr<const LaneKernel>> kernels;
    for (size_t p = 0; p < n; ++p) {
      std::vector<const Block*> lanes;
      for (const Instance& in : list) lanes.push_back(m_.blocks[in.blocks[p]].block.get());
      LaneOptions options = options_;
      options.read.assign(lanes[0]->outputs().size(), false);
      for (const Instance& in : list)
        for (size_t o = 0; o < options.read.size(); ++o)
          if (Read({in.blocks[p], static_cast<int>(o)})) options.read[o] = true;
      auto k = LanesOf(lanes, options);
      if (!k) {
        const FlatBlock& fb = m_.blocks[list[0].blocks[p]];
        *why =
            fmt::format(lanes[0]->body() ? "{} ({}) differs in structure between these instances"
                                         : "{} ({}) is not written as a body (engine/core/Body.h)",
                        fb.path, fb.type);
        return false;
      }
      if (static_cast<int>(lanes[0]->inputs().size()) > kMaxInputs) {
        *why = fmt::format("{} has more than {} inputs", m_.blocks[list[0].blocks[p]].path,
                           kMaxInputs);
        return false;
      }
      kernels.push_back(std::move(k));
    }
    kernels_.push_back(std::move(kernels));
    return true;
  }

  // The outputs each group exports: read outside its instance, or probed.
  void Exported() {
    exported_.assign(groups_.size(), {});
    auto mark = [&](int block, int port) {
      const int g = owner_[block];
      if (g >= 0) exported_[g].insert({position_[block], port});
    };
    for (size_t c = 0; c < m_.blocks.size(); ++c)
      for (const SignalRef& d : m_.blocks[c].drivers)
        if (d.connected() && !SameLane(d.block, static_cast<int>(c))) mark(d.block, d.port);
    for (const Probe& p : m_.probes)
      if (!p.is_state()) mark(p.signal.block, p.signal.port);
  }

  // Whether two blocks are of one instance of one group.
  bool SameLane(int a, int b) const {
    return owner_[a] >= 0 && owner_[a] == owner_[b] && lane_[a] == lane_[b];
  }

  // For group g: per position, the external inputs (index e) its outputs
  // depend on directly, by the positions' order in the model's schedule.
  struct Wiring {
    std::vector<int> order;                      // positions in schedule order
    std::vector<std::pair<int, int>> externals;  // (position, input) per e
    std::vector<std::vector<int>> sources;       // per position, input: row/ext/zero
    std::vector<std::set<int>> deps;             // per position
    std::vector<bool> for_outputs;               // per position
    std::vector<bool> external_feedthrough;      // per e
  };

  Wiring Wire(int g) const {
    const Group& gr = groups_[g];
    const Instance& first = gr.lanes[0];
    const int n = static_cast<int>(first.blocks.size());
    Wiring w;
    std::map<int, int> position;
    for (int p = 0; p < n; ++p) position[first.blocks[p]] = p;
    for (int b : m_.order)
      if (position.count(b)) w.order.push_back(position[b]);
    w.sources.resize(n);
    for (int p = 0; p < n; ++p) {
      const FlatBlock& fb = m_.blocks[first.blocks[p]];
      w.sources[p].resize(fb.drivers.size());
      for (size_t i = 0; i < fb.drivers.size(); ++i) {
        const SignalRef d = fb.drivers[i];
        const auto it = d.connected() ? position.find(d.block) : position.end();
        if (it != position.end()) {
          w.sources[p][i] = kInternal;  // resolved to a row in Make
          continue;
        }
        // Outside in some lane (or unconnected in every lane: zero).
        bool any = false;
        for (const Instance& in : gr.lanes) any |= m_.blocks[in.blocks[p]].drivers[i].connected();
        if (!any) {
          w.sources[p][i] = kZeroSource;
          continue;
        }
        w.sources[p][i] = -1 - static_cast<int>(w.externals.size());
        w.externals.push_back({p, static_cast<int>(i)});
      }
    }
    w.deps.assign(n, {});
    for (int p : w.order) {
      const FlatBlock& fb = m_.blocks[first.blocks[p]];
      for (size_t i = 0; i < fb.drivers.size(); ++i) {
        if (!fb.block->ReadsDirectly(static_cast<int>(i))) continue;
        const int s = w.sources[p][i];
        if (s == kZeroSource) continue;
        if (s != kInternal) {
          w.deps[p].insert(-1 - s);
        } else {
          const int q = position.at(fb.drivers[i].block);
          w.deps[p].insert(w.deps[q].begin(), w.deps[q].end());
        }
      }
    }
    w.for_outputs.assign(n, false);
    for (const auto& [p, port] : exported_[g]) w.for_outputs[p] = true;
    for (auto it = w.order.rbegin(); it != w.order.rend(); ++it) {
      const int p = *it;
      if (!w.for_outputs[p]) continue;
      const FlatBlock& fb = m_.blocks[first.blocks[p]];
      for (size_t i = 0; i < fb.drivers.size(); ++i)
        if (fb.block->ReadsDirectly(static_cast<int>(i)) && w.sources[p][i] == kInternal)
          w.for_outputs[position.at(fb.drivers[i].block)] = true;
    }
    w.external_feedthrough.assign(w.externals.size(), false);
    for (int p = 0; p < n; ++p)
      if (w.for_outputs[p])
        for (int e : w.deps[p]) w.external_feedthrough[e] = true;
    return w;
  }

  // Drops the groups that, each as one block, would close a loop.
  void DropLoops() {
    for (;;) {
      std::vector<Wiring> wiring;
      for (size_t g = 0; g < groups_.size(); ++g) wiring.push_back(Wire(static_cast<int>(g)));
      // Nodes: blocks outside groups, and one per group.
      const int n = static_cast<int>(m_.blocks.size());
      auto node = [&](int b) { return owner_[b] >= 0 ? n + owner_[b] : b; };
      const int nodes = n + static_cast<int>(groups_.size());
      std::vector<std::vector<int>> next(nodes);
      std::vector<int> indegree(nodes, 0);
      auto edge = [&](int from, int to) {
        next[from].push_back(to);
        ++indegree[to];
      };
      for (int c = 0; c < n; ++c) {
        const FlatBlock& fb = m_.blocks[c];
        for (size_t i = 0; i < fb.drivers.size(); ++i) {
          const SignalRef d = fb.drivers[i];
          if (!d.connected() || SameLane(d.block, c)) continue;
          bool through = fb.block->ReadsDirectly(static_cast<int>(i));
          if (owner_[c] >= 0) {
            // Feedthrough into the batch only where the batch's outputs read it.
            const int g = owner_[c];
            const Wiring& w = wiring[g];
            const int p = position_[c];
            through = false;
            for (size_t e = 0; e < w.externals.size(); ++e)
              if (w.externals[e] == std::make_pair(p, static_cast<int>(i)))
                through = w.external_feedthrough[e];
          }
          if (through) edge(node(d.block), node(c));
        }
      }
      std::vector<int> ready;
      for (int v = 0; v < nodes; ++v)
        if (indegree[v] == 0) ready.push_back(v);
      int done = 0;
      while (!ready.empty()) {
        const int v = ready.back();
        ready.pop_back();
        ++done;
        for (int u : next[v])
          if (--indegree[u] == 0) ready.push_back(u);
      }
      if (done == nodes) {
        wiring_ = std::move(wiring);
        return;
      }
      // The groups left with inputs unresolved are on or behind a loop: keep
      // them scalar (a loop of scalar blocks alone is the scheduler's to report).
      std::vector<bool> drop(groups_.size(), false);
      bool any = false;
      for (size_t g = 0; g < groups_.size(); ++g)
        if (indegree[n + g] > 0) drop[g] = any = true;
      if (!any) {
        wiring_ = std::move(wiring);
        return;
      }
      std::vector<Group> kept;
      std::vector<std::vector<std::shared_ptr<const LaneKernel>>> kernels;
      std::vector<std::set<std::pair<int, int>>> exported;
      for (size_t g = 0; g < groups_.size(); ++g) {
        if (drop[g]) {
          report_.scalar.emplace_back(groups_[g].box,
                                      "as one block its instances would close a loop through "
                                      "blocks outside them");
          continue;
        }
        kept.push_back(std::move(groups_[g]));
        kernels.push_back(std::move(kernels_[g]));
        exported.push_back(std::move(exported_[g]));
      }
      groups_ = std::move(kept);
      kernels_ = std::move(kernels);
      exported_ = std::move(exported);
      Own();
      if (groups_.empty()) return;
    }
  }

  void Rebuild() {
    const int n = static_cast<int>(m_.blocks.size());
    // Where each exported output of a lane goes: (batch index, port).
    std::map<std::pair<int, int>, SignalRef> moved;
    std::vector<FlatBlock> live;
    std::vector<int> index(n, -1);
    for (int b = 0; b < n; ++b)
      if (owner_[b] < 0) {
        index[b] = static_cast<int>(live.size());
        live.push_back(std::move(m_.blocks[b]));
      }
    std::vector<std::vector<std::pair<int, int>>> batch_drivers(groups_.size());
    std::vector<std::map<std::pair<int, int>, int>> state_index(groups_.size());
    std::vector<FlatBlock> batches;
    for (size_t g = 0; g < groups_.size(); ++g) {
      const int at = static_cast<int>(live.size() + batches.size());
      batches.push_back(Make(static_cast<int>(g), at, &moved, &batch_drivers[g], &state_index[g]));
      report_.batched.push_back({groups_[g].box, static_cast<int>(groups_[g].lanes.size()),
                                 static_cast<int>(groups_[g].lanes[0].blocks.size())});
    }
    auto remap = [&](SignalRef d) -> SignalRef {
      if (!d.connected()) return d;
      if (owner_[d.block] >= 0) return moved.at({d.block, d.port});
      return {index[d.block], d.port};
    };
    for (FlatBlock& fb : live)
      for (SignalRef& d : fb.drivers) d = remap(d);
    for (size_t g = 0; g < groups_.size(); ++g) {
      FlatBlock& fb = batches[g];
      for (size_t i = 0; i < batch_drivers[g].size(); ++i) {
        const auto [block, input] = batch_drivers[g][i];
        fb.drivers[i] = remap(m_.blocks[block].drivers[input]);
        fb.driver_where[i] = m_.blocks[block].driver_where[input];
      }
    }
    for (Probe& p : m_.probes) {
      const int b = p.signal.block;
      if (owner_[b] < 0) {
        p.signal.block = index[b];
        continue;
      }
      if (p.is_state()) {
        p.signal.block = static_cast<int>(live.size()) + owner_[b];
        p.state = state_index[owner_[b]].at({b, p.state});
      } else {
        p.signal = moved.at({b, p.signal.port});
      }
    }
    for (FlatBlock& fb : batches) live.push_back(std::move(fb));
    m_.blocks = std::move(live);
    m_.box_inputs.clear();
    m_.box_outputs.clear();
    m_.order = ScheduleOrder(m_);
  }

  FlatBlock Make(int g, int at, std::map<std::pair<int, int>, SignalRef>* moved,
                 std::vector<std::pair<int, int>>* drivers,
                 std::map<std::pair<int, int>, int>* states) {
    const Group& gr = groups_[g];
    const std::string base = Parent(gr.lanes[0].path);
    bool same_parent = true;
    for (const Instance& in : gr.lanes) same_parent = same_parent && Parent(in.path) == base;
    const std::string prefix = same_parent ? base : "";
    long words = 0;
    std::shared_ptr<BatchImpl> impl = Layout(g, &words);
    Programs(g, impl.get());
    Signature s = BatchSignature(g, at, prefix, words, impl.get(), moved, drivers, states);
    FlatBlock out;
    out.path = prefix;
    out.type = "Batch";
    out.where = m_.blocks[gr.lanes[0].blocks[0]].where;
    out.block = std::make_unique<BatchBlock>(std::move(s), std::move(impl));
    out.drivers.resize(drivers->size());
    out.driver_where.resize(drivers->size());
    return out;
  }

  // Where each position's rows are, its kernel and its lanes' blocks (moved
  // out of the model), and the rows its inputs read; `words` counts them.
  std::shared_ptr<BatchImpl> Layout(int g, long* words_out) {
    const Group& gr = groups_[g];
    const Wiring& w = wiring_[g];
    const int lanes = static_cast<int>(gr.lanes.size());
    const int stride = (lanes + kLaneGroup - 1) / kLaneGroup * kLaneGroup;
    const int n = static_cast<int>(gr.lanes[0].blocks.size());
    auto impl = std::make_shared<BatchImpl>();
    impl->lanes = lanes;
    impl->stride = stride;
    impl->positions.resize(n);
    int row = 0, x_row = 0, scratch_row = 0;
    long words = 0;
    for (int p = 0; p < n; ++p) {
      Position& pos = impl->positions[p];
      const Block& k = *m_.blocks[gr.lanes[0].blocks[p]].block;
      pos.kernel = kernels_[g][p];
      pos.outputs = static_cast<int>(k.outputs().size());
      pos.states = static_cast<int>(k.state_names().size());
      pos.words = k.signature().words;
      pos.scratch = k.signature().scratch;
      pos.out_row = row;
      row += pos.outputs;
      pos.x_row = x_row;
      x_row += pos.states;
      pos.scratch_row = scratch_row;
      scratch_row += pos.scratch;
      pos.word_base = words;
      words += static_cast<long>(pos.words) * stride;  // padded too: each position's on a line
      pos.for_outputs = w.for_outputs[p];
      for (const Instance& in : gr.lanes) {
        FlatBlock& fb = m_.blocks[in.blocks[p]];
        pos.paths.push_back(fb.path);
        pos.lanes.push_back(std::shared_ptr<const Block>(std::move(fb.block)));
      }
    }
    impl->internal_rows = row;
    impl->externals = static_cast<int>(w.externals.size());
    impl->external_feedthrough = w.external_feedthrough;
    // Kernel scratch after the internal signals and the gathered inputs.
    const int scratch_base = row + impl->externals;
    std::map<int, int> position;
    for (int p = 0; p < n; ++p) position[gr.lanes[0].blocks[p]] = p;
    for (int p = 0; p < n; ++p) {
      Position& pos = impl->positions[p];
      pos.scratch_row += scratch_base;
      pos.sources = w.sources[p];
      const FlatBlock& fb = m_.blocks[gr.lanes[0].blocks[p]];
      for (size_t i = 0; i < pos.sources.size(); ++i)
        if (pos.sources[i] == kInternal) {
          const SignalRef d = fb.drivers[i];
          pos.sources[i] = impl->positions[position.at(d.block)].out_row + d.port;
        }
    }
    impl->scratch_rows = scratch_base + scratch_row;

    *words_out = words;
    return impl;
  }

  // The step programs: the Output phase, the Update phase, and both at once.
  void Programs(int g, BatchImpl* impl) {
    const Group& gr = groups_[g];
    const Wiring& w = wiring_[g];
    const int n = static_cast<int>(gr.lanes[0].blocks.size());
    std::map<int, int> position;
    for (int p = 0; p < n; ++p) position[gr.lanes[0].blocks[p]] = p;
    for (int p : w.order)
      if (w.for_outputs[p]) impl->output_phase.push_back({p, 0});
    for (int p : w.order)
      if (!w.for_outputs[p]) impl->update_phase.push_back({p, 0});
    for (int p : w.order)
      if (impl->positions[p].states > 0 || impl->positions[p].scratch > 0)
        impl->update_phase.push_back({p, 1});
    {
      std::vector<int> at_order(n);
      for (size_t i = 0; i < w.order.size(); ++i) at_order[w.order[i]] = static_cast<int>(i);
      std::vector<std::vector<int>> after(n);
      for (int p = 0; p < n; ++p) {
        const Position& pos = impl->positions[p];
        if (pos.states == 0 && pos.scratch == 0) continue;
        int last = at_order[p];
        const FlatBlock& fb = m_.blocks[gr.lanes[0].blocks[p]];
        for (size_t i = 0; i < pos.sources.size(); ++i)
          if (w.sources[p][i] == kInternal)
            last = std::max(last, at_order[position.at(fb.drivers[i].block)]);
        after[w.order[last]].push_back(p);
      }
      for (int p : w.order) {
        const bool both = std::find(after[p].begin(), after[p].end(), p) != after[p].end();
        impl->both_phase.push_back({p, both ? 2 : 0});
        for (int u : after[p])
          if (u != p) impl->both_phase.push_back({u, 1});
      }
    }
  }

  // The batch's signature: inputs (e, lane), outputs (o, lane), states (s,
  // lane), with the diagram's names relative to `prefix`; where the lanes'
  // outputs and states went (moved, states) and what drives the inputs.
  Signature BatchSignature(int g, int at, const std::string& prefix, long words, BatchImpl* impl,
                           std::map<std::pair<int, int>, SignalRef>* moved,
                           std::vector<std::pair<int, int>>* drivers,
                           std::map<std::pair<int, int>, int>* states) {
    const Group& gr = groups_[g];
    const Wiring& w = wiring_[g];
    const int lanes = impl->lanes, stride = impl->stride;
    const int n = static_cast<int>(gr.lanes[0].blocks.size());
    auto relative = [&](const std::string& path) {
      return prefix.empty() ? path : path.substr(prefix.size() + 1);
    };
    Signature s;
    for (size_t e = 0; e < w.externals.size(); ++e) {
      const auto [p, i] = w.externals[e];
      for (int l = 0; l < lanes; ++l) {
        const int b = gr.lanes[l].blocks[p];
        const SignalRef d = m_.blocks[b].drivers[i];
        if (d.connected() && owner_[d.block] == g) impl->self_driven = true;
        s.In(relative(impl->positions[p].paths[l]) + "." +
             impl->positions[p].lanes[l]->inputs()[i].name);
        drivers->push_back({b, i});
      }
    }
    std::vector<std::pair<int, int>> exported(exported_[g].begin(), exported_[g].end());
    for (size_t o = 0; o < exported.size(); ++o) {
      const auto [p, port] = exported[o];
      impl->exported_rows.push_back(impl->positions[p].out_row + port);
      for (int l = 0; l < lanes; ++l) {
        std::vector<int> reads;
        for (int e : w.deps[p]) reads.push_back(e * lanes + l);
        const auto& spec = impl->positions[p].lanes[l]->outputs()[port];
        s.Out(relative(impl->positions[p].paths[l]) + "." + spec.name, spec.unit, reads);
        (*moved)[{gr.lanes[l].blocks[p], port}] = {at, static_cast<int>(o * lanes + l)};
      }
    }
    for (int p = 0; p < n; ++p) {
      const Position& pos = impl->positions[p];
      for (int st = 0; st < pos.states; ++st)
        for (int l = 0; l < stride; ++l) {
          if (l < lanes) {
            s.State(relative(pos.paths[l]) + "." + pos.lanes[l]->state_names()[st]);
            (*states)[{gr.lanes[l].blocks[p], st}] = (pos.x_row + st) * stride + l;
          } else {
            s.State(fmt::format("(lane padding {}.{})", p, st * stride + l));
          }
        }
    }
    s.Words(static_cast<int>(words));
    s.Scratch(impl->scratch_rows * stride);
    bool linear = true;
    for (const Position& pos : impl->positions) linear = linear && pos.lanes[0]->linear();
    s.Linear(linear);

    return s;
  }

  Model& m_;
  LaneOptions options_;
  std::set<std::pair<int, int>> read_;  // (block, output) read by a block or a probe
  BatchReport report_;
  std::vector<Group> groups_;
  std::vector<std::vector<std::shared_ptr<const LaneKernel>>> kernels_;
  std::vector<int> owner_, lane_, position_;  // by block: its group (or −1), lane, position
  std::vector<bool> pinned_;                  // by block: changed by an event
  std::vector<std::set<std::pair<int, int>>> exported_;
  std::vector<Wiring> wiring_;
};

}  // namespace

BatchReport BatchInstances(Model& model, const LaneOptions& options, int min_instances) {
  // An instance holding a block an event changes runs by itself, as drawn.
  return Batcher(model, options).Run(std::max(2, min_instances));
}

}  // namespace e2e
