#include "engine/io/Series.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/Catalogue.h"
#include "engine/core/Error.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"

namespace e2e {

namespace {

// `want` empty: every signal.
Series ReadCsvSeries(const std::string& path, const std::vector<std::string>& want) {
  const CsvTable t = ReadCsv(path, true);
  const SourceLocation at{path, 1};
  if (t.names.empty() || t.names[0] != "t")
    throw DiagramError(at, "a run's CSV starts with the column t (this one: '" +
                               (t.names.empty() ? "" : t.names[0]) + "')");
  if (t.names.size() < 2) throw DiagramError(at, "no signal columns besides t");
  std::vector<size_t> cols;
  for (const std::string& w : want) {
    const auto it = std::find(t.names.begin() + 1, t.names.end(), w);
    if (it == t.names.end()) {
      const std::vector<std::string> have(t.names.begin() + 1, t.names.end());
      const std::string near = NearestName(w, have);
      throw DiagramError(
          at, "no column '" + w + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    cols.push_back(static_cast<size_t>(it - t.names.begin()));
  }
  if (want.empty())
    for (size_t c = 1; c < t.names.size(); ++c) cols.push_back(c);
  // The rows where every column asked for has a value (probes with `every`
  // leave gaps).
  std::vector<size_t> rows;
  for (size_t r = 0; r < t.rows(); ++r) {
    bool all = !std::isnan(t.columns[0][r]);
    for (size_t c : cols) all &= !std::isnan(t.columns[c][r]);
    if (all) rows.push_back(r);
  }
  if (rows.size() < 8) throw DiagramError(at, "fewer than 8 rows with every column recorded");
  Series s;
  s.dt = t.columns[0][rows[1]] - t.columns[0][rows[0]];
  if (!(s.dt > 0)) throw DiagramError(at, "t must increase");
  for (size_t i = 1; i < rows.size(); ++i)
    if (std::fabs(t.columns[0][rows[i]] - t.columns[0][rows[i - 1]] - s.dt) > 1e-6 * s.dt)
      throw DiagramError({path, static_cast<int>(rows[i]) + 2},
                         "the rows are not evenly spaced in t (columns recorded with different "
                         "every?)");
  for (size_t c : cols) {
    s.names.push_back(t.names[c]);
    std::vector<double> x;
    for (size_t r : rows) x.push_back(t.columns[c][r]);
    s.columns.push_back(std::move(x));
  }
  return s;
}

// An HDF5 file as `e2esim run` writes it: one dataset per probe, its
// sample spacing in the attribute dx.
Series ReadHdf5Series(const std::string& path, const std::vector<std::string>& want) {
  const SourceLocation at{path, 0};
  std::vector<std::string> names = want;
  try {
    if (names.empty()) names = ListHdf5Datasets(path);
    Series s;
    for (const std::string& n : names) {
      double dx = 0;
      std::vector<double> x = ReadHdf5Dataset(path, n, &dx);
      if (!(dx > 0)) {
        if (!want.empty())
          throw DiagramError(at, "the dataset '" + n +
                                     "' has no sample spacing (its attribute dx): not a run's "
                                     "series");
        continue;  // not a probe's series
      }
      if (s.names.empty()) s.dt = dx;
      if (std::fabs(dx - s.dt) > 1e-9 * s.dt ||
          x.size() != (s.columns.empty() ? x.size() : s.columns[0].size()))
        throw DiagramError(at, fmt::format("the datasets '{}' and '{}' are sampled differently "
                                           "(dx {:g} and {:g} s, {} and {} samples): take together "
                                           "only series sampled alike (asd --channels; --x, --y)",
                                           s.names[0], n, s.dt, dx, s.columns[0].size(), x.size()));
      s.names.push_back(n);
      s.columns.push_back(std::move(x));
    }
    if (s.names.empty()) {
      // Say what the datasets' dx is, where they have one that is no spacing.
      for (const std::string& n : names) {
        const std::string dx = ReadHdf5AttributeText(path, n, "dx");
        if (!dx.empty())
          throw DiagramError(at, "the dataset '" + n + "' has dx = " + dx +
                                     ": a sample spacing is a positive number of seconds");
      }
      throw DiagramError(at, "no dataset with a sample spacing (dx)");
    }
    if (s.columns[0].size() < 8) throw DiagramError(at, "fewer than 8 samples");
    return s;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const DiagramError*>(&e)) throw;
    throw DiagramError(at, e.what());
  }
}

}  // namespace

Series ReadSeries(const std::string& path, const std::vector<std::string>& want) {
  for (const std::string& w : want)
    if (w == "t")
      throw DiagramError({path, 0}, "'t' is the time of the rows, not a signal: name a probe");
  Series s = IsHdf5File(path) ? ReadHdf5Series(path, want) : ReadCsvSeries(path, want);
  // As in a CSV, a value that is not a number is refused (its spectrum
  // would be NaN throughout).
  for (size_t c = 0; c < s.columns.size(); ++c)
    for (size_t k = 0; k < s.columns[c].size(); ++k)
      if (!std::isfinite(s.columns[c][k]))
        throw DiagramError({path, 0}, fmt::format("sample {} of '{}' is {}, not a finite number", k,
                                                  s.names[c], s.columns[c][k]));
  return s;
}

}  // namespace e2e
