// FabryPerot: a cavity of length L between an input mirror and an end
// mirror, lit by a phase-modulated laser; the fields follow the round-trip
// recursion, sub-stepped inside the block (docs/optics.md).
//
//   inputs   x_in, x_end [m]   the mirrors' positions along the beam (input
//                              → end), so the cavity lengthens by x_end − x_in
//            dnu [Hz]          the laser's frequency deviation
//   outputs  P_circ, P_trans, P_refl [W]
//            pdh_I, pdh_Q [W]  the reflected power's components at f_mod,
//                              in phase and in quadrature with
//                              cos(2π·f_mod·t + demod_phase)
//            F_in, F_end [N]   radiation pressure on each mirror, along +x
//
// For each frequency component j (carrier 0, sidebands ±1, at ω_j = ω0 +
// 2π·dnu + j·Ω) the field E_j just inside the input mirror, heading to the
// end mirror, obeys per round trip (τ = 2L/c)
//
//   E_j ← t_in·a_j + M_j·E_j,   M_j = r_in·r_end·e^{−iφ_j},
//   φ_j = 2·(L + offset + x_end − x_in)·ω_j/c   (L resonant for the carrier:
//          2L·ω0/c ≡ 0 mod 2π),
//
// with a_0 = J0(Γ)·√P, a_±1 = ±J1(Γ)·√P the incident components. Over a
// diagram step of n = 1/(rate·τ) round trips, with the mirrors and the
// laser held (their values of the step), the recursion sums exactly:
//
//   E_j ← M_j^n·E_j + t_in·a_j·(1 − M_j^n)/(1 − M_j)
//
// — for a whole n the n round trips themselves; for a fractional n the
// same map with the principal power M^n = e^{n·ln M}, which keeps the
// cavity's pole exactly at ln(r_in·r_end)/τ.
#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Params.h"
#include "primitives/support/Phasor.h"

namespace e2e {

namespace {

constexpr double kC = 299792458.0;
using C = std::complex<double>;

class FabryPerot final : public Bodied<FabryPerot> {
 public:
  struct Spec {
    double length, power, wavelength, f_mod, depth, t_in, t_end, loss_in, loss_end, offset,
        demod_deg, rate;
    bool steady;  // start with the fields of the static cavity (else: empty)
  };
  explicit FabryPerot(const Spec& s)
      : Bodied(Signature()
                   .In("x_in", "m", s.wavelength * 1e-9)
                   .In("x_end", "m", s.wavelength * 1e-9)
                   .In("dnu", "Hz", 1e-9 * kC / (2 * s.length))
                   .Out("P_circ", "W", Through::All)
                   .Out("P_trans", "W", Through::All)
                   .Out("P_refl", "W", Through::All)
                   .Out("pdh_I", "W", Through::All)
                   .Out("pdh_Q", "W", Through::All)
                   .Out("F_in", "N", Through::All)
                   .Out("F_end", "N", Through::All)
                   .State("Ec_re")
                   .State("Ec_im")
                   .State("Eu_re")
                   .State("Eu_im")
                   .State("El_re")
                   .State("El_im")),
        s_(s) {
    const double r_in = std::sqrt(1 - s.t_in - s.loss_in);
    const double r_end = std::sqrt(1 - s.t_end - s.loss_end);
    const double tau = 2 * s.length / kC;
    const double n = 1 / (s.rate * tau);
    const double log_rr = std::log(r_in * r_end);
    const double omega = 2 * M_PI * s.f_mod;
    const double a0 = std::cyl_bessel_j(0.0, s.depth) * std::sqrt(s.power);
    const double a1 = std::cyl_bessel_j(1.0, s.depth) * std::sqrt(s.power);
    std::vector<double> k(kConstants);
    k[kRR] = std::exp(log_rr);
    k[kRRn] = std::exp(n * log_rr);
    k[kN] = n;
    k[kK0] = 2 * M_PI / s.wavelength;
    k[kOmegaC] = omega / kC;
    k[kDnuL] = 2 * s.length * 2 * M_PI / kC;
    k[kDnuC] = 2 * M_PI / kC;
    // The sidebands' static round-trip phase 2L·Ω/c, reduced mod 2π.
    k[kSide] = std::remainder(2 * s.length * omega / kC, 2 * M_PI);
    k[kOffset] = s.offset;
    k[kTin] = std::sqrt(s.t_in);
    k[kRin] = r_in;
    k[kRend2] = r_end * r_end;
    k[kTend] = s.t_end;
    k[kA0] = a0;
    k[kA1] = a1;
    k[kIncident] = a0 * a0 + 2 * a1 * a1;
    k[kDemodRe] = std::cos(s.demod_deg * M_PI / 180);
    k[kDemodIm] = -std::sin(s.demod_deg * M_PI / 180);
    SetConstants(k);
    log_rr_ = log_rr;
    a_[0] = a0, a_[1] = a1, a_[2] = -a1;
  }

  // The fields at t = 0: those of the cavity lit for long with the mirrors at
  // x_in = x_end = 0 and dnu = 0 (the infinite round-trip sum t·a/(1 − M)),
  // or none.
  void Initialize(const Frame& f) const override {
    const double tin = constants()[kTin];
    for (int j = 0; j < 3; ++j) {
      const double sign = j == 0 ? 0 : (j == 1 ? 1 : -1);
      const double phi =
          std::remainder(2 * s_.offset * (constants()[kK0] + sign * constants()[kOmegaC]) +
                             sign * constants()[kSide],
                         2 * M_PI);
      const C m = std::exp(C(log_rr_, -phi));
      const C e = s_.steady ? tin * a_[j] / (1.0 - m) : C(0);
      f.x[2 * j] = e.real();
      f.x[2 * j + 1] = e.imag();
    }
  }

  template <class E>
  E2E_INLINE void Out(E& e) const {
    Phasor<typename E::T> f[3];
    Evolve(e, f);
    Emit(e, f);
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    Phasor<typename E::T> f[3];
    Evolve(e, f);
    Store(e, f);
  }
  template <class E>
  E2E_INLINE void OutNext(E& e) const {
    Phasor<typename E::T> f[3];
    Evolve(e, f);
    Emit(e, f);
    Store(e, f);
  }

  std::string Describe() const override {
    const double tau = 2 * s_.length / kC;
    const double rr = constants()[kRR];
    const double pole = -std::log(rr) / tau / (2 * M_PI);
    const double finesse = M_PI * std::sqrt(rr) / (1 - rr);
    return fmt::format(
        "cavity pole {:.6g} Hz, finesse {:.6g}, FSR {:.6g} Hz, {:.6g} round trips "
        "per step",
        pole, finesse, 1 / tau, constants()[kN]);
  }

 private:
  // The constants of an instance.
  enum : int {
    kRR,        // r_in·r_end
    kRRn,       // (r_in·r_end)^n
    kN,         // round trips per step
    kK0,        // 2π/λ
    kOmegaC,    // Ω/c
    kDnuL,      // 2L·2π/c: the round-trip phase per Hz of dnu
    kDnuC,      // 2π/c
    kSide,      // the sidebands' static round-trip phase, mod 2π
    kOffset,    // m
    kTin,       // t_in (amplitude)
    kRin,       // r_in
    kRend2,     // r_end²
    kTend,      // T_end (power)
    kA0,        // carrier amplitude J0(Γ)·√P
    kA1,        // upper sideband J1(Γ)·√P (the lower: −)
    kIncident,  // incident power
    kDemodRe,   // e^{−i·demod_phase}
    kDemodIm,
    kConstants
  };

  // The fields at the end of this step, from those at its start: for each
  // component j, M_j = r_in·r_end·e^{−iφ_j}, G_j = M_j^n, with
  // φ = 2·dl·ω_j/c + 2L·(2π·dnu + jΩ)/c, the second part reduced mod 2π.
  template <class E>
  E2E_INLINE void Evolve(E& e, Phasor<typename E::T>* f) const {
    using T = typename E::T;
    const T dl = e.k(kOffset) + e.in(1) - e.in(0);
    const T dnu = e.in(2);
    const T base = WrapPhase(e.k(kDnuL) * dnu);
    for (int j = 0; j < 3; ++j) {
      const double sign = j == 0 ? 0 : (j == 1 ? 1 : -1);
      // The length's part is reduced before it is added to (a multiply-add
      // there would round a phase of thousands of radians, which the
      // cavity's finesse amplifies: fast mode would drift from exact).
      const T length = WrapPhase(2 * dl * (e.k(kK0) + (e.k(kDnuC) * dnu + sign * e.k(kOmegaC))));
      const T phi = WrapPhase(length + base + sign * e.k(kSide));
      const Phasor<T> m = Polar(e.k(kRR), -phi);
      const Phasor<T> g = Polar(e.k(kRRn), -(e.k(kN) * phi));
      const Phasor<T> x{e.x(2 * j), e.x(2 * j + 1)};
      const Phasor<T> one{T{} + 1.0, T{}};
      const T a = j == 2 ? -e.k(kA1) : e.k(j == 0 ? kA0 : kA1);
      f[j] = g * x + Scale(e.k(kTin) * a, (one - g) / (one - m));
    }
  }

  template <class E>
  E2E_INLINE void Emit(E& e, const Phasor<typename E::T>* f) const {
    using T = typename E::T;
    T circ{}, refl{};
    Phasor<T> r[3];
    for (int j = 0; j < 3; ++j) {
      circ = circ + Norm(f[j]);
      // The reflected field: −r_in·a + t_in·(the field returning from the end
      // mirror), that returning field being (E − t_in·a)/r_in.
      const T a = T{} + (j == 2 ? -e.k(kA1) : e.k(j == 0 ? kA0 : kA1));
      const Phasor<T> incident{a, T{}};
      r[j] = Scale(-e.k(kRin), incident) +
             Scale(e.k(kTin) / e.k(kRin), f[j] - Scale(e.k(kTin), incident));
      refl = refl + Norm(r[j]);
    }
    const Phasor<T> demod{T{} + e.k(kDemodRe), T{} + e.k(kDemodIm)};
    const Phasor<T> beat = (r[1] * Conj(r[0]) + r[0] * Conj(r[2])) * demod;
    e.out(0, circ);
    e.out(1, e.k(kTend) * circ);
    e.out(2, refl);
    e.out(3, 2 * beat.re);
    e.out(4, 2 * beat.im);
    // The outer face takes the incident and reflected light's momentum (+x);
    // the inner face that of the light leaving it (P_circ) and of the light
    // coming back from the end mirror (r_end²·P_circ), both towards −x.
    e.out(5, (e.k(kIncident) + refl - (1 + e.k(kRend2)) * circ) / kC);
    e.out(6, (2 - e.k(kTend)) * circ / kC);
  }

  template <class E>
  E2E_INLINE static void Store(E& e, const Phasor<typename E::T>* f) {
    for (int j = 0; j < 3; ++j) {
      e.set_x(2 * j, f[j].re);
      e.set_x(2 * j + 1, f[j].im);
    }
  }

  Spec s_;
  double log_rr_;
  double a_[3];
};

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
  const std::string& start = p.Text("start");
  if (start != "steady" && start != "empty")
    throw ParamError("start", "start must be \"steady\" or \"empty\", not \"" + start + "\"");
  s.steady = start == "steady";
  if (!(s.length > 0) || !std::isfinite(s.length))
    throw ParamError("length", "the length must be positive");
  if (!(s.wavelength > 0) || !std::isfinite(s.wavelength))
    throw ParamError("wavelength", "the wavelength must be positive");
  if (!(s.power >= 0) || !std::isfinite(s.power))
    throw ParamError("power", "the power must be 0 or more");
  if (!(s.f_mod >= 0) || !std::isfinite(s.f_mod))
    throw ParamError("f_mod", "f_mod must be 0 or more");
  if (!(s.depth >= 0) || !std::isfinite(s.depth))
    throw ParamError("mod_depth", "the modulation depth must be 0 or more");
  if (!(s.depth == 0 || s.f_mod > 0))
    throw ParamError("f_mod", "sidebands (mod_depth > 0) need f_mod > 0");
  for (const char* m : {"in", "end"}) {
    const double t = p.Number(std::string("T_") + m), l = p.Number(std::string("loss_") + m);
    if (!(t > 0 && t < 1))
      throw ParamError(std::string("T_") + m,
                       std::string("T_") + m + " (a transmissivity) must be between 0 and 1");
    if (!(l >= 0 && l < 1))
      throw ParamError(std::string("loss_") + m,
                       std::string("loss_") + m + " must be from 0 to below 1");
    if (!(t + l < 1))
      throw ParamError(std::string("loss_") + m,
                       std::string("T_") + m + " + loss_" + m + " must be below 1");
  }
  if (!std::isfinite(s.offset)) throw ParamError("offset", "the offset must be finite");
  if (!std::isfinite(s.demod_deg)) throw ParamError("demod_phase", "must be finite");
  return std::make_unique<FabryPerot>(s);
}

}  // namespace

extern const PrimitiveType kFabryPerot{
    "FabryPerot",
    "a Fabry–Perot cavity: fields by the round-trip recursion, powers, PDH signals, radiation "
    "pressure",
    {Required(Num("length", "", "m", "cavity length (resonant for the carrier)")),
     Num("power", "1", "W", "laser power"), Num("wavelength", "1.064e-6", "m", "laser wavelength"),
     Num("f_mod", "0", "Hz", "phase-modulation frequency"),
     Num("mod_depth", "0", "rad", "phase-modulation depth Γ (0: no sidebands)"),
     Required(Num("T_in", "", "", "input mirror power transmissivity")),
     Required(Num("T_end", "", "", "end mirror power transmissivity")),
     Num("loss_in", "0", "", "input mirror loss per reflection"),
     Num("loss_end", "0", "", "end mirror loss per reflection"),
     Num("offset", "0", "m", "static detuning added to the length"),
     Num("demod_phase", "0", "deg", "demodulation phase of pdh_I, pdh_Q"),
     Text("start", "steady",
          "the fields at t = 0: steady (lit for long, mirrors at 0) or empty (no light)")},
    Build,
    {{"length", "4000"}, {"T_in", "0.014"}, {"T_end", "5e-6"}}};

}  // namespace e2e
