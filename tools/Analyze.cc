// The analysis commands: modes, tf, asd, plot.
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/Csv.h"
#include "engine/Linearize.h"
#include "engine/Measure.h"
#include "engine/Registry.h"
#include "engine/Spectrum.h"
#include "tools/Commands.h"

namespace e2e {

namespace {

std::string Number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  std::string s;
  AppendNumber(s, v);
  return s;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? Number(v) : "null"; }

ModelOptions AnalysisOptions(const std::vector<std::string>& sets) {
  ModelOptions o;
  o.sets = ParseSets(sets);
  o.need_duration = false;
  return o;
}

void WriteOut(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::ofstream out(path);
  out << text;
  if (!out) throw DiagramError({}, "cannot write '" + path + "'");
}

}  // namespace

int ModesCommand(const std::string& diagram, const std::vector<std::string>& sets, bool json,
                 const std::string& normalize) {
  Model m = LoadModel(diagram, AnalysisOptions(sets));
  const LinearModel lin = Linearize(m, {}, {});
  int other = 0;
  std::vector<Mode> modes = OscillatingModes(lin, &other);
  if (!normalize.empty()) {
    const auto it = std::find(lin.state_names.begin(), lin.state_names.end(), normalize);
    if (it == lin.state_names.end()) {
      std::string names;
      for (const auto& s : lin.state_names) names += (names.empty() ? "" : ", ") + s;
      throw DiagramError({}, "--normalize: no state '" + normalize + "' (states: " + names + ")");
    }
    const size_t k = it - lin.state_names.begin();
    for (Mode& md : modes) {
      const std::complex<double> scale = md.vector[k];
      if (std::abs(scale) > 1e-12)
        for (auto& c : md.vector) c /= scale;
    }
  }
  if (json) {
    std::string out = "{\"modes\": [";
    for (size_t j = 0; j < modes.size(); ++j) {
      const Mode& md = modes[j];
      out += fmt::format("{}\n  {{\"f_hz\": {}, \"q\": {}, \"gamma\": {}, \"vector\": {{",
                         j ? "," : "", JsonNumber(md.f_hz), JsonNumber(md.q), JsonNumber(md.gamma));
      for (size_t k = 0; k < md.vector.size(); ++k)
        out += fmt::format("{}\"{}\": [{}, {}]", k ? ", " : "", lin.state_names[k],
                           JsonNumber(md.vector[k].real()), JsonNumber(md.vector[k].imag()));
      out += "}}";
    }
    out += "\n]}\n";
    std::fputs(out.c_str(), stdout);
    return 0;
  }
  fmt::print("{}: {} states, {} oscillating modes", m.name, lin.state_names.size(), modes.size());
  fmt::print(other ? fmt::format(" ({} real or discrete-only eigenvalues not shown)\n", other)
                   : std::string("\n"));
  fmt::print("  {:>4}  {:>12}  {:>12}  {:>12}   largest components of the eigenvector\n", "mode",
             "f [Hz]", "Q", "gamma [1/s]");
  for (size_t j = 0; j < modes.size(); ++j) {
    const Mode& md = modes[j];
    std::vector<size_t> idx(md.vector.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return std::abs(md.vector[a]) > std::abs(md.vector[b]); });
    std::string parts;
    for (size_t k = 0; k < std::min<size_t>(4, idx.size()); ++k) {
      const auto c = md.vector[idx[k]];
      if (std::abs(c) < 1e-6) break;
      parts += fmt::format("{}{} {:.4g}∠{:.1f}°", parts.empty() ? "" : ", ",
                           lin.state_names[idx[k]], std::abs(c), std::arg(c) * 180 / M_PI);
    }
    fmt::print("  {:>4}  {:>12.6f}  {:>12.5g}  {:>12.5g}   {}\n", j + 1, md.f_hz, md.q, md.gamma,
               parts);
  }
  for (const FlatBlock& fb : m.blocks) {
    const std::string d = fb.block->Describe();
    if (!d.empty()) fmt::print("{}: {}\n", fb.path, d);
  }
  return 0;
}

namespace {

std::string Candidates(const Model& m, bool inputs, const std::string& near) {
  std::vector<std::string> names;
  for (const FlatBlock& fb : m.blocks)
    for (const PortSpec& p : inputs ? fb.block->inputs() : fb.block->outputs())
      names.push_back(fb.path + "." + p.name);
  for (const auto& [n, t] :
       inputs ? m.box_inputs : std::map<std::string, std::vector<std::pair<int, int>>>{})
    names.push_back(n);
  if (!inputs)
    for (const auto& [n, s] : m.box_outputs) names.push_back(n);
  const std::string best = NearestName(near, names);
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace

int TfCommand(const TfArgs& a) {
  if (a.in.empty() || a.out.empty())
    throw DiagramError({}, "tf needs --in BLOCK.INPUT and --out BLOCK.OUTPUT");
  if (!(a.fmin > 0) || !(a.fmax > 0))
    throw DiagramError({}, "--fmin and --fmax must be positive frequencies");
  if (a.fmin >= a.fmax) throw DiagramError({}, "--fmin must be below --fmax");
  if (a.points < 1) throw DiagramError({}, "--points must be at least 1");
  Model m = LoadModel(a.diagram, AnalysisOptions(a.sets));
  if (a.fmax > m.rate / 2)
    throw DiagramError({}, fmt::format("--fmax {:g} Hz is above Nyquist ({:g} Hz at the diagram's "
                                       "rate)",
                                       a.fmax, m.rate / 2));
  const auto input = m.FindInputs(a.in);
  if (input.empty()) {
    if (m.FindAnyOutput(a.in))
      throw DiagramError({}, "'" + a.in + "' is an output; --in needs an input port");
    throw DiagramError({}, "no input port '" + a.in + "'" + Candidates(m, true, a.in));
  }
  const auto output = m.FindAnyOutput(a.out);
  if (!output) {
    if (!m.FindInputs(a.out).empty())
      throw DiagramError({}, "'" + a.out + "' is an input; --out needs an output port");
    throw DiagramError({}, "no output port '" + a.out + "'" + Candidates(m, false, a.out));
  }
  const std::vector<double> f = LogSpaced(a.fmin, a.fmax, a.points);
  std::vector<std::complex<double>> h;
  if (a.measure) {
    MeasureOptions o;
    o.amplitude = a.amplitude;
    o.settle = a.settle;
    o.cycles = a.cycles;
    h = MeasureTransferFunction(m, input, *output, f, o);
  } else {
    const LinearModel lin = Linearize(m, {input}, {*output});
    for (double x : f) h.push_back(lin.Response(x));
  }
  std::string out = "f,mag,phase_deg,re,im\n";
  for (size_t j = 0; j < f.size(); ++j)
    out +=
        fmt::format("{},{},{},{},{}\n", Number(f[j]), Number(std::abs(h[j])),
                    Number(std::arg(h[j]) * 180 / M_PI), Number(h[j].real()), Number(h[j].imag()));
  WriteOut(a.output, out);
  return 0;
}

int AsdCommand(const AsdArgs& a) {
  const CsvTable t = ReadCsv(a.run);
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
  if (a.segment < 0) throw DiagramError({}, "--segment must be positive");
  o.overlap = a.overlap;
  o.window = a.window;
  std::vector<Spectrum> spectra;
  for (size_t c = 1; c < t.names.size(); ++c) {
    std::vector<double> x;
    for (size_t r : rows) x.push_back(t.columns[c][r]);
    try {
      spectra.push_back(WelchAsd(x, 1 / dt, o));
    } catch (const std::invalid_argument& e) {
      throw DiagramError({a.run, 0}, e.what());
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

int PlotCommand(const PlotArgs& a) {
  if (a.files.empty()) throw DiagramError({}, "plot needs at least one CSV file");
  if (a.output.empty()) throw DiagramError({}, "plot needs -o OUT.png");
  enum Kind { kTime, kAsd, kBode } kind = kTime;
  std::vector<CsvTable> tables;
  for (size_t i = 0; i < a.files.size(); ++i) {
    CsvTable t = ReadCsv(a.files[i]);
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
  namespace fs = std::filesystem;
  const fs::path script =
      fs::temp_directory_path() / ("e2esim-plot-" + std::to_string(::getpid()) + ".gp");
  std::ofstream gp(script);
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  auto title = [&](size_t file, const std::string& column) {
    return quote(a.files.size() > 1 ? fs::path(a.files[file]).stem().string() + ": " + column
                                    : column) +
           " noenhanced";
  };
  // Bode plots show the phase unwrapped: written to a side file per input.
  std::vector<std::string> data = a.files;
  std::vector<fs::path> scratch;
  if (kind == kBode)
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
      data[i] = scratch.back().string();
    }
  gp << "set terminal pngcairo size 1000," << (kind == kBode ? 900 : 600)
     << " enhanced font 'sans,11'\nset output " << quote(a.output) << "\n"
     << "set datafile separator ','\nset grid\nset key outside right top\n";
  if (!a.title.empty()) gp << "set title " << quote(a.title) << "\n";
  std::string plots;
  if (kind == kBode) {
    gp << "set multiplot layout 2,1\nset key inside top right\nset logscale xy\n"
          "set format y '10^{%L}'\nset ylabel '|H|'\nset xlabel 'frequency [Hz]'\n";
    for (size_t i = 0; i < tables.size(); ++i)
      plots += (plots.empty() ? "plot " : ", ") + quote(data[i]) +
               " every ::1 using 1:2 with lines lw 2 title " + title(i, "magnitude");
    gp << plots << "\nunset logscale y\nset format y '%g'\nset ylabel 'phase [deg]'\n"
       << "set ytics 90\nunset title\n";
    plots.clear();
    for (size_t i = 0; i < tables.size(); ++i)
      plots += (plots.empty() ? "plot " : ", ") + quote(data[i]) +
               " every ::1 using 1:3 with lines lw 2 title " + title(i, "phase");
    gp << plots << "\nunset multiplot\n";
  } else {
    if (kind == kAsd)
      gp << "set logscale xy\nset format y '10^{%L}'\nset xlabel 'frequency [Hz]'\n"
         << "set ylabel " << quote(a.ylabel.empty() ? "ASD [units/√Hz]" : a.ylabel) << "\n";
    else
      gp << "set xlabel 't [s]'\nset ylabel "
         << quote(a.ylabel.empty() ? "signal [SI units: m, rad, N, N·m]" : a.ylabel) << "\n";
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
    for (size_t i = 0; i < tables.size(); ++i)
      for (size_t c = 1; c < tables[i].names.size(); ++c) {
        if (!wanted.empty() &&
            std::find(wanted.begin(), wanted.end(), tables[i].names[c]) == wanted.end())
          continue;
        // Skip bins at f = 0 on log axes, and empty fields of sparse probes.
        const std::string x = kind == kAsd ? "($1 > 0 ? $1 : NaN)" : "1";
        plots += (plots.empty() ? "plot " : ", ") + quote(a.files[i]) + " every ::1 using " + x +
                 ":(valid(" + std::to_string(c + 1) + ") ? $" + std::to_string(c + 1) +
                 " : NaN) with lines lw 1.5 title " + title(i, tables[i].names[c]);
      }
    gp << plots << "\n";
  }
  gp.close();
  const std::string cmd = "gnuplot " + quote(script.string()) + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw RunError("cannot run gnuplot");
  std::string messages;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) messages += buf;
  const int status = pclose(pipe);
  fs::remove(script);
  for (const auto& s : scratch) fs::remove(s);
  if (status != 0 || !fs::exists(a.output))
    throw RunError("gnuplot failed (is gnuplot-nox installed? tools/setup installs it): " +
                   messages);
  return 0;
}

}  // namespace e2e
