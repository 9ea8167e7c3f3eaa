// What every primitive declares, checked against what it computes: over the
// whole catalogue (each type's sample, and extra shapes below), an output
// declared without feedthrough from an input does not change when that input
// does; OutputAndUpdate is Output then Update to the bit; a block declared
// linear is affine in its inputs and state (superposition); a continuous
// block's own step is the exact hold of the matrices it declares. And for
// every primitive written as a body: its lanes are the scalar body to the
// bit (exact) or within 1e-12 (fused multiply-adds), and its Jacobians are
// those the step has (against central differences).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/core/Body.h"
#include "engine/core/Continuous.h"
#include "engine/diagram/Diagram.h"
#include "primitives/Registry.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

struct Sample {
  std::string label;
  Model model;  // owns the block
  const Block& block() const { return *model.blocks[0].block; }
};

Sample Build(const std::string& type,
             const std::vector<std::pair<std::string, std::string>>& params,
             const std::string& label) {
  Diagram d;
  d.top.name = "declarations";
  BlockDef b;
  b.name = "b";
  b.type = type;
  b.where = SourceLocation{"declarations.xml", 1};
  b.dir = ".";
  for (const auto& [name, value] : params) b.params.push_back({name, value, {}, {}});
  d.top.blocks.push_back(b);
  // An optical component is sampled in its network, which is the block.
  if (const PrimitiveType* t = StandardPrimitives().Find(type)) {
    Surroundings light = LightAround(*t, "b");
    for (BlockDef& e : light.blocks) {
      e.where = b.where;
      d.top.blocks.push_back(e);
    }
    for (ConnectDef& c : light.connects) {
      c.where = b.where;
      d.top.connects.push_back(c);
    }
  }
  ModelOptions options;
  options.need_duration = false;
  options.rate = 1024;
  return {label, BuildModel(d, "declarations", StandardPrimitives(), options)};
}

// Every type by its sample, and shapes the samples do not show.
std::vector<Sample> Samples(std::vector<std::string>* skipped) {
  std::vector<Sample> out;
  for (const PrimitiveType* t : StandardPrimitives().types()) {
    try {
      out.push_back(Build(t->type, t->sample, t->type));
    } catch (const std::exception& e) {
      skipped->push_back(t->type + ": " + e.what());
    }
  }
  out.push_back(
      Build("StateSpace",
            {{"A", "0 1; -4 -0.2"}, {"B", "0 1; 1 0"}, {"C", "1 0; 0 1"}, {"D", "0 0.5; 0 0"}},
            "StateSpace with D"));
  out.push_back(Build("StateSpace",
                      {{"A", "0.5"}, {"B", "1"}, {"C", "2"}, {"D", "1"}, {"domain", "discrete"}},
                      "StateSpace discrete"));
  out.push_back(Build("TransferFunction", {{"num", "2 1 5"}, {"den", "1 0.4 9"}},
                      "TransferFunction biproper"));
  out.push_back(Build("RigidBody",
                      {{"preset", "LOS"}, {"m_load", "3"}, {"d_load", "0.01"}, {"k_pitch", "2"}},
                      "RigidBody with a load"));
  out.push_back(Build("Matrix", {{"rows", "1 2 3; -1 0 4"}}, "Matrix 2x3"));
  out.push_back(Build("Sum", {{"signs", "+-+"}}, "Sum +-+"));
  return out;
}

// One block's values for one call.
struct Values {
  std::vector<double> in, out, x, scratch;
  std::vector<std::uint64_t> words;
  std::vector<const double*> ptr;
  Frame Bind() {
    ptr.resize(in.size());
    for (size_t i = 0; i < in.size(); ++i) ptr[i] = &in[i];
    return Frame{ptr.data(), out.data(), x.data(), words.data(), scratch.data(), 7, 0};
  }
};

Values Start(const Block& b, std::mt19937_64& rng) {
  Values v;
  v.in.resize(b.inputs().size());
  v.out.assign(b.outputs().size(), 0);
  v.x.assign(b.state_names().size() + 1, 0);
  v.scratch.assign(static_cast<size_t>(b.signature().scratch) + 1, 0);
  v.words.assign(static_cast<size_t>(b.signature().words) + 1, 0);
  std::uniform_real_distribution<double> u(-1, 1);
  b.Initialize(v.Bind());
  for (size_t i = 0; i + 1 < v.x.size(); ++i) v.x[i] += 1e-3 * u(rng);
  for (double& in : v.in) in = 1e-3 * u(rng);
  return v;
}

// An input or state with a declared difference step (a cavity's mirror
// positions, now and past) a thousand of those steps from 0: picometres,
// not millimetres, from resonance, where a phase of 10⁴ rad would leave
// the fields only the digits rounding leaves them.
void ScaleDeclared(const Block& b, Values* v) {
  for (size_t i = 0; i < b.signature().state_steps.size(); ++i)
    if (const double step = b.signature().state_steps[i]; step > 0) v->x[i] *= 1e6 * step;
}
void ScaleDeclaredInputs(const Block& b, Values* v) {
  for (size_t i = 0; i < v->in.size(); ++i)
    if (const double step = b.signature().inputs[i].difference_step; step > 0)
      v->in[i] *= 1e6 * step;
}

}  // namespace

TEST(Declarations, HoldForTheWholeCatalogue) {
  std::vector<std::string> skipped;
  const std::vector<Sample> samples = Samples(&skipped);
  // Types whose sample needs a file are left out, and say so.
  for (const std::string& s : skipped) std::cout << "  not sampled: " << s << "\n";
  EXPECT_GE(samples.size(), StandardPrimitives().types().size() - skipped.size() + 6);
  EXPECT_LE(skipped.size(), 3u);
  std::mt19937_64 rng(3);
  const Tick tick{5, 5 / 1024.0};
  int feedthrough_checks = 0, linear_checks = 0;
  for (const Sample& s : samples) {
    const Block& b = s.block();
    SCOPED_TRACE(s.label);
    const Values start = Start(b, rng);
    // No feedthrough: an input the output does not read changes nothing.
    for (size_t i = 0; i < b.inputs().size(); ++i) {
      Values a = start, c = start;
      c.in[i] += 0.37;
      b.Output(a.Bind(), tick);
      b.Output(c.Bind(), tick);
      for (size_t o = 0; o < b.outputs().size(); ++o) {
        const auto& reads = b.outputs()[o].reads;
        if (std::find(reads.begin(), reads.end(), static_cast<int>(i)) != reads.end()) continue;
        EXPECT_EQ(a.out[o], c.out[o]) << b.outputs()[o].name << " changes with "
                                      << b.inputs()[i].name << ", which it does not read";
        ++feedthrough_checks;
      }
    }
    // OutputAndUpdate is Output then Update.
    {
      Values a = start, c = start;
      Frame fa = a.Bind(), fc = c.Bind();
      b.Output(fa, tick);
      b.Update(fa, tick);
      b.OutputAndUpdate(fc, tick);
      EXPECT_EQ(a.out, c.out);
      EXPECT_EQ(a.x, c.x);
      EXPECT_EQ(a.words, c.words);
    }
    // Linear: affine in (inputs, state): F(p + q) + F(0) = F(p) + F(q).
    if (b.linear() && !b.signature().noise) {
      Values zero = start, p = start, q = start, pq = start;
      std::fill(zero.in.begin(), zero.in.end(), 0.0);
      std::fill(zero.x.begin(), zero.x.end(), 0.0);
      std::uniform_real_distribution<double> u(-1, 1);
      for (size_t i = 0; i < q.in.size(); ++i)
        q.in[i] = 1e-3 * u(rng), pq.in[i] = p.in[i] + q.in[i];
      for (size_t i = 0; i + 1 < q.x.size(); ++i) q.x[i] = 1e-3 * u(rng), pq.x[i] = p.x[i] + q.x[i];
      for (Values* v : {&zero, &p, &q, &pq}) {
        Frame f = v->Bind();
        b.Output(f, tick);
        b.Update(f, tick);
      }
      double scale = 1e-300;
      for (double y : pq.out) scale = std::max(scale, std::abs(y));
      for (double y : pq.x) scale = std::max(scale, std::abs(y));
      for (size_t o = 0; o < pq.out.size(); ++o)
        EXPECT_NEAR(pq.out[o] + zero.out[o], p.out[o] + q.out[o], 1e-9 * scale)
            << b.outputs()[o].name << " is not affine";
      for (size_t i = 0; i + 1 < pq.x.size(); ++i)
        EXPECT_NEAR(pq.x[i] + zero.x[i], p.x[i] + q.x[i], 1e-9 * scale)
            << b.state_names()[i] << " is not affine";
      ++linear_checks;
    }
    // A continuous block steps by the exact hold of what it declares.
    if (const ContinuousForm* c = b.Continuous()) {
      Values a = start;
      Frame f = a.Bind();
      b.Output(f, tick);
      b.Update(f, tick);
      const HeldStep h = ZeroOrderHold(c->a, c->b, 1 / 1024.0);
      const Eigen::Map<const Eigen::VectorXd> x0(start.x.data(), c->states()),
          u(start.in.data(), c->inputs());
      const Eigen::VectorXd y = c->c * x0 + c->d * u, x1 = h.ad * x0 + h.bd * u;
      for (int o = 0; o < c->outputs(); ++o)
        EXPECT_NEAR(a.out[o], y(o), 1e-12 * (std::abs(y(o)) + 1e-9)) << b.outputs()[o].name;
      for (int i = 0; i < c->states(); ++i)
        EXPECT_NEAR(a.x[i], x1(i), 1e-12 * (std::abs(x1(i)) + 1e-9)) << b.state_names()[i];
    }
  }
  EXPECT_GT(feedthrough_checks, 50);
  EXPECT_GT(linear_checks, 8);
}

namespace {

// kLanes lanes of one block, each from its own start, through the body's
// lane kernel (one call of Output then Update, or OutputAndUpdate), and
// the same lanes one by one through the scalar block.
constexpr int kLanes = 2 * kLaneGroup;

struct LaneRun {
  std::vector<std::vector<double>> out, x;
  std::vector<std::vector<std::uint64_t>> words;
};

LaneRun ByLanes(const Block& b, const std::vector<Values>& starts, bool fma, bool both, Tick tick) {
  const Signature& s = b.signature();
  const int ni = static_cast<int>(s.inputs.size()), no = static_cast<int>(s.outputs.size()),
            nx = static_cast<int>(s.states.size()), nw = s.words, ns = s.scratch;
  std::vector<double> in(static_cast<size_t>(ni) * kLanes), out(static_cast<size_t>(no) * kLanes),
      x(static_cast<size_t>(nx) * kLanes + 1), scratch(static_cast<size_t>(ns) * kLanes + 1);
  std::vector<std::uint64_t> words(static_cast<size_t>(nw) * kLanes + 1);
  for (int l = 0; l < kLanes; ++l) {
    for (int i = 0; i < ni; ++i) in[i * kLanes + l] = starts[l].in[i];
    for (int i = 0; i < nx; ++i) x[i * kLanes + l] = starts[l].x[i];
    for (int i = 0; i < nw; ++i) words[i * kLanes + l] = starts[l].words[i];
  }
  std::vector<const double*> ins(ni + 1);
  for (int i = 0; i < ni; ++i) ins[i] = in.data() + i * kLanes;
  LaneOptions options;
  options.fma = fma;
  const std::vector<const Block*> lanes(kLanes, &b);
  const auto kernel = b.body()->lanes(lanes, options);
  EXPECT_TRUE(kernel);
  if (!kernel) return {};
  const LaneFrame f{ins.data(), out.data(),   kLanes, x.data(), scratch.data(),
                    kLanes,     words.data(), 0,      kLanes};
  if (both) {
    kernel->OutputAndUpdate(f, kLanes, tick);
  } else {
    kernel->Output(f, kLanes, tick);
    kernel->Update(f, kLanes, tick);
  }
  LaneRun r;
  r.out.assign(kLanes, std::vector<double>(no));
  r.x.assign(kLanes, std::vector<double>(nx));
  r.words.assign(kLanes, std::vector<std::uint64_t>(nw));
  for (int l = 0; l < kLanes; ++l) {
    for (int i = 0; i < no; ++i) r.out[l][i] = out[i * kLanes + l];
    for (int i = 0; i < nx; ++i) r.x[l][i] = x[i * kLanes + l];
    for (int i = 0; i < nw; ++i) r.words[l][i] = words[i * kLanes + l];
  }
  return r;
}

}  // namespace

TEST(Declarations, BodiesAsLanesAreTheScalarBody) {
  std::vector<std::string> skipped;
  const std::vector<Sample> samples = Samples(&skipped);
  std::mt19937_64 rng(11);
  const Tick tick{5, 5 / 1024.0};
  int bodies = 0;
  for (const Sample& s : samples) {
    const Block& b = s.block();
    if (!b.body()) continue;
    SCOPED_TRACE(s.label);
    ++bodies;
    std::vector<Values> starts;
    for (int l = 0; l < kLanes; ++l) {
      Values v = Start(b, rng);
      // Each lane its own random stream (a noise source's words differ).
      Frame f = v.Bind();
      f.stream = 100 + l;
      std::fill(v.x.begin(), v.x.end(), 0.0);
      b.Initialize(f);
      std::uniform_real_distribution<double> u(-1, 1);
      for (size_t i = 0; i + 1 < v.x.size(); ++i) v.x[i] += 1e-3 * u(rng);
      ScaleDeclared(b, &v);
      ScaleDeclaredInputs(b, &v);
      // Every third lane a step ahead in its words (a Gaussian spare held
      // in some lanes and not in others).
      if (b.signature().words > 0 && l % 3 == 0) {
        Values ahead = v;
        Frame g = ahead.Bind();
        b.Output(g, tick);
        v.words = ahead.words;
      }
      starts.push_back(v);
    }
    for (const bool both : {false, true}) {
      std::vector<Values> scalar = starts;
      for (Values& v : scalar) {
        Frame f = v.Bind();
        b.Output(f, tick);
        b.Update(f, tick);
      }
      const LaneRun exact = ByLanes(b, starts, false, both, tick);
      const LaneRun fast = ByLanes(b, starts, true, both, tick);
      if (exact.out.empty() || fast.out.empty()) continue;
      for (int l = 0; l < kLanes; ++l) {
        const std::vector<double> xs(scalar[l].x.begin(), scalar[l].x.end() - 1);
        const std::vector<std::uint64_t> ws(scalar[l].words.begin(), scalar[l].words.end() - 1);
        EXPECT_EQ(exact.out[l], scalar[l].out) << "lane " << l;
        EXPECT_EQ(exact.x[l], xs) << "lane " << l;
        EXPECT_EQ(exact.words[l], ws) << "lane " << l;
        for (size_t o = 0; o < xs.size(); ++o)
          EXPECT_NEAR(fast.x[l][o], xs[o], 1e-12 * (std::abs(xs[o]) + 1e-300)) << "lane " << l;
        for (size_t o = 0; o < scalar[l].out.size(); ++o)
          EXPECT_NEAR(fast.out[l][o], scalar[l].out[o],
                      1e-12 * (std::abs(scalar[l].out[o]) + 1e-300))
              << "lane " << l;
      }
    }
  }
  EXPECT_GE(bodies, 18);
}

TEST(Declarations, BodiesGiveTheJacobiansOfTheirStep) {
  std::vector<std::string> skipped;
  const std::vector<Sample> samples = Samples(&skipped);
  std::mt19937_64 rng(5);
  const Tick tick{5, 5 / 1024.0};
  for (const Sample& s : samples) {
    const Block& b = s.block();
    if (!b.body() || b.signature().noise) continue;
    SCOPED_TRACE(s.label);
    Values start = Start(b, rng);
    // An input with a declared difference step starts a thousand steps from
    // 0 (a cavity's mirrors picometres, not millimetres, from resonance:
    // there a phase of 10⁴ rad would leave differences only 4 digits).
    ScaleDeclaredInputs(b, &start);
    ScaleDeclared(b, &start);
    const Jacobians j =
        b.body()->jacobians(b, start.x.data(), start.in.data(), start.words.data(), tick);
    const size_t nx = b.state_names().size(), nu = b.inputs().size(), ny = b.outputs().size();
    // Differences of the scalar step, column by column, of fourth order
    // (8·(f(h) − f(−h)) − (f(2h) − f(−2h)))/12h, h ten thousand of the steps
    // a block declares for them (a cavity's length: a femtometre; nearer,
    // the differences are rounding), else 1e-6.
    for (size_t k = 0; k < nx + nu; ++k) {
      const double declared =
          k < nx ? b.signature().state_steps[k] : b.signature().inputs[k - nx].difference_step;
      const double h = declared > 0 ? 1e4 * declared : 1e-6;
      std::vector<Values> at;
      for (const double by : {h, -h, 2 * h, -2 * h}) {
        Values v = start;
        (k < nx ? v.x[k] : v.in[k - nx]) += by;
        Frame f = v.Bind();
        b.Output(f, tick);
        b.Update(f, tick);
        at.push_back(std::move(v));
      }
      auto difference = [&](auto value) {
        return (8 * (value(at[0]) - value(at[1])) - (value(at[2]) - value(at[3]))) / (12 * h);
      };
      for (size_t r = 0; r < ny; ++r) {
        const double d = difference([&](const Values& v) { return v.out[r]; });
        const double got = k < nx ? j.c[r * nx + k] : j.d[r * nu + k - nx];
        EXPECT_NEAR(got, d, 1e-6 * (std::abs(d) + 1)) << b.outputs()[r].name << " / " << k;
      }
      for (size_t r = 0; r < nx; ++r) {
        const double d = difference([&](const Values& v) { return v.x[r]; });
        const double got = k < nx ? j.a[r * nx + k] : j.b[r * nu + k - nx];
        EXPECT_NEAR(got, d, 1e-6 * (std::abs(d) + 1)) << b.state_names()[r] << " / " << k;
      }
    }
  }
}

}  // namespace e2e::test
