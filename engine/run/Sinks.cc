#include "engine/run/Sinks.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/core/Error.h"
#include "engine/io/Csv.h"
#include "engine/io/Json.h"

namespace e2e {

CsvSink::CsvSink(const Program& program, std::function<void(const std::string&)> write)
    : write_(std::move(write)), columns_(program.probes().size()) {
  buffer_ = "t";
  for (const Probe& p : program.probes()) buffer_ += "," + p.name;
  buffer_ += "\n";
}

void CsvSink::Write(const Row& row) {
  AppendNumber(buffer_, row.t);
  for (size_t i = 0; i < columns_; ++i) {
    buffer_ += ',';
    if (row.records[i]) AppendNumber(buffer_, row.value(i));
  }
  buffer_ += '\n';
  if (buffer_.size() > (1 << 16)) Flush();
}

void CsvSink::Flush() {
  write_(buffer_);
  buffer_.clear();
}

void CsvSink::Finish(const std::string&) { Flush(); }

namespace {

std::vector<Hdf5Writer::Series> SeriesOf(const Program& program) {
  const Model& m = program.model();
  std::vector<Hdf5Writer::Series> out;
  for (const Probe& p : m.probes)
    out.push_back({p.name, m.ProbeTarget(p), m.ProbeUnit(p), p.every / m.rate});
  return out;
}

std::vector<std::string> ArrayNames(const Program& program) {
  std::vector<std::string> names{"t"};
  for (const Probe& p : program.probes()) {
    if (p.name == "t")
      throw DiagramError(p.where,
                         "a probe named 't' in a NumPy archive would be the time's "
                         "array: name it otherwise");
    names.push_back(p.name);
  }
  return names;
}

}  // namespace

Hdf5Sink::Hdf5Sink(const Program& program, const std::string& path, bool single,
                   const std::string& shown, Compression compression)
    : writer_(path, SeriesOf(program), single, shown, compression),
      columns_(program.probes().size()) {
  const Model& m = program.model();
  every_step_ = true;
  for (const Probe& p : m.probes) every_step_ &= p.every == 1;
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
    params += fmt::format("{}{}: {}", params.size() > 1 ? ", " : "", JsonString(k), JsonString(v));
  writer_.RootText("sets", sets);
  writer_.RootText("parameters", params + "}");
  writer_.RootText("status", "running");
  last_flush_ = std::chrono::steady_clock::now();
}

// When every probe records at every step, one row a step (Hdf5Writer::Row);
// else each probe that records. Flushed every few seconds of wall time, so that even
// a killed run leaves a file that reads back to there.
void Hdf5Sink::Write(const Row& row) {
  if (every_step_) {
    double* out = writer_.Row();
    for (size_t i = 0; i < columns_; ++i) out[i] = row.value(i);
    writer_.Commit();
  } else {
    for (size_t i = 0; i < columns_; ++i)
      if (row.records[i]) writer_.Append(i, row.value(i));
  }
  if ((row.k & 65535) == 65535) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush_ > std::chrono::seconds(5)) {
      writer_.Flush();
      last_flush_ = now;
    }
  }
}

void Hdf5Sink::Finish(const std::string& status) {
  writer_.RootText("status", status);
  writer_.Close();
}

NpzSink::NpzSink(const Program& program, const std::string& path)
    : writer_(path, ArrayNames(program)), columns_(program.probes().size()) {}

void NpzSink::Write(const Row& row) {
  for (size_t i = 0; i < columns_; ++i)
    if (row.records[i]) writer_.Append(i + 1, row.value(i));
  writer_.Append(0, row.t);
}

void NpzSink::Finish(const std::string&) { writer_.Close(); }

MemorySink::MemorySink(const Program& program) : series_(program.probes().size()) {
  for (size_t i = 0; i < series_.size(); ++i)
    series_[i].reserve(static_cast<size_t>(program.steps() / program.probes()[i].every + 1));
}

StatsSink::StatsSink(const Program& program) {
  const size_t n = program.probes().size();
  squares_.assign(n, 0.0);
  lo_.assign(n, NAN);
  hi_.assign(n, NAN);
  count_.assign(n, 0);
}

void StatsSink::Write(const Row& row) {
  for (size_t i = 0; i < count_.size(); ++i) {
    if (!row.records[i]) continue;
    const double v = row.value(i);
    squares_[i] += v * v;
    if (v < lo_[i] || count_[i] == 0) lo_[i] = v;     // the first least,
    if (!(v < hi_[i]) || count_[i] == 0) hi_[i] = v;  // the last greatest
    ++count_[i];
  }
}

double StatsSink::rms(size_t i) const {
  return std::sqrt(squares_[i] / static_cast<double>(count_[i]));
}

}  // namespace e2e
