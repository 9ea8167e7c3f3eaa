// FabryPerot against closed forms and an independent recursion.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <functional>

#include "engine/analysis/Linearize.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

constexpr double kC = 299792458.0;
using C = std::complex<double>;

struct Cavity {
  double L = 4000, P = 1, T1 = 0.014, T2 = 5e-6, l1 = 0, l2 = 0;
  double r1() const { return std::sqrt(1 - T1 - l1); }
  double r2() const { return std::sqrt(1 - T2 - l2); }
  // The steady field inside for a round-trip phase φ (the Airy sum).
  C Inside(double phi, double a) const {
    return std::sqrt(T1) * a / (1.0 - r1() * r2() * std::polar(1.0, -phi));
  }
  C Reflected(double phi, double a) const {
    return -r1() * a +
           T1 * r2() * std::polar(1.0, -phi) * a / (1.0 - r1() * r2() * std::polar(1.0, -phi));
  }
  std::map<std::string, std::string> Params(double offset = 0) const {
    return {{"length", fmt::format("{:.17g}", L)}, {"power", fmt::format("{:.17g}", P)},
            {"T_in", fmt::format("{}", T1)},       {"T_end", fmt::format("{}", T2)},
            {"loss_in", fmt::format("{}", l1)},    {"loss_end", fmt::format("{}", l2)},
            {"offset", fmt::format("{}", offset)}, {"start", "empty"}};
  }
};

// Steady outputs: run long enough (50 storage times) and take the last step.
std::vector<double> Steady(std::map<std::string, std::string> p, double rate = 16384,
                           long steps = 40000) {
  const auto out = RunPrimitive("FabryPerot", p, {{}, {}, {}}, steps, rate);
  std::vector<double> last;
  for (const auto& o : out) last.push_back(o.back());
  return last;
}

}  // namespace

TEST(FabryPerot, StaticPowersAreTheAiryFormula) {
  Cavity c;
  const double lambda = 1.064e-6, k = 2 * M_PI / lambda;
  for (double offset : {0.0, 1e-12, 5e-12, 3e-11, lambda / 8}) {
    const auto y = Steady(c.Params(offset));
    const double phi = 2 * k * offset;
    const double circ = std::norm(c.Inside(phi, 1));
    EXPECT_NEAR(y[0] / circ, 1, 1e-9) << offset;           // P_circ
    EXPECT_NEAR(y[1] / (c.T2 * circ), 1, 1e-9) << offset;  // P_trans
    EXPECT_NEAR(y[2], std::norm(c.Reflected(phi, 1)), 1e-9) << offset;
    // lossless: what is not reflected is transmitted
    EXPECT_NEAR(y[1] + y[2], c.P, 1e-9) << offset;
    // the light's momentum: the cavity as a whole takes that of the light
    // arriving less that of the light leaving it, reflected and transmitted,
    // (P_in + P_refl − P_trans)/c; the end mirror (2 − 2·T_end)·P_circ/c
    EXPECT_NEAR((y[5] + y[6]) * kC, c.P + y[2] - y[1], 1e-9 * y[0]) << offset;
    EXPECT_NEAR(y[6], (2 - 2 * c.T2) * y[0] / kC, 1e-9 * y[6]) << offset;
  }
  // With sidebands the light incident is Σ|a_j|² = P·(J0² + 2·J1²), and a
  // lossless cavity reflects or transmits all of it.
  for (double offset : {0.0, 3e-11}) {
    auto p = c.Params(offset);
    p["f_mod"] = "9e6";
    p["mod_depth"] = "0.3";
    const auto y = Steady(p);
    const double incident = c.P * (std::pow(std::cyl_bessel_j(0.0, 0.3), 2) +
                                   2 * std::pow(std::cyl_bessel_j(1.0, 0.3), 2));
    EXPECT_NEAR(y[1] + y[2], incident, 1e-9) << offset;
    EXPECT_GT(c.P - incident, 1e-4);  // the orders left out
  }
  // At resonance: the build-up 4/T1 of a high-finesse cavity, nearly.
  const auto y = Steady(c.Params());
  EXPECT_NEAR(y[0], c.T1 / std::pow(1 - c.r1() * c.r2(), 2), 1e-9 * y[0]);
  EXPECT_GT(y[0], 280);
}

TEST(FabryPerot, LossesAreAccounted) {
  Cavity c;
  c.l1 = 30e-6;
  c.l2 = 50e-6;
  const auto y = Steady(c.Params());
  // lost at the end mirror: loss_end·P_circ; at the input mirror: loss_in of
  // the incident light and of the light coming back, r_end²·P_circ
  EXPECT_NEAR(c.P - y[1] - y[2], c.l1 * c.P + (c.l2 + c.l1 * c.r2() * c.r2()) * y[0], 1e-9 * y[0]);
}

// The cavity pole: the linearized cavity's eigenvalue is ln(r1 r2)/τ, and
// the response of the transmitted power to a detuned mirror rolls off there.
TEST(FabryPerot, CavityPoleIsLnR1R2OverTau) {
  Cavity c;
  const double tau = 2 * c.L / kC, pole = -std::log(c.r1() * c.r2()) / tau;
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(R"(<diagram name="fp" rate="16384">
      <block name="fp" type="FabryPerot"><param name="length" value="4000"/>
        <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
        <param name="offset" value="2e-11"/></block></diagram>)",
                           o);
  // The grid holds the last round trip: its modes are the delay
  // equation's, e^{sτ} = r_in·r_end·e^{−iφ}, s = (ln(r_in·r_end) − iφ +
  // 2πim)/τ. The resonance itself (m = 0: the carrier's
  // conjugate pair) decays at the pole to 1e-6; the others,
  // one free spectral range and more away (here above the Nyquist frequency,
  // aliased), are damped more by the grid's interpolation, never less. The
  // inputs' past adds eigenvalues at z = 0.
  const auto eig = Eigenvalues(Linearize(m, {}, {}));
  int at_pole = 0;
  for (const Eigenvalue& e : eig) {
    if (std::abs(e.z) < 1e-9) continue;
    at_pole += std::fabs(e.s.real() + pole) < 1e-6 * pole;
    EXPECT_LT(e.s.real(), -pole * (1 - 1e-6)) << e.s;
  }
  EXPECT_EQ(at_pole, 2);  // the carrier's pair (no sidebands here)
  // |H(f)| of x_end → P_trans for a detuning well inside the line width: the
  // field responds through the pole, the power through its square,
  // 1/(1 + (f/f_p)²): one half at the pole.
  const auto h = FrequencyResponse(m, m.FindInputs("fp.x_end"), *m.FindOutput("fp.P_trans"),
                                   {0.01, pole / (2 * M_PI)});
  EXPECT_NEAR(std::abs(h[1]) / std::abs(h[0]), 0.5, 0.005);
}

// The Pound–Drever–Hall signal: its slope at resonance against the closed
// form of the steady reflection coefficients, for sidebands at 9 MHz.
TEST(FabryPerot, PdhSlopeAtResonanceIsTheClosedForm) {
  Cavity c;
  const double fm = 9.1e6, gamma = 0.3, lambda = 1.064e-6, k = 2 * M_PI / lambda;
  auto params = [&](double offset, double demod) {
    auto p = c.Params(offset);
    p["f_mod"] = fmt::format("{}", fm);
    p["mod_depth"] = fmt::format("{}", gamma);
    p["demod_phase"] = fmt::format("{}", demod);
    return p;
  };
  const double side = std::remainder(2 * c.L * 2 * M_PI * fm / kC, 2 * M_PI);
  const double a0 = std::cyl_bessel_j(0.0, gamma), a1 = std::cyl_bessel_j(1.0, gamma);
  auto closed = [&](double offset) {
    const double phi = 2 * k * offset;
    const double phi_u = 2 * offset * (k + 2 * M_PI * fm / kC) + side;
    const double phi_l = 2 * offset * (k - 2 * M_PI * fm / kC) - side;
    const C r0 = c.Reflected(phi, a0), ru = c.Reflected(phi_u, a1), rl = c.Reflected(phi_l, -a1);
    return 2.0 * (ru * std::conj(r0) + r0 * std::conj(rl));
  };
  const double d = 1e-13;
  const auto yp = Steady(params(d, 0)), ym = Steady(params(-d, 0)), y0 = Steady(params(0, 0));
  const C slope = (closed(d) - closed(-d)) / (2 * d);
  EXPECT_NEAR((yp[3] - ym[3]) / (2 * d), slope.real(), 1e-5 * std::abs(slope));
  EXPECT_NEAR((yp[4] - ym[4]) / (2 * d), slope.imag(), 1e-5 * std::abs(slope));
  EXPECT_NEAR(y0[3], closed(0).real(), 1e-9);
  // demod_phase rotates I into Q
  const auto yr = Steady(params(d, 90));
  EXPECT_NEAR(yr[3], yp[4], 1e-6 * std::fabs(yp[4]));
  // The optical gain of the linearization about the steady, resonant
  // cavity: x_end → pdh_I and pdh_Q well below the cavity pole is the slope.
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(R"(<diagram name="fp" rate="16384">
      <block name="fp" type="FabryPerot"><param name="length" value="4000"/>
        <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
        <param name="f_mod" value="9.1e6"/><param name="mod_depth" value="0.3"/></block>
      </diagram>)",
                           o);
  const auto hi = FrequencyResponse(m, m.FindInputs("fp.x_end"), *m.FindOutput("fp.pdh_I"), {1e-3});
  const auto hq = FrequencyResponse(m, m.FindInputs("fp.x_end"), *m.FindOutput("fp.pdh_Q"), {1e-3});
  EXPECT_NEAR(hi[0].real(), slope.real(), 1e-5 * std::abs(slope));
  EXPECT_NEAR(hq[0].real(), slope.imag(), 1e-5 * std::abs(slope));
}

// The exact recursion, written from the physics: for each component j the
// field inside the input mirror is E_j(t) = t_in·a_j + ρ·e^{−iφ_j(t)}·E_j(t − τ)
// with φ_j(t) = 2·(offset + x_end(t − τ/2))·k_j + j·(Ω·τ mod 2π): the end
// mirror met half a round trip before the light returns. The chain of round
// trips is followed back from t to the steady field of the cavity before
// the run (t ≤ −1/rate, the mirror at 0). x_end is a function of time.
struct Exact {
  Cavity c;
  double rate = 16384, f_mod = 0, depth = 0, offset = 0;
  std::function<double(double)> x_end;
  std::function<double(double)> theta = [](double) { return 0.0; };  // the laser's phase

  double tau() const { return 2 * c.L / kC; }
  double a(int j) const {
    const double a0 = std::cyl_bessel_j(0.0, depth) * std::sqrt(c.P);
    const double a1 = std::cyl_bessel_j(1.0, depth) * std::sqrt(c.P);
    return j == 0 ? a0 : (j == 1 ? a1 : -a1);
  }
  double Phase(int j, double x) const {
    const double sign = j == 0 ? 0 : (j == 1 ? 1 : -1);
    const double kj = 2 * M_PI / 1.064e-6 + sign * 2 * M_PI * f_mod / kC;
    return 2 * (offset + x) * kj + sign * std::remainder(tau() * 2 * M_PI * f_mod, 2 * M_PI);
  }
  C Field(int j, double t) const {
    const double rho = c.r1() * c.r2(), t1 = std::sqrt(c.T1);
    std::vector<double> times;
    double weight = 1;
    for (double u = t; u > -1 / rate && weight > 1e-18; u -= tau()) {
      times.push_back(u);
      weight *= rho;
    }
    C e = t1 * a(j) / (1.0 - rho * std::polar(1.0, -Phase(j, 0)));
    for (auto u = times.rbegin(); u != times.rend(); ++u)
      e = t1 * a(j) +
          rho * std::polar(1.0, -Phase(j, x_end(*u - tau() / 2)) - theta(*u) + theta(*u - tau())) *
              e;
    return e;
  }
  // P_circ, P_trans, P_refl, pdh_I at time t.
  std::array<double, 4> Outputs(double t) const {
    std::array<double, 4> y{};
    C r[3];
    for (int j = 0; j < 3; ++j) {
      const C e = Field(j, t);
      y[0] += std::norm(e);
      y[1] += c.T2 * std::norm(Field(j, t - tau() / 2));
      r[j] = -c.r1() * a(j) + std::sqrt(c.T1) / c.r1() * (e - std::sqrt(c.T1) * a(j));
      y[2] += std::norm(r[j]);
    }
    y[3] = 2 * (r[1] * std::conj(r[0]) + r[0] * std::conj(r[2])).real();
    return y;
  }
};

// A sweep of the end mirror through resonance at constant velocity, with
// sidebands, against the exact recursion at the outputs' time stamps
// (sample k at k/rate): the 4 km arm at 16384 Hz (2.29 round trips per
// step, the round trip on a grid), at 65536 Hz (a round trip longer than a
// step), a 915 m cavity (a tenth of a round trip per step) and a 10 m one
// (915 round trips per step, summed). Each output within 1e-3 of its
// largest value at every step, at up to 32 µm/s: the line (1.2 nm wide)
// crossed in 37 µs, two thirds of a step, and the field left ringing. The
// 10 m cavity, which stores its light for a sixth of a step, follows the
// line's passage within its summed sub-steps to 1.2e-3 (P_circ) and 3e-3
// (pdh_I).
TEST(FabryPerot, ASweepThroughResonanceIsTheExactRecursion) {
  struct Case {
    double length, rate, v, tolerance = 1e-3;
  };
  for (const Case& k : {Case{4000, 16384, 0.5e-6}, Case{4000, 16384, 2e-6}, Case{4000, 16384, 8e-6},
                        Case{4000, 16384, 32e-6}, Case{4000, 65536, 32e-6}, Case{915, 16384, 32e-6},
                        Case{10, 16384, 32e-6, 4e-3}}) {
    Exact x;
    x.c.L = k.length;
    x.rate = k.rate;
    x.f_mod = 9e6;
    x.depth = 0.3;
    const double t0 = 6e-9 / k.v;  // the crossing, five line widths from the start
    x.offset = -k.v * t0;
    x.x_end = [&](double t) { return k.v * std::max(t, 0.0); };
    const double ts = -x.tau() / std::log(x.c.r1() * x.c.r2());
    const long steps = static_cast<long>((t0 + 2 * ts + 0.002) * k.rate);
    std::vector<double> x_end(steps);
    for (long s = 0; s < steps; ++s) x_end[s] = x.x_end(s / k.rate);
    auto p = x.c.Params(x.offset);
    p["f_mod"] = "9e6";
    p["mod_depth"] = "0.3";
    p["start"] = "steady";
    const auto out =
        RunPrimitive("FabryPerot", p, {std::vector<double>(steps, 0.0), x_end, {}}, steps, k.rate);
    std::array<double, 4> worst{}, peak{};
    const int port[4] = {0, 1, 2, 3};
    for (long s = 0; s < steps; ++s) {
      const auto y = x.Outputs(s / k.rate);
      for (int i = 0; i < 4; ++i) {
        peak[i] = std::max(peak[i], std::fabs(y[i]));
        worst[i] = std::max(worst[i], std::fabs(out[port[i]][s] - y[i]));
      }
    }
    for (int i = 0; i < 4; ++i)
      EXPECT_LT(worst[i], k.tolerance * peak[i])
          << "output " << port[i] << ", L = " << k.length << " m at " << k.rate
          << " Hz, v = " << k.v << ": " << worst[i] / peak[i];
  }
}

// Radiation pressure, statically: the momentum balance of each mirror,
// F_end = (2 − 2·T_end − loss_end)·P_circ/c (incident P_circ, reflected
// (1 − T_end − loss_end)·P_circ, transmitted T_end·P_circ going on), and the
// two forces sum to the momentum the light brings and takes away outside the
// cavity, (P_inc + P_refl − P_trans)/c. With T_end = 0.05 and 1% loss the
// earlier (2 − T_end)·P_circ/c was 3.2% too large.
TEST(FabryPerot, StaticRadiationPressure) {
  for (auto [t_end, loss] : {std::pair{5e-6, 0.0}, {5e-6, 1e-4}, {0.05, 0.01}}) {
    Cavity c;
    c.T2 = t_end;
    c.l1 = c.l2 = loss;
    for (double offset : {0.0, 2e-10}) {
      const auto y = Steady(c.Params(offset));
      const double phi = 2 * 2 * M_PI / 1.064e-6 * offset;
      const double circ = std::norm(c.Inside(phi, 1.0));
      EXPECT_NEAR(y[0], circ, 1e-9 * circ);
      EXPECT_NEAR(y[6], (2 - 2 * c.T2 - c.l2) * circ / kC, 1e-9 * circ / kC);
      EXPECT_NEAR(y[5] + y[6], (1 + y[2] - y[1]) / kC, 1e-9 * circ / kC);
    }
  }
}

// The optical spring: an end mirror on a pendulum (the LOS, its pitch
// decoupled with b → 0) in a cavity detuned by half a line width, held in
// place by the light's pressure. Statically the spring constant is
// K0 = −dF_end/dx = −(2 − 2·T_end)/c · 2k · dP_circ/dφ; the mode then sits at
// ω² = ωp² + K0/m. With the cavity's response to motion, the same
// characteristic equation reads
//
//   m(s² + ωp²) − (2 − 2·T_end)/c · 2k · H(s) = 0,
//   H(s) = i·ρ·P0·[e^{iφ0}/(e^{sτ} − ρe^{iφ0}) − e^{−iφ0}/(e^{sτ} − ρe^{−iφ0})]
//
// (ρ = r_in·r_end, P0 the circulating power; H(0) = dP_circ/dφ), whose
// root near the static one gives the frequency and the anti-damping of a
// positive optical spring. The linearized diagram's eigenvalue agrees.
TEST(FabryPerot, OpticalSpringOfADetunedCavity) {
  Cavity c;  // 4 km, T_in = 0.014: finesse 450, 285 W inside at 1 W
  const double k = 2 * M_PI / 1.064e-6, rho = c.r1() * c.r2(), tau = 2 * c.L / kC;
  const double phi0 = (1 - rho) / std::sqrt(rho);  // half a line width
  const double offset = phi0 / (2 * k);
  const double m = 10.5, l = 0.442, g = 9.81, wp2 = g / l;
  const double P0 = std::norm(c.Inside(phi0, 1.0));
  auto H = [&](C s) {
    const C e = std::exp(s * tau), u = std::polar(1.0, phi0);
    return C(0, 1) * rho * P0 * (u / (e - rho * u) - std::conj(u) / (e - rho * std::conj(u)));
  };
  const double force = (2 - 2 * c.T2) / kC * 2 * k;
  const double K0 = -force * H(0).real();
  ASSERT_GT(K0, 5 * m * wp2);  // a spring stronger than the pendulum's
  auto D = [&](C s) { return m * (s * s + wp2) - force * H(s); };
  C s = C(0, std::sqrt(wp2 + K0 / m));
  for (int i = 0; i < 50; ++i) {  // Newton, the derivative by differences
    const C h = 1e-6 * std::abs(s);
    s -= D(s) / ((D(s + h) - D(s - h)) / (2.0 * h));
  }
  ASSERT_LT(std::abs(D(s)), 1e-9 * m * wp2);
  ASSERT_GT(s.real(), 0);  // anti-damped, as a positive optical spring is

  ModelOptions o;
  o.need_duration = false;
  const Model model = BuildXml(fmt::format(R"(<diagram name="spring" rate="16384">
      <block name="etm" type="RigidBody"><param name="preset" value="LOS"/>
        <param name="b" value="1e-9"/></block>
      <block name="fp" type="FabryPerot"><param name="length" value="4000"/>
        <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
        <param name="offset" value="{:.17g}"/></block>
      <connect from="etm.x" to="fp.x_end"/>
      <connect from="fp.F_end" to="etm.F_x"/></diagram>)",
                                           offset),
                               o);
  const Eigenvalue* spring = nullptr;
  for (const Eigenvalue& e : Eigenvalues(Linearize(model, {}, {})))
    if (e.s.imag() > 0 && std::fabs(e.s.imag() - s.imag()) < 0.2 * s.imag()) spring = &e;
  if (!spring)
    for (const Eigenvalue& e : Eigenvalues(Linearize(model, {}, {})))
      ADD_FAILURE() << e.s << " vs " << s;
  ASSERT_NE(spring, nullptr);
  // The frequency: the static closed form to its dynamic correction, and
  // the characteristic root to 1e-4.
  EXPECT_NEAR(spring->s.imag(), std::sqrt(wp2 + K0 / m), 2e-3 * std::sqrt(wp2 + K0 / m));
  EXPECT_NEAR(spring->s.imag(), s.imag(), 1e-4 * s.imag());
  // The anti-damping rate: the held positions of a step delay the force by
  // part of a step (K0·T/(2m) would be 2% here); 0.35% found.
  EXPECT_NEAR(spring->s.real(), s.real(), 0.01 * s.real());
  EXPECT_EQ(Stability(Eigenvalues(Linearize(model, {}, {}))), Eigenvalue::kUnstable);
}

// A sweep through resonance against the published transient (M. Rakhmanov,
// Appl. Opt. 40 (2001) 1942; Rakhmanov, Savage, Reitze, Tanner, Phys. Lett.
// A 305 (2002) 239): in the limit of many round trips the field obeys
//
//   dE/dt = t_in·a/τ − (1/τ_s + i·φ(t)/τ)·E,   φ(t) = 2k·v·(t − t0),
//
// τ_s = −τ/ln(r_in·r_end) the storage time. Its solution (a complex error
// function in the papers; here integrated independently with steps of
// τ/20) has a peak reduced from the static one as the velocity grows, and
// after the peak rings: the stored field, left at the frequency of the
// resonance, beats with the light entering at the Doppler shift
// accumulated since, 2v·(t − t0)/(λτ) — the minima of the power fall
// where (t − t0)² grows in steps of λτ/v — and the ringing decays with
// the storage time. The block, at the 4 km arm's 2.29 round trips per
// step of 16384 Hz, against all three.
TEST(FabryPerot, ASweepRingsAsTheDopplerTransient) {
  Cavity c;
  const double lambda = 1.064e-6, k = 2 * M_PI / lambda, rate = 16384;
  const double tau = 2 * c.L / kC, ts = -tau / std::log(c.r1() * c.r2());
  const double static_peak = std::norm(std::sqrt(c.T1) / (1 - c.r1() * c.r2()));
  const double continuum_static = std::norm(std::sqrt(c.T1) * ts / tau);
  double last_reduction = 1;
  for (double v : {0.5e-6, 1e-6, 2e-6, 4e-6}) {
    // The mirror crosses resonance at t0, 5 ms after the start.
    const double t0 = 0.005, duration = 0.005 + 20 * ts;
    const long steps = static_cast<long>(duration * rate);
    std::vector<double> x_end(steps);
    for (long s = 0; s < steps; ++s) x_end[s] = v * (s / rate - t0);
    const auto out = RunPrimitive("FabryPerot", c.Params(),
                                  {std::vector<double>(steps, 0.0), x_end, {}}, steps, rate);
    // The continuum model, sampled at the block's steps (the block's
    // output of step s is the field at s/rate), the mirror moving
    // continuously.
    std::vector<double> model(steps);
    C e = 0;
    const int sub = 20;
    const double h = tau / sub;
    double t = 0;
    for (long s = 0; s < steps; ++s) {
      const double end = s / rate;
      while (t < end - 1e-15) {
        const double dt = std::min(h, end - t);
        const C a = 1 / ts + C(0, 2 * k * v * (t + dt / 2 - t0) / tau);
        const C g = std::exp(-a * dt);
        e = g * e + std::sqrt(c.T1) / tau * (1.0 - g) / a;
        t += dt;
      }
      model[s] = std::norm(e);
    }
    const auto peak = std::max_element(out[0].begin(), out[0].end());
    const double block_peak = *peak;
    const double model_peak = *std::max_element(model.begin(), model.end());
    const double reduction = block_peak / static_peak;
    // (the continuum is the limit of many round trips per storage time; the
    // arm stores for 143, and the block is the round trips themselves,
    // ASweepThroughResonanceIsTheExactRecursion: they differ by 1.3% here)
    EXPECT_NEAR(reduction, model_peak / continuum_static, 0.015 * reduction) << "v = " << v;
    // The whole passage and ringdown, normalized to each one's static peak:
    // the decay of the ringing is the storage time's.
    double worst = 0;
    for (long s = 0; s < steps; ++s)
      worst = std::max(worst, std::fabs(out[0][s] / static_peak - model[s] / continuum_static));
    EXPECT_LT(worst, 0.01) << "v = " << v;
    EXPECT_LT(reduction, last_reduction) << "v = " << v;  // falls as v grows
    last_reduction = reduction;
    // The minima after the peak: (t_n − t0)² in steps of λτ/v.
    std::vector<double> minima;
    for (long s = peak - out[0].begin() + 1; s + 1 < steps; ++s)
      if (out[0][s] < out[0][s - 1] && out[0][s] <= out[0][s + 1]) {
        // the vertex of the parabola through three samples
        const double y0 = out[0][s - 1], y1 = out[0][s], y2 = out[0][s + 1];
        const double d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2);
        minima.push_back((s + d) / rate - t0);
      }
    ASSERT_GE(minima.size(), 4u) << "v = " << v;
    for (size_t n = 1; n + 1 < 4; ++n) {
      const double step = minima[n + 1] * minima[n + 1] - minima[n] * minima[n];
      EXPECT_NEAR(step, lambda * tau / v, 0.01 * lambda * tau / v) << "v = " << v << " n = " << n;
    }
  }
}

}  // namespace e2e::test

namespace e2e::test {
namespace {

// The exact small-signal response of pdh_I to x_end (input 1) or dnu
// (input 2) about the steady cavity, from the physics: per component j,
// δE_j = −i·M_j·E_j·δφ_j/(1 − M_j·e^{−sτ}) with δφ_j = 2k_j·e^{−sτ/2}·δx_end
// (the end mirror met τ/2 before the light returns) or
// 2π·(1 − e^{−sτ})/s·δν (the laser's phase over the round trip); the
// reflected field moves by t_in/r_in·δE_j; pdh_I = 2·Re(r_{+1}·r̄_0 + r_0·r̄_{−1}).
C ExactPdh(const Exact& x, int input, double f) {
  const double t1 = std::sqrt(x.c.T1), r1 = x.c.r1(), rho = r1 * x.c.r2(), tau = x.tau();
  C e0[3], r[3];
  for (int j = 0; j < 3; ++j) {
    e0[j] = t1 * x.a(j) / (1.0 - rho * std::polar(1.0, -x.Phase(j, 0)));
    r[j] = -r1 * x.a(j) + t1 / r1 * (e0[j] - t1 * x.a(j));
  }
  auto g = [&](int j, C s) {
    const double sign = j == 0 ? 0 : (j == 1 ? 1 : -1);
    const double kj = 2 * M_PI / 1.064e-6 + sign * 2 * M_PI * x.f_mod / kC;
    const C dphi =
        input == 1 ? 2 * kj * std::exp(-s * tau / 2.0) : 2 * M_PI * (1.0 - std::exp(-s * tau)) / s;
    const C m = rho * std::polar(1.0, -x.Phase(j, 0));
    return t1 / r1 * C(0, -1) * m * e0[j] * dphi / (1.0 - m * std::exp(-s * tau));
  };
  auto w = [&](C s) {
    const C sc = std::conj(s);
    return g(1, s) * std::conj(r[0]) + r[1] * std::conj(g(0, sc)) + g(0, s) * std::conj(r[2]) +
           r[0] * std::conj(g(2, sc));
  };
  const C s(0, 2 * M_PI * f);
  return 2.0 * 0.5 * (w(s) + std::conj(w(std::conj(s))));
}

}  // namespace

// tf: x_end → pdh_I and dnu → pdh_I about the locked arm (sidebands at
// 9 MHz, Γ = 0.3) and a 10 m cavity, against the closed form above to 1e-9
// at every frequency up to Nyquist; against the exact recursion driven by a
// true sinusoid (lock-in over whole periods, a round-trip phase of 10⁻⁶
// rad, 60 ms settled) to 1e-6; and the run's own sampled response (linearize) against
// both at low frequency, where its inputs' interpolation between samples is
// exact to (f/rate)²: 1e-8 at 1 Hz, 1.3% at 1 kHz (docs/optics.md).
TEST(FabryPerot, TfIsTheExactResponse) {
  for (double length : {4000.0, 10.0}) {
    Exact x;
    x.c.L = length;
    x.f_mod = 9e6;
    x.depth = 0.3;
    x.x_end = [](double) { return 0.0; };
    ModelOptions o;
    o.need_duration = false;
    const Model m = BuildXml(fmt::format(R"(<diagram name="fp" rate="16384">
      <block name="fp" type="FabryPerot"><param name="length" value="{}"/>
        <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
        <param name="f_mod" value="9e6"/><param name="mod_depth" value="0.3"/></block></diagram>)",
                                         length),
                             o);
    const std::vector<double> f = {0.1, 1, 10, 100, 1000, 2000, 4000, 6000, 8000, 8191.9};
    for (const int input : {1, 2}) {
      const char* name = input == 1 ? "fp.x_end" : "fp.dnu";
      SCOPED_TRACE(fmt::format("{} m, {}", length, name));
      const auto h = FrequencyResponse(m, m.FindInputs(name), *m.FindOutput("fp.pdh_I"), f);
      for (size_t i = 0; i < f.size(); ++i)
        EXPECT_LT(std::abs(h[i] / ExactPdh(x, input, f[i]) - 1.0), 1e-9) << f[i] << " Hz";
      const LinearModel lin = Linearize(m, {m.FindInputs(name)}, {*m.FindOutput("fp.pdh_I")});
      EXPECT_LT(std::abs(lin.Response(1) / h[1] - 1.0), 1e-6);
      EXPECT_LT(std::abs(lin.Response(1000) / h[4] - 1.0), 0.02);
      // The exact recursion, driven continuously.
      for (const double fd : {1000.0, 6000.0}) {
        if (length < 100 && fd > 1000) continue;
        // a round-trip phase of 10⁻⁶ rad: linear, above the rounding
        const double w = 2 * M_PI * fd,
                     amplitude = input == 1 ? 1e-13 : 1e-6 / (2 * M_PI * x.tau());
        Exact d = x;
        if (input == 1)
          d.x_end = [&](double t) { return t < 0 ? 0 : amplitude * std::sin(w * t); };
        else
          d.theta = [&](double t) {
            return t < 0 ? 0 : 2 * M_PI * amplitude * (1 - std::cos(w * t)) / w;
          };
        const double still = x.Outputs(1)[3];
        const int per = 40, periods = static_cast<int>(std::ceil(0.002 * fd));
        C lock = 0;
        for (int n = 0; n < per * periods; ++n) {
          const double t = 0.06 + n / (per * fd);
          lock += (d.Outputs(t)[3] - still) * std::polar(1.0, -w * t);
        }
        const C measured = 2.0 * lock / static_cast<double>(per * periods) / amplitude;
        // sin(ωt) = Im e^{iωt}: the response's phasor is i·measured.
        const C expected = ExactPdh(x, input, fd);
        EXPECT_LT(std::abs(C(0, 1) * measured / expected - 1.0), 1e-6) << fd << " Hz";
      }
    }
  }
}

// The free spectral range, where the round trip's delay puts the next
// resonance: with a round trip shorter than two steps (the 4 km arm at
// 131072 Hz, FSR 37.47 kHz) tf finds x_end → P_trans's response there at the
// height the closed form gives and, where the light's delay cancels a
// frequency's phase (f = FSR exactly), dnu → P_trans vanishes.
TEST(FabryPerot, TheFreeSpectralRangeResonanceIsThere) {
  const double rate = 131072, fsr = kC / (2 * 4000.0);
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(fmt::format(R"(<diagram name="fp" rate="{}">
      <block name="fp" type="FabryPerot"><param name="length" value="4000"/>
        <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
        <param name="offset" value="2e-11"/></block></diagram>)",
                                       rate),
                           o);
  const auto x = FrequencyResponse(m, m.FindInputs("fp.x_end"), *m.FindOutput("fp.P_trans"),
                                   {10, fsr / 2, fsr + 10});
  EXPECT_GT(std::abs(x[2]) / std::abs(x[1]), 100);
  EXPECT_NEAR(std::abs(x[2]) / std::abs(x[0]), 1, 1e-6);  // each FSR a copy of DC's line
  const auto d =
      FrequencyResponse(m, m.FindInputs("fp.dnu"), *m.FindOutput("fp.P_trans"), {10, fsr});
  EXPECT_LT(std::abs(d[1]), 1e-9 * std::abs(d[0]));
}

// Sidebands of every order a modulator makes, to `order`: the 4 km arm at
// f_mod = 9.1 MHz puts 2·f_mod at 485.0015 free spectral ranges, within the
// line: the second-order sidebands resonate. The static reflected power and
// PDH signals (B = Σ_m r_{m+1}·r̄_m over neighbouring orders) and the PDH
// slope are the Airy sums of each order kept, to 1e-9 (the slope to 1e-5,
// by differences); keeping the second order moves the slope by −0.35%;
// tf's slope about the steady cavity is the same. A 10 m cavity (its round
// trips summed: the continuum) holds order 3's sums too. Left at the
// default order (1), the arm is told its second order resonates, at the
// mod_depth's line; order="1" given says it is meant.
TEST(FabryPerot, SidebandsOfEachOrderKeptAreTheAirySums) {
  const double fm = 9.1e6, gamma = 0.3, lambda = 1.064e-6, k = 2 * M_PI / lambda;
  auto closed = [&](const Cavity& c, int order, double offset) {
    const double side = std::remainder(2 * c.L * 2 * M_PI * fm / kC, 2 * M_PI);
    std::map<int, C> r;
    double refl = 0;
    for (int m = -order; m <= order; ++m) {
      const double a =
          std::cyl_bessel_j(static_cast<double>(std::abs(m)), gamma) * (m < 0 && m % 2 ? -1 : 1);
      const double phi = 2 * offset * (k + m * 2 * M_PI * fm / kC) + m * side;
      r[m] = c.Reflected(phi, a);
      refl += std::norm(r[m]);
    }
    C beat = 0;
    for (int m = -order; m < order; ++m) beat += r[m + 1] * std::conj(r[m]);
    return std::pair{refl, 2.0 * beat};
  };
  for (const double length : {3994.5, 10.0}) {
    Cavity c;
    c.L = length;
    c.T1 = 0.03;
    for (const int order : {1, 2, 3}) {
      SCOPED_TRACE(fmt::format("{} m, order {}", length, order));
      auto params = [&](double offset) {
        auto p = c.Params(offset);
        p["f_mod"] = fmt::format("{}", fm);
        p["mod_depth"] = fmt::format("{}", gamma);
        p["order"] = fmt::format("{}", order);
        return p;
      };
      const double d = 1e-13, offset = 3e-12;
      const long steps = 6000;  // 280 storage times of the arm
      const auto y = Steady(params(offset), 16384, steps);
      const auto [refl, beat] = closed(c, order, offset);
      EXPECT_NEAR(y[2], refl, 1e-9 * refl);
      EXPECT_NEAR(y[3], beat.real(), 1e-9 * std::abs(beat));
      EXPECT_NEAR(y[4], beat.imag(), 1e-9 * std::abs(beat));
      const auto yp = Steady(params(d), 16384, steps), ym = Steady(params(-d), 16384, steps);
      const C slope = (closed(c, order, d).second - closed(c, order, -d).second) / (2 * d);
      EXPECT_NEAR((yp[3] - ym[3]) / (2 * d), slope.real(), 1e-5 * std::abs(slope));
      EXPECT_NEAR((yp[4] - ym[4]) / (2 * d), slope.imag(), 1e-5 * std::abs(slope));
      if (length > 100 && order == 2) {
        const C first = (closed(c, 1, d).second - closed(c, 1, -d).second) / (2 * d);
        EXPECT_NEAR(std::abs(slope) / std::abs(first) - 1, -0.0035, 0.0005);
      }
      ModelOptions o;
      o.need_duration = false;
      const Model m = BuildXml(fmt::format(R"(<diagram name="fp" rate="16384">
      <block name="fp" type="FabryPerot"><param name="length" value="{}"/>
        <param name="T_in" value="0.03"/><param name="T_end" value="5e-6"/>
        <param name="f_mod" value="{}"/><param name="mod_depth" value="{}"/>
        <param name="order" value="{}"/></block>
      </diagram>)",
                                           length, fm, gamma, order),
                               o);
      const auto h =
          FrequencyResponse(m, m.FindInputs("fp.x_end"), *m.FindOutput("fp.pdh_Q"), {1e-3});
      EXPECT_NEAR(h[0].real(), slope.imag(), 1e-5 * std::abs(slope));
      for (const Warning& w : m.warnings)
        EXPECT_EQ(w.message.find("sidebands"), std::string::npos) << w.message;
    }
  }
  ModelOptions o;
  o.need_duration = false;
  const std::string xml = R"(<diagram name="fp" rate="16384">
      <block name="fp" type="FabryPerot"><param name="length" value="3994.5"/>
        <param name="T_in" value="0.03"/><param name="T_end" value="5e-6"/>
        <param name="f_mod" value="9.1e6"/>
        <param name="mod_depth" value="0.3"/>ORDER</block>
      </diagram>)";
  auto with = [&](const std::string& order) {
    std::string text = xml;
    text.replace(text.find("ORDER"), 5, order);
    std::vector<std::string> said;
    for (const Warning& w : BuildXml(text, o).warnings)
      if (w.message.find("sidebands") != std::string::npos) said.push_back(WarningText(w));
    return said;
  };
  const auto w = with("");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find(":5: warning: the sidebands of order 2 (0.00025 of the power) resonate "
                      "in the cavity (2·f_mod is 485.002 free spectral ranges"),
            std::string::npos)
      << w[0];
  EXPECT_TRUE(with(R"(<param name="order" value="1"/>)").empty());
  EXPECT_TRUE(with(R"(<param name="order" value="2"/>)").empty());
}

}  // namespace e2e::test
