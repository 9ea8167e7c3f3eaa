// e2esim run: a diagram in the time domain, probes to CSV.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "engine/compile/Fuse.h"
#include "engine/io/Csv.h"
#include "engine/run/Simulator.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

// Streams probe rows as CSV: "t,<probes>", one row for every step at which
// some probe records; a probe that does not record at that step (every > 1)
// leaves its field empty.
class CsvRecorder {
 public:
  CsvRecorder(const Model& m, const Simulator& sim, std::FILE* out) : out_(out), rate_(m.rate) {
    std::string header = "t";
    for (const Probe& p : m.probes) {
      header += "," + p.name;
      values_.push_back(sim.Signal(p.signal));
      every_.push_back(p.every);
    }
    header += "\n";
    std::fputs(header.c_str(), out_);
  }
  ~CsvRecorder() { Flush(); }

  void Record(long k) {
    bool any = every_.empty();
    for (long e : every_) any |= k % e == 0;
    if (!any) return;
    AppendNumber(buffer_, k / rate_);
    for (size_t i = 0; i < values_.size(); ++i) {
      buffer_ += ',';
      if (k % every_[i] == 0) AppendNumber(buffer_, *values_[i]);
    }
    buffer_ += '\n';
    if (buffer_.size() > (1 << 16)) Flush();
  }
  void Flush() {
    std::fwrite(buffer_.data(), 1, buffer_.size(), out_);
    buffer_.clear();
  }

 private:
  std::FILE* out_;
  double rate_;
  std::vector<const double*> values_;
  std::vector<long> every_;
  std::string buffer_;
};

}  // namespace

int RunCommand(const RunArgs& args) {
  ModelOptions options;
  options.sets = ParseSets(args.sets);
  options.duration = args.duration;
  options.rate = args.rate;
  options.seed = args.seed;
  Model model = LoadWithStandardPrimitives(args.diagram, options);
  if (!args.quiet) PrintWarnings(model);
  FuseLinearBlocks(model);  // folds linear chains and controllers (engine/compile/Fuse.h)
  Simulator sim(model);

  // Write to a temporary file and rename it at the end, so a failed run
  // never leaves a file that looks like a result.
  const std::string partial = args.output.empty() ? "" : args.output + ".partial";
  std::FILE* out = stdout;
  if (!partial.empty()) {
    out = std::fopen(partial.c_str(), "w");
    if (!out) throw DiagramError({}, "cannot write '" + args.output + "'");
  }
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
  try {
    CsvRecorder recorder(model, sim, out);
    RunModel(
        model, sim, [&](long k) { recorder.Record(k); }, progress);
  } catch (...) {
    if (show_progress) std::fputs("\n", stderr);
    if (!partial.empty()) {
      std::fclose(out);
      std::filesystem::remove(partial);
    }
    throw;
  }
  if (show_progress) std::fputs("\r\033[K", stderr);
  if (!partial.empty()) {
    if (std::fclose(out) != 0) throw DiagramError({}, "cannot write '" + args.output + "'");
    std::filesystem::rename(partial, args.output);
  } else {
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace e2e
