// Where a run's recorded values go. The run call (engine/run/Run.h) decides
// which probes record at each step — probe i at the steps k with
// k % every_i == 0 — and hands every sink the row of each step at which
// some probe records (every step when there are no probes). A sink only
// stores or reduces: CSV, HDF5, NumPy archives, memory, statistics
// (engine/run/Sinks.h), or whatever a front end adds as one class.
#pragma once

#include <cstddef>
#include <string>

namespace e2e {

struct Row {
  long k = 0;    // the step
  double t = 0;  // its time, k / rate
  // Probe i's value at step k is *at[i] (value(i)), in the program's order
  // of probes (Program::probes()): read where the step wrote it, never
  // copied; meaningful only where records[i] is nonzero.
  const double* const* at = nullptr;
  const unsigned char* records = nullptr;
  bool all = false;  // every probe records at step k
  double value(std::size_t i) const { return *at[i]; }
};

class Sink {
 public:
  virtual ~Sink() = default;
  virtual void Write(const Row& row) = 0;
  // Once, after the last row: "complete", or why the run stopped. A sink
  // that is destroyed without it leaves nothing that looks like a result.
  virtual void Finish(const std::string& /*status*/) {}
};

}  // namespace e2e
