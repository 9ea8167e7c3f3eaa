// A run's signals read back for the spectra: the columns of a CSV that
// `e2esim run` wrote, or the datasets of its HDF5 file, evenly sampled.
// Shared by the command line (asd, csd, coherence, tfestimate) and the
// editor's server (its plots).
#pragma once

#include <string>
#include <vector>

namespace e2e {

// `want` empty: every signal. Throws DiagramError at the file: a column or
// dataset that is not there (with the nearest name), rows that are not
// evenly spaced, datasets sampled differently, a sample that is not a
// finite number, fewer than 8 samples.
struct Series {
  double dt = 0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};
Series ReadSeries(const std::string& path, const std::vector<std::string>& want);

}  // namespace e2e
