// Sweeps and ensembles: one diagram run many times, over the cartesian
// product of parameter values and over noise realizations (docs/sweeps.md).
//
// Members are numbered setting-major: member m is setting m / seeds, and
// realization j = m % seeds of it, whose run seed is base_seed + j; the
// random streams of a run follow from its seed (engine/core/Streams.h), so
// `e2esim run --seed base_seed+j --set …` reproduces any member, and the
// members' results do not depend on which thread, process or machine ran
// them, nor in what order. The realizations of one setting are independent;
// realization j of two settings is the same noise (common random numbers:
// settings are compared on the same ground motion).
//
// The diagram is parsed once; each setting's model is built once and shared
// read-only by the threads that run its members, each with its own plan.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/Spectrum.h"
#include "engine/compile/Compile.h"
#include "engine/core/Catalogue.h"
#include "engine/diagram/Diagram.h"
#include "engine/model/Model.h"

namespace e2e {

class Simulator;
class Sink;

// One swept parameter and its values, each text read as `--set` reads it.
struct SweepAxis {
  std::string name;
  std::vector<std::string> values;
};

// "NAME=a:b:n" (n values from a to b), "NAME=a:b:n:log" (log-spaced,
// a, b > 0), "NAME=v1,v2,…" or "NAME=v". Throws DiagramError at the
// setting "set NAME".
SweepAxis ParseSweepAxis(const std::string& arg);

enum class Reduce { kNone, kAsd, kRms, kMinMax };
// "none", "asd", "rms", "minmax"; throws DiagramError at the setting "reduce".
Reduce ParseReduce(const std::string& text);
const char* ReduceName(Reduce r);

struct SweepDefinition {
  std::string diagram;
  std::vector<SweepAxis> axes;
  long seeds = 1;
  std::uint64_t base_seed = 0;
  std::optional<double> duration, rate;
  std::vector<std::string> probes;  // --probe patterns, after the diagram's own
  // The digest of the diagram's files (Diagram::digest, in hex), set by
  // SweepRunner: --resume and merge refuse results of an edited diagram.
  std::string sources;
  Reduce reduce = Reduce::kNone;
  WelchOptions welch;  // --reduce asd

  // At most this many members (the results keep a row per member).
  static constexpr long kMaxMembers = 10'000'000;
  // Throws DiagramError, naming the argument, for no seeds, more members
  // than kMaxMembers (settings × seeds, checked without overflow), or run
  // seeds past 2^64 − 1. Every sweep (command line, Python, MPI) checks it.
  void Check() const;
  long settings() const;
  long members() const { return settings() * seeds; }
  long SettingOf(long member) const { return member / seeds; }
  std::uint64_t SeedOf(long member) const {
    return base_seed + static_cast<std::uint64_t>(member % seeds);
  }
  // The value of each axis at setting s (the first axis varies slowest).
  std::vector<std::string> Setting(long s) const;
  // The definition as canonical JSON: what a results file records, and
  // what --resume and merge compare.
  std::string Describe() const;
};

// What a member gave: its series, or their statistics.
struct MemberResult {
  long member = 0;
  bool ok = false;
  std::string message;  // why it failed
  double seconds = 0;   // wall time of its build and run
  // Per probe: the recorded series (kNone), the ASD (kAsd), {rms} (kRms),
  // {min, max} (kMinMax).
  std::vector<std::vector<double>> data;
  // kAsd: the frequencies of data[i], per probe (probes recorded at other
  // intervals have other grids)
  std::vector<std::vector<double>> frequencies;
  // The run was stopped part way (the worker's `stop` said so): nothing of
  // it is a result, and the member is still to be run.
  bool interrupted = false;
  // kNone, when the results file asked for it (SweepRunner::Prepare): each
  // probe's series as the file's chunks, already compressed (empty: the
  // file compresses data itself).
  std::vector<std::vector<std::vector<unsigned char>>> packed;
};

// The probes of the sweep's members: names, what they record, units and
// seconds between samples. Taken from the first setting's model.
struct SweepProbe {
  std::string name, channel, unit;
  double dx = 0;    // s between samples
  long every = 1;   // steps between samples
  double rate = 0;  // steps per second
};

class SweepRunner {
 public:
  // Parses the diagram and builds setting 0 (a DiagramError from either is
  // the sweep's: the whole sweep is refused before any member runs).
  SweepRunner(const SweepDefinition& definition, const Catalogue& primitives);
  ~SweepRunner();
  const SweepDefinition& definition() const { return definition_; }
  const std::vector<SweepProbe>& probes() const { return probes_; }

  // What one thread keeps between members: the plan of the setting it ran last.
  class Worker {
   public:
    Worker();
    ~Worker();
    // Polled every 4096 steps of a member's run (engine/run/Run.h): when it says true the run
    // stops and its result is `interrupted`.
    std::function<bool()> stop;

   private:
    friend class SweepRunner;
    long setting = -1;
    std::shared_ptr<const Program> program;
    std::unique_ptr<Simulator> sim;
  };
  // Runs member m. Safe to call from several threads, each with its own
  // Worker. A failure (a setting the diagram refuses, a value that became
  // non-finite) is the result's message; it throws only for a bad index.
  MemberResult Run(long member, Worker& worker);
  // Called on every result that is one by Run, in the thread that ran it,
  // before it is passed on: a results file compresses the series there, on
  // as many threads as the members run (set before any member runs).
  void Prepare(std::function<void(MemberResult&)> prepare) { prepare_ = std::move(prepare); }
  // Each member's run also written by a sink of its own (a folder's
  // member_<m>.csv or .npz), made by `file` in the thread that runs it and
  // finished when the run completes (a member that fails or is stopped
  // leaves none: the sink is destroyed unfinished). With --reduce none its
  // series are then not kept in the result. Set before any member runs.
  using MemberFile = std::function<std::unique_ptr<Sink>(long member, const Program&)>;
  void WriteMembers(MemberFile file) { member_file_ = std::move(file); }

 private:
  std::shared_ptr<const Program> Build(long setting) const;  // throws DiagramError
  void CheckShapes();                                        // throws DiagramError
  std::shared_ptr<const Program> ProgramOf(long setting, std::string* failure);
  SweepDefinition definition_;
  long first_ = 0;  // the first setting that builds: the results' shape is its
  const Catalogue& primitives_;
  Diagram diagram_;
  std::vector<SweepProbe> probes_;
  std::mutex mutex_;
  struct Built {
    std::shared_ptr<const Program> program;
    std::string failure;
  };
  std::map<long, Built> models_;
  std::function<void(MemberResult&)> prepare_;
  MemberFile member_file_;
};

// The q-quantile (0 ≤ q ≤ 1) of `values` by linear interpolation between
// order statistics (numpy's default); NaN when empty.
double Quantile(std::vector<double> values, double q);

}  // namespace e2e

namespace e2e {

// Runs the given members on `threads` threads (each with its own Worker);
// `done` is called on the calling thread with each result as it finishes
// (in no fixed order), and `stop` is polled there between results and at
// least every 200 ms: when it says true no further member starts, those
// running stop part way, finished results not yet passed on are dropped
// (all of these are still to be run), and the call returns once the
// threads have: a stop waits for the `done` in progress at most. At most
// two finished results per thread wait for `done`: runs faster than their
// writes wait for them. Returns the number of members passed on.
long RunMembers(SweepRunner& runner, const std::vector<long>& members, int threads,
                const std::function<void(MemberResult&&)>& done,
                const std::function<bool()>& stop = nullptr);

}  // namespace e2e
