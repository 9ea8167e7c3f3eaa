// Optical networks built from components (engine/model/Optics.h,
// primitives/{Laser,Modulator,Mirror,BeamSplitter,Space,Photodiode}.cc):
// against FabryPerot, which is checked against the exact recursion
// (FabryPerotTest.cc), and against closed forms written here from the
// physics.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <string>

#include "engine/analysis/Budget.h"
#include "engine/analysis/Linearize.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

constexpr double kC = 299792458.0;
using C = std::complex<double>;

std::string Block(const std::string& name, const std::string& type,
                  const std::map<std::string, std::string>& params = {}) {
  std::string s = fmt::format("  <block name=\"{}\" type=\"{}\">", name, type);
  for (const auto& [k, v] : params) s += fmt::format("<param name=\"{}\" value=\"{}\"/>", k, v);
  return s + "</block>\n";
}
std::string Link(const std::string& a, const std::string& b) {
  return fmt::format("  <connect from=\"{}\" to=\"{}\"/>\n", a, b);
}
std::string Num(double v) { return fmt::format("{:.17g}", v); }

// A 4 km arm made of Laser–Modulator–Photodiode–Mirror–Photodiode–Space–
// Mirror–Photodiode beside a FabryPerot of the same numbers, both driven by
// the same signals: the end mirror's position and the laser's frequency.
std::string ArmBesideFabryPerot(double length, double rate, const std::string& drives,
                                double offset = 0) {
  const std::string fm = "9e6", depth = "0.3", tin = "0.014", tend = "5e-6";
  std::string s = fmt::format("<diagram name=\"arm\" rate=\"{}\" duration=\"0.01\">\n", Num(rate));
  s += Block("laser", "Laser") +
       Block("eom", "Modulator", {{"f_mod", fm}, {"depth", depth}, {"order", "1"}}) +
       Block("refl", "Photodiode", {{"f_demod", fm}, {"phase", "-90"}}) +
       Block("itm", "Mirror", {{"T", tin}}) + Block("circ", "Photodiode") +
       Block("arm", "Space", {{"length", Num(length)}}) +
       Block("etm", "Mirror", {{"T", tend}, {"offset", Num(offset)}}) +
       Block("trans", "Photodiode") +
       Block("fp", "FabryPerot",
             {{"length", Num(length)},
              {"T_in", tin},
              {"T_end", tend},
              {"f_mod", fm},
              {"mod_depth", depth},
              {"demod_phase", "-90"},
              {"offset", Num(offset)}});
  s += Link("laser.out", "eom.in") + Link("eom.out", "refl.out") + Link("refl.in", "itm.back") +
       Link("itm.front", "circ.in") + Link("circ.out", "arm.a") + Link("arm.b", "etm.front") +
       Link("etm.back", "trans.in");
  s += drives;
  const char* probes[][2] = {
      {"a_circ", "circ.P"},      {"b_circ", "fp.P_circ"}, {"a_trans", "trans.P"},
      {"b_trans", "fp.P_trans"}, {"a_refl", "refl.P"},    {"b_refl", "fp.P_refl"},
      {"a_I", "refl.I"},         {"b_I", "fp.pdh_I"},     {"a_Q", "refl.Q"},
      {"b_Q", "fp.pdh_Q"},       {"a_F", "etm.F"},        {"b_F", "fp.F_end"}};
  for (auto& p : probes) s += fmt::format("  <probe name=\"{}\" signal=\"{}\"/>\n", p[0], p[1]);
  return s + "</diagram>\n";
}

ModelOptions Steps(long steps, double rate) {
  ModelOptions o;
  o.duration = steps / rate;
  return o;
}

}  // namespace

// The sweep of FabryPerotTest's hardest case (the 4 km arm at 32 µm/s, the
// line crossed in two thirds of a step) with the laser's frequency swinging
// too: every output of the cavity made of components equals FabryPerot's.
TEST(Optics, ACavityOfComponentsIsFabryPerotInASweep) {
  for (const double rate : {16384.0, 65536.0}) {
    const double v = 32e-6, x0 = 1e-8;
    const std::string drives = Block("drive", "Ramp",
                                     {{"from", Num(-x0)},
                                      {"to", Num(x0)},
                                      {"start", "0.001"},
                                      {"duration", Num(2 * x0 / v)}}) +
                               Block("swing", "Sine", {{"amplitude", "30"}, {"frequency", "700"}}) +
                               Link("drive.out", "etm.x") + Link("drive.out", "fp.x_end") +
                               Link("swing.out", "laser.dnu") + Link("swing.out", "fp.dnu");
    Model m = BuildXml(ArmBesideFabryPerot(3994.5, rate, drives), Steps(long(0.004 * rate), rate));
    const auto y = RunProbes(m);
    for (const char* q : {"circ", "trans", "refl", "I", "Q", "F"}) {
      const auto& a = y.at(std::string("a_") + q);
      const auto& b = y.at(std::string("b_") + q);
      double worst = 0, peak = 0;
      for (size_t k = 0; k < a.size(); ++k)
        worst = std::max(worst, std::abs(a[k] - b[k])), peak = std::max(peak, std::abs(b[k]));
      EXPECT_GT(peak, 0) << q;
      EXPECT_LT(worst, 1e-9 * peak) << q << " at " << rate << " Hz: " << worst / peak;
    }
  }
}

// tf of the cavity made of components equals FabryPerot's exact response up
// to Nyquist: the mirrors' positions (the input mirror's x is along its own
// normal, −x_in) and the laser's frequency, to the PDH signal, the powers
// and the forces (the input mirror's F along its normal, −F_in).
TEST(Optics, ACavityOfComponentsIsFabryPerotInTf) {
  ModelOptions o;
  o.need_duration = false;
  // Detuned by a tenth of the line width, so that the powers move to first order.
  const Model m = BuildXml(ArmBesideFabryPerot(3994.5, 16384, "", 1.2e-10), o);
  const std::vector<double> f = {0.1, 1, 10, 91, 300, 1000, 3000, 6000, 8000, 8191.9};
  struct Pair {
    const char *net_in, *fp_in, *net_out, *fp_out;
    double sign;
  };
  for (const Pair& p : {Pair{"etm.x", "fp.x_end", "refl.I", "fp.pdh_I", 1},
                        Pair{"itm.x", "fp.x_in", "refl.I", "fp.pdh_I", -1},
                        Pair{"laser.dnu", "fp.dnu", "refl.I", "fp.pdh_I", 1},
                        Pair{"laser.dnu", "fp.dnu", "refl.Q", "fp.pdh_Q", 1},
                        Pair{"etm.x", "fp.x_end", "circ.P", "fp.P_circ", 1},
                        Pair{"etm.x", "fp.x_end", "refl.P", "fp.P_refl", 1},
                        Pair{"itm.x", "fp.x_in", "etm.F", "fp.F_end", -1},
                        Pair{"etm.x", "fp.x_end", "itm.F", "fp.F_in", -1}}) {
    SCOPED_TRACE(fmt::format("{} → {}", p.net_in, p.net_out));
    const auto a = FrequencyResponse(m, m.FindInputs(p.net_in), *m.FindOutput(p.net_out), f);
    const auto b = FrequencyResponse(m, m.FindInputs(p.fp_in), *m.FindOutput(p.fp_out), f);
    double peak = 0;
    for (const C& v : b) peak = std::max(peak, std::abs(v));
    ASSERT_GT(peak, 0);
    for (size_t i = 0; i < f.size(); ++i)
      EXPECT_LT(std::abs(a[i] - p.sign * b[i]), 1e-9 * peak) << f[i] << " Hz";
  }
}

// A loop shorter than the grid (10 m, or 57.65 m as a recycling cavity,
// at 16384 Hz) has its round trips summed over each sub-step: the light
// leaving the input mirror is FabryPerot's continuum to 1e-9 at every step,
// through the start and a sweep at 1 and 32 µm/s (57.65 m: to 5e-9, its
// 9 MHz sidebands being far from resonance, which the network takes as
// steady over a sub-step and FabryPerot steps by the principal power). The light read elsewhere
// differs by what FabryPerot leaves out there and the network does not: the
// half round trip to the end mirror, the round trip back (after the start's
// transient, at most 2e-2; docs/optics.md gives the figures).
TEST(Optics, AShortCavityOfComponentsIsFabryPerotsContinuum) {
  const double rate = 16384;
  for (const double length : {10.0, 57.65})
    for (const double v : {1e-6, 32e-6}) {
      const double x0 = 3e-9;
      const std::string drives = Block("drive", "Ramp",
                                       {{"from", Num(-x0)},
                                        {"to", Num(x0)},
                                        {"start", "0.001"},
                                        {"duration", Num(2 * x0 / v)}}) +
                                 Link("drive.out", "etm.x") + Link("drive.out", "fp.x_end");
      Model m =
          BuildXml(ArmBesideFabryPerot(length, rate, drives), Steps(long(0.004 * rate), rate));
      std::string network;
      for (const FlatBlock& fb : m.blocks)
        if (fb.type == "OpticalNetwork") network = fb.block->Describe();
      EXPECT_NE(network.find("1 loop shorter than the grid: 1 with its round trips summed"),
                std::string::npos)
          << network;
      const auto y = RunProbes(m);
      for (const char* q : {"circ", "trans", "refl", "I", "Q", "F"}) {
        const bool same = std::string(q) == "circ";
        const auto& a = y.at(std::string("a_") + q);
        const auto& b = y.at(std::string("b_") + q);
        double worst = 0, peak = 0;
        for (size_t k = 0; k < a.size(); ++k) {
          peak = std::max(peak, std::abs(b[k]));
          if (same || k >= 16) worst = std::max(worst, std::abs(a[k] - b[k]));
        }
        EXPECT_LT(worst, (same ? (length < 20 ? 1e-9 : 5e-9) : 2e-2) * peak)
            << q << ", " << length << " m at " << v << " m/s: " << worst / peak;
      }
    }
}

namespace {

// A Michelson with a Schnupp asymmetry: the beam splitter sends the light
// through to the X arm and reflects it to the Y arm; the dark port is back2.
struct Michelson {
  double lx = 5.05, ly = 4.95, power = 2, f_mod = 45e6, depth = 0.2, tmx = 1e-5, tmy = 2e-5,
         tbs = 0.5, dx = 1e-10, dy = -3e-11;
  double lambda = 1.064e-6;

  std::string Xml(const std::string& extra = "") const {
    std::string s = "<diagram name=\"mich\" rate=\"16384\" duration=\"0.01\">\n";
    s += Block("laser", "Laser", {{"power", Num(power)}}) +
         Block("eom", "Modulator", {{"f_mod", Num(f_mod)}, {"depth", Num(depth)}}) +
         Block("bs", "BeamSplitter", {{"T", Num(tbs)}}) +
         Block("sx", "Space", {{"length", Num(lx)}}) + Block("sy", "Space", {{"length", Num(ly)}}) +
         Block("mx", "Mirror", {{"T", Num(tmx)}, {"offset", Num(dx)}}) +
         Block("my", "Mirror", {{"T", Num(tmy)}, {"offset", Num(dy)}}) +
         Block("dark", "Photodiode", {{"f_demod", Num(f_mod)}, {"phase", "30"}}) +
         Block("dark2", "Photodiode", {{"f_demod", Num(2 * f_mod)}});
    s += Link("laser.out", "eom.in") + Link("eom.out", "bs.front1") + Link("bs.back1", "sx.a") +
         Link("sx.b", "mx.front") + Link("bs.front2", "sy.a") + Link("sy.b", "my.front") +
         Link("bs.back2", "dark.in") + Link("dark.out", "dark2.in");
    return s + extra + "</diagram>\n";
  }
  // The orders the modulator keeps at its default accuracy (1e-9).
  int Order() const {
    double kept = std::pow(std::cyl_bessel_j(0.0, depth), 2);
    int n = 1;
    for (;; ++n) {
      kept += 2 * std::pow(std::cyl_bessel_j(double(n), depth), 2);
      if (1 - kept <= 1e-9) return n;
    }
  }
  // The field at the dark port, component m (f = m·f_mod), with the mirrors
  // at xm (plus their offsets), written from the physics.
  C Dark(int m, double xmx, double xmy) const {
    const double j = std::cyl_bessel_j(double(std::abs(m)), depth) * (m < 0 && m % 2 ? -1 : 1);
    const double f = m * f_mod, k = 2 * M_PI * (kC / lambda + f) / kC;
    const double r = std::sqrt(1 - tbs), t = std::sqrt(tbs);
    // X: transmitted, reflected at mx, reflected on the back of the splitter (−r).
    const C ex = t * std::sqrt(1 - tmx) * -r * std::polar(1.0, -2 * k * (xmx + dx)) *
                 std::polar(1.0, -2 * M_PI * f * 2 * lx / kC);
    // Y: reflected on the front (+r), reflected at my, transmitted.
    const C ey = r * std::sqrt(1 - tmy) * t * std::polar(1.0, -2 * k * (xmy + dy)) *
                 std::polar(1.0, -2 * M_PI * f * 2 * ly / kC);
    return j * std::sqrt(power) * (ex + ey);
  }
  // P, and I + iQ at harmonic h with phase θ (rad).
  double Power(double xmx = 0, double xmy = 0) const {
    double p = 0;
    for (int m = -Order(); m <= Order(); ++m) p += std::norm(Dark(m, xmx, xmy));
    return p;
  }
  C Demod(int h, double theta, double xmx = 0, double xmy = 0) const {
    C z = 0;
    for (int m = -Order(); m <= Order(); ++m)
      if (std::abs(m - h) <= Order()) z += Dark(m, xmx, xmy) * std::conj(Dark(m - h, xmx, xmy));
    return 2.0 * z * std::polar(1.0, -theta);
  }
};

}  // namespace

// The static fields of the Michelson against the closed form: the dark
// port's power and its signals at f_mod and 2·f_mod.
TEST(Optics, MichelsonStaticFieldsAreTheClosedForm) {
  const Michelson mi;
  Model m =
      BuildXml(mi.Xml("  <probe name=\"P\" signal=\"dark.P\"/><probe name=\"I\" signal=\"dark.I\"/>"
                      "<probe name=\"Q\" signal=\"dark.Q\"/><probe name=\"I2\" signal=\"dark2.I\"/>"
                      "<probe name=\"Q2\" signal=\"dark2.Q\"/>\n"),
               Steps(3, 16384));
  const auto y = RunProbes(m);
  const double p = mi.Power();
  EXPECT_GT(p, 1e-6);
  EXPECT_LT(p, 1e-2 * mi.power);  // near the dark fringe
  EXPECT_NEAR(y.at("P").back() / p, 1, 1e-9);
  const C z = mi.Demod(1, 30 * M_PI / 180), z2 = mi.Demod(2, 0);
  const double scale = std::abs(z), scale2 = std::abs(z2);
  EXPECT_GT(scale, 1e-6);
  EXPECT_NEAR(y.at("I").back(), z.real(), 1e-9 * scale);
  EXPECT_NEAR(y.at("Q").back(), z.imag(), 1e-9 * scale);
  EXPECT_NEAR(y.at("I2").back(), z2.real(), 1e-9 * scale2);
  EXPECT_NEAR(y.at("Q2").back(), z2.imag(), 1e-9 * scale2);
}

// The Michelson of the box library is the same closed form: its defaults
// (1 W, 45 MHz of depth 0.3, 5.05 m and 4.95 m, mirrors of T = 1e-5), the
// end mirrors held off the dark fringe by constant positions.
TEST(Optics, MichelsonBoxIsTheClosedForm) {
  Michelson mi;
  mi.power = 1, mi.depth = 0.3, mi.tmx = mi.tmy = 1e-5, mi.dx = mi.dy = 0;
  const double xmx = 1e-10, xmy = -3e-11;
  Model m = BuildXml(
      "<diagram name=\"m\" rate=\"16384\" duration=\"0.001\">"
      "<include file=\"interferometers.xml\"/><block name=\"ifo\" type=\"Michelson\"/>" +
          Block("cx", "Constant", {{"value", Num(xmx)}}) +
          Block("cy", "Constant", {{"value", Num(xmy)}}) +
          Block("zero", "Constant", {{"value", "0"}}) + Link("cx.out", "ifo.x_mx") +
          Link("cy.out", "ifo.x_my") + Link("zero.out", "ifo.x_bs") + Link("zero.out", "ifo.dnu") +
          "<probe name=\"P\" signal=\"ifo.AS_DC\"/><probe name=\"I\" signal=\"ifo.AS_I\"/>"
          "<probe name=\"Q\" signal=\"ifo.AS_Q\"/></diagram>",
      Steps(3, 16384));
  const auto y = RunProbes(m);
  const double p = mi.Power(xmx, xmy);
  const C z = mi.Demod(1, 0, xmx, xmy);
  EXPECT_GT(p, 1e-6);
  EXPECT_NEAR(y.at("P").back() / p, 1, 1e-9);
  EXPECT_NEAR(y.at("I").back(), z.real(), 1e-9 * std::abs(z));
  EXPECT_NEAR(y.at("Q").back(), z.imag(), 1e-9 * std::abs(z));
}

// DARM (the arms' difference) to the dark port's signals: the static gain
// times the light's delay from the end mirror to the splitter, at every
// frequency up to Nyquist (tf); and in a run, the mirror moving linearly,
// the power at each step that of the mirror's position L/c earlier.
TEST(Optics, MichelsonDarmIsTheExactDelay) {
  const Michelson mi;
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(mi.Xml(), o);
  const double h = 1e-13;
  const C gain =
      (mi.Demod(1, 30 * M_PI / 180, h, 0) - mi.Demod(1, 30 * M_PI / 180, -h, 0)) / (2 * h);
  const double gain_p = (mi.Power(h, 0) - mi.Power(-h, 0)) / (2 * h);
  const std::vector<double> f = {0.1, 10, 1000, 4000, 8191.9};
  const auto hi = FrequencyResponse(m, m.FindInputs("mx.x"), *m.FindOutput("dark.I"), f);
  const auto hq = FrequencyResponse(m, m.FindInputs("mx.x"), *m.FindOutput("dark.Q"), f);
  const auto hp = FrequencyResponse(m, m.FindInputs("mx.x"), *m.FindOutput("dark.P"), f);
  for (size_t i = 0; i < f.size(); ++i) {
    const C delay = std::polar(1.0, -2 * M_PI * f[i] * mi.lx / kC);
    EXPECT_LT(std::abs(hi[i] - gain.real() * delay), 1e-6 * std::abs(gain)) << f[i];
    EXPECT_LT(std::abs(hq[i] - gain.imag() * delay), 1e-6 * std::abs(gain)) << f[i];
    EXPECT_LT(std::abs(hp[i] - gain_p * delay), 1e-6 * std::abs(gain_p)) << f[i];
  }
  // A run: mx moves at 2 µm/s through a quarter fringe.
  const double v = 2e-6, rate = 16384;
  Model r = BuildXml(
      mi.Xml(Block("ramp", "Ramp", {{"from", "0"}, {"to", Num(v * 0.1)}, {"duration", "0.1"}}) +
             Link("ramp.out", "mx.x") + "  <probe name=\"P\" signal=\"dark.P\"/>\n"),
      Steps(1000, rate));
  const auto y = RunProbes(r);
  double worst = 0;
  for (long k = 0; k < 1000; ++k) {
    const double t = k / rate - mi.lx / kC;
    worst = std::max(worst, std::abs(y.at("P")[k] - mi.Power(v * std::max(t, 0.0), 0)));
  }
  EXPECT_LT(worst, 1e-9 * mi.power) << worst;
}

// The modulator keeps the orders its accuracy asks for: the power after it
// is P·(J0² + 2·Σ J_m²), at least P·(1 − accuracy).
TEST(Optics, ModulatorKeepsTheOrdersItsAccuracyNeeds) {
  for (const double depth : {0.1, 0.3, 1.5}) {
    for (const double accuracy : {1e-3, 1e-9}) {
      const std::string xml =
          "<diagram name=\"m\" rate=\"1000\">" + Block("laser", "Laser", {{"power", "3"}}) +
          Block("eom", "Modulator",
                {{"f_mod", "1e6"}, {"depth", Num(depth)}, {"accuracy", Num(accuracy)}}) +
          Block("pd", "Photodiode") + Link("laser.out", "eom.in") + Link("eom.out", "pd.in") +
          "<probe name=\"P\" signal=\"pd.P\"/></diagram>";
      Model m = BuildXml(xml, Steps(2, 1000));
      const double p = RunProbes(m).at("P").back();
      double kept = std::pow(std::cyl_bessel_j(0.0, depth), 2);
      int n = 1;
      for (;; ++n) {
        kept += 2 * std::pow(std::cyl_bessel_j(double(n), depth), 2);
        if (1 - kept <= accuracy) break;
      }
      EXPECT_NEAR(p, 3 * kept, 1e-12) << depth << " " << accuracy;
      EXPECT_GE(p, 3 * (1 - accuracy));
      EXPECT_NE(m.blocks.back().block->Describe().find(fmt::format("{} frequencies", 2 * n + 1)),
                std::string::npos)
          << m.blocks.back().block->Describe();
    }
  }
}

// Two modulators in series (9 MHz of depth 0.3, 40 MHz of depth 0.2, each
// to second order: 25 frequencies m·f1 + n·f2 of amplitude J_m(Γ1)·J_n(Γ2))
// on a 10 m cavity (FSR 15 MHz) whose end mirror is 0.5 nm off the
// carrier's resonance (a tenth of the line): the reflected light's power
// and its beats at f1, f2, f2 − f1, 2·f1 and f1 + f2 are the sums over the
// components of the cavity's static reflectivity, to 1e-9.
TEST(Optics, TwoModulatorsBeatAsTheirSidebandsProducts) {
  const double f1 = 9e6, f2 = 40e6, g1 = 0.3, g2 = 0.2, length = 10, t1 = 0.05, t2 = 0.01;
  const double phase = 20, offset = 5e-10;  // deg, m
  std::string xml =
      "<diagram name=\"m\" rate=\"16384\">" + Block("laser", "Laser") +
      Block("e1", "Modulator", {{"f_mod", Num(f1)}, {"depth", Num(g1)}, {"order", "2"}}) +
      Block("e2", "Modulator", {{"f_mod", Num(f2)}, {"depth", Num(g2)}, {"order", "2"}}) +
      Block("p0", "Photodiode") + Block("itm", "Mirror", {{"T", Num(t1)}}) +
      Block("arm", "Space", {{"length", Num(length)}}) +
      Block("etm", "Mirror", {{"T", Num(t2)}, {"offset", Num(offset)}}) +
      Link("laser.out", "e1.in") + Link("e1.out", "e2.in");
  const std::vector<double> demods{f1, f2, f2 - f1, 2 * f1, f1 + f2};
  std::string chain = "e2.out";
  for (size_t q = 0; q < demods.size(); ++q) {
    const std::string pd = fmt::format("pd{}", q);
    xml += Block(pd, "Photodiode", {{"f_demod", Num(demods[q])}, {"phase", Num(phase)}}) +
           Link(chain, pd + ".out") +
           fmt::format(
               "<probe name=\"I{0}\" signal=\"pd{0}.I\"/>"
               "<probe name=\"Q{0}\" signal=\"pd{0}.Q\"/>",
               q);
    chain = pd + ".in";
  }
  xml += Link(chain, "p0.out") + Link("p0.in", "itm.back") + Link("itm.front", "arm.a") +
         Link("arm.b", "etm.front") + "<probe name=\"P\" signal=\"pd0.P\"/></diagram>";
  Model m = BuildXml(xml, Steps(3, 16384));
  const auto y = RunProbes(m);
  EXPECT_NE(m.blocks.back().block->Describe().find("25 frequencies"), std::string::npos)
      << m.blocks.back().block->Describe();
  // The reflected components: −r1·a + t1²·r2·e^{−iφ}·a/(1 − r1·r2·e^{−iφ}),
  // φ = 4π·f·L/c (the carrier's round trip a whole number of turns) plus
  // 2·k·offset, k = 2π·(ν0 + f)/c.
  const double r1 = std::sqrt(1 - t1), r2 = std::sqrt(1 - t2);
  std::vector<std::pair<double, C>> e;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) {
      const double f = a * f1 + b * f2;
      const double k = 2 * M_PI * (kC / 1064e-9 + f) / kC;
      const C turn = std::polar(1.0, -4 * M_PI * f * length / kC - 2 * k * offset);
      const C amp = std::cyl_bessel_j(std::abs(a), g1) * (a < 0 && a % 2 ? -1.0 : 1.0) *
                    std::cyl_bessel_j(std::abs(b), g2) * (b < 0 && b % 2 ? -1.0 : 1.0);
      e.push_back({f, amp * (-r1 + t1 * r2 * turn / (1.0 - r1 * r2 * turn))});
    }
  double p = 0;
  for (const auto& [f, v] : e) p += std::norm(v);
  EXPECT_NEAR(y.at("P").back(), p, 1e-9 * p);
  for (size_t q = 0; q < demods.size(); ++q) {
    C z = 0;
    double scale = 0;
    for (const auto& [fj, vj] : e)
      for (const auto& [fk, vk] : e)
        if (std::fabs(fj - fk - demods[q]) < 1) {
          z += 2.0 * vj * std::conj(vk);
          scale += 2 * std::abs(vj) * std::abs(vk);
        }
    z *= std::polar(1.0, -phase * M_PI / 180);
    ASSERT_GT(std::abs(z), 1e-3 * scale) << demods[q];  // a beat, not a cancellation
    EXPECT_NEAR(y.at(fmt::format("I{}", q)).back(), z.real(), 1e-9 * scale) << demods[q];
    EXPECT_NEAR(y.at(fmt::format("Q{}", q)).back(), z.imag(), 1e-9 * scale) << demods[q];
  }
}

// Radiation pressure on a lone mirror: a beam of P on the front of a mirror
// of T and loss pushes it with (2 − 2T − loss)·P/c... the light transmitted
// goes on along +x; a beam on the back pushes it the other way.
TEST(Optics, RadiationPressureIsTheMomentumBalance) {
  const double p = 5, t = 0.2, loss = 0.1;
  for (const bool back : {false, true}) {
    const std::string xml =
        "<diagram name=\"m\" rate=\"1000\">" + Block("laser", "Laser", {{"power", Num(p)}}) +
        Block("s", "Space", {{"length", "3"}}) +
        Block("m", "Mirror", {{"T", Num(t)}, {"loss", Num(loss)}}) + Link("laser.out", "s.a") +
        Link("s.b", back ? "m.back" : "m.front") + "<probe name=\"F\" signal=\"m.F\"/></diagram>";
    Model m = BuildXml(xml, Steps(2, 1000));
    const double f = RunProbes(m).at("F").back();
    EXPECT_NEAR(f / ((back ? -1 : 1) * (2 - 2 * t - loss) * p / kC), 1, 1e-12) << back;
  }
}

// Shot noise (Photodiode shot_noise="1"): white, of one-sided density
// 2·h·ν·P on P and 4·h·ν·P on I and on Q, the three independent — measured
// over 65536 steps (each standard deviation to 2%, its estimate's error
// 0.3%), and `budget` gives each density exactly. Without it, P is exact.
TEST(Optics, ShotNoiseIsTheLightsQuantumNoise) {
  const double rate = 16384, hnu = 6.62607015e-34 * kC / 1064e-9;
  for (const char* shot : {"0", "1"}) {
    const std::string xml =
        "<diagram name=\"s\" rate=\"16384\">" + Block("laser", "Laser", {{"power", "2"}}) +
        Block("eom", "Modulator", {{"f_mod", "9e6"}, {"depth", "0.3"}, {"order", "1"}}) +
        Block("pd", "Photodiode", {{"f_demod", "9e6"}, {"shot_noise", shot}}) +
        Link("laser.out", "eom.in") + Link("eom.out", "pd.in") +
        "<probe name=\"P\" signal=\"pd.P\"/><probe name=\"I\" signal=\"pd.I\"/>"
        "<probe name=\"Q\" signal=\"pd.Q\"/></diagram>";
    Model m = BuildXml(xml, Steps(65536, rate));
    const auto runs = RunProbes(m);
    const auto &p = runs.at("P"), &i = runs.at("I"), &q = runs.at("Q");
    const double mean = 2 * (std::pow(std::cyl_bessel_j(0.0, 0.3), 2) +
                             2 * std::pow(std::cyl_bessel_j(1.0, 0.3), 2));
    auto stats = [](const std::vector<double>& a, const std::vector<double>& b) {
      double ma = 0, mb = 0, ab = 0, aa = 0, bb = 0;
      for (size_t k = 0; k < a.size(); ++k) ma += a[k] / a.size(), mb += b[k] / b.size();
      for (size_t k = 0; k < a.size(); ++k)
        ab += (a[k] - ma) * (b[k] - mb), aa += (a[k] - ma) * (a[k] - ma),
            bb += (b[k] - mb) * (b[k] - mb);
      return std::array<double, 3>{std::sqrt(aa / a.size()), ab / std::sqrt(aa * bb), ma};
    };
    if (std::string(shot) == "0") {
      for (double v : p) ASSERT_NEAR(v, mean, 1e-12);
      for (double v : i) ASSERT_EQ(v, 0.0);
      continue;
    }
    ASSERT_EQ(p.size(), 65536u);
    const auto [sp, rpi, mp] = stats(p, i);
    const auto [si, riq, mi] = stats(i, q);
    const auto [sq, rqp, mq] = stats(q, p);
    EXPECT_NEAR(sp / std::sqrt(hnu * mean * rate), 1, 0.02);
    EXPECT_NEAR(si / std::sqrt(2 * hnu * mean * rate), 1, 0.02);
    EXPECT_NEAR(sq / std::sqrt(2 * hnu * mean * rate), 1, 0.02);
    for (double r : {rpi, riq, rqp}) EXPECT_LT(std::fabs(r), 0.02);  // 5σ of 65536 samples
    EXPECT_NEAR(mp, mean, 5 * sp / 256);
    EXPECT_NEAR(mi, 0, 5 * si / 256);
    EXPECT_NEAR(mq, 0, 5 * sq / 256);
    for (const auto& [out, density] : std::vector<std::pair<std::string, double>>{
             {"pd.P", 2 * hnu * mean}, {"pd.I", 4 * hnu * mean}, {"pd.Q", 4 * hnu * mean}}) {
      const NoiseBudgetResult b = NoiseBudget(m, *m.FindAnyOutput(out), {1.0, 100.0, 5000.0});
      for (double v : b.total) EXPECT_NEAR(v / std::sqrt(density), 1, 1e-9) << out;
    }
  }
}

// Diagrams the network cannot be made of are refused at their line.
TEST(Optics, BadNetworksAreRefusedAtTheirLine) {
  struct Case {
    std::string body, message;
  };
  const std::string laser = Block("laser", "Laser"), mirror = Block("m", "Mirror", {{"T", "0.1"}});
  for (const Case& c : std::vector<Case>{
           {mirror, "no Laser lights m"},
           {laser + Block("l2", "Laser") + Block("bs", "BeamSplitter") +
                Link("laser.out", "bs.front1") + Link("l2.out", "bs.front2"),
            "a second Laser"},
           {laser + mirror + Block("m2", "Mirror", {{"T", "0.1"}}) + Link("laser.out", "m.back") +
                Link("m.front", "m2.front"),
            "a loop of light with no Space on it"},
           {laser + mirror + Block("g", "Gain", {{"k", "1"}}) + Link("laser.out", "m.back") +
                Link("m.front", "g.in"),
            "light connects only to another optical port"},
           {laser + mirror + Block("m2", "Mirror", {{"T", "0.1"}}) + Link("laser.out", "m.back") +
                Link("laser.out", "m2.back"),
            "is connected twice"},
           {laser + Block("pd", "Photodiode", {{"f_demod", "1e6"}}) + Link("laser.out", "pd.in"),
            "is no difference of the light's frequencies"},
           {laser + Block("pd", "Photodiode") + Link("laser.out", "pd.out"), "receives no light"},
           {laser + Block("s", "Space", {{"length", "0"}}) + Link("laser.out", "s.a"),
            "length is 0, outside its range (0, inf)"},
           {laser + Block("m3", "Mirror", {{"T", "0.7"}, {"loss", "0.4"}}) +
                Link("laser.out", "m3.back"),
            "T + loss must be at most 1"},
           {laser + Block("e", "Modulator", {{"f_mod", "1e6"}, {"depth", "0"}}) +
                Link("laser.out", "e.in"),
            "depth is 0, outside its range (0, 20]"},
           {laser + Block("pd", "Photodiode", {{"shot_noise", "2"}}) + Link("laser.out", "pd.in"),
            "shot_noise is 2, outside its range [0, 1]"},
           {laser + Block("pd", "Photodiode", {{"shot_noise", "1"}}) +
                Block("z", "Constant", {{"value", "0"}}) + Link("laser.out", "pd.in") +
                Link("z.out", "pd.shot_P"),
            "carries the photodiode's own shot noise"},
       }) {
    try {
      BuildXml("<diagram name=\"d\" rate=\"1000\" duration=\"1\">\n" + c.body + "</diagram>\n");
      ADD_FAILURE() << "accepted: " << c.message;
    } catch (const DiagramError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_GT(e.where().line, 1) << what;
    }
  }
}

}  // namespace e2e::test

namespace e2e::test {

namespace {

// An independent frequency-domain solution of boxes/interferometers.xml's
// PRFPMI, written here from the physics at the level of beams (not paths):
// every port's leaving field, per frequency component, is a linear function
// of the fields entering the component's ports, (I − M(s))·E = source; the
// small-signal response to a mirror's motion is
// δE(s) = (I − M(s))⁻¹·(∂M/∂x)·E0, each space's delay e^{−sL/c} in M(s).
class PrfpmiSolution {
 public:
  PrfpmiSolution() {
    const double f_mod = 242.5 * kC / (2 * arm_);
    for (int m = -order_; m <= order_; ++m) freqs_.push_back(m * f_mod);
    f_mod_ = f_mod;
    // The components, their ports in the box's order of connection.
    laser_ = Port();
    eom_in_ = Port(), eom_out_ = Port();
    refl_in_ = Port(), refl_out_ = Port();
    prm_f_ = Port(), prm_b_ = Port();
    pop_in_ = Port(), pop_out_ = Port();
    prc_a_ = Port(), prc_b_ = Port();
    bs_f1_ = Port(), bs_f2_ = Port(), bs_b1_ = Port(), bs_b2_ = Port();
    sx_a_ = Port(), sx_b_ = Port(), sy_a_ = Port(), sy_b_ = Port();
    ix_f_ = Port(), ix_b_ = Port(), iy_f_ = Port(), iy_b_ = Port();
    ax_a_ = Port(), ax_b_ = Port(), ay_a_ = Port(), ay_b_ = Port();
    ex_f_ = Port(), ex_b_ = Port(), ey_f_ = Port(), ey_b_ = Port();
    as_in_ = Port(), trx_in_ = Port(), try_in_ = Port();
    for (auto [a, b] : {std::pair{laser_, eom_in_},
                        {eom_out_, refl_out_},
                        {refl_in_, prm_b_},
                        {prm_f_, pop_in_},
                        {pop_out_, prc_a_},
                        {prc_b_, bs_f1_},
                        {bs_b1_, sx_a_},
                        {sx_b_, ix_b_},
                        {ix_f_, ax_a_},
                        {ax_b_, ex_f_},
                        {ex_b_, trx_in_},
                        {bs_f2_, sy_a_},
                        {sy_b_, iy_b_},
                        {iy_f_, ay_a_},
                        {ay_b_, ey_f_},
                        {ey_b_, try_in_},
                        {bs_b2_, as_in_}})
      partner_[a] = b, partner_[b] = a;
  }

  enum Mirror { kPrm, kBs, kItmx, kItmy, kEtmx, kEtmy, kMirrors };

  // The fields leaving every port, at rest, and their response at s to the
  // displacement of mirror `moved` (or none: −1).
  Eigen::VectorXcd Solve(C s, int moved, Eigen::VectorXcd* e0) const {
    const int n = ports_ * F();
    Eigen::MatrixXcd m = Eigen::MatrixXcd::Zero(n, n), dm = Eigen::MatrixXcd::Zero(n, n);
    Eigen::VectorXcd src = Eigen::VectorXcd::Zero(n);
    src[Row(laser_, order_)] = std::sqrt(power_);
    for (int j = 0; j < F(); ++j) {
      const double k = 2 * M_PI * (kC / 1.064e-6 + freqs_[j]) / kC;
      auto add = [&](int out, int in, C c, int mirror = -1, double lever = 0) {
        const int q = partner_.count(in) ? partner_.at(in) : -1;
        if (q < 0) return;
        m(Row(out, j), Row(q, j)) += c;
        if (mirror == moved && mirror >= 0) dm(Row(out, j), Row(q, j)) += C(0, -k * lever) * c;
      };
      auto space = [&](int a, int b, double len) {
        const C d = std::polar(1.0, -2 * M_PI * freqs_[j] * len / kC) * std::exp(-s * len / kC);
        add(a, b, d), add(b, a, d);
      };
      auto mirror = [&](int f, int b, double t, double loss, double offset, int id) {
        const double r = std::sqrt(1 - t - loss), tt = std::sqrt(t);
        add(f, f, r * std::polar(1.0, -2 * k * offset), id, 2);
        add(b, b, -r * std::polar(1.0, 2 * k * offset), id, -2);
        add(f, b, tt), add(b, f, tt);
      };
      mirror(prm_f_, prm_b_, 0.03, 0, 0, kPrm);
      mirror(ix_f_, ix_b_, 0.014, 3e-5, 0, kItmx);
      mirror(iy_f_, iy_b_, 0.014, 3e-5, 0, kItmy);
      mirror(ex_f_, ex_b_, 5e-6, 3e-5, darm_offset_, kEtmx);
      mirror(ey_f_, ey_b_, 5e-6, 3e-5, -darm_offset_, kEtmy);
      const double r = std::sqrt(0.5), t = std::sqrt(0.5), c45 = std::cos(M_PI / 4);
      add(bs_f1_, bs_f2_, r, kBs, 2 * c45), add(bs_f2_, bs_f1_, r, kBs, 2 * c45);
      add(bs_b1_, bs_b2_, -r, kBs, -2 * c45), add(bs_b2_, bs_b1_, -r, kBs, -2 * c45);
      add(bs_f1_, bs_b1_, t), add(bs_b1_, bs_f1_, t), add(bs_f2_, bs_b2_, t),
          add(bs_b2_, bs_f2_, t);
      space(prc_a_, prc_b_, 52.8), space(sx_a_, sx_b_, 4.89), space(sy_a_, sy_b_, 4.81);
      space(ax_a_, ax_b_, arm_), space(ay_a_, ay_b_, arm_);
      for (auto [a, b] : {std::pair{refl_in_, refl_out_}, {pop_in_, pop_out_}})
        add(a, b, 1.0), add(b, a, 1.0);
      add(eom_in_, eom_out_, 1.0);
      // The modulator: component m feeds m + q with J_q(Γ).
      for (int q = -order_; q <= order_; ++q) {
        const int to = j + q;
        if (to < 0 || to >= F()) continue;
        const double jq =
            std::cyl_bessel_j(double(std::abs(q)), depth_) * (q < 0 && q % 2 ? -1 : 1);
        const int in = partner_.at(eom_in_);
        m(Row(eom_out_, to), Row(in, j)) += jq;
      }
    }
    const Eigen::MatrixXcd a = Eigen::MatrixXcd::Identity(n, n) - m;
    if (s == C(0))
      *e0 = a.partialPivLu().solve(src);
    else
      Solve(0, -1, e0);  // the fields at rest
    if (moved < 0) return *e0;
    return a.partialPivLu().solve(dm * *e0);
  }

  // The field entering a port (the partner's leaving field), component j.
  C In(const Eigen::VectorXcd& e, int port, int j) const { return e[Row(partner_.at(port), j)]; }
  double Power(const Eigen::VectorXcd& e, int port) const {
    double p = 0;
    for (int j = 0; j < F(); ++j) p += std::norm(In(e, port, j));
    return p;
  }
  // Z = 2·Σ E_j·Ē_k over f_j − f_k = f_mod (phase 0): I + iQ.
  C Beat(const Eigen::VectorXcd& e, int port) const {
    C z = 0;
    for (int j = 1; j < F(); ++j) z += In(e, port, j) * std::conj(In(e, port, j - 1));
    return 2.0 * z;
  }
  // δP(s), δZ(s) and conj(δZ(s̄)) from the responses at s and s̄.
  C DeltaPower(const Eigen::VectorXcd& e, const Eigen::VectorXcd& ds, const Eigen::VectorXcd& dc,
               int port) const {
    C v = 0;
    for (int j = 0; j < F(); ++j)
      v +=
          std::conj(In(e, port, j)) * In(ds, port, j) + In(e, port, j) * std::conj(In(dc, port, j));
    return v;
  }
  C DeltaI(const Eigen::VectorXcd& e, const Eigen::VectorXcd& ds, const Eigen::VectorXcd& dc,
           int port, bool q) const {
    C dz = 0, dzc = 0;
    for (int j = 1; j < F(); ++j) {
      dz += In(ds, port, j) * std::conj(In(e, port, j - 1)) +
            In(e, port, j) * std::conj(In(dc, port, j - 1));
      dzc += std::conj(In(dc, port, j)) * In(e, port, j - 1) +
             std::conj(In(e, port, j)) * In(ds, port, j - 1);
    }
    return q ? (dz - dzc) / C(0, 1) : dz + dzc;  // 2·Re and 2·Im, Z = 2·Σ
  }

  int refl_in_, pop_in_, as_in_, trx_in_, try_in_;
  int prm_f_, prm_b_, bs_f1_, bs_f2_, bs_b1_, bs_b2_, ix_f_, ix_b_, iy_f_, iy_b_, ex_f_, ex_b_,
      ey_f_, ey_b_;

 private:
  int Port() { return ports_++; }
  int F() const { return static_cast<int>(freqs_.size()); }
  int Row(int port, int j) const { return port * F() + j; }

  double arm_ = 3994.5, power_ = 1, depth_ = 0.3, darm_offset_ = 1e-11, f_mod_ = 0;
  int order_ = 2;  // what accuracy 1e-6 keeps at Γ = 0.3
  std::vector<double> freqs_;
  int ports_ = 0;
  int laser_, eom_in_, eom_out_, refl_out_, pop_out_, prc_a_, prc_b_, sx_a_, sx_b_, sy_a_, sy_b_,
      ax_a_, ax_b_, ay_a_, ay_b_;
  std::map<int, int> partner_;
};

const char* kPrfpmi = R"(<diagram name="p" rate="16384" duration="0.001">
  <include file="interferometers.xml"/>
  <block name="ifo" type="PRFPMI"/>
</diagram>)";

}  // namespace

// The PRFPMI's static powers, RF signals and forces: the network's run
// against the beam-level solution, to 1e-9.
TEST(Optics, PrfpmiStaticFieldsAreTheFrequencyDomainSolution) {
  const PrfpmiSolution sol;
  Eigen::VectorXcd e;
  sol.Solve(0, -1, &e);
  Model m = BuildXml(kPrfpmi, Steps(3, 16384));
  const std::vector<std::string> names = {"REFL_DC", "POP_DC", "AS_DC", "TRX",    "TRY",
                                          "REFL_I",  "REFL_Q", "POP_I", "POP_Q",  "AS_I",
                                          "AS_Q",    "F_prm",  "F_bs",  "F_itmx", "F_etmx"};
  for (const std::string& n : names) AddProbes(m, {"ifo." + n});
  const auto y = RunProbes(m);
  auto force = [&](const std::vector<int>& front, const std::vector<int>& back, double along) {
    double f = 0;
    for (int p : front)
      f += sol.Power(e, p) + [&] {
        double t = 0;
        for (int j = 0; j < 5; ++j) t += std::norm(e[p * 5 + j]);
        return t;
      }();
    for (int p : back)
      f -= sol.Power(e, p) + [&] {
        double t = 0;
        for (int j = 0; j < 5; ++j) t += std::norm(e[p * 5 + j]);
        return t;
      }();
    return along * f / kC;
  };
  const std::map<std::string, double> expected = {
      {"REFL_DC", sol.Power(e, sol.refl_in_)},
      {"POP_DC", sol.Power(e, sol.pop_in_)},
      {"AS_DC", sol.Power(e, sol.as_in_)},
      {"TRX", sol.Power(e, sol.trx_in_)},
      {"TRY", sol.Power(e, sol.try_in_)},
      {"REFL_I", sol.Beat(e, sol.refl_in_).real()},
      {"REFL_Q", sol.Beat(e, sol.refl_in_).imag()},
      {"POP_I", sol.Beat(e, sol.pop_in_).real()},
      {"POP_Q", sol.Beat(e, sol.pop_in_).imag()},
      {"AS_I", sol.Beat(e, sol.as_in_).real()},
      {"AS_Q", sol.Beat(e, sol.as_in_).imag()},
      {"F_prm", force({sol.prm_f_}, {sol.prm_b_}, 1)},
      {"F_bs", force({sol.bs_f1_, sol.bs_f2_}, {sol.bs_b1_, sol.bs_b2_}, std::cos(M_PI / 4))},
      {"F_itmx", force({sol.ix_f_}, {sol.ix_b_}, 1)},
      {"F_etmx", force({sol.ex_f_}, {sol.ex_b_}, 1)}};
  // A recycling gain near 50, some 6.6 kW in each arm: the design works.
  EXPECT_GT(expected.at("POP_DC"), 40);
  // docs/optics.md's numbers: the carrier's recycling gain (its power at the
  // pick-off over the carrier's share J0(0.3)² of the laser's 1 W) and
  // POP_DC / P, the sidebands with it.
  const double j0 = std::cyl_bessel_j(0.0, 0.3);
  EXPECT_NEAR(std::norm(sol.In(e, sol.pop_in_, 2)) / (j0 * j0), 49.12, 0.01);
  EXPECT_NEAR(expected.at("POP_DC"), 52.6, 0.05);
  EXPECT_GT(expected.at("TRX") / 5e-6, 5000);
  // An RF signal is a sum of beats that nearly cancel (POP_Q: 1e-3 W of
  // terms of 10 W): its precision is that of the terms, 2·Σ|E_j|·|E_{j−1}|.
  auto terms = [&](int port) {
    double t = 0;
    for (int j = 1; j < 5; ++j)
      t += 2 * std::abs(sol.In(e, port, j)) * std::abs(sol.In(e, port, j - 1));
    return t;
  };
  const std::map<std::string, int> rf_port = {
      {"REFL", sol.refl_in_}, {"POP", sol.pop_in_}, {"AS", sol.as_in_}};
  for (const std::string& n : names) {
    const double want = expected.at(n), got = y.at("ifo." + n).back();
    const bool rf = n.find("_I") != std::string::npos || n.find("_Q") != std::string::npos;
    const double scale = rf ? terms(rf_port.at(n.substr(0, n.find('_')))) : std::abs(want);
    EXPECT_NEAR(got, want, 1e-9 * scale) << n;
  }
}

// The optical gains of the length degrees of freedom (CARM, DARM, MICH,
// PRCL) in the RF and DC signals, and their responses up to Nyquist: the
// network's tf against the beam-level solution with every delay, to 1e-9
// of each signal's largest response (3e-9 at 0.1 Hz, below).
TEST(Optics, PrfpmiLengthSignalsAreTheFrequencyDomainSolution) {
  const PrfpmiSolution sol;
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(kPrfpmi, o);
  using M = PrfpmiSolution::Mirror;
  struct Dof {
    const char* name;
    std::vector<std::pair<M, double>> mirrors;
  };
  // Each arm lengthens by x_itm + x_etm; MICH by the splitter's Y path.
  const std::vector<Dof> dofs = {
      {"CARM", {{M::kEtmx, 0.5}, {M::kEtmy, 0.5}}},
      {"DARM", {{M::kEtmx, 1}, {M::kEtmy, -1}}},
      {"MICH", {{M::kItmx, 1}, {M::kItmy, -1}}},
      {"PRCL", {{M::kPrm, 1}}},
  };
  const char* inputs[] = {"ifo.x_prm",  "ifo.x_bs",   "ifo.x_itmx",
                          "ifo.x_itmy", "ifo.x_etmx", "ifo.x_etmy"};
  const std::vector<double> f = {0.1, 1, 10, 100, 1000, 4000, 8191.9};
  struct Out {
    const char* name;
    int what;  // 0 P, 1 I, 2 Q
    int port;
  };
  const std::vector<Out> outs = {{"ifo.REFL_I", 1, sol.refl_in_}, {"ifo.REFL_Q", 2, sol.refl_in_},
                                 {"ifo.POP_I", 1, sol.pop_in_},   {"ifo.POP_Q", 2, sol.pop_in_},
                                 {"ifo.AS_Q", 2, sol.as_in_},     {"ifo.AS_DC", 0, sol.as_in_},
                                 {"ifo.TRX", 0, sol.trx_in_}};
  // The solution's responses at s and s̄, per mirror and frequency.
  Eigen::VectorXcd e;
  sol.Solve(0, -1, &e);
  std::map<std::pair<int, size_t>, std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> responses;
  auto response = [&](int mirror,
                      size_t i) -> const std::pair<Eigen::VectorXcd, Eigen::VectorXcd>& {
    auto it = responses.find({mirror, i});
    if (it == responses.end()) {
      const C s(0, 2 * M_PI * f[i]);
      Eigen::VectorXcd rest;
      Eigen::VectorXcd up = sol.Solve(s, mirror, &rest),
                       down = sol.Solve(std::conj(s), mirror, &rest);
      it = responses.emplace(std::make_pair(mirror, i), std::make_pair(up, down)).first;
    }
    return it->second;
  };
  std::map<std::string, std::vector<double>> error;
  std::map<std::string, double> scale;
  for (const Out& out : outs) error[out.name].assign(f.size(), 0.0);
  for (const Out& out : outs)
    for (const Dof& dof : dofs) {
      SCOPED_TRACE(fmt::format("{} → {}", dof.name, out.name));
      std::vector<C> net(f.size(), C(0)), want(f.size(), C(0));
      ASSERT_TRUE(m.FindAnyOutput(out.name));
      for (const auto& [mirror, weight] : dof.mirrors) {
        ASSERT_FALSE(m.FindInputs(inputs[mirror]).empty());
        const auto h =
            FrequencyResponse(m, m.FindInputs(inputs[mirror]), *m.FindAnyOutput(out.name), f);
        for (size_t i = 0; i < f.size(); ++i) {
          const auto& [ds, dc] = response(mirror, i);
          const C v = out.what == 0 ? sol.DeltaPower(e, ds, dc, out.port)
                                    : sol.DeltaI(e, ds, dc, out.port, out.what == 2);
          net[i] += weight * h[i];
          want[i] += weight * v;
        }
      }
      double peak = 0;
      for (const C& v : want) peak = std::max(peak, std::abs(v));
      EXPECT_GT(peak, 0);
      for (size_t i = 0; i < f.size(); ++i)
        error[out.name][i] = std::max(error[out.name][i], std::abs(net[i] - want[i]));
      scale[out.name] = std::max(scale[out.name], peak);
    }
  // Each signal's error as a fraction of its largest response (over the
  // degrees of freedom and frequencies): 1e-9 from 1 Hz up (measured at
  // most 7e-10, and 1e-10 above 1 Hz); at 0.1 Hz, where CARM's response
  // through the coupled cavities is largest (their conditioning ~1e7), 3e-9
  // (measured 1.1e-9 in REFL_I, 2.2e-9 in POP_I): the rounding of either
  // solution there.
  for (const Out& out : outs)
    for (size_t i = 0; i < f.size(); ++i)
      EXPECT_LT(error[out.name][i], (f[i] >= 1 ? 1e-9 : 3e-9) * scale[out.name])
          << out.name << " at " << f[i] << " Hz: " << error[out.name][i] / scale[out.name];
}

}  // namespace e2e::test
