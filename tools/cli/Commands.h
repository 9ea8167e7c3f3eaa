// The subcommands of the e2esim executable. Each returns the exit status:
// 0 success, 2 bad diagram or command line, 1 a failure while running.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace e2e {

struct RunArgs {
  std::string diagram;
  std::string output;  // empty: stdout
  std::optional<double> duration, rate;
  std::vector<std::string> sets;
  std::vector<std::string> probes;  // --probe SIGNAL (or a wildcard), added to the diagram's
  std::vector<std::string> events;  // --event T:NAME=VALUE
  std::uint64_t seed = 0;
  bool quiet = false;
  bool keep_partial = false;    // on SIGINT/SIGTERM/SIGHUP, keep the rows so far as OUTPUT.partial
  bool float32 = false;         // HDF5: store the probes as float32 (lossy)
  std::string compression;      // HDF5: gzip (default), lz4, blosc, none
  std::string batch = "exact";  // engine/compile/Batch.h: exact, fast or off
  int threads = 1;
  std::string start = "initial";  // initial (the diagram's own state) or rest (Rest.h)
};

int RunCommand(const RunArgs& args);
int CheckCommand(const std::string& diagram, const std::vector<std::string>& sets);
int ListCommand(const std::string& type);

// Eigenvectors are scaled so that their largest component is 1, or the
// component `normalize` (a state name) when given.
int ModesCommand(const std::string& diagram, const std::vector<std::string>& sets,
                 std::optional<double> rate, bool json, const std::string& normalize);

struct TfArgs {
  std::string diagram, in, out, output;
  std::optional<double> rate;  // --rate: overrides the diagram's
  double fmin = 0.1, fmax = 100;
  int points = 200;
  bool measure = false;
  bool noise = false;  // --measure: keep the diagram's noise sources on
  double amplitude = 1, settle = 10, cycles = 20;
  std::vector<std::string> sets;
};
int TfCommand(const TfArgs& args);

struct BudgetArgs {
  std::string diagram, out, output;
  std::optional<double> rate, fmin, fmax, duration;
  std::optional<int> points;      // log-spaced points (200); not with --simulate
  bool simulate = false;          // a run's ASD of --out beside, at its Welch frequencies
  std::string start = "initial";  // --simulate: initial or rest, as run's
  long segment = 0;
  std::vector<std::string> sets;
};
int BudgetCommand(const BudgetArgs& args);

struct LoopArgs {
  std::string diagram, open, output;  // output: the L, S, T table as CSV (none: not written)
  std::optional<double> rate, fmin, fmax;
  int points = 2000;
  bool json = false;
  std::vector<std::string> sets;
};
int LoopCommand(const LoopArgs& args);

struct LinearizeArgs {
  std::string diagram, output;  // output: JSON (default, stdout) or .h5
  std::optional<double> rate;   // --rate: overrides the diagram's
  std::vector<std::string> in, out, sets;
};
int LinearizeCommand(const LinearizeArgs& args);

struct DrawArgs {
  std::string diagram, output;  // .dot (default, stdout), .svg, .png, .pdf
  int depth = -1;               // box instances at this depth drawn as one node; -1: none
  std::vector<std::string> sets;
};
int DrawCommand(const DrawArgs& args);

// asd, csd, coherence, tfestimate: a run's CSV or HDF5 file.
struct SpectrumArgs {
  std::string file, output;
  std::string channels;  // asd: comma-separated signals (empty: all)
  std::string x, y;      // the others: from x to y
  long segment = 0;
  double overlap = 0.5;
  std::string window = "hann", average = "mean", detrend = "constant";
  double settle = 0;  // seconds dropped from the start
  int prewhiten = 0;  // N-th differences before, divided out after
  bool rms = false;   // asd: the cumulative RMS beside each ASD
  std::string band;   // asd: "A:B" Hz — print each signal's RMS in that band instead
};
int AsdCommand(const SpectrumArgs& args);
// kind: "csd", "coherence" or "tfestimate".
int CrossCommand(const SpectrumArgs& args, const std::string& kind);

struct PlotArgs {
  std::vector<std::string> files;
  std::string output, title, ylabel;
  std::string columns;  // comma-separated; empty: all
  std::string xrange;   // "A:B", the x axis shown; empty: all
};
int PlotCommand(const PlotArgs& args);

struct SweepArgs {
  std::string diagram, output;
  std::vector<std::string> sets, probes;
  long seeds = 1;
  std::uint64_t seed = 0;
  int threads = 0;  // 0: every core
  std::string reduce = "none", members;
  std::optional<double> duration, rate;
  long segment = 0;  // --reduce asd: samples per Welch segment
  bool resume = false, quiet = false;
  std::string compression;     // HDF5: gzip (default), lz4, blosc, none
  std::string format = "csv";  // a folder's member files: csv or npz
};
int SweepCommand(const SweepArgs& args);
int MergeCommand(const std::vector<std::string>& parts, const std::string& output);

struct FotonArgs {
  std::vector<std::string> files;
  double tolerance = 1e-6;  // the largest relative difference that counts as the same
  bool verbose = false;
};
int FotonCommand(const FotonArgs& args);

// "--set a.b=3" arguments into a map; throws DiagramError on a malformed one.
std::map<std::string, std::string> ParseSets(const std::vector<std::string>& sets);

}  // namespace e2e
