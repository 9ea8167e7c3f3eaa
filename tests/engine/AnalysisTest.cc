// modes, tf, asd and plot against values computed independently here.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <fstream>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Measure.h"
#include "engine/analysis/Spectrum.h"
#include "engine/io/Csv.h"
#include "tests/Harness.h"

namespace e2e::test {

using Cx = std::complex<double>;

struct Mirror {
  double m, R, H, l, b, R1, R2, gx, gt, gp;
  double I() const { return m * (3 * R * R + H * H) / 12; }          // eq. (2)
  double wx2() const { return 9.81 / l; }                            // eq. (29)
  double wt2() const { return m * 9.81 * b * (l + b) / (I() * l); }  // eq. (30)
  double wp2() const { return m * 9.81 * R1 * R2 / (I() * l); }      // eq. (31)
  // det P(s) of eq. (37).
  Cx Det(Cx s) const {
    return (s * s + gx * s + wx2()) * (s * s + gt * s + wt2()) - b * wx2() * wt2() / (l + b);
  }
  // Inverting eq. (36) by Cramer's rule:
  //   x/x_sp = ωx²(s² + γθ s + ωθ² l/(l+b)) / det P     (eq. 59 prints γx)
  //   θ/x_sp = −ωθ²/(l+b) · s(s + γx) / det P          (eq. 64 prints γθ)
  Cx Hx(Cx s) const { return wx2() * (s * s + gt * s + wt2() * l / (l + b)) / Det(s); }
  Cx Htheta(Cx s) const { return -wt2() / (l + b) * s * (s + gx) / Det(s); }
  Cx Hx_printed(Cx s) const { return wx2() * (s * s + gx * s + wt2() * l / (l + b)) / Det(s); }
  Cx Htheta_printed(Cx s) const { return -wt2() / (l + b) * s * (s + gt) / Det(s); }
  std::string Xml(double rate) const {
    return "<diagram name=\"m\" rate=\"" + std::to_string(rate) +
           "\"><block name=\"mirror\" type=\"RigidBody\">" + "<param name=\"m\" value=\"" + Num(m) +
           "\"/><param name=\"R\" value=\"" + Num(R) + "\"/><param name=\"H\" value=\"" + Num(H) +
           "\"/><param name=\"l\" value=\"" + Num(l) + "\"/><param name=\"b\" value=\"" + Num(b) +
           "\"/><param name=\"R1\" value=\"" + Num(R1) + "\"/><param name=\"R2\" value=\"" +
           Num(R2) + "\"/><param name=\"gamma_x\" value=\"" + Num(gx) +
           "\"/><param name=\"gamma_pitch\" value=\"" + Num(gt) +
           "\"/><param name=\"gamma_yaw\" value=\"" + Num(gp) + "\"/></block></diagram>";
  }
  static std::string Num(double v) {
    std::string s;
    AppendNumber(s, v);
    return s;
  }
};
const Mirror kSOS{0.24, 0.038, 0.025, 0.248, 9.85e-4, 7.92e-3, 3.80e-2, 0.05, 0.3, 0.02};
const Mirror kLOS{10.5, 0.125, 0.10, 0.442, 6.83e-3, 1.67e-2, 0.126, 0.04, 0.2, 0.01};

TEST(Modes, MatchTheEigenvaluesOfTheEquationsOfMotion) {
  for (const Mirror& mir : {kSOS, kLOS}) {
    Model m = BuildXml(
        mir.Xml(16384),
        {.sets = {}, .events = {}, .rate = {}, .duration = {}, .seed = 0, .need_duration = false});
    const LinearModel lin = Linearize(m, {}, {});
    const auto modes = OscillatingModes(lin);
    ASSERT_EQ(modes.size(), 3u);
    // Independently: the 6×6 continuous matrix of eqs. (32)–(34).
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    a(0, 3) = a(1, 4) = a(2, 5) = 1;
    a.row(3) << -mir.wx2(), mir.wx2() * mir.b, 0, -mir.gx, 0, 0;
    a.row(4) << mir.wt2() / (mir.l + mir.b), -mir.wt2(), 0, 0, -mir.gt, 0;
    a.row(5) << 0, 0, -mir.wp2(), 0, 0, -mir.gp;
    Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(a);
    std::vector<Cx> want;
    std::vector<Eigen::Matrix<Cx, 6, 1>> vecs;
    for (int j = 0; j < 6; ++j)
      if (es.eigenvalues()(j).imag() > 0) {
        want.push_back(es.eigenvalues()(j));
        vecs.push_back(es.eigenvectors().col(j));
      }
    for (size_t j = 0; j < 3; ++j) {
      size_t best = 0;
      for (size_t k = 0; k < 3; ++k)
        if (std::abs(want[k] - modes[j].s) < std::abs(want[best] - modes[j].s)) best = k;
      EXPECT_LT(std::abs(modes[j].s / want[best] - 1.0), 1e-6);
      EXPECT_NEAR(modes[j].f_hz, std::abs(want[best]) / (2 * M_PI), 1e-6 * modes[j].f_hz);
      EXPECT_NEAR(modes[j].gamma, -want[best].real(), 1e-6 * std::abs(want[best]));
      // Eigenvector ratios on the named states, planar modes: θ/x (eq. 51).
      if (std::abs(vecs[best](2)) < 1e-9 * vecs[best].norm()) {  // a planar mode
        const Cx ratio = modes[j].vector[1] / modes[j].vector[0];
        const Cx ratio_want = vecs[best](1) / vecs[best](0);
        EXPECT_LT(std::abs(ratio / ratio_want - 1.0), 1e-6);
        // And eq. (51) itself: θ/x = (s² + γx s + ωx²)/(ωx² b).
        const Cx s = want[best];
        EXPECT_LT(std::abs(ratio / ((s * s + mir.gx * s + mir.wx2()) / (mir.wx2() * mir.b)) - 1.0),
                  1e-6);
      }
    }
  }
}

// The exact discrete equivalent of H(s) for inputs held over each step:
// H_zoh(z) = (1 − z⁻¹)·Z{H(s)/s}, by the residues of H(s)/s at its poles.
Cx ZohEquivalent(const std::function<Cx(Cx)>& h, const std::vector<Cx>& poles, double f,
                 double rate) {
  const double T = 1 / rate;
  const Cx zinv = std::exp(Cx(0, -2 * M_PI * f * T));
  Cx sum = h(0.0) / (1.0 - zinv);
  for (Cx p : poles) {
    // Residue of H(s)/s at the simple pole p, by a small contour limit.
    const double eps = 1e-7 * std::abs(p);
    const Cx residue = eps * h(p + eps) / (p + eps) * 0.5 + -eps * h(p - eps) / (p - eps) * 0.5;
    sum += residue / (1.0 - std::exp(p * T) * zinv);
  }
  return (1.0 - zinv) * sum;
}

std::vector<Cx> PlanarPoles(const Mirror& mir) {
  // det P(s) as a quartic: its roots from the companion matrix.
  const double c3 = mir.gx + mir.gt, c2 = mir.wx2() + mir.wt2() + mir.gx * mir.gt;
  const double c1 = mir.gx * mir.wt2() + mir.gt * mir.wx2();
  const double c0 = mir.wx2() * mir.wt2() * mir.l / (mir.l + mir.b);
  Eigen::Matrix4d comp = Eigen::Matrix4d::Zero();
  comp.row(0) << -c3, -c2, -c1, -c0;
  comp(1, 0) = comp(2, 1) = comp(3, 2) = 1;
  Eigen::EigenSolver<Eigen::Matrix4d> es(comp);
  std::vector<Cx> p;
  for (int j = 0; j < 4; ++j) p.push_back(es.eigenvalues()(j));
  return p;
}

TEST(TransferFunction, PositionAndPitchMatchTheDerivedClosedForms) {
  const double rate = 2048;
  for (const Mirror& mir : {kSOS, kLOS}) {
    Model m = BuildXml(
        mir.Xml(rate),
        {.sets = {}, .events = {}, .rate = {}, .duration = {}, .seed = 0, .need_duration = false});
    const auto in = m.FindInputs("mirror.x_sp");
    const LinearModel lin =
        Linearize(m, {in}, {*m.FindOutput("mirror.x"), *m.FindOutput("mirror.pitch")});
    const auto poles = PlanarPoles(mir);
    for (double f = 0.05; f < rate / 8; f *= 1.1) {
      const Cx hx = ZohEquivalent([&](Cx s) { return mir.Hx(s); }, poles, f, rate);
      const Cx ht = ZohEquivalent([&](Cx s) { return mir.Htheta(s); }, poles, f, rate);
      EXPECT_LT(std::abs(lin.Response(f, 0) / hx - 1.0), 1e-4) << f;
      EXPECT_LT(std::abs(lin.Response(f, 1) / ht - 1.0), 1e-4) << f;
    }
    // The document's eq. (59) has γx where the derivation gives γθ: near
    // the zero ω_b the two differ well beyond that tolerance.
    const double fb = std::sqrt(mir.wt2() * mir.l / (mir.l + mir.b)) / (2 * M_PI);
    const Cx s(0, 2 * M_PI * fb);
    EXPECT_GT(std::abs(mir.Hx_printed(s) / mir.Hx(s) - 1.0), 0.1);
    // Eq. (64) has γθ where the derivation gives γx: the zero at −γx shows
    // below it, where s(s + γ) is dominated by the γ term.
    const Cx low(0, 0.2 * std::min(mir.gx, mir.gt));
    EXPECT_GT(std::abs(mir.Htheta_printed(low) / mir.Htheta(low) - 1.0), 0.5);
    EXPECT_LT(std::abs(lin.Response(fb, 0) /
                           ZohEquivalent([&](Cx z) { return mir.Hx(z); }, poles, fb, rate) -
                       1.0),
              1e-4);
  }
}

TEST(TransferFunction, MeasuredAgreesWithTheLinearization) {
  const std::string xml = R"(<diagram name="d" rate="256">
      <include file="suspension.xml"/>
      <block name="sus" type="SuspensionSOS"><param name="g_x" value="2*2*pi*1.0"/></block>
    </diagram>)";
  ModelOptions o;
  o.need_duration = false;
  Model a = BuildXml(xml, o), b = BuildXml(xml, o);
  const auto in = a.FindInputs("sus.x_sp");
  ASSERT_FALSE(in.empty());
  const LinearModel lin = Linearize(a, {in}, {*a.FindAnyOutput("sus.x")});
  const std::vector<double> f = {0.2, 0.5, 0.9, 1.5, 3, 6};
  MeasureOptions mo;
  mo.settle = 30;
  const auto measured =
      MeasureTransferFunction(b, b.FindInputs("sus.x_sp"), *b.FindAnyOutput("sus.x"), f, mo);
  for (size_t j = 0; j < f.size(); ++j) {
    EXPECT_LT(std::abs(measured[j].h / lin.Response(f[j]) - 1.0), 0.02) << f[j];
    EXPECT_GT(measured[j].coherence, 0.9999) << f[j];  // noiseless and linear
  }
}

// A diagram with noise: the measurement switches the noise off unless asked,
// and with it on at a small excitation the coherence says the number is not
// to be trusted.
TEST(MeasuredTf, SwitchesNoiseOffUnlessAskedAndReportsCoherence) {
  const std::string xml = R"(<diagram name="m" rate="256">
      <include file="suspension.xml"/>
      <block name="ground" type="SeismicNoise"><param name="model" value="NHNM"/></block>
      <block name="sus" type="SuspensionSOS"><param name="g_x" value="2*2*pi*1.0"/></block>
      <connect from="ground.out" to="sus.x_sp"/>
    </diagram>)";
  ModelOptions o;
  o.need_duration = false;
  Model lin_model = BuildXml(xml, o);
  const auto in = lin_model.FindInputs("sus.x_sp");
  const LinearModel lin = Linearize(lin_model, {in}, {*lin_model.FindAnyOutput("sus.x")});
  const std::vector<double> f = {0.7, 2};
  MeasureOptions mo;
  mo.settle = 20;
  mo.amplitude = 1e-12;  // far below the ground motion (1e-7 m and more)
  // Noise on: three realizations (a drift of the ground, which demodulates
  // alike in every segment, must not pass for coherence).
  for (int trial = 0; trial < 4; ++trial) {
    const bool noise = trial > 0;
    o.seed = noise ? trial - 1 : 0;
    Model m = BuildXml(xml, o);
    mo.noise = noise;
    const auto r =
        MeasureTransferFunction(m, m.FindInputs("sus.x_sp"), *m.FindAnyOutput("sus.x"), f, mo);
    for (size_t j = 0; j < f.size(); ++j) {
      const double error = std::abs(r[j].h / lin.Response(f[j]) - 1.0);
      if (!noise) {
        EXPECT_LT(error, 0.02) << f[j];
        EXPECT_GT(r[j].coherence, 0.9999) << f[j];
      } else {
        EXPECT_GT(error, 0.5) << f[j];
        EXPECT_LT(r[j].coherence, 0.5) << f[j];
      }
    }
  }
}

TEST(Asd, WhiteNoiseOfKnownSigmaIsFlatAtSigmaSqrt2OverRate) {
  const double rate = 1000, sigma = 2.5;
  auto x = RunPrimitive("WhiteNoise", {{"sigma", "2.5"}, {"seed", "4"}}, {}, 400000, rate)[0];
  const Spectrum s = WelchAsd(x, rate, {4096, 0.5, "hann"});
  double mean = 0;
  int n = 0;
  for (size_t j = 5; j + 5 < s.f.size(); ++j) mean += s.asd[j] * s.asd[j], ++n;
  EXPECT_NEAR(std::sqrt(mean / n) / (sigma * std::sqrt(2 / rate)), 1.0, 0.01);
}

TEST(Asd, SineOfKnownAmplitudeCarriesItsPower) {
  const double rate = 1024, a = 3, f0 = 37.3;
  auto x = RunPrimitive("Sine", {{"amplitude", "3"}, {"frequency", "37.3"}}, {}, 1 << 17, rate)[0];
  for (const char* window : {"hann", "blackman"}) {
    const Spectrum s = WelchAsd(x, rate, {8192, 0.5, window});
    const double df = s.f[1];
    double power = 0;
    for (size_t j = 0; j < s.f.size(); ++j)
      if (std::fabs(s.f[j] - f0) < 6 * df) power += s.asd[j] * s.asd[j] * df;
    EXPECT_NEAR(power / (a * a / 2), 1.0, 0.01) << window;  // mean square A²/2
  }
}

TEST(Asd, CommandWritesOneColumnPerProbe) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/d.xml") << R"(<diagram name="d" rate="512" duration="64">
      <block name="n" type="WhiteNoise"><param name="sigma" value="1"/></block>
      <block name="s" type="Sine"><param name="frequency" value="10"/></block>
      <probe name="noise" signal="n.out"/><probe name="sine" signal="s.out"/></diagram>)";
  ASSERT_EQ(RunCli("run " + dir + "/d.xml -o " + dir + "/run.csv").status, 0);
  const CliResult r = RunCli("asd " + dir + "/run.csv -o " + dir + "/asd.csv --segment 1024");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ReadCsv(dir + "/asd.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"f", "noise", "sine"}));
  EXPECT_EQ(t.rows(), 513u);
  EXPECT_DOUBLE_EQ(t.columns[0][1], 0.5);
}

TEST(Plot, WritesPngFilesForRunsSpectraAndBodePlots) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/d.xml") << R"(<diagram name="d" rate="256" duration="20">
      <block name="m" type="RigidBody"><param name="preset" value="SOS"/>
        <param name="pitch0" value="1e-6"/></block>
      <probe name="x" signal="m.x"/><probe name="pitch" signal="m.pitch" every="2"/></diagram>)";
  ASSERT_EQ(RunCli("run " + dir + "/d.xml -o " + dir + "/run.csv").status, 0);
  ASSERT_EQ(
      RunCli("tf " + dir + "/d.xml --in m.x_sp --out m.x --points 50 -o " + dir + "/tf.csv").status,
      0);
  std::ofstream(dir + "/asd.csv") << "f,a\n0,1\n1,0.5\n2,0.25\n";
  for (const char* f : {"run", "tf", "asd"}) {
    const CliResult r =
        RunCli("plot " + dir + "/" + f + ".csv -o " + dir + "/" + std::string(f) + ".png");
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream png(dir + "/" + f + ".png", std::ios::binary);
    char sig[8] = {};
    png.read(sig, 8);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << f;
  }
  EXPECT_EQ(RunCli("plot " + dir + "/run.csv " + dir + "/tf.csv -o " + dir + "/mix.png").status, 2);
}

TEST(AnalysisCommands, BadInputIsExitStatus2WithAClearMessage) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/d.xml") << R"(<diagram name="d" rate="256">
      <block name="m" type="RigidBody"><param name="preset" value="SOS"/></block></diagram>)";
  std::ofstream(dir + "/bad.csv") << "t,a\n0,1\n0.1,x\n";
  std::ofstream(dir + "/short.csv") << "t,a\n0,1\n1,2\n2,3\n3,4\n4,5\n5,6\n6,7\n7,8\n8,9\n";
  const std::string d = dir + "/d.xml";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"tf " + d + " --in m.nope --out m.x", "no input port 'm.nope'"},
      {"tf " + d + " --in m.x --out m.x", "--in: 'm.x' is an output; an input port is needed"},
      {"tf " + d + " --in m.x_sp --out m.F_x",
       "--out: 'm.F_x' is an input; an output port is needed"},
      {"tf " + d + " --in m.x_sp --out m.x --fmin 10 --fmax 1", "--fmin must be below --fmax"},
      {"tf " + d + " --in m.x_sp --out m.x --fmin -1", "must be positive"},
      {"tf " + d + " --in m.x_sp --out m.x --fmax 200", "above Nyquist"},
      {"asd " + dir + "/none.csv", "cannot read"},
      {"asd " + dir + "/bad.csv", "bad.csv:3: error: 'x' in column 'a' is not a finite number"},
      {"asd " + dir + "/short.csv --segment 64", "longer than the data"},
      {"plot " + dir + "/bad.csv -o " + dir + "/p.png", "bad.csv:3: error:"},
      {"plot " + dir + "/short.csv -o " + dir + "/p.png --columns zz", "no column 'zz'"},
      {"modes " + d + " --normalize m.nope", "no state 'm.nope'"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace e2e::test
