// e2esim run: a diagram in the time domain, probes to CSV, HDF5 or a NumPy
// archive: the run's arguments read, the program compiled, one sink chosen.
#include "engine/run/Run.h"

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
#include "engine/io/Hdf5.h"
#include "engine/io/Npz.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tools/cli/Common.h"
#include "tools/cli/Output.h"

namespace e2e {

namespace {

// Loaded and compiled as `run` executes it, with the warnings it gives.
Program LoadForRun(const RunArgs& args) {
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
  Program program = Compile(std::move(model), compile);
  const BatchReport& batches = program.report().batches;
  if (program.probes().empty() && !args.quiet)
    std::cerr << "e2esim: warning: the diagram has no probes; the output has the column t only\n";
  if (!args.quiet) PrintWarnings(program.model());
  if (args.threads > 1 && batches.batched.empty() && !args.quiet) {
    std::string why = args.start == "rest"  ? "--start rest runs without batches"
                      : args.batch == "off" ? "--batch off"
                                            : "no batch of identical box instances";
    for (const auto& [box, reason] : batches.scalar) why += fmt::format("; {}: {}", box, reason);
    std::cerr << "e2esim: warning: --threads " << args.threads
              << " shares nothing: the threads share batches' lanes, and there is none (" << why
              << ")\n";
  }
  return program;
}

// The sink -o chooses: HDF5 (NAME.h5), a NumPy archive (NAME.npz) or CSV.
std::unique_ptr<Sink> SinkFor(const RunArgs& args, const Program& program, OutputTarget& out) {
  if (HasHdf5Extension(args.output))
    return std::make_unique<Hdf5Sink>(program, out.temp_path(), args.float32, out.shown(),
                                      CompressionArg(args.compression, true));
  if (HasNpzExtension(args.output)) return std::make_unique<NpzSink>(program, out.temp_path());
  return std::make_unique<CsvSink>(program, [&out](const std::string& text) { out.Write(text); });
}

}  // namespace

int RunCommand(const RunArgs& args) {
  // From the start: a signal during loading stops the run at its first step,
  // and none can fall between the temporary file and the handlers.
  const StopOnSignals stop;
  CheckStart(args.start);
  const Program program = LoadForRun(args);
  const Model& model = program.model();
  Simulator sim(program, args.threads);
  const std::optional<RunState> rest = StartState(args.start, model);

  const bool hdf5 = HasHdf5Extension(args.output), npz = HasNpzExtension(args.output);
  if (args.float32 && !hdf5)
    throw DiagramError(AtSetting("float32"),
                       "--float32 applies to HDF5 output (-o NAME.h5); CSV and NumPy archives are "
                       "written in full");
  CompressionArg(args.compression, hdf5);  // refused before anything runs
  OutputTarget out(args.output,
                   hdf5 || npz ? OutputTarget::Kind::kFile : OutputTarget::Kind::kStream);
  const bool show_progress = !args.quiet && isatty(STDERR_FILENO) && model.steps > 100000;
  auto last = std::chrono::steady_clock::now();
  RunControl control;
  control.start = rest ? &*rest : nullptr;
  control.stop = [] { return StopSignal() != 0; };
  control.progress = [&](long k) {
    if (!show_progress || (k & 16383) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(250)) return;
    last = now;
    std::fprintf(stderr, "\re2esim: %3.0f%%  t = %.1f of %.1f s", 100.0 * k / model.steps,
                 k / model.rate, model.duration);
  };
  const std::unique_ptr<Sink> sink = SinkFor(args, program, out);
  RunOutcome outcome;
  try {
    outcome = Run(program, sim, {sink.get()}, control);
  } catch (...) {
    if (show_progress) std::fputs("\n", stderr);
    throw;
  }
  if (outcome.stopped) {
    if (show_progress) std::fputs("\n", stderr);
    const int signo = StopSignal();
    const std::string when = fmt::format("t = {:g} s (step {} of {})", outcome.steps / model.rate,
                                         outcome.steps, model.steps);
    std::string kept = "no output written";
    if (args.keep_partial) {
      const std::string why =
          fmt::format("partial run: stopped by {} at {}", SignalName(signo), when);
      sink->Finish(why);
      kept = "partial output in " + out.KeepPartial("# e2esim: " + why);
    }
    std::cerr << "e2esim: error: stopped by " << SignalName(signo) << " at " << when << "; " << kept
              << "\n";
    return 128 + signo;
  }
  sink->Finish("complete");
  out.Commit();
  if (show_progress) std::fputs("\r\033[K", stderr);
  return 0;
}

}  // namespace e2e
