// Batches: identical box instances run as one block of lanes, for `run`.
//
// Instances of one box type whose flattened blocks have the same types, the
// same structure (port, state and section counts) and the same internal
// wiring — any parameter values — become one BatchBlock. Each of the box's
// blocks (after fusion, engine/compile/Fuse.h) is then one LaneKernel
// (engine/core/Lanes.h) over all the instances: instance l is lane l,
// its values stored side by side with those of the other lanes (structure
// of arrays), so that one step runs each kernel once over all lanes with
// SIMD instructions instead of once per instance.
//
// A batch is formed only when
//   - every block of the box has a lane kernel (RigidBody, WhiteNoise, the
//     fused controller, and any block that declares a matrix — Gain, Sum,
//     Matrix, fused matrices — or a filter module with feedthrough —
//     Filter, FilterBank; others keep the instances scalar),
//   - the instances run at the diagram's rate and the diagram has no
//     events, and
//   - treating the batch as one block leaves the schedule free of loops
//     (a signal from one instance through outside blocks into another's
//     feedthrough path is a loop of the batch with itself).
// Everything else of the diagram stays as it is. Signals that leave an
// instance, and probed ones, are outputs of the batch named by their
// paths; the states keep their names, so probes, FirstNonFinite and
// messages name the diagram's signals.
//
// Lanes run in chunks of 128 (values of one chunk stay in the L1 cache
// from one kernel to the next). With a LaneTeam of T threads the chunks
// are divided among them (batches of at least 8 chunks; below, a share is
// shorter than handing it over); lanes are independent, so the result is
// the same to the bit for any T.
//
// Arithmetic: LaneOptions::fma false (the default of `run`) gives the
// scalar engine's numbers; with fma, see engine/core/Lanes.h.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/Lanes.h"
#include "engine/model/Model.h"

namespace e2e {

struct BatchReport {
  struct Group {
    std::string box;  // the box type
    int instances = 0, blocks = 0;
  };
  std::vector<Group> batched;
  // Box types with at least 2 instances that stayed scalar, and why.
  std::vector<std::pair<std::string, std::string>> scalar;
};

// Replaces every batchable group of at least `min_instances` instances by
// a BatchBlock; reschedules the model. An instance that holds a block an
// event changes stays scalar (the simulator swaps that block by path).
BatchReport BatchInstances(Model& model, const LaneOptions& options, int min_instances = 2);

// Whether a block is a batch: its states, words, scratch and outputs are
// rows that threads share out by cache lines, so the plan starts each of
// them on a 64-byte boundary (engine/compile/Plan.h).
bool IsBatch(const Block& block);

// Threads that share a batch's chunks: the caller's own and T − 1 workers.
// Between jobs a worker spins (a step's batches are microseconds apart),
// and after 2 ms without one it sleeps until the next.
class LaneTeam {
 public:
  explicit LaneTeam(int threads);
  ~LaneTeam();
  LaneTeam(const LaneTeam&) = delete;
  LaneTeam& operator=(const LaneTeam&) = delete;
  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls job(context, t) for t = 0 … size() − 1, t = 0 on this thread, and
  // returns when all have returned. The workers compute in this thread's
  // floating-point mode (on x86, its MXCSR: subnormals flushed or not).
  void Run(void (*job)(const void* context, int t), const void* context);

 private:
  void Work(int t);
  std::vector<std::thread> workers_;
  std::atomic<long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> sleeping_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  void (*job_)(const void*, int) = nullptr;
  const void* context_ = nullptr;
  unsigned csr_ = 0;  // x86: the caller's MXCSR, which the workers take on
};

// Gives every batch of the plan's copies the team (nullptr: one thread).
class Plan;
void UseTeam(const std::vector<Block*>& copies, LaneTeam* team);

}  // namespace e2e
