// e2esim asd, csd, coherence, tfestimate: Welch estimates of a run's
// signals, read from its CSV or its HDF5 file.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <sstream>

#include "engine/analysis/Spectrum.h"
#include "engine/core/Catalogue.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

WelchOptions Options(const SpectrumArgs& a) {
  if (a.segment < 0)
    throw DiagramError(AtSetting("segment"), "must be a positive number of samples");
  if (a.segment > 0 && a.segment < 4)
    throw DiagramError(AtSetting("segment"), "a segment needs at least 4 samples");
  if (!(a.overlap >= 0 && a.overlap < 1))
    throw DiagramError(AtSetting("overlap"), "must be at least 0 and below 1");
  if (!(a.settle >= 0) || !std::isfinite(a.settle))
    throw DiagramError(AtSetting("settle"), "must be 0 or more seconds");
  if (a.prewhiten < 0 || a.prewhiten > 8)
    throw DiagramError(AtSetting("prewhiten"), "the order of differences must be from 0 to 8");
  WelchOptions o;
  o.segment = static_cast<size_t>(std::max(0L, a.segment));
  o.overlap = a.overlap;
  o.window = a.window;
  o.average = a.average;
  o.detrend = a.detrend;
  for (const auto& [what, value, known] :
       {std::tuple<const char*, std::string, std::vector<std::string>>{
            "window", a.window, {"hann", "hamming", "blackman", "rect"}},
        {"average", a.average, {"mean", "median"}},
        {"detrend", a.detrend, {"constant", "linear", "none"}}}) {
    if (std::find(known.begin(), known.end(), value) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    const std::string near = NearestName(value, known);
    throw DiagramError(AtSetting(what), "unknown " + std::string(what) + " '" + value + "' (" +
                                            list + ")" +
                                            (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }
  return o;
}

// The series after --settle and --prewhiten (N-th differences).
std::vector<double> Conditioned(const std::vector<double>& x, double dt, const SpectrumArgs& a,
                                const std::string& name) {
  const size_t drop = static_cast<size_t>(std::llround(a.settle / dt));
  if (drop + 8 > x.size())
    throw DiagramError(AtSetting("settle"),
                       fmt::format("{:g} s leaves fewer than 8 samples of '{}' ({} samples of "
                                   "{:g} s)",
                                   a.settle, name, x.size(), dt));
  std::vector<double> y(x.begin() + static_cast<long>(drop), x.end());
  for (int k = 0; k < a.prewhiten; ++k) {
    for (size_t i = 0; i + 1 < y.size(); ++i) y[i] = y[i + 1] - y[i];
    y.pop_back();
  }
  return y;
}

// |1 − e^{−i2πf·dt}|^(2N): what N differences multiply a density by.
double Whitening(double f, double dt, int n) {
  return std::pow(2 * std::sin(M_PI * f * dt), 2 * n);
}

CrossSpectrum Cross(const Series& s, size_t i, size_t j, const SpectrumArgs& a,
                    const WelchOptions& o) {
  const std::vector<double> x = Conditioned(s.columns[i], s.dt, a, s.names[i]);
  try {
    if (i == j) return WelchCsd(x, x, 1 / s.dt, o);
    const std::vector<double> y = Conditioned(s.columns[j], s.dt, a, s.names[j]);
    return WelchCsd(x, y, 1 / s.dt, o);
  } catch (const std::invalid_argument& e) {
    throw DiagramError(AtSetting("segment"), e.what());
  }
}

// The bins reported: all, or from the first above DC when prewhitened (the
// density divided by |1 − e^{−iω}|^(2N) is undefined at f = 0).
size_t FirstBin(const SpectrumArgs& a) { return a.prewhiten > 0 ? 1 : 0; }

size_t Index(const Series& s, const std::string& name, const char* option) {
  const auto it = std::find(s.names.begin(), s.names.end(), name);
  if (it == s.names.end()) throw DiagramError({option, 0}, "no signal '" + name + "'");
  return static_cast<size_t>(it - s.names.begin());
}

// A plain estimate (no --prewhiten) of a steep spectrum is leakage-
// dominated: the window's sidelobes carry the power of lower frequencies
// into the bins above them, and the estimate there is the window's, not the
// signal's. Checked against the estimate of the series' second differences
// (divided back out), which leaks far less where the spectrum falls: where
// the plain one is more than 1.5 times it (in amplitude) over at least 5%
// of the bins, a warning names the band, the factor and the options that
// fix it. Never for a prewhitened estimate; only a warning: the output is
// the estimate asked for.
void WarnOfLeakage(const Series& s, size_t c, const std::vector<double>& psd, const SpectrumArgs& a,
                   const WelchOptions& o) {
  if (a.prewhiten != 0 || psd.size() < 20) return;
  SpectrumArgs whitened = a;
  whitened.prewhiten = 2;
  CrossSpectrum w;
  try {
    w = Cross(s, c, c, whitened, o);
  } catch (const DiagramError&) {
    return;  // too short to difference: nothing to compare with
  }
  size_t leaky = 0, first = 0, last = 0;
  double worst = 0;
  for (size_t j = 1; j < psd.size() && j < w.f.size(); ++j) {
    const double reference = w.p[j].real() / Whitening(w.f[j], s.dt, 2);
    if (!(reference > 0) || !(psd[j] > 2.25 * reference)) continue;
    if (leaky++ == 0) first = j;
    last = j;
    worst = std::max(worst, std::sqrt(psd[j] / reference));
  }
  if (leaky < std::max<size_t>(5, psd.size() / 20)) return;
  std::cerr << fmt::format(
      "e2esim: warning: '{}' from {:g} to {:g} Hz is leakage-dominated: the window's sidelobes "
      "carry the power of lower frequencies there ({} bins, up to {:.3g} times the estimate of "
      "its differences); give --prewhiten 2 (and --settle S to leave out a start transient)\n",
      s.names[c], w.f[first], w.f[last], leaky, worst);
}

}  // namespace

int AsdCommand(const SpectrumArgs& a) {
  const WelchOptions o = Options(a);
  double band_lo = 0, band_hi = 0;
  if (!a.band.empty()) {
    const size_t colon = a.band.find(':');
    char* end = nullptr;
    bool ok = colon != std::string::npos;
    if (ok) {
      const std::string lo = a.band.substr(0, colon), hi = a.band.substr(colon + 1);
      band_lo = std::strtod(lo.c_str(), &end);
      ok = !lo.empty() && *end == '\0';
      band_hi = std::strtod(hi.c_str(), &end);
      ok = ok && !hi.empty() && *end == '\0';
    }
    if (!ok || !(band_lo >= 0) || !(band_hi > band_lo) || !std::isfinite(band_hi))
      throw DiagramError(AtSetting("band"),
                         "'" + a.band + "' is not a band A:B with 0 <= A < B (Hz)");
  }
  const Series s = ReadSeries(a.file, Split(a.channels));
  std::vector<CrossSpectrum> spectra;
  for (size_t c = 0; c < s.names.size(); ++c) spectra.push_back(Cross(s, c, c, a, o));
  std::string out = "f";
  for (const std::string& n : s.names) out += "," + n + (a.rms ? "," + n + "_rms" : "");
  out += "\n";
  const size_t bins = spectra[0].f.size();
  // The density of each bin, and (--rms) the RMS of the band from that bin
  // to the top, integrated from high frequency down: Σ density·df.
  std::vector<std::vector<double>> psd(spectra.size(), std::vector<double>(bins)),
      rms(spectra.size(), std::vector<double>(bins));
  const double df = spectra[0].f.size() > 1 ? spectra[0].f[1] - spectra[0].f[0] : 0;
  for (size_t c = 0; c < spectra.size(); ++c) {
    for (size_t j = FirstBin(a); j < bins; ++j)
      psd[c][j] = spectra[c].p[j].real() /
                  (a.prewhiten ? Whitening(spectra[c].f[j], s.dt, a.prewhiten) : 1.0);
    double total = 0;
    for (size_t j = bins; j-- > FirstBin(a);) {
      total += psd[c][j] * df;
      rms[c][j] = std::sqrt(total);
    }
    WarnOfLeakage(s, c, psd[c], a, o);
  }
  if (!a.band.empty()) {
    // Σ density·df over the bins from A to B.
    std::string lines;
    size_t count = 0;
    for (size_t c = 0; c < spectra.size(); ++c) {
      double sum = 0;
      count = 0;
      for (size_t j = FirstBin(a); j < bins; ++j)
        if (spectra[c].f[j] >= band_lo && spectra[c].f[j] <= band_hi)
          sum += psd[c][j] * df, ++count;
      lines += fmt::format("{}: RMS from {:g} to {:g} Hz: {}\n", s.names[c], band_lo, band_hi,
                           Number(std::sqrt(sum)));
    }
    if (count == 0)
      throw DiagramError(AtSetting("band"),
                         fmt::format("no bin of the spectrum ({:g} Hz apart) lies from {:g} to "
                                     "{:g} Hz",
                                     df, band_lo, band_hi));
    WriteOut(a.output, lines);
    return 0;
  }
  for (size_t j = FirstBin(a); j < bins; ++j) {
    out += Number(spectra[0].f[j]);
    for (size_t c = 0; c < spectra.size(); ++c) {
      out += "," + Number(std::sqrt(psd[c][j]));
      if (a.rms) out += "," + Number(rms[c][j]);
    }
    out += "\n";
  }
  WriteOut(a.output, out);
  return 0;
}

int CrossCommand(const SpectrumArgs& a, const std::string& kind) {
  if (a.x.empty() || a.y.empty())
    throw DiagramError({}, kind + " needs --x SIGNAL and --y SIGNAL (from x to y)");
  const WelchOptions o = Options(a);
  const Series s = ReadSeries(a.file, {a.x, a.y});
  const size_t i = Index(s, a.x, "--x"), j = Index(s, a.y, "--y");
  const CrossSpectrum pxy = Cross(s, i, j, a, o);
  std::string out = kind == "csd"         ? "f,re,im,mag,phase_deg\n"
                    : kind == "coherence" ? "f,coherence\n"
                                          : "f,mag,phase_deg,re,im,coherence\n";
  CrossSpectrum pxx, pyy;
  if (kind != "csd") {
    pxx = Cross(s, i, i, a, o);
    pyy = Cross(s, j, j, a, o);
  }
  for (size_t k = FirstBin(a); k < pxy.f.size(); ++k) {
    const double f = pxy.f[k];
    const double white = a.prewhiten ? Whitening(f, s.dt, a.prewhiten) : 1.0;
    const std::complex<double> p = pxy.p[k] / white;
    if (kind == "csd") {
      out += fmt::format("{},{},{},{},{}\n", Number(f), Number(p.real()), Number(p.imag()),
                         Number(std::abs(p)), Number(std::arg(p) * 180 / M_PI));
      continue;
    }
    const double xx = pxx.p[k].real(), yy = pyy.p[k].real();
    const double coherence = std::norm(pxy.p[k]) / (xx * yy);
    if (kind == "coherence") {
      out += fmt::format("{},{}\n", Number(f), Number(coherence));
    } else {
      const std::complex<double> h = pxy.p[k] / xx;  // x → y: Pxy/Pxx
      out += fmt::format("{},{},{},{},{},{}\n", Number(f), Number(std::abs(h)),
                         Number(std::arg(h) * 180 / M_PI), Number(h.real()), Number(h.imag()),
                         Number(coherence));
    }
  }
  WriteOut(a.output, out);
  return 0;
}

}  // namespace e2e
