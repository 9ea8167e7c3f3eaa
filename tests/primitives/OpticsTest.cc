// Optical networks built from components (engine/model/Optics.h,
// primitives/{Laser,Modulator,Mirror,BeamSplitter,Space,Photodiode}.cc):
// against FabryPerot, which is checked against the exact recursion
// (FabryPerotTest.cc), and against closed forms written here from the
// physics.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <string>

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
// through the start and a sweep at 1 and 32 µm/s. The light read elsewhere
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
        EXPECT_LT(worst, (same ? 1e-9 : 2e-2) * peak)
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
            "the length must be positive"},
           {laser + Block("m3", "Mirror", {{"T", "0.7"}, {"loss", "0.4"}}) +
                Link("laser.out", "m3.back"),
            "T + loss must be at most 1"},
           {laser + Block("e", "Modulator", {{"f_mod", "1e6"}, {"depth", "0"}}) +
                Link("laser.out", "e.in"),
            "modulation depth"},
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
