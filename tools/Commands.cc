#include "tools/Commands.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "engine/Csv.h"
#include "engine/Fuse.h"
#include "engine/Model.h"
#include "engine/Registry.h"
#include "engine/Simulator.h"

namespace e2e {

std::map<std::string, std::string> ParseSets(const std::vector<std::string>& sets) {
  std::map<std::string, std::string> out;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw DiagramError({}, "--set needs NAME=VALUE, not '" + s + "'");
    out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return out;
}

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

void PrintWarnings(const Model& m) {
  for (const auto& w : m.warnings) std::cerr << w << "\n";
}

}  // namespace

int RunCommand(const RunArgs& args) {
  ModelOptions options;
  options.sets = ParseSets(args.sets);
  options.duration = args.duration;
  options.rate = args.rate;
  options.seed = args.seed;
  Model model = LoadModel(args.diagram, options);
  if (!args.quiet) PrintWarnings(model);
  FuseLinearBlocks(model);  // folds linear chains and controllers (engine/Fuse.h)
  Simulator::Relocate(model);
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

int CheckCommand(const std::string& diagram, const std::vector<std::string>& sets) {
  ModelOptions options;
  options.sets = ParseSets(sets);
  options.need_duration = false;
  Model m = LoadModel(diagram, options);
  fmt::print("{}: {} blocks, rate {} Hz, duration {} s ({} steps)\n", m.name, m.blocks.size(),
             m.rate, m.duration, m.steps);
  fmt::print("execution order:\n");
  int i = 0;
  for (int b : m.order) {
    const FlatBlock& fb = m.blocks[b];
    fmt::print("  {:4}  {:<32} {:<14}{}\n", ++i, fb.path, fb.type,
               fb.block->HasFeedthrough() ? "" : "  (no feedthrough)");
  }
  if (!m.probes.empty()) {
    fmt::print("probes:\n");
    for (const Probe& p : m.probes)
      fmt::print("  {:<20} {}{}\n", p.name, m.SignalName(p.signal),
                 p.every > 1 ? fmt::format("  every {}", p.every) : "");
  }
  PrintWarnings(m);
  return 0;
}

namespace {

void PrintPrimitive(const PrimitiveInfo& info) {
  fmt::print("{}\n  {}\n", info.type, info.summary);
  // Build a sample instance to read its ports from the same declarations
  // the engine uses.
  Diagram d;
  d.top.name = "list";
  BlockDef b{"sample", info.type, {}, {}, "."};
  for (const auto& [name, value] : info.sample) b.params.push_back({name, value, {}});
  d.top.blocks.push_back(b);
  ModelOptions options;
  options.need_duration = false;
  auto show = [](const PortSpec& p, bool output) {
    std::string s = p.name;
    if (!p.unit.empty()) s += " [" + p.unit + "]";
    if (output && !p.feedthrough) s += " (no feedthrough)";
    return s;
  };
  try {
    Model m = BuildModel(d, "list", options);
    const Block& block = *m.blocks[0].block;
    std::string ins, outs;
    for (const auto& p : block.inputs()) ins += (ins.empty() ? "" : ", ") + show(p, false);
    for (const auto& p : block.outputs()) outs += (outs.empty() ? "" : ", ") + show(p, true);
    fmt::print("  inputs:  {}\n  outputs: {}\n", ins.empty() ? "—" : ins, outs);
  } catch (const std::exception&) {
    fmt::print("  outputs: out\n");
  }
  if (!info.ports_note.empty()) fmt::print("  ports:   {}\n", info.ports_note);
  if (!info.params.empty()) fmt::print("  parameters:\n");
  for (const ParamSpec& p : info.params) {
    std::string def = p.required
                          ? "required"
                          : (p.default_value.empty() ? "optional" : "default " + p.default_value);
    fmt::print("    {:<14} {:<22} {}{}\n", p.name, "(" + def + ")",
               p.unit.empty() ? "" : "[" + p.unit + "] ", p.doc);
  }
}

}  // namespace

int ListCommand(const std::string& type) {
  if (!type.empty()) {
    const PrimitiveInfo* info = FindPrimitive(type);
    if (!info) {
      std::vector<std::string> names;
      for (const auto& p : Primitives()) names.push_back(p.type);
      const std::string near = NearestName(type, names);
      throw DiagramError({}, "unknown primitive type '" + type + "'" +
                                 (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    PrintPrimitive(*info);
    return 0;
  }
  for (const auto& p : Primitives()) {
    PrintPrimitive(p);
    fmt::print("\n");
  }
  return 0;
}

}  // namespace e2e
