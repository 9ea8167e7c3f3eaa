#include "engine/sweep/Sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <limits>
#include <system_error>
#include <thread>

#include "engine/compile/Compile.h"
#include "engine/core/Error.h"
#include "engine/core/Machine.h"
#include "engine/io/Csv.h"
#include "engine/io/Json.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"

namespace e2e {

namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t from = 0;
  for (size_t at; (at = s.find(sep, from)) != std::string::npos; from = at + 1)
    out.push_back(s.substr(from, at - from));
  out.push_back(s.substr(from));
  return out;
}

bool ReadNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

std::string Text(double v) {
  std::string s;
  AppendNumber(s, v);
  return s;
}

}  // namespace

SweepAxis ParseSweepAxis(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw DiagramError(AtSetting("set"),
                       "needs NAME=VALUE or NAME=a:b:n[:log] or NAME=v1,v2,…, not '" + arg + "'");
  SweepAxis axis{arg.substr(0, eq), {}};
  const std::string value = arg.substr(eq + 1);
  const SourceLocation where = AtSetting("set " + axis.name);
  if (value.find(':') != std::string::npos) {
    const auto parts = Split(value, ':');
    const bool log = parts.size() == 4 && parts[3] == "log";
    if (parts.size() != 3 && !log)
      throw DiagramError(where, "a range is a:b:n or a:b:n:log, not '" + value + "'");
    double a, b, n;
    if (!ReadNumber(parts[0], &a) || !ReadNumber(parts[1], &b))
      throw DiagramError(
          where, "the ends of a range are numbers, not '" + parts[0] + "' and '" + parts[1] + "'");
    if (!ReadNumber(parts[2], &n) || n < 1 || n != std::floor(n) || n > 1e7)
      throw DiagramError(
          where, "the number of values is a whole number from 1 up, not '" + parts[2] + "'");
    if (log && !(a > 0 && b > 0))
      throw DiagramError(where,
                         "a log range needs ends above 0, not " + parts[0] + " and " + parts[1]);
    const long count = static_cast<long>(n);
    for (long i = 0; i < count; ++i) {
      const double f = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
      const double v = count > 1 && i == count - 1 ? b
                       : log                       ? a * std::pow(b / a, f)
                                                   : a + (b - a) * f;
      axis.values.push_back(Text(v));
    }
  } else {
    axis.values = Split(value, ',');
    for (const auto& v : axis.values)
      if (v.empty()) throw DiagramError(where, "an empty value in '" + value + "'");
  }
  return axis;
}

Reduce ParseReduce(const std::string& text) {
  if (text.empty() || text == "none") return Reduce::kNone;
  if (text == "asd") return Reduce::kAsd;
  if (text == "rms") return Reduce::kRms;
  if (text == "minmax") return Reduce::kMinMax;
  throw DiagramError(AtSetting("reduce"), "'" + text + "' is not one of asd, rms, minmax");
}

const char* ReduceName(Reduce r) {
  switch (r) {
    case Reduce::kAsd:
      return "asd";
    case Reduce::kRms:
      return "rms";
    case Reduce::kMinMax:
      return "minmax";
    default:
      return "none";
  }
}

void SweepDefinition::Check() const {
  if (seeds < 1) throw DiagramError(AtSetting("seeds"), "give 1 or more seeds");
  if (seeds > kMaxMembers)
    throw DiagramError(AtSetting("seeds"),
                       fmt::format("{} seeds: a sweep has at most {} members", seeds, kMaxMembers));
  long n = seeds;
  for (const SweepAxis& a : axes) {
    const long k = static_cast<long>(a.values.size());
    if (k > kMaxMembers / n)
      throw DiagramError(AtSetting("set " + a.name),
                         fmt::format("with it the sweep would have more than {} members "
                                     "(settings × seeds)",
                                     kMaxMembers));
    n *= k;
  }
  if (base_seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(seeds - 1))
    throw DiagramError(AtSetting("seed"), fmt::format("the run seeds {} … {} + {} pass 2^64 − 1",
                                                      base_seed, base_seed, seeds - 1));
}

long SweepDefinition::settings() const {
  long n = 1;
  for (const SweepAxis& a : axes) n *= static_cast<long>(a.values.size());
  return n;
}

std::vector<std::string> SweepDefinition::Setting(long s) const {
  std::vector<std::string> out(axes.size());
  for (size_t i = axes.size(); i-- > 0;) {
    const long n = static_cast<long>(axes[i].values.size());
    out[i] = axes[i].values[s % n];
    s /= n;
  }
  return out;
}

std::string SweepDefinition::Describe() const {
  std::string out = "{\"diagram\": " + JsonString(diagram) + ", \"axes\": [";
  for (size_t i = 0; i < axes.size(); ++i) {
    out +=
        (i ? ", " : "") + std::string("{\"name\": ") + JsonString(axes[i].name) + ", \"values\": [";
    for (size_t j = 0; j < axes[i].values.size(); ++j)
      out += (j ? ", " : "") + JsonString(axes[i].values[j]);
    out += "]}";
  }
  out += fmt::format("], \"seeds\": {}, \"base_seed\": {}", seeds, base_seed);
  out += ", \"duration\": " + (duration ? Text(*duration) : std::string("null"));
  out += ", \"rate\": " + (rate ? Text(*rate) : std::string("null"));
  out += ", \"probes\": [";
  for (size_t i = 0; i < probes.size(); ++i) out += (i ? ", " : "") + JsonString(probes[i]);
  out += "], \"reduce\": " + JsonString(ReduceName(reduce));
  if (!sources.empty()) out += ", \"sources\": " + JsonString(sources);
  if (reduce == Reduce::kAsd)
    out += fmt::format(", \"segment\": {}, \"overlap\": {}, \"window\": {}", welch.segment,
                       Text(welch.overlap), JsonString(welch.window));
  return out + "}";
}

SweepRunner::Worker::Worker() = default;
SweepRunner::Worker::~Worker() = default;
SweepRunner::~SweepRunner() = default;

SweepRunner::SweepRunner(const SweepDefinition& definition, const Catalogue& primitives)
    : definition_(definition), primitives_(primitives), diagram_(LoadDiagram(definition.diagram)) {
  definition_.Check();
  definition_.sources = fmt::format("{:016x}", diagram_.digest);
  for (size_t i = 0; i < definition_.axes.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (definition_.axes[i].name == definition_.axes[j].name)
        throw DiagramError(AtSetting("set " + definition_.axes[i].name), "given twice");
  // The results' shape is the first setting's that builds; a setting that
  // does not is left to fail as its members. When none builds, the first
  // one's error is the sweep's.
  std::shared_ptr<const Program> program;
  std::optional<DiagramError> first_error;
  for (first_ = 0; first_ < definition_.settings(); ++first_) {
    try {
      program = Build(first_);
      break;
    } catch (const DiagramError& e) {
      if (!first_error) first_error = e;
      if (models_.size() < 16) models_[first_].failure = e.what();
    }
  }
  if (!program) throw *first_error;
  models_[first_].program = program;
  const Model* first = &program->model();
  for (const Probe& p : first->probes) {
    probes_.push_back({p.name, first->ProbeTarget(p), first->ProbeUnit(p), p.every / first->rate,
                       p.every, first->rate});
  }
  if (probes_.empty())
    throw DiagramError({definition_.diagram, 0},
                       "the diagram has no probes: a sweep would record nothing (add a <probe>, "
                       "or name the signals to probe)");
  // A member's series are held in memory (--reduce none and asd): one that
  // would not fit in half of this machine's memory is refused before any
  // member runs (it was a 10 GB allocation, or the kernel's OOM killer).
  if (definition_.reduce == Reduce::kNone || definition_.reduce == Reduce::kAsd) {
    double bytes = 0;
    for (const Probe& p : first->probes)
      bytes += static_cast<double>((first->steps + p.every - 1) / p.every) * sizeof(double);
    const double memory = MachineMemoryBytes();
    if (bytes > memory / 2)
      throw DiagramError(
          AtSetting("reduce " + std::string(ReduceName(definition_.reduce))),
          fmt::format("a member's probes hold {:.3g} GB ({} steps), more than half this "
                      "machine's memory ({:.3g} GB): reduce them as the run goes (rms or "
                      "minmax), shorten the duration, or give the probes every=\"N\"",
                      bytes * 1e-9, first->steps, memory * 1e-9));
  }
  // Every member's spectra would fail alike: refused before any runs.
  if (definition_.reduce == Reduce::kAsd)
    for (const Probe& p : first->probes) {
      const size_t samples = static_cast<size_t>((first->steps + p.every - 1) / p.every);
      const size_t n = WelchSegment(samples, definition_.welch);
      if (n < 4)
        throw DiagramError(AtSetting("segment"), fmt::format("a segment needs at least 4 samples, "
                                                             "not {}",
                                                             n));
      if (n > samples)
        throw DiagramError(
            AtSetting(definition_.welch.segment ? "segment" : "reduce asd"),
            fmt::format(
                "probe '{}' records {} samples, fewer than a segment of {}{}", p.name, samples, n,
                definition_.welch.segment ? "" : " (give a shorter segment, or a longer run)"));
    }
  CheckShapes();
}

namespace {

// How `m` differs from `first` in what a sweep's file holds one of for all
// members: the rate, the number of steps, the probes, their names and
// intervals. Empty when it does not.
std::string ShapeDifference(const Model& first, const Model& m) {
  if (m.rate != first.rate)
    return fmt::format("the rate ({:g} Hz, not the first member's {:g} Hz)", m.rate, first.rate);
  if (m.steps != first.steps)
    return fmt::format("the number of steps ({}, not the first member's {})", m.steps, first.steps);
  if (m.probes.size() != first.probes.size())
    return fmt::format("the probes ({} signals, not the first member's {})", m.probes.size(),
                       first.probes.size());
  for (size_t i = 0; i < m.probes.size(); ++i) {
    const Probe& a = first.probes[i];
    const Probe& b = m.probes[i];
    if (a.name != b.name || first.ProbeTarget(a) != m.ProbeTarget(b))
      return fmt::format("the probes ('{}' where the first member has '{}')", b.name, a.name);
    if (a.every != b.every)
      return fmt::format("how often '{}' is recorded (every {} steps, not {})", a.name, b.every,
                         a.every);
    if (a.filtered != b.filtered)
      return fmt::format("how '{}' is recorded ({}, not as the first member)", a.name,
                         b.filtered ? "decimated through its filter" : "plain samples");
  }
  return {};
}

}  // namespace

// Every setting against the first, before any member runs: a setting that
// changes the shape of the results (a parameter used as the rate or the
// duration, a probe's interval, a Matrix's rows that a wildcard probe
// counts) is refused, naming it; a setting that cannot be built is left to
// fail as its members (a failed member, as before).
void SweepRunner::CheckShapes() {
  const Model& first = models_[first_].program->model();
  for (long setting = first_ + 1; setting < definition_.settings(); ++setting) {
    std::shared_ptr<const Program> m;
    try {
      m = Build(setting);
    } catch (const DiagramError&) {
      continue;
    }
    const std::string difference = ShapeDifference(first, m->model());
    if (!difference.empty()) {
      const auto values = definition_.Setting(setting);
      std::string set;
      for (size_t i = 0; i < definition_.axes.size(); ++i)
        set += (set.empty() ? "" : " ") + definition_.axes[i].name + "=" + values[i];
      throw DiagramError(AtSetting("set " + set),
                         "this setting changes " + difference +
                             "; the members of a sweep share the first's rate, duration and "
                             "probes (docs/sweeps.md)");
    }
    if (models_.size() < 16) models_[setting].program = std::move(m);
  }
}

std::shared_ptr<const Program> SweepRunner::Build(long setting) const {
  ModelOptions options;
  const auto values = definition_.Setting(setting);
  for (size_t i = 0; i < definition_.axes.size(); ++i)
    options.sets[definition_.axes[i].name] = values[i];
  options.duration = definition_.duration;
  options.rate = definition_.rate;
  // As `run` does it (exact batches: the numbers of `run` bit for bit).
  CompileOptions compile;
  compile.probes = definition_.probes;
  return std::make_shared<const Program>(
      Compile(BuildModel(diagram_, definition_.diagram, primitives_, options), compile));
}

std::shared_ptr<const Program> SweepRunner::ProgramOf(long setting, std::string* failure) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = models_.find(setting);
    if (it != models_.end()) {
      *failure = it->second.failure;
      return it->second.program;
    }
  }
  // Built outside the lock (several settings at once); the first to finish keeps its own.
  Built built;
  try {
    built.program = Build(setting);
  } catch (const DiagramError& e) {
    built.failure = e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  // Keep a few: the settings in progress are among the most recent.
  while (models_.size() > 16) models_.erase(models_.begin());
  auto [it, fresh] = models_.emplace(setting, std::move(built));
  (void)fresh;
  *failure = it->second.failure;
  return it->second.program;
}

MemberResult SweepRunner::Run(long member, Worker& worker) {
  if (member < 0 || member >= definition_.members())
    throw std::out_of_range(fmt::format("member {} of {}", member, definition_.members()));
  const auto start = std::chrono::steady_clock::now();
  MemberResult r;
  r.member = member;
  const long setting = definition_.SettingOf(member);
  if (worker.setting != setting) {
    worker.sim.reset();
    worker.program = ProgramOf(setting, &r.message);
    worker.setting = setting;
    if (worker.program) worker.sim = std::make_unique<Simulator>(*worker.program);
  }
  if (!worker.program) {
    if (r.message.empty()) ProgramOf(setting, &r.message);
    return r;
  }
  const Program& program = *worker.program;
  const size_t n = program.probes().size();
  // Series are kept for kNone and kAsd (none: unless a member file takes
  // them); rms and min/max are accumulated as the run goes, in constant memory.
  try {
    std::unique_ptr<Sink> file = member_file_ ? member_file_(member, program) : nullptr;
    const bool keep =
        (definition_.reduce == Reduce::kNone && !file) || definition_.reduce == Reduce::kAsd;
    std::optional<MemorySink> memory;
    std::optional<StatsSink> stats;
    std::vector<Sink*> sinks;
    if (file) sinks.push_back(file.get());
    if (keep) sinks.push_back(&memory.emplace(program));
    if (definition_.reduce == Reduce::kRms || definition_.reduce == Reduce::kMinMax)
      sinks.push_back(&stats.emplace(program));
    RunControl control;
    control.seed = definition_.SeedOf(member);
    control.stop = worker.stop;
    if (e2e::Run(program, *worker.sim, sinks, control).stopped) {
      r.interrupted = true;
      r.message = "interrupted";
      return r;
    }
    if (file) file->Finish("complete");
    switch (definition_.reduce) {
      case Reduce::kNone:
        if (memory) r.data = std::move(memory->series());
        break;
      case Reduce::kAsd:
        for (size_t i = 0; i < n; ++i) {
          Spectrum s = WelchAsd(memory->series()[i], program.rate() / program.probes()[i].every,
                                definition_.welch);
          r.data.push_back(std::move(s.asd));
          r.frequencies.push_back(std::move(s.f));
        }
        break;
      case Reduce::kRms:
        for (size_t i = 0; i < n; ++i) r.data.push_back({stats->rms(i)});
        break;
      case Reduce::kMinMax:
        for (size_t i = 0; i < n; ++i) r.data.push_back({stats->min(i), stats->max(i)});
        break;
    }
    r.ok = true;
  } catch (const RunError& e) {
    r.message = e.what();
  } catch (const std::exception& e) {  // an ASD of too few samples, …
    r.message = e.what();
  }
  if (!r.ok) r.data.clear();
  if (r.ok && prepare_) prepare_(r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace e2e

namespace e2e {

namespace {

// Threads that run members and a queue of their results, passed on by the
// calling thread.
class MemberPool {
 public:
  MemberPool(SweepRunner& runner, const std::vector<long>& members, int threads,
             const std::function<bool()>& stop)
      : runner_(runner),
        members_(members),
        threads_(threads),
        queue_limit_(2 * static_cast<size_t>(threads)),
        running_(threads),
        stop_(stop) {}

  long Run(const std::function<void(MemberResult&&)>& done) {
    Start();
    long count = 0;
    try {
      count = PassOn(done);
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        halt_ = true;
      }
      room_.notify_all();
      for (auto& t : pool_) t.join();
      throw;
    }
    for (auto& t : pool_) t.join();
    if (failure_) std::rethrow_exception(failure_);
    return count;
  }

 private:
  // One thread: members until none is left or the sweep stops.
  void Work() {
    SweepRunner::Worker worker;
    worker.stop = [this] { return halt_.load(); };
    try {
      for (size_t i; !halt_ && (i = next_++) < members_.size();) {
        MemberResult r = runner_.Run(members_[i], worker);
        if (r.interrupted) break;
        std::unique_lock<std::mutex> lock(mutex_);
        room_.wait(lock, [&] { return halt_ || finished_.size() < queue_limit_; });
        if (finished_.size() < queue_limit_) {
          finished_.push_back(std::move(r));
          ready_.notify_one();
        }
        if (halt_) break;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
      halt_ = true;
      room_.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    ready_.notify_one();
  }

  void Start() {
    try {
      for (int t = 0; t < threads_; ++t) pool_.emplace_back([this] { Work(); });
    } catch (const std::system_error& e) {
      // The machine gives no more threads: the sweep goes on with those it
      // has, or, with none, fails saying why.
      {
        std::lock_guard<std::mutex> lock(mutex_);
        running_ -= threads_ - static_cast<int>(pool_.size());
      }
      if (pool_.empty())
        throw RunError(std::string("cannot start a thread for the sweep: ") + e.what());
    }
  }

  void HaltIfAsked() {
    if (stop_ && stop_() && !halt_) {
      halt_ = true;
      room_.notify_all();
    }
  }

  // Each result to `done` as it comes, until every thread has ended.
  long PassOn(const std::function<void(MemberResult&&)>& done) {
    long count = 0;
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait_for(lock, std::chrono::milliseconds(200),
                      [&] { return !finished_.empty() || running_ == 0; });
      if (finished_.empty() && running_ == 0) break;
      while (!finished_.empty()) {
        HaltIfAsked();
        // Stopping: the results not yet passed on are dropped (they are
        // still to be run, as the members stopped part way), so that the
        // stop waits for one write at most.
        if (halt_ && stop_ && stop_()) {
          finished_.clear();
          break;
        }
        MemberResult r = std::move(finished_.front());
        finished_.pop_front();
        room_.notify_one();
        lock.unlock();
        done(std::move(r));
        ++count;
        lock.lock();
      }
      HaltIfAsked();
    }
    return count;
  }

  SweepRunner& runner_;
  const std::vector<long>& members_;
  const int threads_;
  // Finished members wait to be written in a queue of at most two per
  // thread: a sweep whose writes are slower than its runs holds bounded
  // memory, and a stop request is answered after at most that many writes.
  const size_t queue_limit_;
  int running_;
  const std::function<bool()>& stop_;
  std::atomic<size_t> next_{0};
  std::atomic<bool> halt_{false};
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<MemberResult> finished_;
  std::exception_ptr failure_;
  std::vector<std::thread> pool_;
};

}  // namespace

long RunMembers(SweepRunner& runner, const std::vector<long>& members, int threads,
                const std::function<void(MemberResult&&)>& done,
                const std::function<bool()>& stop) {
  threads = std::max(1, std::min<int>(threads, static_cast<int>(members.size())));
  return MemberPool(runner, members, threads, stop).Run(done);
}

}  // namespace e2e
