#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/Linearize.h"
#include "primitives/Filter.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

// A pendulum written by someone who never thought about linearization: it
// declares no linearity. Symplectic Euler at T = 1/rate:
//   p ← p − T·ω²·sin(q) + T·torque,   q ← q + T·p   (the new p)
class Pendulum final : public Primitive<Pendulum> {
 public:
  Pendulum(double w2, double dt, double q0)
      : Primitive(Signature().In("torque").Out("q", "rad", Through::None).State("q").State("p")),
        w2_(w2),
        dt_(dt),
        q0_(q0) {}
  void Initialize(const Frame& f) const override {
    f.x[0] = q0_;
    f.x[1] = 0;
  }
  void Output(const Frame& f, Tick) const override { f.out[0] = f.x[0]; }
  void Update(const Frame& f, Tick) const override {
    const double p = f.x[1] - dt_ * w2_ * std::sin(f.x[0]) + dt_ * *f.in[0];
    f.x[1] = p;
    f.x[0] += dt_ * p;
  }

 private:
  double w2_, dt_, q0_;
};

const PrimitiveType kPendulum{"Pendulum",
                              "a pendulum that does not declare itself linear",
                              {Num("w2", "1", "1/s²", ""), Num("q0", "0", "rad", "")},
                              [](const Params& p, const BuildContext& c) -> std::unique_ptr<Block> {
                                return std::make_unique<Pendulum>(p.Number("w2"), 1 / c.rate,
                                                                  p.Number("q0"));
                              }};

}  // namespace

// About q0 the small-signal stiffness is ω²·cos(q0). The one-step map's
// Jacobian [[1 − T²k, T], [−T·k, 1]] (k = ω²cos q0) has eigenvalues e^{±iθ}
// with cos θ = 1 − T²k/2: a mode at θ·rate/2π with no damping. Unit
// differences would give sin(1)·ω²cos(q0) instead: 16% low in k.
TEST(Linearize, ABlockThatDoesNotDeclareLinearityGetsCorrectSmallSignalModes) {
  const Catalogue only({&kPendulum});
  const double rate = 64, w2 = 4 * M_PI * M_PI, q0 = 0.7;
  const std::string path = WriteTemp("pendulum.xml", R"(<diagram name="p" rate="64">
      <block name="pend" type="Pendulum"><param name="w2" value="4*pi^2"/>
        <param name="q0" value="0.7"/></block>
    </diagram>)");
  ModelOptions o;
  o.need_duration = false;
  const Model m = LoadModel(path, only, o);
  EXPECT_FALSE(m.blocks[0].block->linear());
  const LinearModel lin = Linearize(m, {}, {});
  ASSERT_EQ(lin.A.rows(), 2);
  const double T = 1 / rate, k = w2 * std::cos(q0);
  EXPECT_NEAR(lin.A(1, 0), -T * k, 1e-9 * T * k);
  EXPECT_NEAR(lin.A(0, 0), 1 - T * T * k, 1e-9);
  const auto modes = OscillatingModes(lin);
  ASSERT_EQ(modes.size(), 1u);
  const double theta = std::acos(1 - T * T * k / 2);
  EXPECT_NEAR(modes[0].f_hz, theta * rate / (2 * M_PI), 1e-7);
  EXPECT_NEAR(modes[0].gamma, 0, 1e-6);
}

}  // namespace e2e::test

namespace e2e::test {

// A filter module of 20 sections with resonances near 0.6 Hz at 16384 Hz, in
// a loop with a gain: the transfer function matches the product of the
// sections' own responses, closed through the loop, to 1e-9 at every
// frequency, resonances included. (Through a dense (zI − A)⁻¹ of the 40
// states it does not.)
TEST(FrequencyResponse, ALongCascadeIsAsAccurateAsItsSections) {
  std::string design;
  for (int j = 0; j < 20; ++j) {
    const double f = 0.5 + 0.01 * j;
    // One section each: a 30 dB resonance of Q 30 (a zero2 alone would be
    // an improper factor, completed by foton with poles of its own).
    design += (j ? "*" : "") + std::string("resgain(") + std::to_string(f) + ",30,30)";
  }
  const std::string xml = R"(<diagram name="c" rate="16384">
      <block name="f" type="FilterBank"><param name="design" value=")" +
                          design + R"("/></block>
      <block name="k" type="Gain"><param name="k" value="-0.3"/></block>
      <block name="z" type="Delay"/>
      <block name="s" type="Sum"/>
      <connect from="s.out" to="f.in"/><connect from="f.out" to="z.in"/>
      <connect from="z.out" to="k.in"/><connect from="k.out" to="s.in2"/>
    </diagram>)";
  ModelOptions o;
  o.need_duration = false;
  const Model m = BuildXml(xml, o);
  const int fb = m.FindBlock("f");
  const Cascade& c = dynamic_cast<const Filter&>(*m.blocks[fb].block).cascade();
  ASSERT_EQ(c.sections.size(), 20u);
  std::vector<double> f;
  for (double x = 0.3; x < 1.0; x += 0.0013) f.push_back(x);
  const auto h = FrequencyResponse(m, m.FindInputs("s.in1"), *m.FindOutput("f.out"), f);
  const LinearModel lin = Linearize(m, {m.FindInputs("s.in1")}, {*m.FindOutput("f.out")});
  double worst = 0, worst_dense = 0;
  for (size_t j = 0; j < f.size(); ++j) {
    // f.out = F·(e + k·z⁻¹·f.out)  ⇒  f.out/e = F / (1 − k·z⁻¹·F)
    const Complex zinv = std::exp(Complex(0, -2 * M_PI * f[j] / 16384));
    const Complex F = c.Response(f[j], 16384);
    const Complex want = F / (1.0 + 0.3 * zinv * F);
    worst = std::max(worst, std::abs(h[j] / want - 1.0));
    worst_dense = std::max(worst_dense, std::abs(lin.Response(f[j]) / want - 1.0));
  }
  EXPECT_LT(worst, 1e-9) << "dense (zI - A)^-1 gives " << worst_dense;
}

}  // namespace e2e::test
