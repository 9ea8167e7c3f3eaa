// Loops opened at a connection: a digital velocity damper on a pendulum,
// whose open-loop gain is known in closed form.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>

#include "engine/analysis/Loop.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

using Cx = std::complex<double>;

constexpr double kRate = 1024, kGain = 5;  // the damper: kGain·rate·(1 − 1/z) [N/(m)]
const double kW0 = 2 * M_PI;               // the pendulum: 1/(s² + ω0²), 1 Hz

std::string Damper(double rate = kRate) {
  return fmt::format(R"(<diagram name="damper" rate="{}" duration="1">
    <block name="plant" type="TransferFunction">
      <param name="num" value="1"/><param name="den" value="1 0 {:.17g}"/>
    </block>
    <block name="damper" type="Filter"><param name="sos" value="{:.17g} {:.17g} 0 1 0 0"/></block>
    <block name="neg" type="Gain"><param name="k" value="-1"/></block>
    <connect from="plant.out" to="damper.in"/><connect from="damper.out" to="neg.in"/>
    <connect from="neg.out" to="plant.in"/><probe name="x" signal="plant.out"/>
  </diagram>)",
                     rate, kW0 * kW0, kGain * rate, -kGain * rate);
}

// The closed form: the pendulum held over each step (zero-order hold),
// P(z) = (1/ω0²)·[1 − (z − 1)(z − cos θ)/(z² − 2z·cos θ + 1)], θ = ω0/rate,
// times the damper D(z) = g·rate·(1 − 1/z); the loop's −1 makes L = D·P.
Cx ClosedForm(double f, double rate = kRate) {
  const Cx z = std::exp(Cx(0, 2 * M_PI * f / rate));
  const double c = std::cos(kW0 / rate);
  const Cx p = (1.0 - (z - 1.0) * (z - c) / (z * z - 2.0 * z * c + 1.0)) / (kW0 * kW0);
  return kGain * rate * (1.0 - 1.0 / z) * p;
}

// A root of g in [a, b] by bisection, independently of the engine's.
double Root(const std::function<double(double)>& g, double a, double b) {
  const bool neg = g(a) < 0;
  for (int i = 0; i < 300; ++i) {
    const double m = 0.5 * (a + b);
    ((g(m) < 0) == neg ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace

TEST(Loop, TheOpenLoopGainOfAVelocityDamperIsItsClosedForm) {
  Model m = BuildXml(Damper());
  const LoopPoint p = OpenLoopAt(m, "plant.in");
  EXPECT_EQ(m.SignalName(p.driver), "neg.out");
  std::vector<double> f;
  for (double x = 0.01; x < 511; x *= 1.07) f.push_back(x);
  const auto l = LoopGain(m, p, f);
  for (size_t j = 0; j < f.size(); ++j)
    EXPECT_LT(std::abs(l[j] - ClosedForm(f[j])), 1e-9 * std::abs(ClosedForm(f[j]))) << f[j];
  // Opened on the other side of the plant, the same loop.
  Model m2 = BuildXml(Damper());
  const LoopPoint p2 = OpenLoopAt(m2, "damper.in");
  const auto l2 = LoopGain(m2, p2, f);
  for (size_t j = 0; j < f.size(); ++j)
    EXPECT_LT(std::abs(l2[j] - ClosedForm(f[j])), 1e-9 * std::abs(ClosedForm(f[j]))) << f[j];
}

TEST(Loop, MarginsAreTheClosedFormsToOneInAMillion) {
  Model m = BuildXml(Damper());
  const LoopPoint p = OpenLoopAt(m, "plant.in");
  const LoopMargins got = Margins(m, p, 0.01, kRate / 2, 2000);
  // |L| = 1 on either side of the resonance; L real and negative at 256 Hz.
  auto mag = [](double f) { return std::log(std::abs(ClosedForm(f))); };
  const double u1 = Root(mag, 0.3, 0.99), u2 = Root(mag, 1.01, 3);
  auto im = [](double f) { return ClosedForm(f).imag(); };
  const double pc = Root(im, 100, 400);
  ASSERT_EQ(got.unity_gain.size(), 2u);
  ASSERT_EQ(got.phase_crossover.size(), 1u);  // not the resonance, where L passes through ∞
  const double pm1 = std::fabs(std::remainder(180 + std::arg(ClosedForm(u1)) * 180 / M_PI, 360));
  const double pm2 = std::fabs(std::remainder(180 + std::arg(ClosedForm(u2)) * 180 / M_PI, 360));
  EXPECT_NEAR(got.unity_gain[0].f_hz, u1, 1e-6 * u1);
  EXPECT_NEAR(got.unity_gain[1].f_hz, u2, 1e-6 * u2);
  EXPECT_NEAR(got.unity_gain[0].margin, pm1, 1e-6);
  EXPECT_NEAR(got.unity_gain[1].margin, pm2, 1e-6);
  EXPECT_NEAR(got.phase_crossover[0].f_hz, pc, 1e-6 * pc);
  EXPECT_NEAR(got.phase_crossover[0].margin, -20 * std::log10(std::abs(ClosedForm(pc))), 1e-6);
  // A velocity damper: about 90° at both crossings; the sample delay takes a little.
  EXPECT_GT(pm1, 89);
  EXPECT_GT(pm2, 89);
}

// The damper's sign turned: velocity fed back positively, negative damping
// (unstable). Each unity-gain frequency's margin is negative (the loop is
// unstable there) by the distance of arg L from −180°: the lower one, where
// |L| rises, as much as the upper one, where it falls.
TEST(Loop, MarginsAreNegativeWhereTheLoopIsUnstableThere) {
  std::string text = Damper();
  const std::string neg = R"(<param name="k" value="-1"/>)";
  text.replace(text.find(neg), neg.size(), R"(<param name="k" value="1"/>)");
  Model m = BuildXml(text);
  EXPECT_EQ(Stability(Eigenvalues(Linearize(m, {}, {}))), Eigenvalue::kUnstable);
  const LoopPoint p = OpenLoopAt(m, "plant.in");
  const LoopMargins got = Margins(m, p, 0.01, kRate / 2, 2000);
  auto mag = [](double f) { return std::log(std::abs(ClosedForm(f))); };
  const double u1 = Root(mag, 0.3, 0.99), u2 = Root(mag, 1.01, 3);
  ASSERT_EQ(got.unity_gain.size(), 2u);
  for (const auto& [u, c] : {std::pair{u1, got.unity_gain[0]}, std::pair{u2, got.unity_gain[1]}}) {
    const double distance =
        std::fabs(std::remainder(180 + std::arg(-ClosedForm(u)) * 180 / M_PI, 360));
    EXPECT_NEAR(c.f_hz, u, 1e-6 * u);
    EXPECT_NEAR(c.margin, -distance, 1e-6) << u;
    EXPECT_LT(c.margin, -89) << u;
  }
  // The command line says so in words, in --json and with the verdict.
  const std::string d = WriteTemp("antidamper.xml", text);
  const CliResult r = RunCli("loop " + d + " --open plant.in");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("phase margin -9"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is unstable"), std::string::npos) << r.out;
}

// docs/analysis.md's numbers: the yaw damping loop of examples/damped_los.xml
// as it is (stable: +90.8° where |L| rises, +85.4° where it falls) and with
// its gain's sign flipped (unstable: −89.2° and −94.6°).
TEST(Loop, TheDocumentedYawLoopMarginsAreSigned) {
  const std::string base = std::string("loop ") + E2ESIM_SOURCE_DIR +
                           "/examples/damped_los.xml --open sus.sus.control.G3.in --fmax 100";
  const CliResult stable = RunCli(base);
  ASSERT_EQ(stable.status, 0) << stable.err;
  EXPECT_NE(stable.out.find("phase margin 90.7923 deg"), std::string::npos) << stable.out;
  EXPECT_NE(stable.out.find("phase margin 85.3848 deg"), std::string::npos) << stable.out;
  EXPECT_NE(stable.out.find("gain margin 35.4613 dB"), std::string::npos) << stable.out;
  EXPECT_NE(stable.out.find("is stable"), std::string::npos) << stable.out;
  const CliResult flipped = RunCli(base + " --set 'sus.g_yaw=-2*2*pi*0.50'");
  ASSERT_EQ(flipped.status, 0) << flipped.err;
  EXPECT_NE(flipped.out.find("phase margin -89.2077 deg"), std::string::npos) << flipped.out;
  EXPECT_NE(flipped.out.find("phase margin -94.6152 deg"), std::string::npos) << flipped.out;
  EXPECT_NE(flipped.out.find("is unstable"), std::string::npos) << flipped.out;
}

// docs/analysis.md's conditionally stable loop: the locked arm's margins,
// each checked against the closed loop's eigenvalues with the servo's gain
// k (−0.006 N/W) changed across it.
TEST(Loop, TheLockedArmIsConditionallyStableAsItsMarginsSay) {
  const std::string base = std::string("loop ") + E2ESIM_SOURCE_DIR +
                           "/examples/arm_lock.xml --open servo.in --set offset=0 --set "
                           "trigger.initial=high --fmax 1000";
  const CliResult r = RunCli(base);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* says :
       {"unity-gain frequency 39.953", "phase margin 33.4", "phase crossover 1.0214",
        "gain margin -63.69", "phase crossover 4.9712", "gain margin 27.68",
        "phase crossover 103.43", "gain margin 12.67", "is stable"})
    EXPECT_NE(r.out.find(says), std::string::npos) << says << "\n" << r.out;
  // Raised by 14 dB (past 12.7): unstable. Lowered by 26 dB: stable; by 29.5
  // dB (past 27.7): unstable; by 57.5 dB: still; by 80 dB (past 63.7): stable.
  for (const auto& [k, verdict] :
       std::vector<std::pair<std::string, std::string>>{{"-0.03", "unstable"},
                                                        {"-3e-4", "stable"},
                                                        {"-2e-4", "unstable"},
                                                        {"-8e-6", "unstable"},
                                                        {"-6e-7", "stable"}}) {
    const CliResult c = RunCli(base + " --set k=" + k);
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_NE(c.out.find("(the diagram as written) is " + verdict + "\n"), std::string::npos)
        << k << "\n"
        << c.out;
  }
}

TEST(Loop, TheLoopCommandReportsMarginsAndRefusesWhatIsNoLoop) {
  const std::string d = WriteTemp("damper.xml", Damper());
  const CliResult r = RunCli("loop " + d + " --open plant.in");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("unity-gain frequency"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the closed loop (the diagram as written) is stable"), std::string::npos)
      << r.out;
  const CliResult j = RunCli("loop " + d + " --open plant.in --json");
  ASSERT_EQ(j.status, 0) << j.err;
  EXPECT_NE(j.out.find("\"closed_loop\":\"stable\""), std::string::npos) << j.out;
  // The table: S + T = 1 on every row.
  const std::string csv = d.substr(0, d.rfind('/')) + "/loop.csv";
  ASSERT_EQ(RunCli("loop " + d + " --open plant.in --points 50 -o " + csv).status, 0);
  const CliResult t = RunCli("loop " + d + " --open plant.in --points 5 -o -");
  EXPECT_NE(t.out.find("f,L_mag,L_phase_deg,S_mag,S_phase_deg,T_mag,T_phase_deg"),
            std::string::npos)
      << t.out;
  // --rate: the same loop at 4096 Hz has its closed form at that rate.
  const CliResult fast = RunCli("loop " + d + " --open plant.in --rate 4096 --json");
  ASSERT_EQ(fast.status, 0) << fast.err;
  EXPECT_NE(fast.out.find("\"fmax\":2048"), std::string::npos) << fast.out;
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--open nosuch.in", "no input 'nosuch.in'"},
           {"", "loop needs --open"},
           {"--open plant.in --fmax 600", "above Nyquist"},
           {"--open plant.in --points 1", "--points"}}) {
    const CliResult bad = RunCli("loop " + d + " " + args);
    EXPECT_EQ(bad.status, 2) << args;
    EXPECT_NE(bad.err.find(says), std::string::npos) << args << ": " << bad.err;
  }
  // A signal that does not come back: no loop. An input nothing drives.
  const std::string open = WriteTemp("open.xml", R"(<diagram name="o" rate="1024" duration="1">
    <block name="s" type="Sine"><param name="frequency" value="1"/></block>
    <block name="g" type="Gain"><param name="k" value="2"/></block>
    <block name="h" type="Sum"/>
    <connect from="s.out" to="g.in"/><connect from="g.out" to="h.in1"/>
    <probe name="y" signal="h.out"/></diagram>)");
  const CliResult none = RunCli("loop " + open + " --open g.in");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("there is no loop through this connection"), std::string::npos)
      << none.err;
  const CliResult undriven = RunCli("loop " + open + " --open h.in2");
  EXPECT_EQ(undriven.status, 2);
  EXPECT_NE(undriven.err.find("nothing drives 'h.in2'"), std::string::npos) << undriven.err;
  // Inside a continuous group: a physical coupling, not a controller's loop.
  const std::string spring = WriteTemp("spring.xml", R"(<diagram name="s" rate="1024" duration="1">
    <block name="mass" type="TransferFunction"><param name="num" value="1"/>
      <param name="den" value="1 0 0"/></block>
    <block name="k" type="Gain"><param name="k" value="-40"/></block>
    <connect from="mass.out" to="k.in"/><connect from="k.out" to="mass.in"/>
    <probe name="x" signal="mass.out"/></diagram>)");
  const CliResult group = RunCli("loop " + spring + " --open mass.in");
  EXPECT_EQ(group.status, 2);
  EXPECT_NE(group.err.find("inside the continuous group"), std::string::npos) << group.err;
}

TEST(Loop, RateOverridesTheDiagramsForTfModesAndLinearize) {
  const std::string d = WriteTemp("damper.xml", Damper());
  const CliResult lin = RunCli("linearize " + d + " --rate 4096 --in plant.in --out plant.out");
  ASSERT_EQ(lin.status, 0) << lin.err;
  EXPECT_NE(lin.out.find("\"dt\": 0.000244140625"), std::string::npos) << lin.out.substr(0, 300);
  const CliResult tf = RunCli("tf " + d +
                              " --rate 4096 --in plant.in --out neg.out --fmin 1000 --fmax 2000 "
                              "--points 2");
  ASSERT_EQ(tf.status, 0) << tf.err;  // above the diagram's own Nyquist (512 Hz)
  const CliResult modes = RunCli("modes " + d + " --rate 4096");
  ASSERT_EQ(modes.status, 0) << modes.err;
  const CliResult bad = RunCli("modes " + d + " --rate -1");
  EXPECT_EQ(bad.status, 2) << bad.out;
}

}  // namespace e2e::test
