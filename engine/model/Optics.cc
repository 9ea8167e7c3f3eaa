#include "engine/model/Optics.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>

#include "engine/core/Delays.h"
#include "engine/core/Optics.h"
#include "engine/core/Stop.h"
#include "engine/model/Replace.h"

namespace e2e {

namespace {

constexpr double kC = 299792458.0;
constexpr double kPlanck = 6.62607015e-34;  // J·s
using C = std::complex<double>;
using Mat = Eigen::MatrixXcd;
using Vec = Eigen::VectorXcd;

constexpr int kTaps = kLagrangeTaps;
constexpr int kGridSubsteps = 96;  // the most a stored path on the grid asks for
constexpr size_t kMaxPaths = 100000;
// The light's frequencies (carrier and every sideband the modulators make):
// each is a field on every path at every sub-step, so a network of more is
// no model anyone can run; refused before it is built.
constexpr size_t kMaxFrequencies = 1000;
constexpr long kMaxHistory = 100000;  // samples of an input held
constexpr double kMaxHeld = 4e6;      // fields held on the loops' grids

// A scalar input read `back` seconds before the path's time, times `weight`.
struct Read {
  int input;
  double back;
  double weight;
};

// A stretch of a path between modulators: per frequency component a
// constant, and the displacements whose phase depends on the frequency.
struct Segment {
  std::vector<C> c;
  std::vector<Read> x;
  double x_static = 0;
};

// One path of light back from a beam to where it was stored or emitted.
struct Path {
  int stored = -1;  // the stored beam it ends at (an index into the stored), or −1: the source
  double delay = 0;
  std::vector<Read> x;  // every displacement on it, for the carrier's phase
  double x_static = 0;
  std::vector<Segment> segs;  // from the terminal towards the beam
  std::vector<int> mods;      // the modulator (a member) after segs[k]
  // A stored path too short for the grid: read at the node being computed
  // and solved with the beams it joins (the loop's light taken as steady
  // over the sub-step).
  bool implicit = false;
};

// A linear combination of the inputs' samples (slot = input·(H + 1) + back).
struct Lin {
  std::vector<std::pair<int, double>> w;
  double Eval(const double* hist) const {
    double v = 0;
    for (const auto& [slot, weight] : w) v += weight * hist[slot];
    return v;
  }
};

// A path compiled for one sub-step.
struct PathStep {
  Lin x, theta, dnu, intensity;
  std::vector<Lin> segx;
};

struct CompiledPath {
  Path path;
  // Reading the stored beam: weights on nodes n + base … n + base + 5 (n the
  // node being computed), or the node n + base itself when `direct`.
  bool direct = false;
  bool middle = false;  // timed at the sub-step's middle (a loop shorter than the grid)
  long base = 0;
  double taps[kTaps] = {};
  std::vector<PathStep> steps;  // per sub-step (recursion) or the last one (outputs)
};

struct Member {
  int block = -1;
  std::string name;
  const OpticalPart* part = nullptr;
  int u0 = 0, y0 = 0;
  std::vector<int> beam;     // per optical port: the beam leaving it
  std::vector<int> partner;  // per optical port: the beam entering it, or −1
};

// A reading compiled: the beams it needs (indices into the needed beams).
struct Reading {
  OpticalReading::What what;
  int output;
  int beam = -1;                              // power, demodulation
  std::vector<std::pair<int, int>> pairs;     // (j, k) with f_j − f_k = f_demod
  C demod = 1;                                // e^{−i·phase}
  std::vector<std::pair<int, double>> terms;  // force: (needed beam, weight/c)
  int noise = -1;                             // the network input of its shot noise, or −1
  double variance = 1;                        // in units of h·ν·P·rate
};

struct Design {
  std::vector<Member> members;
  std::vector<double> freqs;
  // When every frequency is a whole multiple mult[j] of `base` (one
  // modulator), |mult| at most `top`; else mult is empty.
  std::vector<int> mult;
  double base = 0;
  int top = 0;
  std::vector<std::vector<std::pair<int, std::pair<int, double>>>>
      mix;  // per member: (to, (from, J))
  double k0 = 0, power = 0;
  int carrier = 0;
  int dnu = -1, intensity = -1;  // network inputs
  bool steady = true;
  int p = 1;  // sub-steps per step
  double rate = 0;
  long l = 1;                     // grid points held per stored beam
  long hist = 0;                  // past samples held per input
  std::vector<int> stored_beams;  // in evaluation order
  // The stored beams in groups solved together (first, count), in order.
  std::vector<std::pair<int, int>> groups;
  std::vector<char> solved;   // per group: a linear solve
  std::vector<char> unmixed;  // per solved group: no path in it passes a modulator
  std::vector<char> stepped;  // per solved group: one beam, its loop's round trips summed exactly
  std::vector<std::vector<CompiledPath>> rec;  // per stored beam
  std::vector<int> needed;                     // beams the outputs read
  std::vector<int> needed_stored;              // per needed: its stored index or −1
  std::vector<std::vector<CompiledPath>> out;  // per needed beam not stored
  std::vector<Reading> readings;
  std::vector<char> noise_input;  // per input: shot noise's unit samples
  std::vector<int> reads;         // the inputs the outputs read directly
  int nu = 0, ny = 0;
  std::string describe;
};

class OpticalNetwork final : public Primitive<OpticalNetwork> {
 public:
  OpticalNetwork(Signature s, std::shared_ptr<const Design> d) : Primitive(std::move(s)), d_(d) {
    f_ = static_cast<int>(d_->freqs.size());
    ns_ = static_cast<int>(d_->stored_beams.size());
    hist0_ = ns_ * static_cast<int>(d_->l) * f_ * 2;
  }

  // The round trip of the stored light at constant inputs (stored beam →
  // stored beam, every frequency; the carrier alone for a large network):
  // its largest |λ|, and the stored beam most in that eigenvector. A loop
  // that loses nothing has |λ| = 1 whatever its detuning.
  std::pair<double, int> LargestRoundTrip() const {
    if (ns_ == 0) return {0.0, -1};
    const bool all = ns_ * f_ <= 400;
    const int w = all ? f_ : 1, n = ns_ * w;
    std::vector<double> u0(d_->nu, 0.0);
    Mat l = Mat::Zero(n, n);
    for (int b = 0; b < ns_; ++b)
      for (const CompiledPath& cp : d_->rec[b]) {
        if (cp.path.stored < 0) continue;
        const Mat k = PathAt(cp.path, u0.data()).k;
        if (all)
          l.block(b * w, cp.path.stored * w, w, w) += k;
        else
          l(b, cp.path.stored) += k(d_->carrier, d_->carrier);
      }
    const Eigen::ComplexEigenSolver<Mat> es(l);
    Eigen::Index top = 0, at = 0;
    es.eigenvalues().cwiseAbs().maxCoeff(&top);
    es.eigenvectors().col(top).cwiseAbs().maxCoeff(&at);
    return {std::abs(es.eigenvalues()[top]), static_cast<int>(at / w)};
  }

  void Initialize(const Frame& f) const override {
    std::fill(f.x, f.x + state_names().size(), 0.0);
    if (!d_->steady || ns_ == 0) return;
    std::vector<double> u0(d_->nu, 0.0);
    const Vec s0 = SteadyStored(u0.data());
    for (int b = 0; b < ns_; ++b)
      for (long c = 0; c < d_->l; ++c)
        for (int j = 0; j < f_; ++j) {
          f.x[Node(b, c, j)] = s0[b * f_ + j].real();
          f.x[Node(b, c, j) + 1] = s0[b * f_ + j].imag();
        }
  }

  void Output(const Frame& f, Tick) const override {
    const Design& d = *d_;
    thread_local std::vector<double> hist;
    hist.resize(static_cast<size_t>(d.nu) * (d.hist + 1));
    History(f, hist.data());
    // The fresh grid points: scratch[((b·P) + i)·F + j] as (re, im).
    C* fresh = reinterpret_cast<C*>(f.scratch);
    thread_local std::vector<C> v, acc;
    v.resize(f_), acc.resize(f_);
    for (int i = 0; i < d.p; ++i)
      for (size_t g = 0; g < d.groups.size(); ++g) {
        const auto [first, count] = d.groups[g];
        if (!d.solved[g]) {
          for (int b = first; b < first + count; ++b) {
            std::fill(acc.begin(), acc.end(), C(0));
            for (const CompiledPath& cp : d.rec[b]) {
              Evaluate(f, fresh, hist.data(), cp, cp.steps[i], d.l + i, &v);
              for (int j = 0; j < f_; ++j) acc[j] += v[j];
            }
            for (int j = 0; j < f_; ++j) fresh[(b * d.p + i) * f_ + j] = acc[j];
          }
          continue;
        }
        if (d.stepped[g]) {
          Continuum(f, fresh, hist.data(), first, i);
          continue;
        }
        // Loops shorter than the grid: (I − A)·E = the light from outside them.
        if (d.unmixed[g]) {
          SolveEachFrequency(f, fresh, hist.data(), first, count, i);
          continue;
        }
        const int n = count * f_;
        Mat a = Mat::Identity(n, n);
        Vec rhs = Vec::Zero(n);
        for (int b = first; b < first + count; ++b)
          for (const CompiledPath& cp : d.rec[b]) {
            const int t = cp.path.stored;
            if (cp.path.implicit && t >= first && t < first + count) {
              for (int q = 0; q < f_; ++q) {
                std::fill(v.begin(), v.end(), C(0));
                v[q] = 1;
                Apply(hist.data(), cp.path, cp.steps[i], &v);
                for (int j = 0; j < f_; ++j) a((b - first) * f_ + j, (t - first) * f_ + q) -= v[j];
              }
              continue;
            }
            Evaluate(f, fresh, hist.data(), cp, cp.steps[i], d.l + i, &v);
            for (int j = 0; j < f_; ++j) rhs[(b - first) * f_ + j] += v[j];
          }
        const Vec e = a.partialPivLu().solve(rhs);
        for (int b = first; b < first + count; ++b)
          for (int j = 0; j < f_; ++j) fresh[(b * d.p + i) * f_ + j] = e[(b - first) * f_ + j];
      }
    // The beams the outputs read, at the step's time stamp.
    const long n = d.l + d.p - 1;
    thread_local std::vector<std::vector<C>> beams;
    beams.resize(d.needed.size());
    for (auto& beam : beams) beam.assign(f_, C(0));
    for (size_t q = 0, o = 0; q < d.needed.size(); ++q) {
      if (d.needed_stored[q] >= 0) {
        for (int j = 0; j < f_; ++j)
          beams[q][j] = fresh[(d.needed_stored[q] * d.p + d.p - 1) * f_ + j];
        continue;
      }
      for (const CompiledPath& cp : d.out[o]) {
        Evaluate(f, fresh, hist.data(), cp, cp.steps[0], n, &v);
        for (int j = 0; j < f_; ++j) beams[q][j] += v[j];
      }
      ++o;
    }
    for (const Reading& r : d.readings)
      f.out[r.output] = Value(r, beams) + (r.noise < 0 ? 0.0 : Shot(r, beams) * *f.in[r.noise]);
  }

  void Update(const Frame& f, Tick) const override {
    const Design& d = *d_;
    const C* fresh = reinterpret_cast<const C*>(f.scratch);
    for (int b = 0; b < ns_; ++b)
      for (long c = 0; c < d.l; ++c) {
        const long src = c + d.p;
        for (int j = 0; j < f_; ++j) {
          const C v = src < d.l ? C(f.x[Node(b, src, j)], f.x[Node(b, src, j) + 1])
                                : fresh[(b * d.p + (src - d.l)) * f_ + j];
          f.x[Node(b, c, j)] = v.real();
          f.x[Node(b, c, j) + 1] = v.imag();
        }
      }
    for (int m = 0; m < d.nu; ++m) {
      double* h = f.x + hist0_ + m * d.hist;
      for (long s = d.hist - 1; s >= 1; --s) h[s] = h[s - 1];
      if (d.hist > 0) h[0] = *f.in[m];
    }
  }

  // The exact response about the steady state for the constant inputs u0.
  bool ResponseAt(double freq, double, const double* u0, std::vector<Complex>* g) const override {
    const Design& d = *d_;
    if (!d.steady) return false;
    const Vec s0 = SteadyStored(u0);
    std::vector<Vec> b0 = NeededBeams(u0, s0);
    const C s(0, 2 * M_PI * freq);
    g->assign(static_cast<size_t>(d.ny) * d.nu, C(0));
    // Shot noise's samples enter at once, scaled by the steady power.
    std::vector<std::vector<C>> steady(b0.size());
    for (size_t q = 0; q < b0.size(); ++q) steady[q].assign(b0[q].data(), b0[q].data() + f_);
    for (const Reading& r : d.readings)
      if (r.noise >= 0) (*g)[static_cast<size_t>(r.output) * d.nu + r.noise] = Shot(r, steady);
    for (int m = 0; m < d.nu; ++m) {
      if (d.noise_input[m]) continue;
      const std::vector<Vec> ds = Perturbed(u0, s0, m, s), dc = Perturbed(u0, s0, m, std::conj(s));
      for (const Reading& r : d.readings) {
        auto dpow = [&](int q) {
          C t = 0;
          for (int j = 0; j < f_; ++j)
            t += std::conj(b0[q][j]) * ds[q][j] + b0[q][j] * std::conj(dc[q][j]);
          return t;
        };
        C v = 0;
        switch (r.what) {
          case OpticalReading::What::kPower:
            v = dpow(r.beam);
            break;
          case OpticalReading::What::kForce:
            for (const auto& [q, w] : r.terms) v += w * dpow(q);
            break;
          case OpticalReading::What::kDemodI:
          case OpticalReading::What::kDemodQ: {
            // Z = 2·Σ E_j·Ē_k·e^{−iθ}: δZ(s), and conj(δZ(s̄)) for Z̄.
            C dz = 0, dzc = 0;
            const Vec &e = b0[r.beam], &a = ds[r.beam], &b = dc[r.beam];
            for (const auto& [j, k] : r.pairs) {
              dz += a[j] * std::conj(e[k]) + e[j] * std::conj(b[k]);
              dzc += std::conj(b[j] * std::conj(e[k]) + e[j] * std::conj(a[k]));
            }
            dz *= 2.0 * r.demod;
            dzc *= 2.0 * std::conj(r.demod);
            v = r.what == OpticalReading::What::kDemodI ? (dz + dzc) / 2.0 : (dz - dzc) / C(0, 2);
          } break;
        }
        (*g)[static_cast<size_t>(r.output) * d.nu + m] = v;
      }
    }
    return true;
  }

  std::string Describe() const override { return d_->describe; }

 private:
  int Node(int b, long c, int j) const { return static_cast<int>(((b * d_->l + c) * f_ + j) * 2); }

  // hist[m·(H + 1) + s]: input m, s samples back.
  void History(const Frame& f, double* hist) const {
    const long h = d_->hist;
    for (int m = 0; m < d_->nu; ++m) {
      hist[m * (h + 1)] = *f.in[m];
      for (long s = 1; s <= h; ++s) hist[m * (h + 1) + s] = f.x[hist0_ + m * h + s - 1];
    }
  }

  C Point(const Frame& f, const C* fresh, int b, long c, int j) const {
    if (c < d_->l) return {f.x[Node(b, c, j)], f.x[Node(b, c, j) + 1]};
    return fresh[(b * d_->p + (c - d_->l)) * f_ + j];
  }

  // One path's light at grid node n (sub-step n − l).
  void Evaluate(const Frame& f, const C* fresh, const double* hist, const CompiledPath& cp,
                const PathStep& st, long n, std::vector<C>* v) const {
    const Design& d = *d_;
    const Path& p = cp.path;
    std::vector<C>& out = *v;
    if (p.stored < 0) {
      std::fill(out.begin(), out.end(), C(0));
      double scale = 1 + (d.intensity >= 0 ? st.intensity.Eval(hist) : 0.0);
      out[d.carrier] = std::sqrt(d.power * std::max(0.0, scale));
    } else {
      const int b = p.stored;
      for (int j = 0; j < f_; ++j) {
        if (cp.direct) {
          out[j] = Point(f, fresh, b, n + cp.base, j);
          continue;
        }
        C acc = 0;
        for (int q = 0; q < kTaps; ++q) acc += cp.taps[q] * Point(f, fresh, b, n + cp.base + q, j);
        out[j] = acc;
      }
    }
    Apply(hist, p, st, v);
  }

  // One beam cut from loops shorter than the grid, per component j: its
  // round trips M_j (their delays τ_p), the light b_j arriving from outside,
  // both at the sub-step's middle, summed over the sub-step h exactly as a
  // loop of M_j per τ = Re(Σ K_p·τ_p / M_j):
  //   E ← E_ss + M_j^{h/τ}·(E − E_ss),   E_ss = b_j/(1 − M_j)
  // (FabryPerot's continuum for a cavity alone).
  void Continuum(const Frame& f, C* fresh, const double* hist, int b, int i) const {
    const Design& d = *d_;
    thread_local std::vector<C> m, md, rhs, v;
    m.assign(f_, C(0)), md.assign(f_, C(0)), rhs.assign(f_, C(0)), v.resize(f_);
    double lo = 0, hi = 0;
    bool any = false;
    for (const CompiledPath& cp : d.rec[b]) {
      if (cp.path.implicit && cp.path.stored == b) {
        for (int j = 0; j < f_; ++j) {
          std::fill(v.begin(), v.end(), C(0));
          v[j] = 1;
          Apply(hist, cp.path, cp.steps[i], &v);
          m[j] += v[j];
          md[j] += v[j] * cp.path.delay;
        }
        lo = any ? std::min(lo, cp.path.delay) : cp.path.delay;
        hi = any ? std::max(hi, cp.path.delay) : cp.path.delay;
        any = true;
        continue;
      }
      Evaluate(f, fresh, hist, cp, cp.steps[i], d.l + i, &v);
      for (int j = 0; j < f_; ++j) rhs[j] += v[j];
    }
    const double h = 1 / (d.rate * d.p);
    for (int j = 0; j < f_; ++j) {
      C e = rhs[j];
      if (m[j].real() <= 0) {
        // Far from resonance (the round trip's phase beyond ±90°) the loop
        // stores its light for about a round trip: steady over the sub-step.
        e = rhs[j] / (1.0 - m[j]);
      } else if (m[j] != C(0)) {
        const double tau = std::clamp((md[j] / m[j]).real(), lo, hi);
        const C ss = rhs[j] / (1.0 - m[j]);
        // M^{h/τ}, the principal power (std::log of a complex number is
        // slower than its parts).
        const double q = h / tau;
        const C g = std::polar(std::exp(0.5 * std::log(std::norm(m[j])) * q), std::arg(m[j]) * q);
        e = ss + g * (Point(f, fresh, b, d.l + i - 1, j) - ss);
      }
      fresh[(b * d.p + i) * f_ + j] = e;
    }
  }

  // A group of short loops none of whose paths passes a modulator: each
  // frequency's light stays at its frequency, so (I − A)·E = b is one small
  // system per frequency (count × count), not one of count·F — the same
  // solution, F² times fewer columns applied and F³/F times less to factor.
  void SolveEachFrequency(const Frame& f, C* fresh, const double* hist, int first, int count,
                          int i) const {
    const Design& d = *d_;
    const size_t n = static_cast<size_t>(count);
    // a[j·n² + r·n + c]: frequency j's matrix, row r, column c; rhs[j·n + r].
    thread_local std::vector<C> a, rhs, v;
    a.assign(static_cast<size_t>(f_) * n * n, C(0));
    rhs.assign(static_cast<size_t>(f_) * n, C(0));
    v.resize(f_);
    for (int j = 0; j < f_; ++j)
      for (size_t r = 0; r < n; ++r) a[(j * n + r) * n + r] = 1;
    for (int b = first; b < first + count; ++b)
      for (const CompiledPath& cp : d.rec[b]) {
        const int t = cp.path.stored;
        if (cp.path.implicit && t >= first && t < first + count) {
          std::fill(v.begin(), v.end(), C(1));
          Apply(hist, cp.path, cp.steps[i], &v);
          for (int j = 0; j < f_; ++j) a[(j * n + (b - first)) * n + (t - first)] -= v[j];
          continue;
        }
        Evaluate(f, fresh, hist, cp, cp.steps[i], d.l + i, &v);
        for (int j = 0; j < f_; ++j) rhs[j * n + (b - first)] += v[j];
      }
    for (int j = 0; j < f_; ++j) {
      C* m = a.data() + j * n * n;
      C* e = rhs.data() + j * n;
      SolveSmall(m, e, n);
      for (int b = first; b < first + count; ++b) fresh[(b * d.p + i) * f_ + j] = e[b - first];
    }
  }

  // Solves m·e = rhs in place (rhs becomes e) for a small dense n × n m by
  // Gaussian elimination with partial pivoting (pivots chosen by |re| + |im|,
  // which orders them as the modulus does to within √2 and needs no square
  // root). The matrix is I − A for loops that lose light, never singular.
  static void SolveSmall(C* m, C* rhs, size_t n) {
    const auto l1 = [](C z) { return std::abs(z.real()) + std::abs(z.imag()); };
    for (size_t k = 0; k < n; ++k) {
      size_t piv = k;
      for (size_t r = k + 1; r < n; ++r)
        if (l1(m[r * n + k]) > l1(m[piv * n + k])) piv = r;
      if (piv != k) {
        for (size_t c = k; c < n; ++c) std::swap(m[k * n + c], m[piv * n + c]);
        std::swap(rhs[k], rhs[piv]);
      }
      const C p = m[k * n + k];
      const C inv = std::conj(p) / std::norm(p);
      for (size_t r = k + 1; r < n; ++r) {
        const C g = m[r * n + k] * inv;
        if (g == C(0)) continue;
        for (size_t c = k + 1; c < n; ++c) m[r * n + c] -= g * m[k * n + c];
        rhs[r] -= g * rhs[k];
      }
    }
    for (size_t k = n; k-- > 0;) {
      C sum = rhs[k];
      for (size_t c = k + 1; c < n; ++c) sum -= m[k * n + c] * rhs[c];
      const C p = m[k * n + k];
      rhs[k] = sum * (std::conj(p) / std::norm(p));
    }
  }

  // The path's couplings and delays applied to the light *v at its end.
  void Apply(const double* hist, const Path& p, const PathStep& st, std::vector<C>* v) const {
    const Design& d = *d_;
    std::vector<C>& out = *v;
    const double dnu = d.dnu >= 0 ? st.dnu.Eval(hist) : 0.0;
    const double x = st.x.Eval(hist) + p.x_static;
    const double theta = d.dnu >= 0 ? st.theta.Eval(hist) : 0.0;
    const double phi = (d.k0 + 2 * M_PI * dnu / kC) * x + theta;
    const C turn = std::polar(1.0, -phi);
    thread_local std::vector<C> tmp, power;
    for (size_t k = 0; k < p.segs.size(); ++k) {
      const Segment& sg = p.segs[k];
      const double xs = sg.x.empty() ? sg.x_static : st.segx[k].Eval(hist) + sg.x_static;
      if (xs == 0) {
        for (int j = 0; j < f_; ++j) out[j] *= sg.c[j];
      } else if (!d.mult.empty()) {
        // Every frequency a multiple m_j of one: its turn the m_j-th power
        // of that one's (one sine and cosine per segment).
        const C w = std::polar(1.0, -2 * M_PI * d.base / kC * xs);
        power.assign(d.top + 1, C(1));
        for (int q = 1; q <= d.top; ++q) power[q] = power[q - 1] * w;
        for (int j = 0; j < f_; ++j) {
          const int q = d.mult[j];
          out[j] *= sg.c[j] * (q >= 0 ? power[q] : std::conj(power[-q]));
        }
      } else {
        for (int j = 0; j < f_; ++j)
          out[j] *= d.freqs[j] == 0 ? sg.c[j]
                                    : sg.c[j] * std::polar(1.0, -2 * M_PI * d.freqs[j] / kC * xs);
      }
      if (k < p.mods.size()) {
        tmp.assign(f_, C(0));
        for (const auto& [to, from] : d.mix[p.mods[k]]) tmp[to] += from.second * out[from.first];
        out.swap(tmp);
      }
    }
    for (int j = 0; j < f_; ++j) out[j] *= turn;
  }

  // The shot noise's standard deviation per sample for reading r:
  // √(variance·h·ν·P·rate), P the power of the beam it reads.
  double Shot(const Reading& r, const std::vector<std::vector<C>>& beams) const {
    double p = 0;
    for (const C& e : beams[r.beam]) p += std::norm(e);
    const double hnu = kPlanck * kC * d_->k0 / (2 * M_PI);
    return std::sqrt(r.variance * hnu * std::max(p, 0.0) * d_->rate);
  }

  double Value(const Reading& r, const std::vector<std::vector<C>>& beams) const {
    auto power = [&](int q) {
      double t = 0;
      for (const C& e : beams[q]) t += std::norm(e);
      return t;
    };
    switch (r.what) {
      case OpticalReading::What::kPower:
        return power(r.beam);
      case OpticalReading::What::kForce: {
        double t = 0;
        for (const auto& [q, w] : r.terms) t += w * power(q);
        return t;
      }
      case OpticalReading::What::kDemodI:
      case OpticalReading::What::kDemodQ: {
        C z = 0;
        for (const auto& [j, k] : r.pairs) z += beams[r.beam][j] * std::conj(beams[r.beam][k]);
        z *= 2.0 * r.demod;
        return r.what == OpticalReading::What::kDemodI ? z.real() : z.imag();
      }
    }
    return 0;
  }

  // --- The network at constant inputs, and its small-signal response ---

  struct Constant {
    Mat k;  // the path's matrix at u0
    double x0, phi0;
    std::vector<Mat> seg;  // diag per segment
  };

  Constant PathAt(const Path& p, const double* u0) const {
    const Design& d = *d_;
    Constant c;
    const double dnu = d.dnu >= 0 ? u0[d.dnu] : 0.0;
    c.x0 = p.x_static;
    for (const Read& r : p.x) c.x0 += r.weight * u0[r.input];
    c.phi0 = (d.k0 + 2 * M_PI * dnu / kC) * c.x0 + 2 * M_PI * dnu * p.delay;
    Mat k = Mat::Identity(f_, f_);
    for (size_t s = 0; s < p.segs.size(); ++s) {
      const Segment& sg = p.segs[s];
      double xs = sg.x_static;
      for (const Read& r : sg.x) xs += r.weight * u0[r.input];
      Mat m = Mat::Zero(f_, f_);
      for (int j = 0; j < f_; ++j)
        m(j, j) = sg.c[j] * std::polar(1.0, -2 * M_PI * d.freqs[j] / kC * xs);
      c.seg.push_back(m);
      k = m * k;
      if (s < p.mods.size()) k = Mix(p.mods[s]) * k;
    }
    c.k = std::polar(1.0, -c.phi0) * k;
    return c;
  }

  Mat Mix(int member) const {
    Mat m = Mat::Zero(f_, f_);
    for (const auto& [to, from] : d_->mix[member]) m(to, from.first) += from.second;
    return m;
  }

  Vec Source(const double* u0) const {
    Vec a = Vec::Zero(f_);
    const double scale = 1 + (d_->intensity >= 0 ? u0[d_->intensity] : 0.0);
    a[d_->carrier] = std::sqrt(d_->power * std::max(0.0, scale));
    return a;
  }

  // The stored beams' steady fields (stacked, F per beam).
  Vec SteadyStored(const double* u0) const {
    const Design& d = *d_;
    const int n = ns_ * f_;
    Mat a = Mat::Identity(n, n);
    Vec rhs = Vec::Zero(n);
    const Vec src = Source(u0);
    for (int b = 0; b < ns_; ++b)
      for (const CompiledPath& cp : d.rec[b]) {
        const Constant c = PathAt(cp.path, u0);
        if (cp.path.stored < 0)
          rhs.segment(b * f_, f_) += c.k * src;
        else
          a.block(b * f_, cp.path.stored * f_, f_, f_) -= c.k;
      }
    return n ? Vec(a.partialPivLu().solve(rhs)) : Vec();
  }

  // The steady fields of the beams the outputs read.
  std::vector<Vec> NeededBeams(const double* u0, const Vec& s0) const {
    const Design& d = *d_;
    std::vector<Vec> out;
    const Vec src = Source(u0);
    for (size_t q = 0, o = 0; q < d.needed.size(); ++q) {
      if (d.needed_stored[q] >= 0) {
        out.push_back(s0.segment(d.needed_stored[q] * f_, f_));
        continue;
      }
      Vec v = Vec::Zero(f_);
      for (const CompiledPath& cp : d.out[o]) {
        const Constant c = PathAt(cp.path, u0);
        v += c.k * (cp.path.stored < 0 ? src : Vec(s0.segment(cp.path.stored * f_, f_)));
      }
      out.push_back(v);
      ++o;
    }
    return out;
  }

  // δ of a path's matrix per unit of input m at s, and its e^{−sτ} matrix.
  Mat PathDelta(const Path& p, const Constant& c, const double* u0, int m, C s) const {
    const Design& d = *d_;
    const double dnu = d.dnu >= 0 ? u0[d.dnu] : 0.0;
    auto dx = [&](const std::vector<Read>& reads) {
      C t = 0;
      for (const Read& r : reads)
        if (r.input == m) t += r.weight * std::exp(-s * r.back);
      return t;
    };
    C dphi = (d.k0 + 2 * M_PI * dnu / kC) * dx(p.x);
    if (m == d.dnu) {
      const C st = s * p.delay;
      const C window = std::abs(st) < 1e-6 ? p.delay * (1.0 - st / 2.0) : (1.0 - std::exp(-st)) / s;
      dphi += 2 * M_PI / kC * c.x0 + 2 * M_PI * window;
    }
    Mat delta = C(0, -1) * dphi * c.k;
    for (size_t k = 0; k < p.segs.size(); ++k) {
      const C dk = dx(p.segs[k].x);
      if (dk == C(0)) continue;
      Mat prod = Mat::Identity(f_, f_);
      for (size_t q = 0; q < p.segs.size(); ++q) {
        Mat sg = c.seg[q];
        if (q == k)
          for (int j = 0; j < f_; ++j) sg(j, j) *= C(0, -1) * (2 * M_PI * d.freqs[j] / kC) * dk;
        prod = sg * prod;
        if (q < p.mods.size()) prod = Mix(p.mods[q]) * prod;
      }
      delta += std::polar(1.0, -c.phi0) * prod;
    }
    return delta;
  }

  // δ of the needed beams per unit of input m at s.
  std::vector<Vec> Perturbed(const double* u0, const Vec& s0, int m, C s) const {
    const Design& d = *d_;
    const Vec src = Source(u0);
    Vec dsrc = Vec::Zero(f_);
    if (m == d.intensity && d.intensity >= 0) {
      const double scale = 1 + u0[d.intensity];
      if (scale > 0) dsrc[d.carrier] = std::sqrt(d.power) / (2 * std::sqrt(scale));
    }
    auto terminal = [&](const Path& p) {
      return p.stored < 0 ? src : Vec(s0.segment(p.stored * f_, f_));
    };
    // Every path's contribution: δK·T0 + K0·e^{−sτ}·δT.
    auto forcing = [&](const CompiledPath& cp, const Constant& c) {
      Vec v = PathDelta(cp.path, c, u0, m, s) * terminal(cp.path);
      if (cp.path.stored < 0) v += c.k * std::exp(-s * cp.path.delay) * dsrc;
      return v;
    };
    const int n = ns_ * f_;
    Vec ds;
    if (n) {
      Mat a = Mat::Identity(n, n);
      Vec rhs = Vec::Zero(n);
      for (int b = 0; b < ns_; ++b)
        for (const CompiledPath& cp : d.rec[b]) {
          const Constant c = PathAt(cp.path, u0);
          rhs.segment(b * f_, f_) += forcing(cp, c);
          if (cp.path.stored >= 0)
            a.block(b * f_, cp.path.stored * f_, f_, f_) -= c.k * std::exp(-s * cp.path.delay);
        }
      ds = a.partialPivLu().solve(rhs);
    }
    std::vector<Vec> out;
    for (size_t q = 0, o = 0; q < d.needed.size(); ++q) {
      if (d.needed_stored[q] >= 0) {
        out.push_back(ds.segment(d.needed_stored[q] * f_, f_));
        continue;
      }
      Vec v = Vec::Zero(f_);
      for (const CompiledPath& cp : d.out[o]) {
        const Constant c = PathAt(cp.path, u0);
        v += forcing(cp, c);
        if (cp.path.stored >= 0)
          v += c.k * std::exp(-s * cp.path.delay) * Vec(ds.segment(cp.path.stored * f_, f_));
      }
      out.push_back(v);
      ++o;
    }
    return out;
  }

  std::shared_ptr<const Design> d_;
  int f_ = 1, ns_ = 0, hist0_ = 0;
};

// --- Building a network from its members ---

class Builder {
 public:
  Builder(Model& m, const std::vector<int>& blocks, const std::vector<OpticalLink>& links,
          const std::string& prefix)
      : m_(m), links_(links), prefix_(prefix) {
    for (int b : blocks) {
      Member mem;
      mem.block = b;
      const std::string& path = m.blocks[b].path;
      mem.name = prefix.empty() ? path : path.substr(prefix.size() + 1);
      mem.part = m.blocks[b].block->Optics();
      at_[b] = static_cast<int>(d_.members.size());
      d_.members.push_back(mem);
    }
  }

  FlatBlock Make() {
    Beams();
    Source();
    Frequencies();
    Reach();
    Storage();
    Plan();
    Readings();
    Compile();
    return MakeBlock();
  }

 private:
  const FlatBlock& Fb(int member) const { return m_.blocks[d_.members[member].block]; }
  const Block& Blk(int member) const { return *Fb(member).block; }
  std::string PortName(int beam) const {
    const auto [e, p] = beam_at_[beam];
    return d_.members[e].name + "." + Blk(e).signature().optical[p];
  }

  void Beams() {
    for (size_t e = 0; e < d_.members.size(); ++e) {
      Member& mem = d_.members[e];
      const size_t n = Blk(static_cast<int>(e)).signature().optical.size();
      for (size_t p = 0; p < n; ++p) {
        mem.beam.push_back(static_cast<int>(beam_at_.size()));
        beam_at_.push_back({static_cast<int>(e), static_cast<int>(p)});
      }
      mem.partner.assign(n, -1);
    }
    for (const OpticalLink& l : links_) {
      auto a = at_.find(l.block_a), b = at_.find(l.block_b);
      if (a == at_.end() || b == at_.end()) continue;
      d_.members[a->second].partner[l.port_a] = d_.members[b->second].beam[l.port_b];
      d_.members[b->second].partner[l.port_b] = d_.members[a->second].beam[l.port_a];
    }
  }

  void Source() {
    for (size_t e = 0; e < d_.members.size(); ++e) {
      const OpticalPart& p = *d_.members[e].part;
      if (!p.source) continue;
      if (source_ >= 0)
        throw DiagramError(Fb(static_cast<int>(e)).where,
                           "'" + Fb(static_cast<int>(e)).path +
                               "' is a second Laser in the light of '" + Fb(source_).path +
                               "': a network of light has one (join the beams with a BeamSplitter "
                               "from one Laser)");
      source_ = static_cast<int>(e);
    }
    if (source_ < 0) {
      std::string names;
      for (size_t e = 0; e < d_.members.size(); ++e)
        names += (names.empty() ? "" : ", ") + Fb(static_cast<int>(e)).path;
      throw DiagramError(Fb(0).where, "no Laser lights " + names +
                                          ": join its optical ports to a network with one");
    }
    int u = 0, y = 0;
    for (size_t e = 0; e < d_.members.size(); ++e) {
      Member& mem = d_.members[e];
      mem.u0 = u, mem.y0 = y;
      u += static_cast<int>(Blk(static_cast<int>(e)).inputs().size());
      y += static_cast<int>(Blk(static_cast<int>(e)).outputs().size());
    }
    d_.nu = u, d_.ny = y;
    d_.noise_input.assign(u, 0);
    for (const Member& mem : d_.members)
      for (int i : mem.part->noise_inputs) d_.noise_input[mem.u0 + i] = 1;
    const Member& src = d_.members[source_];
    if (src.part->dnu_input >= 0) d_.dnu = src.u0 + src.part->dnu_input;
    if (src.part->intensity_input >= 0) d_.intensity = src.u0 + src.part->intensity_input;
    const OpticalPart& s = *d_.members[source_].part;
    d_.k0 = 2 * M_PI / s.wavelength;
    d_.power = s.power;
    d_.steady = s.steady;
  }

  void Frequencies() {
    std::vector<double> f = {0.0};
    std::string made;  // the modulators so far, for the message
    for (size_t e = 0; e < d_.members.size(); ++e) {
      const OpticalPart& p = *d_.members[e].part;
      if (p.bessel.empty()) continue;
      const int n = static_cast<int>(p.bessel.size()) / 2;
      made += fmt::format("{}'{}' ({} lines)", made.empty() ? "" : " × ", d_.members[e].name,
                          2 * n + 1);
      std::vector<double> next;
      next.reserve(f.size() * (2 * n + 1));
      for (double base : f)
        for (int m = -n; m <= n; ++m) next.push_back(base + m * p.f_mod);
      ThrowIfStopRequested();
      f = Unique(next);
      if (f.size() > kMaxFrequencies)
        throw DiagramError(
            Fb(static_cast<int>(e)).where,
            fmt::format("the light's modulators {} make {} frequencies, more than the {} a "
                        "network may carry; lower their order or raise their accuracy",
                        made, f.size(), kMaxFrequencies));
    }
    d_.freqs = f;
    d_.carrier = Find(0.0);
    double base = 0;
    for (double x : f)
      if (x > 0 && (base == 0 || x < base)) base = x;
    if (base > 0) {
      std::vector<int> mult;
      for (double x : f) {
        const double q = std::round(x / base);
        if (std::abs(q * base - x) > 1e-12 * std::abs(x) || std::abs(q) > 1000) {
          mult.clear();
          break;
        }
        mult.push_back(static_cast<int>(q));
        d_.top = std::max(d_.top, std::abs(static_cast<int>(q)));
      }
      if (mult.size() == f.size()) d_.mult = mult, d_.base = base;
    }
    d_.mix.assign(d_.members.size(), {});
    for (size_t e = 0; e < d_.members.size(); ++e) {
      const OpticalPart& p = *d_.members[e].part;
      if (p.bessel.empty()) continue;
      const int n = static_cast<int>(p.bessel.size()) / 2;
      for (size_t j = 0; j < f.size(); ++j)
        for (int m = -n; m <= n; ++m) {
          const int to = Find(f[j] + m * p.f_mod);
          if (to >= 0) d_.mix[e].push_back({to, {static_cast<int>(j), p.bessel[m + n]}});
        }
    }
  }
  static bool Same(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
  }
  static std::vector<double> Unique(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    std::vector<double> out;
    for (double x : v)
      if (out.empty() || !Same(out.back(), x)) out.push_back(x);
    return out;
  }
  // d_.freqs is sorted (Unique) and its neighbours differ by more than Same
  // allows, so the one it can be is beside where f would go.
  int Find(double f) const {
    const auto& v = d_.freqs;
    const size_t i = std::lower_bound(v.begin(), v.end(), f) - v.begin();
    for (size_t j = i > 0 ? i - 1 : 0; j < std::min(v.size(), i + 2); ++j)
      if (Same(v[j], f)) return static_cast<int>(j);
    return -1;
  }

  // The beams that light entering member e at port p reaches at once (or
  // after the space, `delayed`).
  template <class Visit>
  void Onward(int e, int p, Visit visit) const {
    const Member& mem = d_.members[e];
    const OpticalPart& part = *mem.part;
    if (part.length > 0) {
      visit(mem.beam[1 - p], true);
      return;
    }
    if (part.source) return;  // absorbed
    for (const OpticalCoupling& c : part.couplings)
      if (c.from == p) visit(mem.beam[c.to], false);
  }

  // Readers of each beam: where the light it carries goes.
  void Reach() {
    const int nb = static_cast<int>(beam_at_.size());
    next_.assign(nb, {});
    for (size_t e = 0; e < d_.members.size(); ++e)
      for (size_t p = 0; p < d_.members[e].partner.size(); ++p) {
        const int in = d_.members[e].partner[p];
        if (in < 0) continue;
        Onward(static_cast<int>(e), static_cast<int>(p), [&](int out, bool delayed) {
          next_[in].push_back({out, delayed});
        });
      }
    // A loop of light with no space on it cannot be stepped: refused.
    std::vector<int> state(nb, 0);
    std::vector<int> stack;
    std::function<void(int)> instant = [&](int b) {
      state[b] = 1;
      stack.push_back(b);
      for (const auto& [n, delayed] : next_[b]) {
        if (delayed) continue;
        if (state[n] == 1) {
          std::string loop;
          for (auto it = std::find(stack.begin(), stack.end(), n); it != stack.end(); ++it)
            loop += PortName(*it) + " → ";
          throw DiagramError(Fb(beam_at_[n].first).where,
                             "a loop of light with no Space on it: " + loop + PortName(n));
        }
        if (state[n] == 0) instant(n);
      }
      stack.pop_back();
      state[b] = 2;
    };
    for (int b = 0; b < nb; ++b)
      if (state[b] == 0) instant(b);
    // Reached from the laser, depth first: the loops are cut at the beams
    // the search comes back to.
    reach_.assign(nb, 0);
    stored_.assign(nb, -1);
    std::vector<int> on(nb, 0);
    std::vector<int> cut;
    std::function<void(int)> visit = [&](int b) {
      reach_[b] = 1;
      on[b] = 1;
      for (const auto& [n, delayed] : next_[b]) {
        if (on[n]) {
          if (std::find(cut.begin(), cut.end(), n) == cut.end()) cut.push_back(n);
        } else if (!reach_[n]) {
          visit(n);
        }
      }
      on[b] = 0;
    };
    const Member& src = d_.members[source_];
    visit(src.beam[src.part->source_port]);
    for (size_t i = 0; i < cut.size(); ++i) stored_[cut[i]] = static_cast<int>(i);
    cut_ = cut;
  }

  // The paths of light back from beam b.
  struct Walk {
    double back = 0;
    std::vector<Read> x;
    double x_static = 0;
    std::vector<Segment> segs;  // from the beam backwards
    std::vector<int> mods;
  };
  void Expand(int b, bool root, Walk w, std::vector<Path>* out) const {
    if (!reach_[b]) return;
    if (!root && stored_[b] >= 0) return Finish(w, stored_[b], out);
    const auto [e, p] = beam_at_[b];
    const Member& mem = d_.members[e];
    const OpticalPart& part = *mem.part;
    const int f = static_cast<int>(d_.freqs.size());
    if (part.length > 0) {
      const int in = mem.partner[1 - p];
      if (in < 0) return;
      const double tau = part.length / kC;
      for (int j = 0; j < f; ++j)
        w.segs.back().c[j] *=
            std::polar(1.0, -std::remainder(2 * M_PI * d_.freqs[j] * tau, 2 * M_PI));
      w.back += tau;
      return Expand(in, false, std::move(w), out);
    }
    if (part.source) {
      if (p == part.source_port) Finish(w, -1, out);
      return;
    }
    for (const OpticalCoupling& c : part.couplings) {
      if (c.to != p) continue;
      const int in = mem.partner[c.from];
      if (in < 0) continue;
      Walk next = w;
      for (C& v : next.segs.back().c) v *= c.amplitude;
      if (c.input >= 0) {
        const Read r{mem.u0 + c.input, next.back, c.lever};
        next.x.push_back(r);
        next.segs.back().x.push_back(r);
        next.x_static += c.lever * c.offset;
        next.segs.back().x_static += c.lever * c.offset;
      }
      if (c.modulated) {
        next.mods.push_back(e);
        next.segs.push_back({std::vector<C>(f, C(1)), {}, 0});
      }
      Expand(in, false, std::move(next), out);
      ThrowIfStopRequested();
      if (out->size() > kMaxPaths)
        throw DiagramError(Fb(e).where, "the light reaches '" + PortName(b) + "' by more than " +
                                            std::to_string(kMaxPaths) + " paths");
    }
  }
  static void Finish(Walk& w, int stored, std::vector<Path>* out) {
    Path p;
    p.stored = stored;
    p.delay = w.back;
    p.x = w.x;
    p.x_static = w.x_static;
    p.segs.assign(w.segs.rbegin(), w.segs.rend());
    p.mods.assign(w.mods.rbegin(), w.mods.rend());
    out->push_back(std::move(p));
  }
  std::vector<Path> PathsOf(int b) const {
    Walk w;
    w.segs.push_back({std::vector<C>(d_.freqs.size(), C(1)), {}, 0});
    std::vector<Path> out;
    Expand(b, true, w, &out);
    return out;
  }

  void Storage() {
    d_.rate = m_.rate / Fb(0).period;
    for (int b : cut_) rec_paths_.push_back(PathsOf(b));
    const int ns = static_cast<int>(cut_.size());
    for (auto& paths : rec_paths_)
      for (Path& p : paths) p.implicit = p.stored >= 0 && p.delay * d_.rate * kGridSubsteps < 6;
    // Evaluation order: a stored beam after those it reads at once; the
    // beams that read each other at once (a loop shorter than the grid) in
    // one group, solved together. Tarjan's components come out each after
    // those it reads.
    std::vector<int> index(ns, -1), low(ns, 0), stack;
    std::vector<char> on(ns, 0);
    std::vector<std::vector<int>> groups;
    int counter = 0;
    std::function<void(int)> connect = [&](int v) {
      index[v] = low[v] = counter++;
      stack.push_back(v);
      on[v] = 1;
      for (const Path& p : rec_paths_[v]) {
        if (!p.implicit) continue;
        const int w = p.stored;
        if (index[w] < 0) {
          connect(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on[w]) {
          low[v] = std::min(low[v], index[w]);
        }
      }
      if (low[v] == index[v]) {
        groups.emplace_back();
        for (int w = -1; w != v;) {
          w = stack.back();
          stack.pop_back();
          on[w] = 0;
          groups.back().push_back(w);
        }
      }
    };
    for (int v = 0; v < ns; ++v)
      if (index[v] < 0) connect(v);
    for (const auto& g : groups) {
      bool solve = g.size() > 1;
      for (const Path& p : rec_paths_[g[0]]) solve |= p.implicit && p.stored == g[0];
      bool stepped = solve && g.size() == 1;
      for (const Path& p : rec_paths_[g[0]])
        if (p.implicit && p.stored == g[0]) stepped &= p.mods.empty();
      d_.groups.push_back({static_cast<int>(order_.size()), static_cast<int>(g.size())});
      bool unmixed = true;
      for (int w : g)
        for (const Path& p : rec_paths_[w])
          if (p.implicit && std::find(g.begin(), g.end(), p.stored) != g.end())
            unmixed &= p.mods.empty();
      d_.solved.push_back(solve);
      d_.unmixed.push_back(unmixed);
      d_.stepped.push_back(stepped);
      order_.insert(order_.end(), g.begin(), g.end());
    }
    // Renumber the stored beams in that order.
    std::vector<int> rank(ns);
    for (int i = 0; i < ns; ++i) rank[order_[i]] = i;
    for (int b = 0; b < static_cast<int>(stored_.size()); ++b)
      if (stored_[b] >= 0) stored_[b] = rank[stored_[b]];
    std::vector<std::vector<Path>> sorted(ns);
    for (int s = 0; s < ns; ++s) {
      sorted[rank[s]] = std::move(rec_paths_[s]);
      for (Path& p : sorted[rank[s]])
        if (p.stored >= 0) p.stored = rank[p.stored];
    }
    rec_paths_ = std::move(sorted);
    d_.stored_beams.assign(ns, -1);
    for (int b = 0; b < static_cast<int>(stored_.size()); ++b)
      if (stored_[b] >= 0) d_.stored_beams[stored_[b]] = b;
  }

  void Plan() {
    double shortest = 0;
    for (const auto& paths : rec_paths_)
      for (const Path& p : paths)
        if (p.stored >= 0 && !p.implicit && (shortest == 0 || p.delay < shortest))
          shortest = p.delay;
    d_.p = 1;
    if (shortest > 0) {
      d_.p = std::max(4, static_cast<int>(std::ceil(6 / (shortest * d_.rate))));
      while (shortest * d_.rate * d_.p < 6) ++d_.p;
    }
    const int given = d_.members[source_].part->substeps;
    if (given > 0) {
      if (given < d_.p)
        throw DiagramError(
            Fb(source_).where,
            fmt::format("substeps = {} is fewer than the {} the light's stored paths "
                        "need (six grid points on the shortest, {:.6g} s)",
                        given, d_.p, shortest));
      d_.p = given;
      return;
    }
    // A loop whose round trips are summed: sub-steps short against its
    // storage time (at rest), as FabryPerot's continuum: 8 to 96.
    for (size_t g = 0; g < d_.groups.size(); ++g) {
      if (!d_.stepped[g]) continue;
      const int b = d_.groups[g].first;
      C m = 0, md = 0;
      for (const Path& p : rec_paths_[b]) {
        if (!p.implicit || p.stored != b) continue;
        C k = std::polar(1.0, -d_.k0 * p.x_static);
        for (const Segment& sg : p.segs) k *= sg.c[d_.carrier];
        m += k, md += k * p.delay;
      }
      int steps = kGridSubsteps;
      if (std::abs(m) > 0 && std::abs(m) < 1) {
        const double storage = -(md / m).real() / std::log(std::abs(m));
        // Clamped as a double: a loop of 1e-12 m stores its light for
        // 1e-20 s, and the ratio is no int.
        const double want = std::ceil(16 / (d_.rate * storage));
        steps = want >= 8 ? static_cast<int>(std::min<double>(want, kGridSubsteps)) : 8;
        if (!(want == want)) steps = kGridSubsteps;
      }
      d_.p = std::max(d_.p, steps);
    }
  }

  void Readings() {
    auto need = [&](int beam) {
      auto it = std::find(d_.needed.begin(), d_.needed.end(), beam);
      if (it != d_.needed.end()) return static_cast<int>(it - d_.needed.begin());
      d_.needed.push_back(beam);
      return static_cast<int>(d_.needed.size()) - 1;
    };
    for (size_t e = 0; e < d_.members.size(); ++e) {
      const Member& mem = d_.members[e];
      for (const OpticalReading& r : mem.part->readings) {
        Reading out;
        out.what = r.what;
        out.output = mem.y0 + r.output;
        if (r.noise >= 0) {
          out.noise = mem.u0 + r.noise;
          out.variance = r.variance;
        }
        if (r.what == OpticalReading::What::kForce) {
          for (const OpticalReading::Term& t : r.terms) {
            const int beam = t.entering ? mem.partner[t.port] : mem.beam[t.port];
            if (beam >= 0) out.terms.push_back({need(beam), t.weight / kC});
          }
        } else {
          const int beam = mem.partner[r.port];
          if (beam < 0 || !reach_[beam])
            throw DiagramError(Fb(static_cast<int>(e)).where,
                               "'" + Fb(static_cast<int>(e)).path + "." +
                                   Blk(static_cast<int>(e)).signature().optical[r.port] +
                                   "' receives no light: join it to the beam it should see");
          out.beam = need(beam);
          const double fd = r.f_demod;
          if (r.what != OpticalReading::What::kPower) {
            for (size_t j = 0; j < d_.freqs.size(); ++j)
              for (size_t k = 0; k < d_.freqs.size(); ++k)
                if (Same(d_.freqs[j] - d_.freqs[k], fd))
                  out.pairs.push_back({static_cast<int>(j), static_cast<int>(k)});
            if (out.pairs.empty())
              throw DiagramError(
                  Fb(static_cast<int>(e)).where,
                  fmt::format("'{}': f_demod = {:g} Hz is no difference of the light's frequencies "
                              "({}): nothing would beat there",
                              Fb(static_cast<int>(e)).path, fd, FrequencyList()));
            out.demod = std::polar(1.0, -r.phase);
          }
        }
        d_.readings.push_back(std::move(out));
      }
    }
  }
  std::string FrequencyList() const {
    std::string s;
    for (double f : d_.freqs) s += (s.empty() ? "" : ", ") + fmt::format("{:g}", f);
    return s + " Hz from the carrier";
  }

  // A path's reads as (input, sample, weight) first; slots once the
  // history's length is known.
  struct Terms {
    struct Term {
      int input;
      long sample;
      double w;
    };
    std::vector<std::pair<Lin*, std::vector<Term>>> all;
    long max_sample = 0;
  };
  using Reads = std::vector<std::pair<int, std::pair<double, double>>>;  // input, (back, weight)

  // The weights of `reads` (each `back` seconds ago, or integrated over
  // `span` from there) sample by sample, for `lin`.
  void AddTerms(Terms* terms, Lin* lin, const Reads& reads, bool integral, double span) const {
    std::vector<Terms::Term> t;
    for (const auto& [input, bw] : reads) {
      // Checked before the weights are laid out sample by sample: a
      // Space of 1e300 m would ask for more samples than there are.
      if (!(std::abs(bw.first) + std::abs(span) <= (kMaxHistory + 8) / d_.rate))
        throw DiagramError(Fb(source_).where,
                           fmt::format("the light's longest path spans more than {} steps of "
                                       "the diagram ({:.3g} s of light)",
                                       kMaxHistory, std::abs(bw.first) + std::abs(span)));
      std::vector<double> w;
      if (integral)
        AddIntegral(bw.first, bw.first + span, d_.rate, bw.second, &w);
      else
        AddPoint(bw.first, d_.rate, bw.second, &w);
      for (size_t s = 0; s < w.size(); ++s)
        if (w[s] != 0) {
          t.push_back({input, static_cast<long>(s), w[s]});
          terms->max_sample = std::max(terms->max_sample, static_cast<long>(s));
        }
    }
    terms->all.push_back({lin, std::move(t)});
  }

  // A path's stencil into the grid of stored light; lowers `lowest`, the
  // lowest node read relative to node l (sub-step 0).
  void Stencil(CompiledPath& cp, bool recursion, long* lowest) const {
    if (cp.path.stored < 0) return;
    const int p = d_.p;
    const double h = 1 / (d_.rate * p);
    const double dd = cp.path.delay / h + (cp.middle ? 0.5 : 0.0);
    if (dd == 0 || (recursion && cp.path.implicit)) {
      cp.direct = true;
      cp.base = 0;
      return;
    }
    // Light stored longer than a network may hold is refused by CheckHeld;
    // here only kept from overflowing the grid's index.
    if (!(dd <= 1e15))
      throw DiagramError(Fb(source_).where,
                         fmt::format("the light's loops would hold light for {:.3g} s, more "
                                     "than a network may hold",
                                     cp.path.delay));
    const long f = static_cast<long>(std::floor(dd));
    const double mu = dd - f;
    const long newest = recursion ? -1 : 0;
    long base = -f - 1;
    double u = 1 - mu;
    if (base + kTaps / 2 > newest) {
      base = newest - kTaps / 2;
      u = -dd - base;
    }
    LagrangeWeights(u, cp.taps);
    cp.base = base - kTaps / 2 + 1;  // the stencil's first node, relative to n
    *lowest = std::min(*lowest, cp.base + (recursion ? 0 : p - 1));
  }

  void CheckHeld() const {
    const double held = static_cast<double>(d_.l) * static_cast<double>(d_.stored_beams.size()) *
                        static_cast<double>(d_.freqs.size());
    if (held > kMaxHeld)
      throw DiagramError(
          Fb(source_).where,
          fmt::format("the light's loops would hold {:.3g} fields ({} stored beams × {} "
                      "frequencies × {} grid points: light stored for {:.3g} s), more than the "
                      "{:g} a network may hold; a loop this long is no cavity to run in time",
                      held, d_.stored_beams.size(), d_.freqs.size(), d_.l,
                      static_cast<double>(d_.l) / (d_.rate * d_.p), kMaxHeld));
  }

  // A path's input weights per sub-step.
  void PathWeights(Terms* terms, CompiledPath& cp, bool recursion) const {
    const int p = d_.p;
    const double h = 1 / (d_.rate * p);
    const Path& path = cp.path;
    for (size_t k = 0; k < cp.steps.size(); ++k) {
      const int i = (recursion ? 0 : p - 1) + static_cast<int>(k);
      const double back = (p - 1 - i + (cp.middle ? 0.5 : 0.0)) * h;
      PathStep& st = cp.steps[k];
      Reads xs;
      for (const Read& r : path.x) xs.push_back({r.input, {back + r.back, r.weight}});
      AddTerms(terms, &st.x, xs, false, 0);
      if (d_.dnu >= 0) {
        AddTerms(terms, &st.dnu, {{d_.dnu, {back, 1.0}}}, false, 0);
        if (path.delay > 0)
          AddTerms(terms, &st.theta, {{d_.dnu, {back, 2 * M_PI}}}, true, path.delay);
      }
      if (d_.intensity >= 0 && path.stored < 0)
        AddTerms(terms, &st.intensity, {{d_.intensity, {back + path.delay, 1.0}}}, false, 0);
      st.segx.resize(path.segs.size());
      for (size_t s = 0; s < path.segs.size(); ++s) {
        Reads sx;
        for (const Read& r : path.segs[s].x) sx.push_back({r.input, {back + r.back, r.weight}});
        if (!sx.empty()) AddTerms(terms, &st.segx[s], sx, false, 0);
      }
    }
  }

  // The recursion's and the outputs' paths, each with its sub-steps.
  void LayOutPaths() {
    const int p = d_.p;
    auto compile = [&](const Path& path, bool recursion) {
      CompiledPath cp;
      cp.path = path;
      const int first = recursion ? 0 : p - 1;
      for (int i = first; i < p; ++i) cp.steps.emplace_back();
      return cp;
    };
    for (size_t b = 0; b < rec_paths_.size(); ++b) {
      d_.rec.emplace_back();
      for (const Path& path : rec_paths_[b]) d_.rec.back().push_back(compile(path, true));
    }
    for (size_t q = 0; q < d_.needed.size(); ++q) {
      const int beam = d_.needed[q];
      d_.needed_stored.push_back(stored_[beam]);
      if (stored_[beam] >= 0) continue;
      d_.out.emplace_back();
      for (const Path& path : PathsOf(beam)) d_.out.back().push_back(compile(path, false));
    }
  }

  // Paths into their per-sub-step weights.
  void Compile() {
    LayOutPaths();
    // Stencils, and the history they need. A beam whose loop's round trips
    // are summed over each sub-step takes everything at the sub-step's
    // middle.
    for (size_t g = 0; g < d_.groups.size(); ++g)
      if (d_.stepped[g])
        for (CompiledPath& cp : d_.rec[d_.groups[g].first]) cp.middle = true;
    long lowest = 0;
    for (auto& paths : d_.rec)
      for (CompiledPath& cp : paths) Stencil(cp, true, &lowest);
    for (auto& paths : d_.out)
      for (CompiledPath& cp : paths) Stencil(cp, false, &lowest);
    d_.l = std::max(1L, -lowest);
    CheckHeld();
    Terms terms;
    for (auto& paths : d_.rec)
      for (CompiledPath& cp : paths) PathWeights(&terms, cp, true);
    for (auto& paths : d_.out)
      for (CompiledPath& cp : paths) PathWeights(&terms, cp, false);
    if (terms.max_sample > kMaxHistory)
      throw DiagramError(Fb(source_).where,
                         fmt::format("the light's longest path spans more than {} steps of the "
                                     "diagram",
                                     kMaxHistory));
    d_.hist = terms.max_sample;
    std::set<int> direct;
    for (auto& [lin, ts] : terms.all)
      for (const Terms::Term& t : ts) {
        lin->w.push_back(
            {t.input * static_cast<int>(d_.hist + 1) + static_cast<int>(t.sample), t.w});
        if (t.sample == 0) direct.insert(t.input);
      }
    d_.reads.assign(direct.begin(), direct.end());
  }

  FlatBlock MakeBlock() {
    FlatBlock fb;
    fb.path = prefix_;
    fb.type = "OpticalNetwork";
    fb.where = Fb(source_).where;
    fb.period = Fb(0).period;
    std::vector<const FlatBlock*> members;
    for (size_t e = 0; e < d_.members.size(); ++e) members.push_back(&Fb(static_cast<int>(e)));
    fb.digest = JoinedDigest(members);
    Signature s;
    for (size_t e = 0; e < d_.members.size(); ++e) {
      const FlatBlock& mb = Fb(static_cast<int>(e));
      for (size_t i = 0; i < mb.block->inputs().size(); ++i) {
        const PortSpec& in = mb.block->inputs()[i];
        s.In(d_.members[e].name + "." + in.name, in.unit, in.difference_step);
        s.inputs.back().optional = in.optional;
        fb.drivers.push_back(mb.drivers[i]);
        fb.driver_where.push_back(mb.driver_where[i]);
      }
    }
    // The outputs read the shot noise's samples at once, too.
    for (int m = 0; m < d_.nu; ++m)
      if (d_.noise_input[m] && !std::count(d_.reads.begin(), d_.reads.end(), m))
        d_.reads.push_back(m);
    std::sort(d_.reads.begin(), d_.reads.end());
    for (size_t e = 0; e < d_.members.size(); ++e)
      for (const PortSpec& o : Blk(static_cast<int>(e)).outputs())
        s.Out(d_.members[e].name + "." + o.name, o.unit, d_.reads);
    const int f = static_cast<int>(d_.freqs.size());
    for (size_t b = 0; b < d_.stored_beams.size(); ++b)
      for (long c = 0; c < d_.l; ++c)
        for (int j = 0; j < f; ++j)
          for (const char* part : {"re", "im"})
            s.State(fmt::format("light:{}:{}:{}[{}]", PortName(d_.stored_beams[b]),
                                fmt::format("{:g}", d_.freqs[j]), part, c - d_.l + 1));
    for (int m = 0; m < d_.nu; ++m)
      for (long k = 1; k <= d_.hist; ++k)
        s.State(fmt::format("{}_{}", s.inputs[m].name, k), s.inputs[m].difference_step);
    s.Scratch(static_cast<int>(d_.stored_beams.size()) * d_.p * f * 2);
    std::string stored;
    for (int b : d_.stored_beams) {
      stored += (stored.empty() ? "" : ", ") + PortName(b);
      stored_names_.push_back(PortName(b));
    }
    for (const auto& [e, p] : beam_at_) beam_member_block_.push_back(d_.members[e].block);
    int solved = 0, stepped = 0;
    for (size_t g = 0; g < d_.solved.size(); ++g) solved += d_.solved[g], stepped += d_.stepped[g];
    size_t paths = 0;
    for (const auto& list : d_.rec) paths += list.size();
    for (const auto& list : d_.out) paths += list.size();
    d_.describe = fmt::format(
        "optical network of {} components, {} frequencies, {} paths of light, {} sub-step{} per "
        "step, {}{}",
        d_.members.size(), f, paths, d_.p, d_.p == 1 ? "" : "s",
        stored.empty() ? "no loop of light" : "light stored at " + stored,
        solved ? fmt::format(" ({} loop{} shorter than the grid: {} with {} round trips summed, {} "
                             "solved as steady at each sub-step)",
                             solved, solved == 1 ? "" : "s", stepped,
                             stepped == 1 ? "its" : "their", solved - stepped)
               : "");
    const std::vector<int> stored_beams = d_.stored_beams;
    auto net = std::make_unique<OpticalNetwork>(std::move(s),
                                                std::make_shared<const Design>(std::move(d_)));
    if (const auto [largest, at] = net->LargestRoundTrip(); largest >= 1 - 1e-13) {
      const int beam = stored_beams[at];
      throw DiagramError(
          m_.blocks[beam_member_block_[beam]].where,
          fmt::format("the light stored at '{}' goes round a loop that loses none of it (a round "
                      "trip keeps {:.15g} of its amplitude), so its field would ring for ever or "
                      "grow without bound; give a mirror on the loop a transmissivity or a loss",
                      stored_names_[at], largest));
    }
    fb.block = std::move(net);
    return fb;
  }

  Model& m_;
  const std::vector<OpticalLink>& links_;
  std::string prefix_;
  Design d_;
  std::map<int, int> at_;                     // block → member
  std::vector<std::pair<int, int>> beam_at_;  // beam → (member, port)
  std::vector<std::vector<std::pair<int, bool>>> next_;
  std::vector<char> reach_;
  std::vector<int> stored_;  // per beam: its stored index, or −1
  std::vector<int> cut_;
  std::vector<int> order_;
  std::vector<std::vector<Path>> rec_paths_;
  std::vector<std::string> stored_names_;  // per stored beam, for messages
  std::vector<int> beam_member_block_;     // per beam: its member's block
  int source_ = -1;
};

}  // namespace

void FormOpticalNetworks(Model& model, const std::vector<OpticalLink>& links) {
  // Each component's noise source (a photodiode's shot noise), beside it:
  // its outputs drive the component's noise inputs.
  for (size_t b = 0, before = model.blocks.size(); b < before; ++b) {
    const OpticalPart* part = model.blocks[b].block->Optics();
    if (!part || !part->noise_source) continue;
    const int at = static_cast<int>(model.blocks.size());
    FlatBlock& fb = model.blocks[b];
    for (size_t k = 0; k < part->noise_inputs.size(); ++k) {
      const int i = part->noise_inputs[k];
      if (fb.drivers[i].connected())
        throw DiagramError(fb.driver_where[i], "'" + fb.path + "." + fb.block->inputs()[i].name +
                                                   "' carries the photodiode's own shot noise: "
                                                   "connect nothing to it");
      fb.drivers[i] = SignalRef{at, static_cast<int>(k)};
    }
    FlatBlock source;
    source.path = fb.path + ".shot";
    source.type = "ShotNoise";
    source.where = fb.where;
    source.period = fb.period;
    source.digest = fb.digest.empty() ? "" : "shot noise of\n" + fb.digest;
    source.block = part->noise_source();
    model.blocks.push_back(std::move(source));
  }
  const int n = static_cast<int>(model.blocks.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const OpticalLink& l : links) parent[find(l.block_a)] = find(l.block_b);
  std::map<int, std::vector<int>> nets;
  for (int b = 0; b < n; ++b)
    if (model.blocks[b].block->Optics()) nets[find(b)].push_back(b);
  if (nets.empty()) return;
  std::vector<Placement> place(n);
  std::vector<FlatBlock> made;
  for (auto& [root, members] : nets) {
    const long period = model.blocks[members[0]].period;
    for (int b : members)
      if (model.blocks[b].period != period)
        throw DiagramError(model.blocks[b].where,
                           "'" + model.blocks[b].path + "' runs at another rate than '" +
                               model.blocks[members[0]].path + "', whose light it shares");
    std::string prefix = CommonBox(model.blocks[members[0]].path, model.blocks[members[0]].path);
    for (int b : members) prefix = CommonBox(prefix + ".", model.blocks[b].path);
    const int g = static_cast<int>(made.size());
    int u = 0, y = 0;
    for (int b : members) {
      place[b] = {g, y, u, 0};
      u += static_cast<int>(model.blocks[b].block->inputs().size());
      y += static_cast<int>(model.blocks[b].block->outputs().size());
    }
    made.push_back(Builder(model, members, links, prefix).Make());
  }
  ReplaceBlocks(model, place, std::move(made));
}

}  // namespace e2e
