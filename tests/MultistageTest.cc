// The multi-stage suspensions of boxes/multistage.xml against the equations
// of the published Matlab model they take their parameters from (quadopt.m
// v14, ssmake4pv2eMB2.m, symbexport4.m: docs/suspensions.md), assembled here
// stage by stage apart from the engine, and the examples' seismic isolation
// and spectra.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Spectrum.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

constexpr double kG = 9.81;

// One stage of the published model: a body on the wires above it.
struct Stage {
  double m, I_pitch, I_yaw;  // the body
  double l, n_top, n_body;   // wire length, transverse half-separations
  double s;                  // longitudinal half-separation of the wires
  double nw, r, Y;           // wires, their radius and Young's modulus
  double d_above, d_below;   // break-offs: above this body, below it (for the next stage)
};

// The quadruple of quadopt.m v14 (silica test mass), top to bottom.
std::vector<Stage> Quad() {
  const double ir = 0.17, ix = 0.2, m2 = 39.6, m3 = 39.6;
  const double i2 = m2 * (ir * ir / 4 + ix * ix / 12), i3 = m3 * (ir * ir / 4 + ix * ix / 12);
  return {{22.11, 0.0712, 0.4547, 0.445, 0.25, 0.09, 0, 2, 540e-6, 2.2e11, 0.001, 0.001},
          {22.011, 0.0598, 0.5205, 0.3085, 0.2, 0.06, 0.003, 4, 350e-6, 2.2e11, 0.001, 0.001},
          {m2, i2, i2, 0.341, 0.14, ir + 0.0062, 0.003, 4, 310e-6, 2.2e11, 0.001, 0.001},
          {m3, i3, i3, 0.6, ir + 0.0012, ir + 0.0012, 0.015, 4, 200e-6, 7e10, 0.001, 0}};
}

// The undamped longitudinal–pitch and yaw frequencies (Hz) of the chain,
// from the stiffness the published model's matrix elements give: per stage
// j, wires inclined by cos c_j in the transverse plane with tension
// T_j = g·(mass they carry), stiffness k_j = Y·π·r²/l·nw/2; pendulum terms
// T/(c·l) in x, T·d·(d + c·l)/(c·l) in pitch at each break-off d and
// T·d_a·d_b/(c·l) between neighbours; the wires' stretch across ±s,
// 2·c²·k·s² − c·T·s²/l + T·s²/(c·l), between neighbours' pitch; in yaw
// T·(n_t·n_b + s²)/(c·l) + 2·k·Δn²·s²/l² − T·Δn²·s²/(c·l³), Δn = n_t − n_b.
// Coordinates (x_j, θ_j) per body; the ground is fixed.
void PublishedFrequencies(const std::vector<Stage>& st, std::vector<double>* lp,
                          std::vector<double>* yaw) {
  const int n = static_cast<int>(st.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n), k = m;
  Eigen::MatrixXd my = Eigen::MatrixXd::Zero(n, n), ky = my;
  for (int j = 0; j < n; ++j) {
    double carried = 0;
    for (int i = j; i < n; ++i) carried += st[i].m;
    const Stage& s = st[j];
    const double dn = s.n_top - s.n_body;
    const double c = std::sqrt(s.l * s.l - dn * dn) / s.l, t = kG * carried;
    const double kw = s.Y * M_PI * s.r * s.r / s.l * s.nw / 2;
    const double cl = c * s.l;
    const double stretch =
        2 * c * c * kw * s.s * s.s - c * t * s.s * s.s / s.l + t * s.s * s.s / (c * s.l);
    const double twist = t * (s.n_top * s.n_body + s.s * s.s) / cl +
                         2 * kw * dn * dn * s.s * s.s / (s.l * s.l) -
                         t * dn * dn * s.s * s.s / (c * s.l * s.l * s.l);
    const int x = 2 * j, p = 2 * j + 1, xu = 2 * j - 2, pu = 2 * j - 1;
    const double da = s.d_above;
    m(x, x) = s.m, m(p, p) = s.I_pitch, my(j, j) = s.I_yaw;
    // this body's own terms from the wires above it
    k(x, x) += t / cl;
    k(p, p) += t * da * (da + cl) / cl + stretch;
    k(p, x) -= t * da / cl, k(x, p) -= t * da / cl;
    ky(j, j) += twist;
    if (j == 0) continue;
    const double db = st[j - 1].d_below;
    k(xu, xu) += t / cl;
    k(x, xu) -= t / cl, k(xu, x) -= t / cl;
    k(pu, pu) += t * db * (db + cl) / cl + stretch;
    k(pu, p) += t * db * da / cl - stretch, k(p, pu) += t * db * da / cl - stretch;
    k(pu, xu) += t * db / cl, k(xu, pu) += t * db / cl;
    k(pu, x) -= t * db / cl, k(x, pu) -= t * db / cl;
    k(p, xu) += t * da / cl, k(xu, p) += t * da / cl;
    ky(j - 1, j - 1) += twist;
    ky(j, j - 1) -= twist, ky(j - 1, j) -= twist;
  }
  auto hz = [](const Eigen::MatrixXd& kk, const Eigen::MatrixXd& mm) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(kk, mm);
    std::vector<double> f;
    for (int i = 0; i < es.eigenvalues().size(); ++i)
      f.push_back(std::sqrt(es.eigenvalues()(i)) / (2 * M_PI));
    return f;
  };
  *lp = hz(k, m);
  *yaw = hz(ky, my);
}

Model Box(const std::string& type, double rate = 2048) {
  return BuildXml(fmt::format(R"(<diagram name="b" rate="{}" duration="1">
    <include file="multistage.xml"/><block name="sus" type="{}"/></diagram>)",
                              rate, type));
}

void ExpectPublishedModes(const std::string& box, const std::vector<Stage>& stages) {
  Model m = Box(box);
  ASSERT_EQ(m.groups.size(), 1u) << box;
  std::vector<double> lp, yaw;
  PublishedFrequencies(stages, &lp, &yaw);
  const std::vector<Mode> modes = OscillatingModes(Linearize(m, {}, {}));
  ASSERT_EQ(modes.size(), 3 * stages.size()) << box;
  std::vector<double> expected = lp;
  expected.insert(expected.end(), yaw.begin(), yaw.end());
  std::sort(expected.begin(), expected.end());
  for (size_t i = 0; i < modes.size(); ++i) {
    EXPECT_NEAR(modes[i].f_hz, expected[i], 1e-9 * expected[i]) << box << " mode " << i;
    EXPECT_LT(std::abs(modes[i].s.real()), 1e-9) << box << " mode " << i;
  }
}

}  // namespace

TEST(Multistage, QuadModesAreThoseOfThePublishedEquations) {
  ExpectPublishedModes("QuadPendulum", Quad());
  // The longitudinal modes LIGO quotes for this design.
  std::vector<double> lp, yaw;
  PublishedFrequencies(Quad(), &lp, &yaw);
  for (double f : {0.44, 0.98, 1.98, 3.39})
    EXPECT_TRUE(std::any_of(lp.begin(), lp.end(), [&](double x) { return std::abs(x - f) < 0.01; }))
        << f;
}

TEST(Multistage, TripleAndDoubleModesAreThoseOfThePublishedEquations) {
  std::vector<Stage> q = Quad();
  ExpectPublishedModes("TriplePendulum", {q.begin() + 1, q.end()});
  ExpectPublishedModes("DoublePendulum", {q.begin() + 2, q.end()});
}

TEST(Multistage, TopMassDampingDampsEveryMode) {
  for (const char* box : {"QuadSuspension", "TripleSuspension", "DoubleSuspension"}) {
    Model m = Box(box);
    for (const Mode& mode : OscillatingModes(Linearize(m, {}, {}))) {
      EXPECT_GT(mode.gamma, 0) << box << " " << mode.f_hz;
      EXPECT_LT(mode.q, 100) << box << " " << mode.f_hz;
    }
  }
}

TEST(Multistage, GroundToTestMassFallsAsFToTheMinus2N) {
  const std::pair<const char*, int> cases[] = {
      {"quad_seismic", 4}, {"triple_seismic", 3}, {"double_seismic", 2}};
  for (const auto& [example, stages] : cases) {
    ModelOptions o;
    o.need_duration = false;
    Model m =
        LoadModel(std::string(E2ESIM_EXAMPLES) + "/" + example + ".xml", StandardPrimitives(), o);
    const auto h = FrequencyResponse(m, RequireInput(m, "sus.x_sp"), RequireOutput(m, "sus.x_tm"),
                                     {0.01, 40, 80});
    EXPECT_NEAR(std::abs(h[0]), 1, 1e-3) << example;  // below the modes it follows the ground
    const double slope = std::log2(std::abs(h[1]) / std::abs(h[2]));
    EXPECT_NEAR(slope, 2 * stages, 0.1) << example;
  }
}

TEST(Multistage, QuadTestMassSpectrumOnNlnmGroundIsTheTransferFunctionTimesTheGround) {
  // The run's ASDs against |H(f)| from the linearization, over bands of
  // several bins.
  Model m = LoadModel(std::string(E2ESIM_EXAMPLES) + "/quad_seismic.xml", StandardPrimitives());
  const double rate = m.rate / 8;  // the probes' every="8"
  auto run = RunProbes(m);
  // Both whitened alike by fourth differences (their ratio unchanged):
  // the test mass falls as f⁻⁸ above its modes, past what a Hann window's
  // f⁻³ leakage from the microseism leaves visible.
  // The first 64 s (the modes ringing from rest) are left out.
  auto whiten = [&](std::vector<double> v) {
    v.erase(v.begin(), v.begin() + static_cast<long>(64 * rate));
    for (int pass = 0; pass < 4; ++pass)
      for (size_t i = v.size() - 1; i > 0; --i) v[i] -= v[i - 1];
    v.erase(v.begin(), v.begin() + 4);
    return v;
  };
  WelchOptions w;
  w.segment = 4096;  // 16 s
  const Spectrum g = WelchAsd(whiten(run["ground"]), rate, w),
                 x = WelchAsd(whiten(run["x_tm"]), rate, w);
  ModelOptions o;
  o.need_duration = false;
  Model lin =
      LoadModel(std::string(E2ESIM_EXAMPLES) + "/quad_seismic.xml", StandardPrimitives(), o);
  for (auto [lo, hi] : {std::pair{0.06, 0.22}, {1.2, 1.8}, {4.0, 6.0}, {10.0, 14.0}}) {
    double ratio2 = 0, model2 = 0;
    int bins = 0;
    std::vector<double> fs;
    for (size_t i = 0; i < g.f.size(); ++i)
      if (g.f[i] >= lo && g.f[i] <= hi)
        fs.push_back(g.f[i]), ratio2 += x.asd[i] * x.asd[i] / (g.asd[i] * g.asd[i]), ++bins;
    const auto h =
        FrequencyResponse(lin, RequireInput(lin, "sus.x_sp"), RequireOutput(lin, "sus.x_tm"), fs);
    for (const auto& v : h) model2 += std::norm(v);
    ASSERT_GT(bins, 2);
    EXPECT_NEAR(std::sqrt(ratio2 / model2), 1, 0.15) << lo << "-" << hi << " Hz";
  }
}

}  // namespace e2e::test
