// CSV files as e2esim reads and writes them: a header line of column names,
// then rows of finite numbers; lines starting with # are comments. "-" is
// standard input.
#pragma once

#include <string>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

struct CsvTable {
  std::string file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // Index of a column by header name or 1-based number; -1 if none.
  int Find(const std::string& name_or_index) const;
};

// Throws DiagramError at the file's own line for anything malformed: a
// field that is not a finite number, a row of the wrong length, and an
// empty field unless `empty_fields` (then NaN: a probe that does not record
// at that step, in a file `run` wrote). `from`: the place that named the file.
CsvTable ReadCsv(const std::string& path, bool empty_fields = false,
                 const SourceLocation& from = {});
// The same for a file's text, named `path` in messages.
CsvTable ParseCsv(const std::string& text, const std::string& path, bool empty_fields = false);

// Formats v with 17 significant digits (round-trips a double).
void AppendNumber(std::string& out, double v);

}  // namespace e2e
