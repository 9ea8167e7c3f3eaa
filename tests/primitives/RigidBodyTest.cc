// The RigidBody against solutions of eqs. (32)–(34) computed here, apart
// from the primitive: the continuous matrices are written out again from the
// equations, and the solution is x(t) = x_eq + V·e^{Λt}·V⁻¹·(x0 − x_eq) from
// an eigen-decomposition (not the matrix exponential the primitive uses).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "primitives/RigidBody.h"
#include "tests/Harness.h"

namespace e2e::test {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Geometry {
  double m, R, H, l, b, R1, R2;
};
const Geometry kSOS{0.24, 0.038, 0.025, 0.248, 9.85e-4, 7.92e-3, 3.80e-2};
const Geometry kLOS{10.5, 0.125, 0.10, 0.442, 6.83e-3, 1.67e-2, 0.126};

struct Model3 {
  double wx2, wt2, wp2, l, b, m, I, gx, gt, gp;
};

Model3 Equations(const Geometry& g, double gx, double gt, double gp, double I = 0) {
  const double grav = 9.81;
  if (I == 0) I = g.m * (3 * g.R * g.R + g.H * g.H) / 12;  // eq. (2)
  return {grav / g.l,                                      // eq. (29)
          g.m * grav * g.b * (g.l + g.b) / (I * g.l),      // eq. (30)
          g.m * grav * g.R1 * g.R2 / (I * g.l),            // eq. (31)
          g.l,
          g.b,
          g.m,
          I,
          gx,
          gt,
          gp};
}

// dX/dt = A X + const for states (x, θ, φ, ẋ, θ̇, φ̇), eqs. (32)–(34).
Mat6 Continuous(const Model3& e) {
  Mat6 a = Mat6::Zero();
  a(0, 3) = a(1, 4) = a(2, 5) = 1;
  a.row(3) << -e.wx2, e.wx2 * e.b, 0, -e.gx, 0, 0;
  a.row(4) << e.wt2 / (e.l + e.b), -e.wt2, 0, 0, -e.gt, 0;
  a.row(5) << 0, 0, -e.wp2, 0, 0, -e.gp;
  return a;
}

Vec6 Analytic(const Mat6& a, const Vec6& x0, const Vec6& eq, double t) {
  Eigen::EigenSolver<Mat6> es(a);
  const Eigen::Matrix<std::complex<double>, 6, 6> v = es.eigenvectors();
  const Eigen::Matrix<std::complex<double>, 6, 1> c =
      v.inverse() * (x0 - eq).cast<std::complex<double>>();
  Eigen::Matrix<std::complex<double>, 6, 1> r = Eigen::Matrix<std::complex<double>, 6, 1>::Zero();
  for (int j = 0; j < 6; ++j) r += v.col(j) * (c(j) * std::exp(es.eigenvalues()(j) * t));
  return eq + r.real();
}

std::string MirrorXml(const std::string& extra, const std::string& drives = "") {
  return R"(<diagram name="m" rate="16384" duration="20">
      <block name="m" type="RigidBody"><param name="preset" value="SOS"/>
        <param name="gamma_x" value="0.01"/><param name="gamma_pitch" value="0.02"/>
        <param name="gamma_yaw" value="0.03"/>)" +
         extra + "</block>" + drives + R"(
      <probe name="x" signal="m.x"/><probe name="pitch" signal="m.pitch"/>
      <probe name="yaw" signal="m.yaw"/></diagram>)";
}

void ExpectMatches(std::map<std::string, std::vector<double>>& p, const Mat6& a, const Vec6& x0,
                   const Vec6& eq) {
  double worst = 0;
  const char* names[] = {"x", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    double scale = 0;
    for (double v : p[names[i]]) scale = std::max(scale, std::fabs(v));
    for (size_t k = 0; k < p[names[i]].size(); k += 997) {
      const Vec6 want = Analytic(a, x0, eq, k / 16384.0);
      worst = std::max(worst, std::fabs(p[names[i]][k] - want(i)) / scale);
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(RigidBody, FreeRingDownMatchesTheAnalyticSolution) {
  Model m = BuildXml(MirrorXml(R"(<param name="x0" value="1e-6"/><param name="pitch0" value="2e-6"/>
      <param name="yaw0" value="-1e-6"/><param name="pitch_dot0" value="1e-6"/>)"));
  auto p = RunProbes(m);
  Vec6 x0;
  x0 << 1e-6, 2e-6, -1e-6, 0, 1e-6, 0;
  ExpectMatches(p, Continuous(Equations(kSOS, 0.01, 0.02, 0.03)), x0, Vec6::Zero());
}

TEST(RigidBody, DrivenResponseMatchesTheAnalyticSolution) {
  // Constant drives switched on at t = 0 (held inputs: the ZOH is exact).
  const double xsp = 2e-6, ysp = 1e-6, F = 1e-5, tp = 2e-9, ty = -1e-9;
  Model m = BuildXml(MirrorXml(R"(<param name="pitch0" value="1e-6"/>)", R"(
      <block name="a" type="Constant"><param name="value" value="2e-6"/></block>
      <block name="b" type="Constant"><param name="value" value="1e-6"/></block>
      <block name="c" type="Constant"><param name="value" value="1e-5"/></block>
      <block name="d" type="Constant"><param name="value" value="2e-9"/></block>
      <block name="e" type="Constant"><param name="value" value="-1e-9"/></block>
      <connect from="a.out" to="m.x_sp"/><connect from="b.out" to="m.yaw_sp"/>
      <connect from="c.out" to="m.F_x"/><connect from="d.out" to="m.tau_pitch"/>
      <connect from="e.out" to="m.tau_yaw"/>)"));
  auto p = RunProbes(m);
  const Model3 e = Equations(kSOS, 0.01, 0.02, 0.03);
  // The static equilibrium of eqs. (69)–(71), solved by hand:
  //   x − x_sp − bθ = F/(m ωx²),  θ·ωθ²·l/(l+b) = τp/I + ωθ²·F/(m ωx² (l+b)),
  //   φ = φ_sp + τy/(I ωφ²).
  const double theta =
      (tp / e.I + e.wt2 * F / (e.m * e.wx2 * (e.l + e.b))) / (e.wt2 * e.l / (e.l + e.b));
  Vec6 eq;
  eq << xsp + e.b * theta + F / (e.m * e.wx2), theta, ysp + ty / (e.I * e.wp2), 0, 0, 0;
  Vec6 x0;
  x0 << 0, 1e-6, 0, 0, 0, 0;
  ExpectMatches(p, Continuous(e), x0, eq);
}

// Prony's method: a sampled sum of n damped modes obeys a linear recursion
// of order 2n; its characteristic roots are z = e^{sT}.
std::vector<std::complex<double>> Prony(const std::vector<double>& y, int order, double rate) {
  const int rows = static_cast<int>(y.size()) - order;
  Eigen::MatrixXd a(rows, order);
  Eigen::VectorXd rhs(rows);
  for (int k = 0; k < rows; ++k) {
    for (int j = 0; j < order; ++j) a(k, j) = y[k + order - 1 - j];
    rhs(k) = y[k + order];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(rhs);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(order, order);
  companion.row(0) = c.transpose();
  for (int j = 1; j < order; ++j) companion(j, j - 1) = 1;
  Eigen::EigenSolver<Eigen::MatrixXd> es(companion);
  std::vector<std::complex<double>> s;
  for (int j = 0; j < order; ++j) {
    const std::complex<double> z = es.eigenvalues()(j);
    if (z.imag() > 0) s.push_back(std::log(z) * rate);
  }
  std::sort(s.begin(), s.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  return s;
}

struct Frequencies {
  double omega1, omega2, omega3;  // eigen-frequencies, Hz
};

// Ring-down of the mirror alone at 64 Hz; the eigen-frequencies from the
// simulated x(t) and φ(t).
Frequencies RingDown(const std::string& preset, const std::string& inertia = "") {
  Model m = BuildXml(R"(<diagram name="r" rate="64" duration="60">
      <block name="m" type="RigidBody"><param name="preset" value=")" +
                     preset + R"("/><param name="x0" value="1e-6"/>
      <param name="pitch0" value="1e-5"/><param name="yaw0" value="1e-6"/>)" +
                     inertia + R"(</block>
      <probe name="x" signal="m.x"/><probe name="yaw" signal="m.yaw"/></diagram>)");
  auto p = RunProbes(m);
  const auto planar = Prony(p["x"], 4, 64);
  const auto yaw = Prony(p["yaw"], 2, 64);
  return {planar.at(0).imag() / (2 * M_PI), planar.at(1).imag() / (2 * M_PI),
          yaw.at(0).imag() / (2 * M_PI)};
}

TEST(RigidBody, RingDownsGiveTheEigenAndNaturalFrequencies) {
  for (const auto& [name, g] : {std::pair{"SOS", kSOS}, std::pair{"LOS", kLOS}}) {
    const Frequencies f = RingDown(name);
    const Model3 e = Equations(g, 0, 0, 0);
    // Undamped eigen-frequencies: det P(s) = 0 (eq. 38) is a quadratic in s².
    const double tr = e.wx2 + e.wt2, det = e.wx2 * e.wt2 * e.l / (e.l + e.b);
    const double o1 = std::sqrt((tr - std::sqrt(tr * tr - 4 * det)) / 2) / (2 * M_PI);
    const double o2 = std::sqrt((tr + std::sqrt(tr * tr - 4 * det)) / 2) / (2 * M_PI);
    EXPECT_NEAR(f.omega1 / o1, 1, 1e-8) << name;
    EXPECT_NEAR(f.omega2 / o2, 1, 1e-8) << name;
    EXPECT_NEAR(f.omega3 / (std::sqrt(e.wp2) / (2 * M_PI)), 1, 1e-8) << name;
    // Eq. (40) is the same root written out.
    const double k = g.m * g.b * (g.l + g.b) / e.I, q = g.m * g.b * g.b / e.I;
    const double eq40 = 9.81 / (2 * g.l) * (1 + k - std::sqrt((1 - k) * (1 - k) + 4 * q));
    EXPECT_NEAR(std::sqrt(eq40) / (2 * M_PI) / o1, 1, 1e-12);
    // The natural frequencies (eqs. 29–30) back from the measured pair:
    // Ω1² + Ω2² = ωx² + ωθ² and Ω1²·Ω2² = ωx²·ωθ²·l/(l + b).
    const double w1 = std::pow(2 * M_PI * f.omega1, 2), w2 = std::pow(2 * M_PI * f.omega2, 2);
    const double s = w1 + w2, pr = w1 * w2 * (g.l + g.b) / g.l;
    const double nat_lo = (s - std::sqrt(s * s - 4 * pr)) / 2,
                 nat_hi = (s + std::sqrt(s * s - 4 * pr)) / 2;
    EXPECT_NEAR(std::max(nat_lo, nat_hi) / std::max(e.wx2, e.wt2), 1, 1e-7) << name;
    EXPECT_NEAR(std::min(nat_lo, nat_hi) / std::min(e.wx2, e.wt2), 1, 1e-7) << name;
  }
}

TEST(RigidBody, PrintedTablesAgreeWithinTheirRoundingOnceTheirInertiaIsUsed) {
  // LOS: Table 4's theory column from eq. (2)'s I = 4.98e-2 kg m², to its 3 digits.
  const Frequencies los = RingDown("LOS");
  EXPECT_NEAR(los.omega1, 0.591, 0.0006);
  EXPECT_NEAR(los.omega2, 0.759, 0.0011);  // 0.7595: printed as 0.759
  EXPECT_NEAR(los.omega3, 0.499, 0.0011);  // 0.4996: printed as 0.499
  // SOS: eq. (2) gives I = 9.91e-5 and Table 2 prints 9.78e-5, but Tables 3
  // and 4 follow from I ≈ 9.877e-5 (docs/mirror-model.md).
  const Frequencies from_eq2 = RingDown("SOS");
  EXPECT_GT(std::fabs(from_eq2.omega1 - 0.769), 0.001);
  const Frequencies sos = RingDown("SOS", R"(<param name="I_pitch" value="9.877e-5"/>
      <param name="I_yaw" value="9.877e-5"/>)");
  EXPECT_NEAR(sos.omega1, 0.769, 0.0005);
  EXPECT_NEAR(sos.omega2, 1.004, 0.0005);
  EXPECT_NEAR(sos.omega3, 0.856, 0.0005);
}

TEST(RigidBody, OnlyTheReactionsReadTheSuspensionPointDirectly) {
  Model m = BuildXml(MirrorXml(""));
  const Block& b = *m.blocks[0].block;
  EXPECT_EQ(b.state_names(),
            (std::vector<std::string>{"x", "pitch", "yaw", "x_dot", "pitch_dot", "yaw_dot"}));
  ASSERT_EQ(b.inputs().size(), 9u);
  ASSERT_EQ(b.outputs().size(), 7u);
  for (int o : {0, 1, 2, 5}) EXPECT_FALSE(b.outputs()[o].feedthrough()) << o;
  EXPECT_EQ(b.outputs()[3].reads, std::vector<int>{0});  // F_sp reads x_sp
  EXPECT_EQ(b.outputs()[4].reads, std::vector<int>{1});  // tau_yaw_sp reads yaw_sp
  EXPECT_EQ(b.outputs()[6].reads, std::vector<int>{7});  // tau_pitch_sp reads pitch_sp
  for (int i : {2, 3, 4, 5, 6, 8}) EXPECT_FALSE(b.ReadsDirectly(i)) << i;
}

TEST(RigidBody, TheWiresPullTheSuspensionPointWithTheTensionTimesTheirAngle) {
  // F_sp = T·(x − b·θ − x_sp)/l and τ_yaw_sp = T·R1·R2/l·(φ − φ_sp), T = (m + m_load)·g;
  // x_low = x + d_load·θ. The state from the initial values, the
  // suspension point from Constants.
  const std::string xml = R"(<diagram name="r" rate="1000" duration="0.001">
    <block name="xs" type="Constant"><param name="value" value="2e-6"/></block>
    <block name="ys" type="Constant"><param name="value" value="3e-6"/></block>
    <block name="mirror" type="RigidBody"><param name="preset" value="LOS"/>
      <param name="m_load" value="4"/><param name="d_load" value="0.05"/>
      <param name="x0" value="1e-5"/><param name="pitch0" value="2e-5"/><param name="yaw0" value="-1e-5"/>
    </block>
    <connect from="xs.out" to="mirror.x_sp"/><connect from="ys.out" to="mirror.yaw_sp"/>
    <probe name="f" signal="mirror.F_sp"/><probe name="t" signal="mirror.tau_yaw_sp"/>
    <probe name="low" signal="mirror.x_low"/></diagram>)";
  Model m = BuildXml(xml);
  auto r = RunProbes(m);
  const double T = (10.5 + 4) * 9.81, l = 0.442, b = 6.83e-3;
  EXPECT_NEAR(r["f"][0], T * (1e-5 - b * 2e-5 - 2e-6) / l, 1e-18);
  EXPECT_NEAR(r["t"][0], T * 1.67e-2 * 0.126 / l * (-1e-5 - 3e-6), 1e-18);
  EXPECT_NEAR(r["low"][0], 1e-5 + 0.05 * 2e-5, 1e-20);
}

TEST(RigidBody, ResultsDoNotDependOnTheStepBeyondTheHold) {
  // Free motion is exact at any step: 64 Hz and 16384 Hz agree at common times.
  auto at = [](double rate) {
    ModelOptions o;
    o.rate = rate;
    Model m = BuildXml(MirrorXml(R"(<param name="pitch0" value="1e-6"/>)"), o);
    return RunProbes(m)["pitch"];
  };
  const auto coarse = at(64), fine = at(16384);
  for (size_t k = 0; k < coarse.size(); k += 64)
    EXPECT_NEAR(coarse[k], fine[k * 256], 1e-9 * 1e-6) << k;
}

}  // namespace e2e::test
