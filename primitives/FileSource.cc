// FileSource: one row of a CSV file, or one sample of an HDF5 dataset, per step.
//
//   out_k = column[k]      (k = 0 … N−1; the file must have at least N rows)
//
// An HDF5 file (by its signature) is read as e2esim and gwpy write them:
// `column` names the dataset; one with a "dx" attribute must be sampled at
// the diagram's rate; a non-finite sample is an error.
// The column is read when the diagram is loaded, so a missing file, a missing
// column or a file shorter than the run is reported before anything runs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/Catalogue.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "engine/io/ReadFile.h"

namespace e2e {

namespace {

class FileSource final : public Primitive<FileSource> {
 public:
  explicit FileSource(std::vector<double> values)
      : Primitive(Signature().Out("out", "", Through::None)),
        values_(std::make_shared<const std::vector<double>>(std::move(values))) {}
  void Output(const Frame& f, Tick t) const override {
    f.out[0] = t.k < static_cast<long>(values_->size()) ? (*values_)[t.k] : 0.0;
  }

 private:
  std::shared_ptr<const std::vector<double>> values_;  // shared by a run plan's copy
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  namespace fs = std::filesystem;
  const fs::path path = c.Resolve(p.Text("file"));
  if (!IsRegularFile(path)) throw ParamError("file", "file '" + path.string() + "' not found");
  if (IsHdf5File(path.string())) {
    double dx = 0;
    std::vector<double> v;
    size_t declared = 0;
    try {
      // The samples the run takes (at least one, for an analysis without a
      // duration): a file may declare far more than it stores.
      v = ReadHdf5Dataset(path.string(), p.Text("column"), &dx,
                          static_cast<size_t>(std::max<long>(c.steps, 1)), &declared);
    } catch (const std::runtime_error& e) {
      throw ParamError("column", e.what());
    }
    if (dx > 0 && std::fabs(dx * c.rate - 1) > 1e-9)
      throw ParamError("column", fmt::format("the dataset '{}' of '{}' is sampled every {:g} s "
                                             "({:g} Hz); the diagram runs at {:g} Hz",
                                             p.Text("column"), path.string(), dx, 1 / dx, c.rate));
    for (size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]))
        throw ParamError("column", fmt::format("sample {} of the dataset '{}' of '{}' is not "
                                               "finite",
                                               k, p.Text("column"), path.string()));
    if (static_cast<long>(declared) < c.steps)
      throw ParamError("file", fmt::format("the dataset '{}' of '{}' has {} samples; the run "
                                           "needs {}",
                                           p.Text("column"), path.string(), declared, c.steps));
    return std::make_unique<FileSource>(std::move(v));
  }
  // A mistake in the file is reported at the file's own line.
  CsvTable table = ReadCsv(path.string());
  const int col = table.Find(p.Text("column"));
  if (col < 0) {
    std::string names;
    for (const auto& n : table.names) names += (names.empty() ? "" : ", ") + n;
    throw ParamError("column", "'" + path.string() + "' has no column '" + p.Text("column") +
                                   "' (columns: " + names + ")");
  }
  if (static_cast<long>(table.rows()) < c.steps)
    throw ParamError("file", "'" + path.string() + "' has " + std::to_string(table.rows()) +
                                 " rows; the run needs " + std::to_string(c.steps));
  return std::make_unique<FileSource>(std::move(table.columns[col]));
}

}  // namespace

extern const PrimitiveType kFileSource{
    "FileSource",
    "one CSV row (or HDF5 sample) per step; a run longer than the file is an error",
    {Required(Text("file", "", "CSV or HDF5 file, relative to the diagram file")),
     Required(Text("column", "", "CSV: header name or 1-based column index; HDF5: dataset"))},
    Build,
    {{"file", "-"}, {"column", "1"}}};

}  // namespace e2e
