// e2esim plot: PNG of time series, ASDs or Bode plots (gnuplot).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Measure.h"
#include "engine/analysis/Spectrum.h"
#include "engine/io/Csv.h"
#include "engine/io/ReadFile.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

namespace fs = std::filesystem;

enum Kind { kTime, kAsd, kBode };

// The tables, all of one kind (a run, ASDs, or transfer functions).
std::vector<CsvTable> ReadTables(const PlotArgs& a, Kind* kind_out) {
  Kind kind = kTime;
  std::vector<CsvTable> tables;
  for (size_t i = 0; i < a.files.size(); ++i) {
    CsvTable t = ReadCsv(a.files[i], true);
    if (t.names.size() < 2 || t.rows() == 0)
      throw DiagramError({a.files[i], 1}, "nothing to plot: needs a header and rows of numbers");
    Kind k;
    if (t.names[0] == "t")
      k = kTime;
    else if (t.names.size() == 5 && t.names[0] == "f" && t.names[1] == "mag" &&
             t.names[2] == "phase_deg")
      k = kBode;
    else if (t.names[0] == "f")
      k = kAsd;
    else
      throw DiagramError({a.files[i], 1},
                         "the first column must be t (a run), or f (an ASD or a "
                         "transfer function)");
    if (i > 0 && k != kind)
      throw DiagramError({a.files[i], 1}, "cannot plot this file with '" + a.files[0] +
                                              "': they hold different kinds of data");
    kind = k;
    tables.push_back(std::move(t));
  }
  *kind_out = kind;
  return tables;
}

// --xrange A:B.
void ParseXRange(const PlotArgs& a, Kind kind, double* x_from, double* x_to) {
  if (a.xrange.empty()) return;
  const auto colon = a.xrange.find(':');
  auto number = [&](const std::string& text, double* v) {
    char* end = nullptr;
    *v = std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size() && std::isfinite(*v);
  };
  if (colon == std::string::npos || !number(a.xrange.substr(0, colon), x_from) ||
      !number(a.xrange.substr(colon + 1), x_to) || !(*x_from < *x_to) ||
      (kind != kTime && !(*x_from > 0)))
    throw DiagramError(AtSetting("xrange"),
                       "--xrange must be A:B, two numbers with A < B (A > 0 on a "
                       "frequency axis), not '" +
                           a.xrange + "'");
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// Bode plots show the phase unwrapped: written to a side file per input,
// whose names replace the inputs' in `data`; returns the side files.
std::vector<fs::path> UnwrappedPhases(const std::vector<CsvTable>& tables, const fs::path& script,
                                      std::vector<std::string>* data) {
  std::vector<fs::path> scratch;
  for (size_t i = 0; i < tables.size(); ++i) {
    scratch.push_back(fs::path(script.string() + "." + std::to_string(i) + ".csv"));
    std::ofstream side(scratch.back());
    side << "f,mag,phase\n";
    double previous = 0, offset = 0;
    for (size_t r = 0; r < tables[i].rows(); ++r) {
      const double p = tables[i].columns[2][r];
      if (r > 0 && p - previous > 180) offset -= 360;
      if (r > 0 && p - previous < -180) offset += 360;
      previous = p;
      std::string line;
      AppendNumber(line, tables[i].columns[0][r]);
      line += ",";
      AppendNumber(line, tables[i].columns[1][r]);
      line += ",";
      AppendNumber(line, p + offset);
      side << line << "\n";
    }
    (*data)[i] = scratch.back().string();
  }
  return scratch;
}

// The magnitude above the phase.
void BodeScript(std::ostream& gp, const std::vector<CsvTable>& tables,
                const std::vector<std::string>& data,
                const std::function<std::string(size_t, const std::string&)>& title) {
  std::string plots;
  gp << "set multiplot layout 2,1\nset key inside top right\nset logscale xy\n"
        "set format y '10^{%L}'\nset ylabel '|H|'\nset xlabel 'frequency [Hz]'\n";
  for (size_t i = 0; i < tables.size(); ++i)
    plots += (plots.empty() ? "plot " : ", ") + Quote(data[i]) +
             " every ::1 using 1:2 with lines lw 2 title " + title(i, "magnitude");
  gp << plots << "\nunset logscale y\nset format y '%g'\nset ylabel 'phase [deg]'\n"
     << "set ytics 90\nunset title\n";
  plots.clear();
  for (size_t i = 0; i < tables.size(); ++i)
    plots += (plots.empty() ? "plot " : ", ") + Quote(data[i]) +
             " every ::1 using 1:3 with lines lw 2 title " + title(i, "phase");
  gp << plots << "\nunset multiplot\n";
}

// Time series or ASDs: the columns asked for (all by default).
void LinesScript(std::ostream& gp, const PlotArgs& a, Kind kind,
                 const std::vector<CsvTable>& tables,
                 const std::function<std::string(size_t, const std::string&)>& title) {
  std::string plots;
  if (kind == kAsd)
    gp << "set logscale xy\nset format y '10^{%L}'\nset xlabel 'frequency [Hz]'\n"
       << "set ylabel " << Quote(a.ylabel.empty() ? "ASD [units/√Hz]" : a.ylabel) << "\n";
  else
    gp << "set xlabel 't [s]'\nset ylabel "
       << Quote(a.ylabel.empty() ? "signal [SI units: m, rad, N, N·m]" : a.ylabel) << "\n";
  std::vector<std::string> wanted;
  {
    std::stringstream in(a.columns);
    for (std::string w; std::getline(in, w, ',');)
      if (!w.empty()) wanted.push_back(w);
  }
  for (const std::string& w : wanted) {
    bool found = false;
    for (const CsvTable& t : tables)
      found |= std::find(t.names.begin(), t.names.end(), w) != t.names.end();
    if (!found) throw DiagramError({}, "--columns: no column '" + w + "' in the files");
  }
  int color = 0;
  for (size_t i = 0; i < tables.size(); ++i) {
    std::map<std::string, int> colors;  // an ASD's colour, for its _rms beside it
    for (size_t c = 1; c < tables[i].names.size(); ++c) {
      const std::string& name = tables[i].names[c];
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), name) == wanted.end())
        continue;
      // A cumulative RMS (asd --rms) is drawn dashed in its ASD's colour.
      const bool rms = kind == kAsd && name.size() > 4 &&
                       name.compare(name.size() - 4, 4, "_rms") == 0 &&
                       colors.count(name.substr(0, name.size() - 4));
      const int lc = rms ? colors[name.substr(0, name.size() - 4)] : ++color;
      colors[name] = lc;
      // Skip bins at f = 0 on log axes, and empty fields of sparse probes.
      const std::string x = kind == kAsd ? "($1 > 0 ? $1 : NaN)" : "1";
      plots += (plots.empty() ? "plot " : ", ") + Quote(a.files[i]) + " every ::1 using " + x +
               ":(valid(" + std::to_string(c + 1) + ") ? $" + std::to_string(c + 1) +
               " : NaN) with lines lw 1.5 lc " + std::to_string(lc) + (rms ? " dt 2" : "") +
               " title " + title(i, rms ? name + " (cumulative RMS)" : name);
    }
  }
  gp << plots << "\n";
}

// Runs gnuplot on the script and renames its picture into place.
void RunGnuplot(const PlotArgs& a, const fs::path& script, const std::vector<fs::path>& scratch,
                const std::string& drawn, const fs::path& final_path) {
  const std::string cmd = "gnuplot " + Quote(script.string()) + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw RunError("cannot run gnuplot");
  std::string messages;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) messages += buf;
  const int status = pclose(pipe);
  fs::remove(script);
  for (const auto& s : scratch) fs::remove(s);
  std::error_code ec;
  if (status != 0 || !fs::exists(drawn) || fs::file_size(drawn, ec) == 0) {
    fs::remove(drawn, ec);
    throw RunError("gnuplot failed (is gnuplot-nox installed? tools/setup installs it): " +
                   messages);
  }
  fs::rename(drawn, final_path, ec);
  if (ec) {
    fs::remove(drawn, ec);
    throw RunError("cannot write '" + a.output + "': " + ec.message());
  }
}

}  // namespace

int PlotCommand(const PlotArgs& a) {
  if (a.files.empty()) throw DiagramError({}, "plot needs at least one CSV file");
  if (a.output.empty()) throw DiagramError({}, "plot needs -o OUT.png");
  Kind kind;
  const std::vector<CsvTable> tables = ReadTables(a, &kind);
  double x_from = 0, x_to = 0;
  ParseXRange(a, kind, &x_from, &x_to);
  // gnuplot writes beside the final name; the picture is renamed into place
  // only when gnuplot succeeded.
  if (IsFolder(a.output))
    throw DiagramError(AtSetting("output"), "'" + a.output + "' is a folder; give a file name");
  const fs::path final_path = fs::absolute(a.output);
  if (!IsFolder(final_path.parent_path()))
    throw DiagramError(AtSetting("output"), "cannot write '" + a.output +
                                                "': there is no folder '" +
                                                final_path.parent_path().string() + "'");
  const std::string drawn = (final_path.parent_path() / ("." + final_path.filename().string() +
                                                         "." + std::to_string(::getpid()) + ".png"))
                                .string();
  const fs::path script =
      fs::temp_directory_path() / ("e2esim-plot-" + std::to_string(::getpid()) + ".gp");
  std::ofstream gp(script);
  auto title = [&](size_t file, const std::string& column) {
    return Quote(a.files.size() > 1 ? fs::path(a.files[file]).stem().string() + ": " + column
                                    : column) +
           " noenhanced";
  };
  std::vector<std::string> data = a.files;
  const std::vector<fs::path> scratch =
      kind == kBode ? UnwrappedPhases(tables, script, &data) : std::vector<fs::path>{};
  gp << "set terminal pngcairo size 1000," << (kind == kBode ? 900 : 600)
     << " enhanced font 'sans,11'\nset output " << Quote(drawn) << "\n"
     << "set datafile separator ','\nset grid\nset key outside right top\n";
  if (!a.title.empty()) gp << "set title " << Quote(a.title) << "\n";
  if (!a.xrange.empty()) gp << fmt::format("set xrange [{:.17g}:{:.17g}]\n", x_from, x_to);
  if (kind == kBode)
    BodeScript(gp, tables, data, title);
  else
    LinesScript(gp, a, kind, tables, title);
  gp.close();
  RunGnuplot(a, script, scratch, drawn, final_path);
  return 0;
}

}  // namespace e2e
