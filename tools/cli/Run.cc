// e2esim run: a diagram in the time domain, probes to CSV or HDF5.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "engine/compile/Compile.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "engine/io/Npz.h"
#include "engine/run/Probes.h"
#include "engine/run/Simulator.h"
#include "tools/cli/Common.h"
#include "tools/cli/Output.h"

namespace e2e {

namespace {

struct Interrupted {
  int signo;
  long step;
};

// Where a run's recorded values go: one of the recorders below, chosen by
// the output's name. Record(k) after step k; Finish once, with the run's
// status ("complete", or why it stopped).
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void Record(long k) = 0;
  virtual void Finish(const std::string& status) = 0;
};

// Streams probe rows as CSV: "t,<probes>", one row for every step at which
// some probe records; a probe that does not record at that step (every > 1)
// leaves its field empty. Rows are written whole.
class CsvRecorder final : public Sink {
 public:
  CsvRecorder(const Model& m, const ProbeValues& values, OutputTarget& out)
      : out_(out), rate_(m.rate), values_(values) {
    buffer_ = "t";
    for (const Probe& p : m.probes) {
      buffer_ += "," + p.name;
      every_.push_back(p.every);
    }
    buffer_ += "\n";
  }

  void Record(long k) override {
    if (StopSignal()) throw Interrupted{StopSignal(), k};
    bool any = every_.empty();
    for (long e : every_) any |= k % e == 0;
    if (!any) return;
    AppendNumber(buffer_, k / rate_);
    for (size_t i = 0; i < values_.size(); ++i) {
      buffer_ += ',';
      if (k % every_[i] == 0) AppendNumber(buffer_, values_[i]);
    }
    buffer_ += '\n';
    if (buffer_.size() > (1 << 16)) Flush();
  }
  void Flush() {
    out_.Write(buffer_);
    buffer_.clear();
  }
  void Finish(const std::string&) override { Flush(); }

 private:
  OutputTarget& out_;
  double rate_;
  const ProbeValues& values_;
  std::vector<long> every_;
  std::string buffer_;
};

// Streams each probe into its own HDF5 dataset (engine/io/Hdf5.h), flushed
// to disk every few seconds of wall time, so that even a killed run leaves
// a file that reads back to there.
class Hdf5Recorder final : public Sink {
 public:
  Hdf5Recorder(const Model& m, const ProbeValues& values, const std::string& path, bool single,
               const std::string& shown, Compression compression)
      : values_(values), writer_(path, SeriesOf(m), single, shown, compression) {
    for (const Probe& p : m.probes) every_.push_back(p.every);
    next_.assign(every_.size(), 0);
    every_step_ = std::all_of(every_.begin(), every_.end(), [](long e) { return e == 1; });
    writer_.RootText("e2esim", E2ESIM_VERSION);
    writer_.RootText("diagram", m.file);
    writer_.RootText("model", m.name);
    writer_.RootNumber("rate", m.rate);
    writer_.RootNumber("duration", m.duration);
    writer_.RootInteger("steps", m.steps);
    writer_.RootInteger("seed", static_cast<std::int64_t>(m.seed));
    std::string sets, params = "{";
    for (const auto& [k, v] : m.sets) sets += (sets.empty() ? "" : " ") + k + "=" + v;
    for (const auto& [k, v] : m.parameters)
      params +=
          fmt::format("{}{}: {}", params.size() > 1 ? ", " : "", JsonString(k), JsonString(v));
    writer_.RootText("sets", sets);
    writer_.RootText("parameters", params + "}");
    writer_.RootText("status", "running");
    last_flush_ = std::chrono::steady_clock::now();
  }

  // Called for k = 0, 1, 2, …. When every probe records at every step, one
  // row a step (Hdf5Writer::Row); else each probe at its own steps,
  // its next one kept (no division per value).
  void Record(long k) override {
    if (StopSignal()) throw Interrupted{StopSignal(), k};
    if (every_step_) {
      double* row = writer_.Row();
      for (size_t i = 0; i < every_.size(); ++i) row[i] = values_[i];
      writer_.Commit();
    } else {
      for (size_t i = 0; i < every_.size(); ++i)
        if (k == next_[i]) {
          writer_.Append(i, values_[i]);
          next_[i] += every_[i];
        }
    }
    if ((k & 65535) == 65535) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_flush_ > std::chrono::seconds(5)) {
        writer_.Flush();
        last_flush_ = now;
      }
    }
  }
  void Finish(const std::string& status) override {
    writer_.RootText("status", status);
    writer_.Close();
  }

 private:
  static std::vector<Hdf5Writer::Series> SeriesOf(const Model& m) {
    std::vector<Hdf5Writer::Series> out;
    for (const Probe& p : m.probes) {
      out.push_back({p.name, m.ProbeTarget(p), m.ProbeUnit(p), p.every / m.rate});
    }
    return out;
  }
  const ProbeValues& values_;
  Hdf5Writer writer_;
  std::vector<long> every_, next_;
  bool every_step_ = false;
  std::chrono::steady_clock::time_point last_flush_;
};

// A NumPy archive (engine/io/Npz.h): the array t, the times of the rows a
// CSV would have (every step at which some probe records), and one array
// per probe of the values it records — the CSV's column without its empty
// fields, equal to it bit for bit.
class NpzRecorder final : public Sink {
 public:
  NpzRecorder(const Model& m, const ProbeValues& values, const std::string& path)
      : values_(values), rate_(m.rate), writer_(path, Names(m)) {
    for (const Probe& p : m.probes) every_.push_back(p.every);
    next_.assign(every_.size(), 0);
  }
  void Record(long k) override {
    if (StopSignal()) throw Interrupted{StopSignal(), k};
    bool any = every_.empty();
    for (size_t i = 0; i < every_.size(); ++i)
      if (k == next_[i]) {
        writer_.Append(i + 1, values_[i]);
        next_[i] += every_[i];
        any = true;
      }
    if (any) writer_.Append(0, static_cast<double>(k) / rate_);
  }
  void Finish(const std::string&) override { writer_.Close(); }

 private:
  static std::vector<std::string> Names(const Model& m) {
    std::vector<std::string> names{"t"};
    for (const Probe& p : m.probes) {
      if (p.name == "t")
        throw DiagramError(p.where,
                           "a probe named 't' in a NumPy archive would be the time's "
                           "array: name it otherwise");
      names.push_back(p.name);
    }
    return names;
  }
  const ProbeValues& values_;
  double rate_;
  NpzWriter writer_;
  std::vector<long> every_, next_;
};

// Loaded and compiled as `run` executes it, with the warnings it gives.
Model LoadForRun(const RunArgs& args) {
  ModelOptions options;
  options.sets = ParseSets(args.sets);
  options.duration = args.duration;
  options.rate = args.rate;
  options.seed = args.seed;
  options.events = args.events;
  Model model = LoadWithStandardPrimitives(args.diagram, options);
  CompileOptions compile;
  compile.probes = args.probes;
  compile.batching = ParseBatching(args.batch);
  // The state at rest is solved on the blocks themselves, not on batches of
  // them (engine/analysis/Rest.h): a run that starts there is not batched.
  if (args.start == "rest") compile.batching = CompileOptions::Batching::kOff;
  // Probes, fusion, batches: engine/compile/Compile.h.
  const BatchReport batches = CompileForRun(model, compile).batches;
  if (model.probes.empty() && !args.quiet)
    std::cerr << "e2esim: warning: the diagram has no probes; the output has the column t only\n";
  if (!args.quiet) PrintWarnings(model);
  if (args.threads > 1 && batches.batched.empty() && !args.quiet) {
    std::string why = args.start == "rest"  ? "--start rest runs without batches"
                      : args.batch == "off" ? "--batch off"
                                            : "no batch of identical box instances";
    for (const auto& [box, reason] : batches.scalar) why += fmt::format("; {}: {}", box, reason);
    std::cerr << "e2esim: warning: --threads " << args.threads
              << " shares nothing: the threads share batches' lanes, and there is none (" << why
              << ")\n";
  }
  return model;
}

}  // namespace

int RunCommand(const RunArgs& args) {
  // From the start: a signal during loading stops the run at its first step,
  // and none can fall between the temporary file and the handlers.
  const StopOnSignals stop;
  CheckStart(args.start);
  Model model = LoadForRun(args);
  Simulator sim(model, args.threads);
  const std::optional<RunState> rest = StartState(args.start, model);

  const bool hdf5 = HasHdf5Extension(args.output), npz = HasNpzExtension(args.output);
  if (args.float32 && !hdf5)
    throw DiagramError(AtSetting("float32"),
                       "--float32 applies to HDF5 output (-o NAME.h5); CSV and NumPy archives are "
                       "written in full");
  const Compression compression = CompressionArg(args.compression, hdf5);
  OutputTarget out(args.output,
                   hdf5 || npz ? OutputTarget::Kind::kFile : OutputTarget::Kind::kStream);
  const bool show_progress = !args.quiet && isatty(STDERR_FILENO) && model.steps > 100000;
  auto last = std::chrono::steady_clock::now();
  auto progress = [&](long k) {
    if (!show_progress || (k & 16383) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(250)) return;
    last = now;
    std::fprintf(stderr, "\re2esim: %3.0f%%  t = %.1f of %.1f s", 100.0 * k / model.steps,
                 k / model.rate, model.duration);
  };
  ProbeValues values(model, sim);
  std::unique_ptr<Sink> sink;
  if (hdf5)
    sink = std::make_unique<Hdf5Recorder>(model, values, out.temp_path(), args.float32, out.shown(),
                                          compression);
  else if (npz)
    sink = std::make_unique<NpzRecorder>(model, values, out.temp_path());
  else
    sink = std::make_unique<CsvRecorder>(model, values, out);
  try {
    RunModel(
        model, sim, [&](long k) { sink->Record(k); }, progress, &values, std::nullopt,
        rest ? &*rest : nullptr);
    sink->Finish("complete");
    out.Commit();
  } catch (const Interrupted& i) {
    if (show_progress) std::fputs("\n", stderr);
    const std::string when =
        fmt::format("t = {:g} s (step {} of {})", i.step / model.rate, i.step, model.steps);
    std::string kept = "no output written";
    if (args.keep_partial) {
      const std::string why =
          fmt::format("partial run: stopped by {} at {}", SignalName(i.signo), when);
      sink->Finish(why);
      kept = "partial output in " + out.KeepPartial("# e2esim: " + why);
    }
    std::cerr << "e2esim: error: stopped by " << SignalName(i.signo) << " at " << when << "; "
              << kept << "\n";
    return 128 + i.signo;
  } catch (...) {
    if (show_progress) std::fputs("\n", stderr);
    throw;
  }
  if (show_progress) std::fputs("\r\033[K", stderr);
  return 0;
}

}  // namespace e2e
