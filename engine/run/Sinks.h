// The sinks a run's rows go to (engine/run/Sink.h), each one class:
//
//   CsvSink     "t,<probes>" and a row per step at which some probe records,
//               a field left empty where a probe does not (`run`, a sweep's
//               member files)
//   Hdf5Sink    one dataset per probe, gwpy's TimeSeries layout, and the
//               run's description at the root (engine/io/Hdf5.h)
//   NpzSink     a NumPy archive: `t` (the CSV's row times) and one array per
//               probe, its CSV column without the empty fields, bit for bit
//   MemorySink  each probe's samples in memory (Python, sweeps, budgets,
//               the tests)
//   StatsSink   each probe's rms, minimum and maximum as the run goes, in
//               constant memory (a sweep's --reduce rms and minmax)
//   RowSink     a function called with each row (for code that embeds the
//               engine and for tests)
//
// Each is built for one program's probes; a sink receives rows only of the
// run of that program.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "engine/compile/Compile.h"
#include "engine/io/Hdf5.h"
#include "engine/io/Npz.h"
#include "engine/run/Sink.h"

namespace e2e {

class CsvSink final : public Sink {
 public:
  // `write` takes the text as it is made, in pieces of whole lines.
  CsvSink(const Program& program, std::function<void(const std::string&)> write);
  void Write(const Row& row) override;
  void Finish(const std::string& status) override;

 private:
  void Flush();
  std::function<void(const std::string&)> write_;
  size_t columns_;
  std::string buffer_;
};

class Hdf5Sink final : public Sink {
 public:
  // The file at `path` (shown in messages as `shown`); `single`: float32.
  Hdf5Sink(const Program& program, const std::string& path, bool single, const std::string& shown,
           Compression compression);
  void Write(const Row& row) override;
  // The status at the root; the file closed.
  void Finish(const std::string& status) override;

 private:
  Hdf5Writer writer_;
  size_t columns_;
  bool every_step_ = false;
  std::chrono::steady_clock::time_point last_flush_;
};

class NpzSink final : public Sink {
 public:
  // Refuses (DiagramError at the probe) a probe named t.
  NpzSink(const Program& program, const std::string& path);
  void Write(const Row& row) override;
  void Finish(const std::string& status) override;

 private:
  NpzWriter writer_;
  size_t columns_;
};

class MemorySink final : public Sink {
 public:
  explicit MemorySink(const Program& program);
  void Write(const Row& row) override {
    for (size_t i = 0; i < series_.size(); ++i)
      if (row.records[i]) series_[i].push_back(row.value(i));
  }
  // Probe i's samples: steps 0, every_i, 2·every_i, …
  std::vector<std::vector<double>>& series() { return series_; }

 private:
  std::vector<std::vector<double>> series_;
};

class StatsSink final : public Sink {
 public:
  explicit StatsSink(const Program& program);
  void Write(const Row& row) override;
  double rms(size_t i) const;
  // The first least and the last greatest sample (NaN-free: the run refuses NaN).
  double min(size_t i) const { return lo_[i]; }
  double max(size_t i) const { return hi_[i]; }

 private:
  std::vector<double> squares_, lo_, hi_;
  std::vector<long> count_;
};

class RowSink final : public Sink {
 public:
  explicit RowSink(std::function<void(const Row&)> each) : each_(std::move(each)) {}
  void Write(const Row& row) override { each_(row); }

 private:
  std::function<void(const Row&)> each_;
};

}  // namespace e2e
