#include "engine/io/Csv.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "engine/core/ParamScope.h"
#include "engine/io/ReadFile.h"

namespace e2e {

int CsvTable::Find(const std::string& key) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == key) return static_cast<int>(i);
  char* end = nullptr;
  const long index = std::strtol(key.c_str(), &end, 10);
  if (!key.empty() && *end == '\0' && index >= 1 && index <= static_cast<long>(names.size()))
    return static_cast<int>(index - 1);
  return -1;
}

namespace {
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(Trim(f));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}
}  // namespace

CsvTable ReadCsv(const std::string& path, bool empty_fields, const SourceLocation& from) {
  return ParseCsv(ReadInputFile(path, from), path, empty_fields);
}

CsvTable ParseCsv(const std::string& text, const std::string& path, bool empty_fields) {
  const std::string shown = path == "-" ? "<stdin>" : path;
  std::istringstream in(text);
  CsvTable t;
  t.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    break;
  }
  if (Trim(line).empty()) throw DiagramError({shown, lineno}, "empty CSV file (no header line)");
  t.names = SplitFields(line);
  t.columns.resize(t.names.size());
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    const auto fields = SplitFields(line);
    if (fields.size() != t.names.size())
      throw DiagramError({shown, lineno}, fmt::format("{} fields where the header has {}",
                                                      fields.size(), t.names.size()));
    for (size_t c = 0; c < fields.size(); ++c) {
      if (fields[c].empty()) {
        if (!empty_fields)
          throw DiagramError({shown, lineno}, "empty field in column '" + t.names[c] + "'");
        t.columns[c].push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(fields[c].c_str(), &end);
      if (*end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw DiagramError({shown, lineno}, "'" + fields[c] + "' in column '" + t.names[c] +
                                                "' is not a finite number");
      t.columns[c].push_back(v);
    }
  }
  return t;
}

void AppendNumber(std::string& out, double v) {
  fmt::format_to(std::back_inserter(out), "{:.17g}", v);
}

}  // namespace e2e
