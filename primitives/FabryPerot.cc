// FabryPerot: a cavity of length L between an input mirror and an end
// mirror, lit by a phase-modulated laser; the fields follow the round-trip
// recursion with the mirrors moving continuously and every delay exact
// (docs/optics.md).
//
//   inputs   x_in, x_end [m]   the mirrors' positions along the beam (input
//                              → end), so the cavity lengthens by x_end − x_in
//            dnu [Hz]          the laser's frequency deviation
//   outputs  P_circ [W]        the power leaving the input mirror inwards
//            P_trans [W]       the power through the end mirror
//            P_refl [W]        the power reflected by the cavity
//            pdh_I, pdh_Q [W]  the reflected power's components at f_mod,
//                              in phase and in quadrature with
//                              cos(2π·f_mod·t + demod_phase)
//            F_in, F_end [N]   radiation pressure on each mirror, along +x
//
// For each frequency component j (the carrier, order 0, and the sidebands of
// orders ±1 … ±order at j·Ω, J_|j|(Γ)·√P each) the field E_j(t)
// just inside the input mirror, heading to the end mirror, obeys
//
//   E_j(t) = t_in·a_j + r_in·r_end·e^{−iφ_j(t)}·E_j(t − τ),   τ = 2L/c,
//   φ_j(t) = 2·(offset + x_end(t − τ/2) − x_in(t))·k_j + θ(t) − θ(t − τ) + jΩτ,
//
// the end mirror met half a round trip before the light returns, θ the
// laser's phase (2π∫dnu) and the inputs continuous: linear between their
// samples. The block computes E_j at P sub-steps of each step:
//
//   τ ≥ dt/16 ("delay"): on a grid h = dt/P with τ ≥ 6h, the recursion
//     itself, E_j(t − τ) read from the grid's history by a six-point
//     Lagrange interpolation (exact for fields polynomial to fifth order
//     over 6h); the grid holds the last round trip;
//   τ < dt/16 ("continuum"): P ≥ 8 sub-steps (short against the storage
//     time) of m = n/P round trips (n = dt/τ), each summed exactly with its
//     inputs at the sub-step's middle, E ← M^m·E + t_in·a·(1 − M^m)/(1 − M),
//     the principal power.
//
// tf, loop and budget take the exact small-signal response about the steady
// cavity instead (ResponseAt): a sampled run approaches it as
// (f/rate)², its inputs being linear between samples.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <type_traits>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Delays.h"
#include "engine/core/Params.h"
#include "primitives/support/Phasor.h"

namespace e2e {

namespace {

constexpr double kC = 299792458.0;
using C = std::complex<double>;

constexpr int kTaps = kLagrangeTaps;  // the grid's interpolation (engine/core/Delays.h)
constexpr int kMaxSubsteps = 96;      // the delay regime's P at τ = dt/16
constexpr int kContinuumSteps = 8;    // at least
constexpr int kMaxOrder = 5;          // the highest order of sidebands kept
constexpr int kMaxComponents = 2 * kMaxOrder + 1;

// Component j's order of sidebands: 0, +1, −1, +2, −2, …
constexpr int OrderOf(int j) { return j == 0 ? 0 : (j % 2 ? (j + 1) / 2 : -j / 2); }
// The component of order m.
constexpr int ComponentOf(int m) { return m == 0 ? 0 : (m > 0 ? 2 * m - 1 : -2 * m); }

class FabryPerot final : public Bodied<FabryPerot> {
 public:
  struct Spec {
    double length, power, wavelength, f_mod, depth, t_in, t_end, loss_in, loss_end, offset,
        demod_deg, rate;
    bool steady;    // start with the fields of the static cavity (else: empty)
    int order = 1;  // the sidebands' highest order kept
  };

  // The sub-steps and their weights, from the spec alone.
  struct Plan {
    bool delay = false;
    int p = 1;                   // sub-steps per step
    long f = 0;                  // floor(τ/h) (delay)
    long half = 0;               // the newest grid point less the base of E(t − τ/2)'s stencil
    long l = 1;                  // grid points held
    int hx = 1, hd = 1;          // past samples of x_end and dnu held
    double mu = 0, mu_half = 0;  // the fractional parts
    std::vector<std::vector<double>> w_in, w_end, w_theta;  // per sub-step
    std::vector<int> reads;
  };
  static Plan MakePlan(const Spec& s) {
    Plan p;
    const double tau = 2 * s.length / kC, dt = 1 / s.rate;
    p.delay = tau * s.rate >= 1.0 / 16;
    double h = dt;
    std::vector<double> back;
    if (p.delay) {
      // A round trip of at least six grid points (the six-point stencil for
      // E(t − τ), centred on it, ends before the point computed from it;
      // with three the sweep of the arm at 32 µm/s was 17× further from the
      // exact recursion, 1.5e-3).
      p.p = std::max(4, static_cast<int>(std::ceil(6 / (tau * s.rate))));
      while (tau * s.rate * p.p < 6) ++p.p;
      h = dt / p.p;
      const double d = tau / h;
      p.f = static_cast<long>(std::floor(d));
      p.mu = d - p.f;
      // E(t − τ/2) at the step's time: the stencil centred on it, or, when
      // that would reach past the newest point, ending there.
      p.half = std::max(static_cast<long>(std::floor(d / 2)) + 1, static_cast<long>(kTaps / 2));
      p.mu_half = p.half - d / 2;  // its place from the stencil's base
      p.l = p.f + kTaps / 2;
      for (int i = 0; i < p.p; ++i) back.push_back((p.p - 1 - i) * h);
    } else {
      // Sub-steps short against the storage time, which the inputs' change
      // within each is weighed against.
      const double storage =
          -tau / std::log(std::sqrt((1 - s.t_in - s.loss_in) * (1 - s.t_end - s.loss_end)));
      p.p =
          std::clamp(static_cast<int>(std::ceil(16 * dt / storage)), kContinuumSteps, kMaxSubsteps);
      for (int i = 0; i < p.p; ++i) back.push_back((p.p - i - 0.5) * dt / p.p);
    }
    size_t nx = 2, nd = 2;
    for (int i = 0; i < p.p; ++i) {
      std::vector<double> wi, we, wt;
      AddPoint(back[i], s.rate, 1, &wi);
      wi.resize(2, 0.0);
      AddPoint(back[i] + tau / 2, s.rate, 1, &we);
      AddIntegral(back[i], back[i] + tau, s.rate, 2 * M_PI, &wt);
      nx = std::max(nx, we.size());
      nd = std::max(nd, wt.size());
      p.w_in.push_back(wi), p.w_end.push_back(we), p.w_theta.push_back(wt);
    }
    for (int i = 0; i < p.p; ++i) p.w_end[i].resize(nx, 0.0), p.w_theta[i].resize(nd, 0.0);
    p.hx = static_cast<int>(nx) - 1;
    p.hd = static_cast<int>(nd) - 1;
    p.reads = {0, 2};
    for (int i = 0; i < p.p; ++i)
      if (p.w_end[i][0] != 0) {
        p.reads = {0, 1, 2};
        break;
      }
    return p;
  }

  // The carrier, and the sidebands if there are any.
  static int Components(const Spec& s) { return s.depth > 0 ? 2 * s.order + 1 : 1; }

  // Component j's state name: Ec, Eu, El (the carrier and first sidebands),
  // then E+2, E-2, …
  static std::string PartName(int j, bool im) {
    const char* part = im ? "_im" : "_re";
    if (j < 3) return std::string(j == 0 ? "Ec" : j == 1 ? "Eu" : "El") + part;
    return fmt::format("E{:+d}{}", OrderOf(j), part);
  }

  static Signature MakeSignature(const Spec& s, const Plan& p) {
    Signature g;
    g.In("x_in", "m", s.wavelength * 1e-9)
        .In("x_end", "m", s.wavelength * 1e-9)
        .In("dnu", "Hz", 1e-9 * kC / (2 * s.length));
    for (const char* name : {"P_circ", "P_trans", "P_refl", "pdh_I", "pdh_Q"})
      g.Out(name, "W", p.reads);
    g.Out("F_in", "N", p.reads).Out("F_end", "N", p.reads);
    for (long i = 0; i < p.l; ++i)
      for (int c = 0; c < 2 * Components(s); ++c) {
        const std::string part = PartName(c / 2, c % 2);
        g.State(p.l == 1 ? part : fmt::format("{}[{}]", part, i - p.l + 1));
      }
    // The inputs' past, with their inputs' difference steps.
    g.Scratch(2 * Components(s) * (p.delay ? p.p : 1));
    g.State("x_in_1", s.wavelength * 1e-9);
    for (int m = 1; m <= p.hx; ++m) g.State(fmt::format("x_end_{}", m), s.wavelength * 1e-9);
    for (int m = 1; m <= p.hd; ++m) g.State(fmt::format("dnu_{}", m), 1e-9 * kC / (2 * s.length));
    return g;
  }

  FabryPerot(const Spec& s, Plan plan)
      : Bodied(MakeSignature(s, plan)), s_(s), plan_(std::move(plan)) {
    const Plan& p = plan_;
    const double r_in = std::sqrt(1 - s.t_in - s.loss_in);
    const double r_end = std::sqrt(1 - s.t_end - s.loss_end);
    const double tau = 2 * s.length / kC;
    const double n = 1 / (s.rate * tau);
    const double log_rr = std::log(r_in * r_end);
    const double omega = 2 * M_PI * s.f_mod;
    components_ = Components(s);
    order_ = (components_ - 1) / 2;
    stride_ = 2 + (p.hx + 1) + (p.hd + 1);
    std::vector<double> k(kFixed + stride_ * p.p, 0.0);
    k[kRR] = std::exp(log_rr);
    k[kRRm] = std::exp(n / p.p * log_rr);
    k[kM] = n / p.p;
    k[kK0] = 2 * M_PI / s.wavelength;
    k[kOmegaC] = omega / kC;
    k[kDnuC] = 2 * M_PI / kC;
    // The sidebands' static round-trip phase 2L·Ω/c, reduced mod 2π.
    k[kSide] = std::remainder(2 * s.length * omega / kC, 2 * M_PI);
    k[kOffset] = s.offset;
    k[kTin] = std::sqrt(s.t_in);
    k[kRin] = r_in;
    k[kEndPush] = 2 - 2 * s.t_end - s.loss_end;
    k[kTend] = s.t_end;
    double incident = 0;
    for (int j = 0; j < components_; ++j) {
      const int m = OrderOf(j);
      const double a = std::cyl_bessel_j(static_cast<double>(std::abs(m)), s.depth) *
                       std::sqrt(s.power) * (m < 0 && m % 2 ? -1 : 1);  // J_{−m} = (−1)^m·J_m
      a_[j] = a;
      k[kAmp + j] = a;
      incident += a * a;
    }
    k[kIncident] = incident;
    k[kDemodRe] = std::cos(s.demod_deg * M_PI / 180);
    k[kDemodIm] = -std::sin(s.demod_deg * M_PI / 180);
    double w[kTaps];
    LagrangeWeights(1 - p.mu, w);
    for (int q = 0; q < kTaps; ++q) k[kTap + q] = w[q];
    LagrangeWeights(p.mu_half, w);
    for (int q = 0; q < kTaps; ++q) k[kHalfTap + q] = w[q];
    for (int i = 0; i < p.p; ++i) {
      double* row = &k[kFixed + stride_ * i];
      row[0] = p.w_in[i][0], row[1] = p.w_in[i][1];
      for (int m = 0; m <= p.hx; ++m) row[2 + m] = p.w_end[i][m];
      for (int m = 0; m <= p.hd; ++m) row[3 + p.hx + m] = p.w_theta[i][m];
    }
    SetConstants(k);
    log_rr_ = log_rr;
    x_in1_ = 2 * components_ * static_cast<int>(p.l);
    x_end1_ = x_in1_ + 1;
    dnu1_ = x_end1_ + p.hx;
  }

  // The fields at t = 0: those of the cavity lit for long with the mirrors at
  // x_in = x_end = 0 and dnu = 0 (the infinite round-trip sum t·a/(1 − M)),
  // or none; the inputs' past at 0.
  void Initialize(const Frame& f) const override {
    const double tin = constants()[kTin];
    for (long i = 0; i < plan_.l; ++i)
      for (int j = 0; j < components_; ++j) {
        const double sign = OrderOf(j);
        const double phi =
            std::remainder(2 * s_.offset * (constants()[kK0] + sign * constants()[kOmegaC]) +
                               sign * constants()[kSide],
                           2 * M_PI);
        const C m = std::exp(C(log_rr_, -phi));
        const C e = s_.steady ? tin * a_[j] / (1.0 - m) : C(0);
        f.x[2 * components_ * i + 2 * j] = e.real();
        f.x[2 * components_ * i + 2 * j + 1] = e.imag();
      }
    for (int i = x_in1_; i < dnu1_ + plan_.hd; ++i) f.x[i] = 0;
  }

  // Out keeps this step's fresh grid points (or the continuum's field) in
  // scratch for Next; OutNext needs none. The grid's arrays are sized for
  // the orders kept, 1, 2 or up to 5 (their elements are zeroed when made:
  // 96 sub-steps × 11 components would cost a third of the arm's step).
  template <class E>
  E2E_INLINE void Out(E& e) const {
    Sized([&](auto n) { OutOf<decltype(n)::value>(e); });
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    Sized([&](auto n) { NextOf<decltype(n)::value>(e); });
  }
  template <class E>
  E2E_INLINE void OutNext(E& e) const {
    Sized([&](auto n) { OutNextOf<decltype(n)::value>(e); });
  }
  // Calls f with the least array size (3, 5 or all) that holds the components.
  template <class F>
  E2E_INLINE void Sized(F&& f) const {
    if (components_ <= 3)
      f(std::integral_constant<int, 3>{});
    else if (components_ <= 5)
      f(std::integral_constant<int, 5>{});
    else
      f(std::integral_constant<int, kMaxComponents>{});
  }
  template <int N, class E>
  E2E_INLINE void OutOf(E& e) const {
    Phasor<typename E::T> fresh[kMaxSubsteps][N];
    Evolve<N>(e, fresh);
    Emit<N>(e, fresh);
    const int n = plan_.delay ? plan_.p : 1;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < components_; ++j) {
        e.set_scratch(2 * components_ * i + 2 * j, fresh[i][j].re);
        e.set_scratch(2 * components_ * i + 2 * j + 1, fresh[i][j].im);
      }
  }
  template <int N, class E>
  E2E_INLINE void NextOf(E& e) const {
    Phasor<typename E::T> fresh[kMaxSubsteps][N];
    const int n = plan_.delay ? plan_.p : 1;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < components_; ++j)
        fresh[i][j] = {e.scratch(2 * components_ * i + 2 * j),
                       e.scratch(2 * components_ * i + 2 * j + 1)};
    Store<N>(e, fresh);
  }
  template <int N, class E>
  E2E_INLINE void OutNextOf(E& e) const {
    Phasor<typename E::T> fresh[kMaxSubsteps][N];
    Evolve<N>(e, fresh);
    Emit<N>(e, fresh);
    Store<N>(e, fresh);
  }

  // The exact response of every output to every input about the steady
  // cavity for the constant inputs u0, from the recursion's physics (not
  // from the step): per component j, with M_j = r_in·r_end·e^{−iφ_j} and E_j
  // its steady field, δE_j = −i·(E_j − t_in·a_j)·δφ_j/(1 − M_j·e^{−sτ}),
  //   δφ_j = −2k_j·δx_in + 2k_j·e^{−sτ/2}·δx_end
  //          + (2π·(1 − e^{−sτ})/s + 2·dl·2π/c)·δν;
  // the end mirror's light (P_trans, F_end) τ/2 later.
  bool ResponseAt(double f, double, const double* u0, std::vector<Complex>* g) const override {
    if (!s_.steady) return false;  // an empty cavity: the step's own response
    const double tau = 2 * s_.length / kC, tin = constants()[kTin], rin = constants()[kRin];
    const double dl = s_.offset + u0[1] - u0[0], dnu = u0[2];
    C e[kMaxComponents], r[kMaxComponents], ret[kMaxComponents], m[kMaxComponents];
    double kj[kMaxComponents];
    for (int j = 0; j < components_; ++j) {
      const double sign = OrderOf(j);
      kj[j] = constants()[kK0] + constants()[kDnuC] * dnu + sign * constants()[kOmegaC];
      const double phi = std::remainder(2 * dl * kj[j], 2 * M_PI) +
                         std::remainder(2 * M_PI * dnu * tau, 2 * M_PI) + sign * constants()[kSide];
      m[j] = std::exp(C(log_rr_, -phi));
      e[j] = tin * a_[j] / (1.0 - m[j]);
      ret[j] = (e[j] - tin * a_[j]) / rin;
      r[j] = -rin * a_[j] + tin * ret[j];
    }
    // δE_j per unit of input i at s.
    auto field = [&](int j, int i, C s) {
      C dphi;
      if (i == 0) dphi = -2 * kj[j];
      if (i == 1) dphi = 2 * kj[j] * std::exp(-s * tau / 2.0);
      if (i == 2) {
        const C st = s * tau;
        const C window = std::abs(st) < 1e-6 ? tau * (1.0 - st / 2.0) : (1.0 - std::exp(-st)) / s;
        dphi = 2 * M_PI * window + 2 * dl * constants()[kDnuC];
      }
      return C(0, -1) * (e[j] - tin * a_[j]) * dphi / (1.0 - m[j] * std::exp(-s * tau));
    };
    const C s(0, 2 * M_PI * f), sc = std::conj(s);
    const C half = std::exp(-s * tau / 2.0);
    const C demod(constants()[kDemodRe], constants()[kDemodIm]);
    g->assign(7 * 3, C(0));
    for (int i = 0; i < 3; ++i) {
      // |z|² moves by z̄·δz + z·δz̄, the latter's transfer conj(δz(s̄)).
      C circ = 0, refl = 0, back = 0;
      for (int j = 0; j < components_; ++j) {
        const C d = field(j, i, s), dc = std::conj(field(j, i, sc));
        circ += std::conj(e[j]) * d + e[j] * dc;
        refl += tin * (std::conj(r[j]) * d + r[j] * dc) / rin;
        back += (std::conj(ret[j]) * d + ret[j] * dc) / rin;
      }
      // pdh: B = Σ_m r_{m+1}·r̄_m over neighbouring orders, δr_j = t_in/r_in·δE_j.
      const double k = tin / rin;
      auto dr = [&](int j, C at) { return k * field(j, i, at); };
      C w = 0, wc = 0;
      for (int o = -order_; o < order_; ++o) {
        const int up = ComponentOf(o + 1), lo = ComponentOf(o);
        w += dr(up, s) * std::conj(r[lo]) + r[up] * std::conj(dr(lo, sc));
        wc += dr(up, sc) * std::conj(r[lo]) + r[up] * std::conj(dr(lo, s));
      }
      w *= demod;
      wc = std::conj(demod * wc);
      const C beat = w + wc;                // 2·Re(B·e^{−iθ})
      const C beat_q = (w - wc) / C(0, 1);  // 2·Im(B·e^{−iθ})
      (*g)[0 * 3 + i] = circ;
      (*g)[1 * 3 + i] = constants()[kTend] * half * circ;
      (*g)[2 * 3 + i] = refl;
      (*g)[3 * 3 + i] = beat;
      (*g)[4 * 3 + i] = beat_q;
      (*g)[5 * 3 + i] = (refl - circ - back) / kC;
      (*g)[6 * 3 + i] = constants()[kEndPush] * half * circ / kC;
    }
    return true;
  }

  std::vector<long> Structure() const {
    return {plan_.delay, plan_.p, plan_.f, plan_.half, plan_.l, plan_.hx, plan_.hd, components_};
  }

  std::string Describe() const override {
    const double tau = 2 * s_.length / kC;
    const double rr = constants()[kRR];
    const double pole = -std::log(rr) / tau / (2 * M_PI);
    const double finesse = M_PI * std::sqrt(rr) / (1 - rr);
    return fmt::format(
        "cavity pole {:.6g} Hz, finesse {:.6g}, FSR {:.6g} Hz, {:.6g} round trips "
        "per step, {} sub-steps ({})",
        pole, finesse, 1 / tau, 1 / (tau * s_.rate), plan_.p,
        plan_.delay ? "the round trip on a grid" : "round trips summed");
  }

 private:
  // The constants of an instance.
  enum : int {
    kRR,        // r_in·r_end
    kRRm,       // (r_in·r_end)^m, m the round trips of a continuum sub-step
    kM,         // m
    kK0,        // 2π/λ
    kOmegaC,    // Ω/c
    kDnuC,      // 2π/c
    kSide,      // the sidebands' static round-trip phase, mod 2π
    kOffset,    // m
    kTin,       // t_in (amplitude)
    kRin,       // r_in
    kEndPush,   // 2 − 2·T_end − loss_end
    kTend,      // T_end (power)
    kIncident,  // incident power
    kDemodRe,   // e^{−i·demod_phase}
    kDemodIm,
    kAmp,                          // component j's incident amplitude J_m(Γ)·√P
    kTap = kAmp + kMaxComponents,  // the grid's weights for E(t − τ)
    kHalfTap = kTap + kTaps,       // and for E(t − τ/2)
    kFixed = kHalfTap + kTaps      // then per sub-step: x_in's 2 weights, x_end's, θ's
  };

  // The carrier's round-trip phase at sub-step i, φ0 (not reduced mod 2π),
  // and the first sidebands' difference from it: order m turns by φ0 + m·δ.
  template <class E>
  E2E_INLINE void Phases(E& e, int i, typename E::T* phi0, typename E::T* delta) const {
    using T = typename E::T;
    const int row = kFixed + stride_ * i;
    const T xi = e.k(row) * e.in(0) + e.k(row + 1) * e.x(x_in1_);
    const T dnu = e.k(row) * e.in(2) + e.k(row + 1) * e.x(dnu1_);
    T xe = e.k(row + 2) * e.in(1);
    for (int m = 1; m <= plan_.hx; ++m) xe = xe + e.k(row + 2 + m) * e.x(x_end1_ + m - 1);
    T theta = e.k(row + 3 + plan_.hx) * e.in(2);
    for (int m = 1; m <= plan_.hd; ++m)
      theta = theta + e.k(row + 3 + plan_.hx + m) * e.x(dnu1_ + m - 1);
    const T dl = e.k(kOffset) + xe - xi;
    // Unreduced: sin and cos reduce exactly, and only the principal power of
    // the continuum needs the phase in (−π, π] (Evolve reduces it there).
    *phi0 = 2 * dl * (e.k(kK0) + e.k(kDnuC) * dnu) + theta;
    *delta = 2 * dl * e.k(kOmegaC) + e.k(kSide);
  }

  // Grid point c of this step's sequence: the held ones (c < l), then the
  // fresh ones.
  template <int N, class E>
  E2E_INLINE Phasor<typename E::T> Point(E& e, const Phasor<typename E::T> (*fresh)[N], long c,
                                         int j) const {
    if (c < plan_.l)
      return {e.x(static_cast<int>(2 * components_ * c + 2 * j)),
              e.x(static_cast<int>(2 * components_ * c + 2 * j + 1))};
    return fresh[c - plan_.l][j];
  }

  // The fields at this step's sub-steps (the last at its time stamp).
  template <int N, class E>
  E2E_INLINE void Evolve(E& e, Phasor<typename E::T> (*fresh)[N]) const {
    using T = typename E::T;
    const Phasor<T> one{T{} + 1.0, T{}};
    T phi0, delta;
    if (plan_.delay) {
      for (int i = 0; i < plan_.p; ++i) {
        Phases(e, i, &phi0, &delta);
        // Order o's round trip m0·turn^o: the powers of one turn.
        Phasor<T> m[N];
        m[0] = Polar(e.k(kRR), -phi0);
        if (components_ > 1) {
          const Phasor<T> turn = Polar(1.0, -delta);
          for (int o = 1; o <= order_; ++o) {
            m[ComponentOf(o)] = m[ComponentOf(o - 1)] * turn;
            m[ComponentOf(-o)] = m[ComponentOf(1 - o)] * Conj(turn);
          }
        }
        const long base = plan_.l + i - plan_.f - 1;
        for (int j = 0; j < components_; ++j) {
          Phasor<T> back{T{}, T{}};
          for (int q = 0; q < kTaps; ++q)
            back = back + Scale(e.k(kTap + q), Point<N>(e, fresh, base + q - kTaps / 2 + 1, j));
          fresh[i][j] = Phasor<T>{e.k(kTin) * Amplitude(e, j), T{}} + m[j] * back;
        }
      }
      return;
    }
    Phasor<T> f[N];
    for (int j = 0; j < components_; ++j) f[j] = {e.x(2 * j), e.x(2 * j + 1)};
    for (int i = 0; i < plan_.p; ++i) {
      Phases(e, i, &phi0, &delta);
      for (int j = 0; j < components_; ++j) {
        // the principal power: each component's phase in (−π, π]
        const T phi = WrapPhase(phi0 + static_cast<double>(OrderOf(j)) * delta);
        const Phasor<T> m = Polar(e.k(kRR), -phi);
        const Phasor<T> g = Polar(e.k(kRRm), -(e.k(kM) * phi));
        f[j] = g * f[j] + Scale(e.k(kTin) * Amplitude(e, j), (one - g) / (one - m));
      }
    }
    for (int j = 0; j < components_; ++j) fresh[0][j] = f[j];
  }

  // The incident amplitude of component j.
  template <class E>
  E2E_INLINE static typename E::T Amplitude(E& e, int j) {
    return typename E::T{} + e.k(kAmp + j);
  }

  template <int N, class E>
  E2E_INLINE void Emit(E& e, const Phasor<typename E::T> (*fresh)[N]) const {
    using T = typename E::T;
    const int last = plan_.delay ? plan_.p - 1 : 0;
    T circ{}, refl{}, back{}, circ_end{};
    Phasor<T> r[N];
    for (int j = 0; j < components_; ++j) {
      const Phasor<T> now = fresh[last][j];
      circ = circ + Norm(now);
      // The reflected field: −r_in·a + t_in·(the field returning from the end
      // mirror), that returning field being (E − t_in·a)/r_in.
      const Phasor<T> incident{Amplitude(e, j), T{}};
      const Phasor<T> ret = Scale(1 / e.k(kRin), now - Scale(e.k(kTin), incident));
      back = back + Norm(ret);
      r[j] = Scale(-e.k(kRin), incident) + Scale(e.k(kTin), ret);
      refl = refl + Norm(r[j]);
      if (plan_.delay) {
        // The light at the end mirror now left the input mirror τ/2 ago.
        const long base = plan_.l + plan_.p - 1 - plan_.half;
        Phasor<T> half{T{}, T{}};
        for (int q = 0; q < kTaps; ++q)
          half = half + Scale(e.k(kHalfTap + q), Point<N>(e, fresh, base + q - kTaps / 2 + 1, j));
        circ_end = circ_end + Norm(half);
      }
    }
    if (!plan_.delay) circ_end = circ;
    Phasor<T> beat{T{}, T{}};
    if (components_ > 1) {
      const Phasor<T> demod{T{} + e.k(kDemodRe), T{} + e.k(kDemodIm)};
      for (int o = -order_; o < order_; ++o)
        beat = beat + r[ComponentOf(o + 1)] * Conj(r[ComponentOf(o)]);
      beat = beat * demod;
    }
    e.out(0, circ);
    e.out(1, e.k(kTend) * circ_end);
    e.out(2, refl);
    e.out(3, 2 * beat.re);
    e.out(4, 2 * beat.im);
    // The input mirror takes the momentum of the light arriving (the laser's
    // and the light returning from inside) less that of the light leaving
    // (reflected outwards, circulating inwards); the end mirror that of the
    // light arriving (P at it), reflected ((1 − T_end − loss_end)·P) and
    // transmitted (T_end·P, going on): (2 − 2·T_end − loss_end)·P/c.
    e.out(5, (e.k(kIncident) + refl - circ - back) / kC);
    e.out(6, e.k(kEndPush) * circ_end / kC);
  }

  template <int N, class E>
  E2E_INLINE void Store(E& e, const Phasor<typename E::T> (*fresh)[N]) const {
    if (plan_.delay) {
      for (long c = 0; c < plan_.l; ++c) {
        const long src = c + plan_.p;
        for (int j = 0; j < components_; ++j) {
          const auto v = Point<N>(e, fresh, src, j);
          e.set_x(static_cast<int>(2 * components_ * c + 2 * j), v.re);
          e.set_x(static_cast<int>(2 * components_ * c + 2 * j + 1), v.im);
        }
      }
    } else {
      for (int j = 0; j < components_; ++j) {
        e.set_x(2 * j, fresh[0][j].re);
        e.set_x(2 * j + 1, fresh[0][j].im);
      }
    }
    e.set_x(x_in1_, e.in(0));
    for (int m = plan_.hx; m >= 2; --m) e.set_x(x_end1_ + m - 1, e.x(x_end1_ + m - 2));
    e.set_x(x_end1_, e.in(1));
    for (int m = plan_.hd; m >= 2; --m) e.set_x(dnu1_ + m - 1, e.x(dnu1_ + m - 2));
    e.set_x(dnu1_, e.in(2));
  }

  Spec s_;
  Plan plan_;
  int stride_ = 0, x_in1_ = 0, x_end1_ = 0, dnu1_ = 0;
  int components_ = 3;  // the carrier, and the sidebands if there are any
  int order_ = 1;       // their highest order (0 without sidebands)
  double log_rr_;
  double a_[kMaxComponents];
};

// A default order that drops sidebands the cavity makes resonate: orders
// above it whose power (2·J_m², relative) is at least 1e-6 and whose round-
// trip phase m·2L·Ω/c is within three half-widths of the carrier's
// resonance (2·f_mod a whole number of free spectral ranges, say). Said,
// not decided: order="m" keeps them, order="1" keeps the first only.
void WarnIfDroppedOrdersResonate(const FabryPerot::Spec& s, const Params& p,
                                 const BuildContext& c) {
  const double rr = std::sqrt((1 - s.t_in - s.loss_in) * (1 - s.t_end - s.loss_end));
  const double half_width = (1 - rr) / std::sqrt(rr);  // of the round-trip phase
  const double turn = 2 * s.length * 2 * M_PI * s.f_mod / kC;
  for (int m = s.order + 1; m <= kMaxOrder; ++m) {
    const double fraction = 2 * std::pow(std::cyl_bessel_j(static_cast<double>(m), s.depth), 2);
    if (fraction < 1e-6) break;
    const double off = std::fabs(std::remainder(m * turn, 2 * M_PI));
    if (off > 3 * half_width) continue;
    c.Warn(p.Where("mod_depth"),
           fmt::format("the sidebands of order {0} ({1:.2g} of the power) resonate in the cavity "
                       "({0}·f_mod is {2:.6g} free spectral ranges, {3:.2g} half-widths from the "
                       "carrier's resonance) but only order 1 is kept: give order=\"{0}\" to keep "
                       "them, or order=\"1\" to drop them",
                       m, fraction, m * turn / (2 * M_PI), off / half_width));
    return;
  }
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  FabryPerot::Spec s{p.Number("length"),
                     p.Number("power"),
                     p.Number("wavelength"),
                     p.Number("f_mod"),
                     p.Number("mod_depth"),
                     p.Number("T_in"),
                     p.Number("T_end"),
                     p.Number("loss_in"),
                     p.Number("loss_end"),
                     p.Number("offset"),
                     p.Number("demod_phase"),
                     c.rate,
                     true};
  s.steady = p.Text("start") == "steady";
  if (!(s.depth == 0 || s.f_mod > 0))
    throw ParamError("f_mod", "sidebands (mod_depth > 0) need f_mod > 0");
  for (const char* m : {"in", "end"}) {
    const double t = p.Number(std::string("T_") + m), l = p.Number(std::string("loss_") + m);
    if (!(t + l < 1))
      throw ParamError(std::string("loss_") + m,
                       std::string("T_") + m + " + loss_" + m + " must be below 1");
  }
  s.order = static_cast<int>(p.Integer("order"));  // from 1 to kMaxOrder, as declared
  if (s.depth > 0 && !p.Given("order")) WarnIfDroppedOrdersResonate(s, p, c);
  if (2 * s.length / kC * s.rate > 2500)
    throw ParamError(
        "length", fmt::format("the round trip ({:.6g} s) spans more than 2500 steps of the diagram",
                              2 * s.length / kC));
  return std::make_unique<FabryPerot>(s, FabryPerot::MakePlan(s));
}

}  // namespace

extern const PrimitiveType kFabryPerot{
    "FabryPerot",
    "a Fabry–Perot cavity: fields by the round-trip recursion, powers, PDH signals, radiation "
    "pressure",
    {Required(Num("length", "", "m", "cavity length (resonant for the carrier)").In("(0, inf)")),
     Num("power", "1", "W", "laser power").In("[0, inf)"),
     Num("wavelength", "1.064e-6", "m", "laser wavelength").In("(0, inf)"),
     Num("f_mod", "0", "Hz", "phase-modulation frequency").In("[0, inf)"),
     Num("mod_depth", "0", "rad", "phase-modulation depth Γ (0: no sidebands)").In("[0, inf)"),
     Required(Num("T_in", "", "", "input mirror power transmissivity").In("(0, 1)")),
     Required(Num("T_end", "", "", "end mirror power transmissivity").In("(0, 1)")),
     Num("loss_in", "0", "", "input mirror loss per reflection").In("[0, 1)"),
     Num("loss_end", "0", "", "end mirror loss per reflection").In("[0, 1)"),
     Num("offset", "0", "m", "static detuning added to the length"),
     Num("demod_phase", "0", "deg", "demodulation phase of pdh_I, pdh_Q"),
     Int("order", "1",
         "the sidebands' highest order kept (a warning when the default drops orders that "
         "resonate)")
         .In(fmt::format("[1, {}]", kMaxOrder)),
     Text("start", "steady",
          "the fields at t = 0: steady (lit for long, mirrors at 0) or empty (no light)")
         .OneOf({"steady", "empty"})},
    Build,
    {{"length", "4000"}, {"T_in", "0.014"}, {"T_end", "5e-6"}}};

}  // namespace e2e
