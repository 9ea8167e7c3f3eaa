// What the subcommands share: options, output, numbers.
#pragma once

#include <csignal>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/Context.h"
#include "engine/core/Stop.h"
#include "engine/io/Hdf5.h"
#include "engine/io/Json.h"
#include "engine/io/Series.h"
#include "engine/model/Model.h"
#include "primitives/support/Sample.h"
#include "tools/cli/Commands.h"

namespace e2e {

// A diagram loaded with the standard primitives.
Model LoadWithStandardPrimitives(const std::string& file, const ModelOptions& options);

// Options of the analysis commands: --set values, no duration needed.
// --fmin and --fmax (their defaults when not given), checked: positive,
// fmin below fmax, fmax at most Nyquist at `rate`.
std::pair<double, double> FrequencyBand(std::optional<double> fmin, std::optional<double> fmax,
                                        double default_min, double default_max, double rate);
// --start: "initial" (nothing: the diagram's own state) or "rest" (Rest.h).
// CheckStart refuses another word before anything is loaded.
void CheckStart(const std::string& start);
std::optional<RunState> StartState(const std::string& start, const Model& model);
// --compression (run, sweep): "" is gzip; another word than gzip, lz4,
// blosc or none, or the option without HDF5 output, is refused; a codec
// whose filter plugin this HDF5 lacks too, before anything runs.
Compression CompressionArg(const std::string& text, bool hdf5);
// `rate`, when given (--rate), overrides the diagram's.
ModelOptions AnalysisOptions(const std::vector<std::string>& sets,
                             std::optional<double> rate = std::nullopt);

// A number as CSV writes it (shortest round trip), "nan" and "inf" spelled out.
std::string Number(double v);
// The same for JSON, with null for non-finite values.
std::string JsonNumber(double v);

// `text` to the file, or to stdout when path is empty.
void WriteOut(const std::string& path, const std::string& text);

void PrintWarnings(const Model& m);

// Why `text` is not a run seed (a whole number from 0 to 2^64 − 1, in
// decimal digits), or "" when it is one.
std::string SeedProblem(const std::string& text);

// Catches SIGINT, SIGTERM and SIGHUP for its lifetime (the previous
// handlers come back): StopSignal() then says which one came, or 0.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction saved_[3];
};
// (The flag is the engine's, engine/core/Stop.h: RequestStop(signo) acts as
// if `signo` had come — e2esim-mpi: another rank was sent it — and the
// engine's long builds stop on it.)
int StopSignal();
const char* SignalName(int signo);

}  // namespace e2e
