// FileSource: one row of a CSV file per step.
//
//   out_k = column[k]      (k = 0 … N−1; the file must have at least N rows)
//
// The column is read when the diagram is loaded, so a missing file, a missing
// column or a file shorter than the run is reported before anything runs.
#include <filesystem>

#include "engine/core/Catalogue.h"
#include "engine/io/Csv.h"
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
    "one CSV row per step; a run longer than the file is an error",
    {Required(Text("file", "", "CSV file, relative to the diagram file")),
     Required(Text("column", "", "header name or 1-based column index"))},
    Build,
    {{"file", "-"}, {"column", "1"}}};

}  // namespace e2e
