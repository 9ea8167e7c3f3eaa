#include "tools/cli/Common.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "engine/analysis/Rest.h"
#include "engine/diagram/Diagram.h"
#include "engine/io/Csv.h"
#include "primitives/Registry.h"
#include "tools/cli/Output.h"

namespace e2e {

Model LoadWithStandardPrimitives(const std::string& file, const ModelOptions& options) {
  return LoadModel(file, StandardPrimitives(), options);
}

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

std::string SeedProblem(const std::string& text) {
  const std::string range = "must be a whole number from 0 to 18446744073709551615 (2^64 - 1)";
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return range;
  const std::string digits = text.substr(std::min(text.find_first_not_of('0'), text.size() - 1));
  const std::string max = "18446744073709551615";
  if (digits.size() > max.size() || (digits.size() == max.size() && digits > max)) return range;
  return {};
}

void PrintWarnings(const Model& m) {
  for (const Warning& w : m.warnings) std::cerr << WarningText(w) << "\n";
}

std::string Number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  std::string s;
  AppendNumber(s, v);
  return s;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? Number(v) : "null"; }

std::pair<double, double> FrequencyBand(std::optional<double> fmin, std::optional<double> fmax,
                                        double default_min, double default_max, double rate) {
  const double lo = fmin.value_or(default_min), hi = fmax.value_or(default_max);
  if (!(lo > 0) || !std::isfinite(hi) || !(hi > lo))
    throw DiagramError({}, "--fmin and --fmax must be positive frequencies, --fmin below --fmax");
  if (hi > rate / 2)
    throw DiagramError({}, fmt::format("--fmax {:g} Hz is above Nyquist ({:g} Hz at the diagram's "
                                       "rate)",
                                       hi, rate / 2));
  return {lo, hi};
}

void CheckStart(const std::string& start) {
  if (start != "initial" && start != "rest")
    throw DiagramError(AtSetting("start"), "must be initial or rest, not '" + start + "'");
}

Compression CompressionArg(const std::string& text, bool hdf5) {
  if (text.empty()) return Compression::kGzip;
  Compression c;
  if (!ParseCompression(text, &c))
    throw DiagramError(AtSetting("compression"),
                       "must be gzip, lz4, blosc or none, not '" + text + "'");
  if (!hdf5)
    throw DiagramError(AtSetting("compression"),
                       "applies to HDF5 output (-o NAME.h5); CSV is not compressed");
  try {
    RequireCompression(c);
  } catch (const RunError& e) {
    throw DiagramError(AtSetting("compression"), e.what());
  }
  return c;
}

std::optional<RunState> StartState(const std::string& start, const Model& model) {
  CheckStart(start);
  if (start == "initial") return std::nullopt;
  try {
    return RestState(model);
  } catch (const RunError& e) {
    throw DiagramError(AtSetting("start"), e.what());
  }
}

ModelOptions AnalysisOptions(const std::vector<std::string>& sets, std::optional<double> rate) {
  ModelOptions o;
  o.sets = ParseSets(sets);
  o.rate = rate;
  o.need_duration = false;
  return o;
}

void WriteOut(const std::string& path, const std::string& text) {
  OutputTarget out(path);
  out.Write(text);
  out.Commit();
}

namespace {
extern "C" void AskToStop(int signo) { RequestStop(signo); }
constexpr int kStopSignals[3] = {SIGINT, SIGTERM, SIGHUP};
}  // namespace

StopOnSignals::StopOnSignals() {
  ClearStopRequest();
  struct sigaction sa {};
  sa.sa_handler = AskToStop;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &sa, &saved_[i]);
}

StopOnSignals::~StopOnSignals() {
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &saved_[i], nullptr);
}

int StopSignal() { return StopRequestedBy(); }

const char* SignalName(int signo) {
  return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "SIGHUP";
}

}  // namespace e2e
