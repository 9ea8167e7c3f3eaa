// e2esim asd: Welch amplitude spectral densities of a run's columns.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Measure.h"
#include "engine/analysis/Spectrum.h"
#include "engine/core/Catalogue.h"
#include "engine/io/Csv.h"
#include "tools/cli/Common.h"

namespace e2e {

int AsdCommand(const AsdArgs& a) {
  // The options first: their mistakes are the command line's, not the file's.
  if (a.segment < 0) throw DiagramError({"--segment", 0}, "must be a positive number of samples");
  if (a.segment > 0 && a.segment < 4)
    throw DiagramError({"--segment", 0}, "a segment needs at least 4 samples");
  if (!(a.overlap >= 0 && a.overlap < 1))
    throw DiagramError({"--overlap", 0}, "must be at least 0 and below 1");
  const std::vector<std::string> windows = {"hann", "hamming", "blackman", "rect"};
  if (std::find(windows.begin(), windows.end(), a.window) == windows.end())
    throw DiagramError({"--window", 0},
                       "unknown window '" + a.window + "' (hann, hamming, blackman, rect)" +
                           (NearestName(a.window, windows).empty()
                                ? ""
                                : "; did you mean '" + NearestName(a.window, windows) + "'?"));
  const CsvTable t = ReadCsv(a.run, true);
  const SourceLocation at{a.run, 1};
  if (t.names.empty() || t.names[0] != "t")
    throw DiagramError(at, "a run's CSV starts with the column t (this one: '" +
                               (t.names.empty() ? "" : t.names[0]) + "')");
  if (t.names.size() < 2) throw DiagramError(at, "no signal columns besides t");
  // The rows where every column has a value (probes with `every` leave gaps).
  std::vector<size_t> rows;
  for (size_t r = 0; r < t.rows(); ++r) {
    bool all = true;
    for (size_t c = 0; c < t.names.size(); ++c) all &= !std::isnan(t.columns[c][r]);
    if (all) rows.push_back(r);
  }
  if (rows.size() < 8) throw DiagramError(at, "fewer than 8 rows with every column recorded");
  const double dt = t.columns[0][rows[1]] - t.columns[0][rows[0]];
  for (size_t i = 1; i < rows.size(); ++i)
    if (std::fabs(t.columns[0][rows[i]] - t.columns[0][rows[i - 1]] - dt) > 1e-6 * dt)
      throw DiagramError({a.run, static_cast<int>(rows[i]) + 2},
                         "the rows are not evenly spaced in t (columns recorded with different "
                         "every?)");
  if (!(dt > 0)) throw DiagramError(at, "t must increase");
  WelchOptions o;
  o.segment = static_cast<size_t>(std::max(0L, a.segment));
  o.overlap = a.overlap;
  o.window = a.window;
  std::vector<Spectrum> spectra;
  for (size_t c = 1; c < t.names.size(); ++c) {
    std::vector<double> x;
    for (size_t r : rows) x.push_back(t.columns[c][r]);
    try {
      spectra.push_back(WelchAsd(x, 1 / dt, o));
    } catch (const std::invalid_argument& e) {
      throw DiagramError({"--segment", 0}, e.what());
    }
  }
  std::string out = "f";
  for (size_t c = 1; c < t.names.size(); ++c) out += "," + t.names[c];
  out += "\n";
  for (size_t j = 0; j < spectra[0].f.size(); ++j) {
    out += Number(spectra[0].f[j]);
    for (const Spectrum& s : spectra) out += "," + Number(s.asd[j]);
    out += "\n";
  }
  WriteOut(a.output, out);
  return 0;
}

}  // namespace e2e
