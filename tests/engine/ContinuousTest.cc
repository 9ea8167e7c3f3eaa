// Continuous groups (engine/model/Continuous.h) against closed forms and
// independent computations written here: a spring closed around a
// pendulum, pendulum chains wired by hand and by the RigidBody's own
// reaction outputs, StateSpace and TransferFunction step responses, a
// linear algebraic loop, the sampled coupling a SampleHold makes, and the
// order of the nonlinear integrator.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "engine/analysis/Linearize.h"
#include "engine/run/Simulator.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

constexpr double kG = 9.81;

std::vector<Eigenvalue> EigenvaluesOf(const Model& m) { return Eigenvalues(Linearize(m, {}, {})); }

std::vector<double> FrequenciesOf(const Model& m) {
  std::vector<double> f;
  for (const Mode& mode : OscillatingModes(Linearize(m, {}, {}))) f.push_back(mode.f_hz);
  return f;
}

// The undamped modes of M·q̈ = −K·q, in Hz, ascending.
std::vector<double> NormalModes(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& k) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, mass);
  std::vector<double> f;
  for (int i = 0; i < es.eigenvalues().size(); ++i)
    f.push_back(std::sqrt(es.eigenvalues()(i)) / (2 * M_PI));
  return f;
}

bool HasFrequency(const std::vector<double>& found, double f, double rel) {
  for (double x : found)
    if (std::abs(x - f) <= rel * f) return true;
  return false;
}

const char* kSpringLoop = R"(<diagram name="spring" rate="2048" duration="600">
  <block name="mass" type="RigidBody">
    <param name="m" value="1"/><param name="R" value="0.05"/><param name="H" value="0.02"/>
    <param name="l" value="0.5"/><param name="b" value="0"/>
    <param name="R1" value="0.01"/><param name="R2" value="0.01"/>
    <param name="x0" value="1e-6"/>
  </block>
  <block name="spring" type="Gain"><param name="k" value="-100"/></block>
  <connect from="mass.x" to="spring.in"/>
  <connect from="spring.out" to="mass.F_x"/>
  <probe name="x" signal="mass.x"/>
  <probe name="v" signal="mass.x_dot"/>
</diagram>)";

}  // namespace

TEST(Continuous, SpringAroundAPendulumIsConservative) {
  Model m = BuildXml(kSpringLoop);
  ASSERT_EQ(m.groups.size(), 1u);
  EXPECT_EQ(m.groups[0].members.size(), 2u);
  for (const Eigenvalue& e : EigenvaluesOf(m)) EXPECT_LT(std::abs(e.s.real()), 1e-9) << e.s;
  const double w = std::sqrt(kG / 0.5 + 100 / 1.0);
  EXPECT_TRUE(HasFrequency(FrequenciesOf(m), w / (2 * M_PI), 1e-9));
  // The amplitude from the state after 600 s: sqrt(x² + (ẋ/ω)²).
  auto run = RunProbes(m);
  const double x = run["x"].back(), v = run["v"].back();
  EXPECT_NEAR(std::hypot(x, v / w), 1e-6, 1e-12);
}

TEST(Continuous, ASampledSpringAntiDampsAsTheHeldSampleDoes) {
  // The same loop through a SampleHold: the spring is a digital controller
  // now, and the held sample gives γ = −(k/m)·dt/4 as before.
  std::string xml = kSpringLoop;
  xml.replace(xml.find("<connect from=\"mass.x\" to=\"spring.in\"/>"),
              std::string("<connect from=\"mass.x\" to=\"spring.in\"/>").size(),
              "<block name=\"adc\" type=\"SampleHold\"/><connect from=\"mass.x\" to=\"adc.in\"/>"
              "<connect from=\"adc.out\" to=\"spring.in\"/>");
  Model m = BuildXml(xml);
  EXPECT_TRUE(m.groups.empty());
  const double w = std::sqrt(kG / 0.5 + 100);
  double gamma = 0;
  for (const Mode& mode : OscillatingModes(Linearize(m, {}, {})))
    if (std::abs(mode.f_hz - w / (2 * M_PI)) < 0.01) gamma = mode.gamma;
  EXPECT_NEAR(gamma, -(100 / 1.0) / 2048 / 4, 1e-3 * 100 / 2048 / 4);
}

TEST(Continuous, HandWiredTwoStagePendulumHasTheContinuousModes) {
  // As a user draws it without reaction outputs: the lower body hangs from
  // the upper's x, the wire forces summed by a Matrix into the upper's F_x.
  const double m1 = 2, m2 = 1, l1 = 0.6, l2 = 0.4;
  const std::string xml =
      fmt::format(R"(<diagram name="double" rate="2048" duration="1">
  <block name="upper" type="RigidBody">
    <param name="m" value="{m1}"/><param name="R" value="0.05"/><param name="H" value="0.02"/>
    <param name="l" value="{l1}"/><param name="b" value="0"/>
    <param name="R1" value="0.01"/><param name="R2" value="0.01"/>
  </block>
  <block name="lower" type="RigidBody">
    <param name="m" value="{m2}"/><param name="R" value="0.05"/><param name="H" value="0.02"/>
    <param name="l" value="{l2}"/><param name="b" value="0"/>
    <param name="R1" value="0.01"/><param name="R2" value="0.01"/>
  </block>
  <block name="wires" type="Matrix">
    <param name="rows" value="-{m2}*9.81/{l1}-{m2}*9.81/{l2}   {m2}*9.81/{l2}"/>
  </block>
  <connect from="upper.x" to="lower.x_sp"/>
  <connect from="upper.x" to="wires.in1"/>
  <connect from="lower.x" to="wires.in2"/>
  <connect from="wires.out1" to="upper.F_x"/>
</diagram>)",
                  fmt::arg("m1", m1), fmt::arg("m2", m2), fmt::arg("l1", l1), fmt::arg("l2", l2));
  Model m = BuildXml(xml);
  ASSERT_EQ(m.groups.size(), 1u);
  Eigen::MatrixXd mass(2, 2), k(2, 2);
  mass << m1, 0, 0, m2;
  k << (m1 + m2) * kG / l1 + m2 * kG / l2, -m2 * kG / l2, -m2 * kG / l2, m2 * kG / l2;
  const std::vector<double> found = FrequenciesOf(m);
  for (double f : NormalModes(mass, k)) EXPECT_TRUE(HasFrequency(found, f, 1e-9)) << f;
  for (const Eigenvalue& e : EigenvaluesOf(m)) EXPECT_LT(std::abs(e.s.real()), 1e-9) << e.s;
}

namespace {

struct Stage {
  double m, I, l, b, d;  // kg, kg·m², wire length, clamp height, load depth
};

// x and pitch of a chain of bodies, each hanging from the one above by a
// wire clamped b above its centre and d below the centre of the one above,
// from Newton–Euler written out here: body i feels its upper wire's tension
// T_i = g·Σ_{j≥i} m_j at angle α_i = (x_i − b_i·θ_i − s_i)/l_i, s_i the
// attachment point x_{i−1} + d_{i−1}·θ_{i−1} (0 for the top), and the wire
// below it. Returns M and K of M·q̈ = −K·q, q = (x_0, θ_0, x_1, θ_1, …).
void ChainMatrices(const std::vector<Stage>& s, Eigen::MatrixXd* mass, Eigen::MatrixXd* k) {
  const int n = static_cast<int>(s.size());
  *mass = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  *k = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  std::vector<double> tension(n + 1, 0.0);
  for (int i = n - 1; i >= 0; --i) tension[i] = tension[i + 1] + s[i].m * kG;
  // α_i as a row over q.
  auto alpha = [&](int i) {
    Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(2 * n);
    a(2 * i) += 1 / s[i].l;
    a(2 * i + 1) -= s[i].b / s[i].l;
    if (i > 0) {
      a(2 * (i - 1)) -= 1 / s[i].l;
      a(2 * (i - 1) + 1) -= s[i - 1].d / s[i].l;
    }
    return a;
  };
  for (int i = 0; i < n; ++i) {
    (*mass)(2 * i, 2 * i) = s[i].m;
    (*mass)(2 * i + 1, 2 * i + 1) = s[i].I;
    // force: −T_i·α_i + T_{i+1}·α_{i+1}; torque: T_i·b_i·α_i − T_i·b_i·θ_i
    // + d_i·T_{i+1}·α_{i+1} − T_{i+1}·d_i·θ_i. K is minus these.
    Eigen::RowVectorXd force = -tension[i] * alpha(i);
    Eigen::RowVectorXd torque = tension[i] * s[i].b * alpha(i);
    torque(2 * i + 1) -= tension[i] * s[i].b;
    if (i + 1 < n) {
      force += tension[i + 1] * alpha(i + 1);
      torque += s[i].d * tension[i + 1] * alpha(i + 1);
      torque(2 * i + 1) -= tension[i + 1] * s[i].d;
    }
    k->row(2 * i) = -force;
    k->row(2 * i + 1) = -torque;
  }
}

std::string ChainXml(const std::vector<Stage>& s) {
  std::string xml = R"(<diagram name="chain" rate="2048" duration="1">)";
  double below = 0;
  for (const Stage& st : s) below += st.m;
  for (size_t i = 0; i < s.size(); ++i) {
    below -= s[i].m;
    xml += fmt::format(
        R"(<block name="s{}" type="RigidBody"><param name="m" value="{}"/>
        <param name="R" value="0.05"/><param name="H" value="0.02"/><param name="l" value="{}"/>
        <param name="b" value="{}"/><param name="R1" value="0.01"/><param name="R2" value="0.01"/>
        <param name="I_pitch" value="{}"/><param name="m_load" value="{}"/>
        <param name="d_load" value="{}"/></block>)",
        i, s[i].m, s[i].l, s[i].b, s[i].I, below, i + 1 < s.size() ? s[i].d : 0.0);
    if (i > 0) {
      xml += fmt::format(R"(<connect from="s{}.x_low" to="s{}.x_sp"/>)", i - 1, i);
      xml += fmt::format(R"(<connect from="s{}.F_sp" to="s{}.F_load"/>)", i, i - 1);
    }
  }
  return xml + "</diagram>";
}

}  // namespace

TEST(Continuous, ChainsThroughReactionOutputsMatchNewtonEuler) {
  const std::vector<Stage> two{{22, 0.3, 0.45, 0.002, 0.01}, {40, 0.4, 0.6, 0.001, 0}};
  const std::vector<Stage> four{{22, 0.3, 0.34, 0.003, 0.002},
                                {22, 0.27, 0.29, 0.002, 0.004},
                                {40, 0.48, 0.33, 0.001, 0.002},
                                {40, 0.46, 0.6, 0.001, 0}};
  for (const auto& chain : {two, four}) {
    Model m = BuildXml(ChainXml(chain));
    ASSERT_EQ(m.groups.size(), 1u);
    Eigen::MatrixXd mass, k;
    ChainMatrices(chain, &mass, &k);
    const std::vector<double> found = FrequenciesOf(m);
    for (double f : NormalModes(mass, k)) EXPECT_TRUE(HasFrequency(found, f, 1e-9)) << f;
    for (const Eigenvalue& e : EigenvaluesOf(m)) EXPECT_LT(std::abs(e.s.real()), 1e-9) << e.s;
  }
}

namespace {

// The step response of dx/dt = A·x + B·u, y = C·x + D·u from rest, u = 1
// from t = 0: y(t) = C·A⁻¹·(e^{At} − I)·B + D, e^{At} from the eigenvectors.
double StepResponse(const Eigen::Matrix2d& a, const Eigen::Vector2d& b, const Eigen::RowVector2d& c,
                    double d, double t) {
  Eigen::EigenSolver<Eigen::Matrix2d> es(a);
  const Eigen::Matrix2cd v = es.eigenvectors();
  Eigen::Matrix2cd e = Eigen::Matrix2cd::Zero();
  for (int i = 0; i < 2; ++i) e(i, i) = std::exp(es.eigenvalues()(i) * t);
  const Eigen::Matrix2d eat = (v * e * v.inverse()).real();
  return (c * a.inverse() * (eat - Eigen::Matrix2d::Identity()) * b)(0) + d;
}

std::string StepDiagram(const std::string& system) {
  return R"(<diagram name="step" rate="1000" duration="3">
    <block name="u" type="Step"/>)" +
         system + R"(<connect from="u.out" to="sys.)" +
         (system.find("TransferFunction") != std::string::npos ? "in" : "in1") +
         R"("/><probe name="y" signal="sys.)" +
         (system.find("TransferFunction") != std::string::npos ? "out" : "out1") +
         R"("/></diagram>)";
}

}  // namespace

TEST(Continuous, StateSpaceAndTransferFunctionStepLikeTheExactHold) {
  Eigen::Matrix2d a;
  a << 0, 1, -39.48, -0.7;
  const Eigen::Vector2d b(0, 1);
  const Eigen::RowVector2d c(39.48, 2.5);
  const double d = 0.2;
  // H(s) = C (sI − A)⁻¹ B + D = (0.2 s² + (2.5 + 0.14) s + 39.48 + 7.896) / (s² + 0.7 s + 39.48)
  const std::string num = fmt::format("{} {} {}", d, 2.5 + 0.7 * d, 39.48 + 39.48 * d);
  // The same poles and zeros in rad/s for the zpk form.
  const std::complex<double> p = (-0.7 + std::sqrt(std::complex<double>(0.49 - 4 * 39.48))) / 2.0;
  const double b1 = (2.5 + 0.7 * d) / d, b0 = (39.48 + 39.48 * d) / d;
  const std::complex<double> z = (-b1 + std::sqrt(std::complex<double>(b1 * b1 - 4 * b0))) / 2.0;
  const std::vector<std::string> systems = {
      R"(<block name="sys" type="StateSpace"><param name="A" value="0 1; -39.48 -0.7"/>
         <param name="B" value="0; 1"/><param name="C" value="39.48 2.5"/>
         <param name="D" value="0.2"/></block>)",
      R"(<block name="sys" type="TransferFunction"><param name="num" value=")" + num +
          R"("/><param name="den" value="1 0.7 39.48"/></block>)",
      fmt::format(R"(<block name="sys" type="TransferFunction">
          <param name="zeros" value="{0:.17g}+{1:.17g}i {0:.17g}-{1:.17g}i"/>
          <param name="poles" value="{2:.17g}+{3:.17g}i {2:.17g}-{3:.17g}i"/>
          <param name="gain" value="{4}"/></block>)",
                  z.real(), std::abs(z.imag()), p.real(), std::abs(p.imag()), d)};
  for (const std::string& s : systems) {
    Model m = BuildXml(StepDiagram(s));
    auto run = RunProbes(m);
    const auto& y = run["y"];
    ASSERT_EQ(y.size(), 3000u);
    double worst = 0;
    for (size_t k = 0; k < y.size(); ++k)
      worst = std::max(worst, std::abs(y[k] - StepResponse(a, b, c, d, k / 1000.0)));
    EXPECT_LT(worst, 1e-12) << s;
  }
}

TEST(Continuous, ALinearAlgebraicLoopInsideAGroupIsSolved) {
  // sum.out = mass.x + 0.5·sum.out: 2·x, a spring of 2·k through a loop of
  // feedthrough blocks that is not an error inside a continuous group.
  std::string xml = kSpringLoop;
  xml.replace(
      xml.find("<connect from=\"mass.x\" to=\"spring.in\"/>"),
      std::string("<connect from=\"mass.x\" to=\"spring.in\"/>").size(),
      R"(<block name="sum" type="Sum"/><block name="half" type="Gain"><param name="k" value="0.5"/></block>
                 <connect from="mass.x" to="sum.in1"/><connect from="sum.out" to="half.in"/>
                 <connect from="half.out" to="sum.in2"/><connect from="sum.out" to="spring.in"/>)");
  Model m = BuildXml(xml);
  ASSERT_EQ(m.groups.size(), 1u);
  EXPECT_EQ(m.groups[0].members.size(), 4u);
  EXPECT_TRUE(HasFrequency(FrequenciesOf(m), std::sqrt(kG / 0.5 + 200) / (2 * M_PI), 1e-9));
}

TEST(Continuous, TheGroupKeepsTheDiagramsNames) {
  Model m = BuildXml(kSpringLoop);
  EXPECT_TRUE(m.FindOutput("mass.x"));
  EXPECT_TRUE(m.FindOutput("spring.out"));
  EXPECT_TRUE(m.FindInput("mass.F_x"));
  const LinearModel lin = Linearize(m, {RequireInput(m, "mass.F_x")}, {RequireOutput(m, "mass.x")});
  EXPECT_EQ(lin.state_names[0], "mass.x");
  // The response to a force at 0.1 Hz is 1/(m(ω0² − ω²)) for this spring,
  // up to the hold's phase: magnitude to 1e-6.
  const double w0 = std::sqrt(kG / 0.5 + 100), w = 2 * M_PI * 0.1;
  EXPECT_NEAR(std::abs(lin.Response(0.1)), 1 / (w0 * w0 - w * w), 1e-6 / (w0 * w0));
}

TEST(Continuous, NonlinearGroupsConvergeAtFourthOrder) {
  // A pendulum whose spring passes a Saturation that never clips: the
  // exact hold of the linear loop is the reference; rk4's error falls 16×
  // when the sub-steps double.
  auto error = [](int substeps) {
    std::string xml = kSpringLoop;
    xml.replace(xml.find("rate=\"2048\" duration=\"600\""), 26,
                fmt::format("rate=\"64\" duration=\"20\" substeps=\"{}\"", substeps));
    std::string clipped = xml;
    clipped.replace(clipped.find("<connect from=\"spring.out\" to=\"mass.F_x\"/>"),
                    std::string("<connect from=\"spring.out\" to=\"mass.F_x\"/>").size(),
                    R"(<block name="clip" type="Saturation"><param name="limit" value="1"/></block>
                       <connect from="spring.out" to="clip.in"/><connect from="clip.out" to="mass.F_x"/>)");
    Model exact = BuildXml(xml), rk = BuildXml(clipped);
    EXPECT_FALSE(rk.groups.at(0).linear);
    auto a = RunProbes(exact), b = RunProbes(rk);
    double worst = 0;
    for (size_t k = 0; k < a["x"].size(); ++k)
      worst = std::max(worst, std::abs(a["x"][k] - b["x"][k]));
    return worst;
  };
  const double e1 = error(1), e2 = error(2), e4 = error(4);
  EXPECT_GT(e1 / e2, 13);
  EXPECT_LT(e1 / e2, 19);
  EXPECT_GT(e2 / e4, 13);
  EXPECT_LT(e2 / e4, 19);
  EXPECT_LT(e4, 1e-3 * 1e-6);
}

TEST(Continuous, CheckPrintsTheGroups) {
  const std::string path = WriteTemp("spring.xml", kSpringLoop);
  const CliResult r = RunCli("check " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("continuous groups:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mass, spring"), std::string::npos) << r.out;
}

}  // namespace e2e::test

namespace e2e::test {

TEST(Continuous, AStateSpaceFromLinearizeStepsAsTheDiagramItCameFrom) {
  const std::string mirror = WriteTemp("mirror.xml", R"(<diagram name="m" rate="4096" duration="1">
    <block name="f" type="Step"><param name="after" value="1e-3"/></block>
    <block name="mirror" type="RigidBody"><param name="preset" value="SOS"/></block>
    <connect from="f.out" to="mirror.F_x"/><probe name="x" signal="mirror.x"/></diagram>)");
  const std::string dir = mirror.substr(0, mirror.rfind('/'));
  const CliResult lin =
      RunCli("linearize " + mirror + " --in mirror.F_x --out mirror.x -o " + dir + "/ss.json");
  ASSERT_EQ(lin.status, 0) << lin.err;
  std::string xml = R"(<diagram name="s" rate="4096" duration="1">
    <block name="f" type="Step"><param name="after" value="1e-3"/></block>
    <block name="ss" type="StateSpace"><param name="file" value=")" +
                    dir + R"(/ss.json"/></block>
    <connect from="f.out" to="ss.in1"/><probe name="x" signal="ss.out1"/></diagram>)";
  Model a = LoadModel(mirror, StandardPrimitives()), b = BuildXml(xml);
  auto ra = RunProbes(a), rb = RunProbes(b);
  ASSERT_EQ(ra["x"].size(), rb["x"].size());
  double scale = 0, worst = 0;
  for (size_t k = 0; k < ra["x"].size(); ++k) {
    scale = std::max(scale, std::abs(ra["x"][k]));
    worst = std::max(worst, std::abs(ra["x"][k] - rb["x"][k]));
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(worst, 1e-12 * scale);
}

}  // namespace e2e::test
