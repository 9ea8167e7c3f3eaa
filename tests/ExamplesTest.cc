// Every diagram in examples/ runs; some also match their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/analysis/Linearize.h"
#include "engine/analysis/Loop.h"
#include "engine/io/Csv.h"
#include "primitives/support/FilterDesign.h"
#include "tests/Harness.h"

namespace e2e {
bool RcgDecimationFilter(long factor, Cascade* out);
}

namespace e2e::test {

namespace fs = std::filesystem;

TEST(Examples, EveryExampleRuns) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(E2ESIM_EXAMPLES)) {
    if (entry.path().extension() != ".xml") continue;
    const std::string out = TempDir() + "/out.csv";
    const CliResult r = RunCli("run " + entry.path().string() + " --quiet --duration 2 -o " + out);
    EXPECT_EQ(r.status, 0) << entry.path() << ": " << r.err;
    EXPECT_TRUE(fs::exists(out)) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(Examples, FeedbackDelayMatchesItsClosedForm) {
  const std::string out = TempDir() + "/fb.csv";
  ASSERT_EQ(RunCli(std::string("run ") + E2ESIM_EXAMPLES + "/feedback_delay.xml -o " + out).status,
            0);
  const CsvTable t = ReadCsv(out, true);
  const int y = t.Find("y");
  ASSERT_EQ(t.rows(), 100u);
  for (size_t k = 0; k < t.rows(); ++k)
    EXPECT_NEAR(t.columns[y][k], (1 - std::pow(0.75, k + 1)) / 0.25, 1e-14);
}

TEST(Examples, HierarchyMatchesItsClosedForm) {
  const std::string out = TempDir() + "/h.csv";
  ASSERT_EQ(RunCli(std::string("run ") + E2ESIM_EXAMPLES + "/hierarchy.xml -o " + out).status, 0);
  const CsvTable t = ReadCsv(out, true);
  for (size_t k = 0; k < t.rows(); ++k)
    EXPECT_EQ(t.columns[t.Find("out")][k], 3 * (1 - std::pow(0.25, k + 1)) / 0.75);
}

// The 4 km arm of examples/arm_lock.xml: the servo engages, the lock holds
// with the carrier's power at the Airy formula's peak, the residual length
// far inside the line width, the force inside its limit; and the loop,
// linearized about the lock, has the margin its comment states.
TEST(Examples, ArmLockAcquiresAndHolds) {
  const std::string out = TempDir() + "/arm.csv", xml = E2ESIM_EXAMPLES "/arm_lock.xml";
  ASSERT_EQ(RunCli("run " + xml + " --quiet -o " + out).status, 0);
  const CsvTable t = ReadCsv(out, true);
  const auto& time = t.columns[0];
  const auto& locked = t.columns[t.Find("locked")];
  const auto& power = t.columns[t.Find("P_trans")];
  const auto& error = t.columns[t.Find("pdh_I")];
  const auto& force = t.columns[t.Find("force")];
  // The last engagement, and that it is the last change.
  size_t last = 0;
  for (size_t k = 1; k < locked.size(); ++k)
    if (locked[k] != locked[k - 1]) last = k;
  ASSERT_GT(last, 0u);
  EXPECT_EQ(locked[last], 1);
  EXPECT_LT(time[last], 90);  // acquired with half a minute to spare
  EXPECT_GT(time[last], 1);   // not at once: the cavity starts dark for the carrier
  // ... where the sidebands resonate, as the example's comment says.
  EXPECT_NEAR(power[0], 2.63e-5, 0.005e-5);
  // The carrier's steady transmitted power at resonance (T_in = 0.03,
  // T_end = 5e-6, 1 W, Γ = 0.3).
  const double r = std::sqrt((1 - 0.03) * (1 - 5e-6));
  const double peak = 5e-6 * 0.03 * std::pow(std::cyl_bessel_j(0.0, 0.3), 2) / std::pow(1 - r, 2);
  double lowest = INFINITY, highest = 0, err2 = 0, worst_force = 0;
  long n = 0;
  for (size_t k = last + 2048; k < time.size(); ++k, ++n) {  // 2 s after engaging
    lowest = std::min(lowest, power[k]);
    highest = std::max(highest, power[k]);
    err2 += error[k] * error[k];
    worst_force = std::max(worst_force, std::fabs(force[k]));
  }
  ASSERT_GT(n, 10000);
  EXPECT_GT(lowest, 0.99 * peak);
  EXPECT_LT(highest, 1.01 * peak);  // the sidebands, off resonance, add 1e-4
  // The error signal's slope is about 9e8 W/m: the length held to 1e-10 m
  // RMS, 1/10 of the half line width λ/(4F) = 1.3 nm.
  EXPECT_LT(std::sqrt(err2 / n) / 9e8, 1e-10);
  EXPECT_LT(worst_force, 1e-3);  // inside the drive's limit once locked

  // The open loop about the lock (the trigger held off): −servo.out per unit
  // force at the ETM. Unity gain between 35 and 45 Hz, phase margin > 30°.
  const std::string tf = TempDir() + "/tf.csv";
  ASSERT_EQ(RunCli("tf " + xml +
                   " --set offset=0 --set trigger_on=1e9 --set trigger_off=1e9 --in "
                   "arm.force_etm --out servo.out --fmin 20 --fmax 80 --points 241 -o " +
                   tf)
                .status,
            0);
  const CsvTable g = ReadCsv(tf, true);
  const auto& f = g.columns[g.Find("f")];
  const auto& mag = g.columns[g.Find("mag")];
  const auto& phase = g.columns[g.Find("phase_deg")];
  size_t u = 0;
  while (u + 1 < f.size() && mag[u + 1] > 1) ++u;
  ASSERT_LT(u + 1, f.size());
  EXPECT_GT(f[u], 35);
  EXPECT_LT(f[u], 45);
  // −T has the phase of T minus 180°: the margin is T's own phase.
  EXPECT_GT(phase[u], 30);
  EXPECT_LT(phase[u], 40);
}

// A parameter's value as a diagram file writes it: <param name="NAME" value="…"/>.
double ParamIn(const std::string& xml, const std::string& name) {
  std::ifstream in(xml);
  std::stringstream text;
  text << in.rdbuf();
  const std::string key = "<param name=\"" + name + "\" value=\"";
  const auto at = text.str().find(key);
  if (at == std::string::npos) ADD_FAILURE() << name << " not in " << xml;
  return at == std::string::npos ? NAN : std::stod(text.str().substr(at + key.size()));
}

// examples/prfpmi_lock.xml: the PRFPMI on its suspensions and NLNM ground,
// its four length loops closed. The constants it holds are the light's at
// its operating point; each loop has the unity gain and margin its comment
// states, and the whole closed loop is stable; run for 4 s, the lock holds:
// the arms' and the recycling cavity's powers within 2% of the operating
// point's (the DC readout's carrier, leaving through the dark port as DARM
// moves, changes the recycling gain by up to 1.5%), the dark port's power
// within 40% of P_as (DARM within a fifth of its 10 pm offset).
TEST(Examples, PrfpmiHoldsItsLockOnSeismicGround) {
  const std::string xml = E2ESIM_EXAMPLES "/prfpmi_lock.xml";
  ModelOptions o;
  o.need_duration = false;
  struct Crossing {
    const char* at;
    double lowest, highest, margin;
  };
  for (const Crossing& c : {Crossing{"darm.in", 35, 45, 50}, Crossing{"carm.in", 450, 550, 60},
                            Crossing{"prcl.in", 32, 42, 30}, Crossing{"mich.in", 38, 48, 30}}) {
    Model m = LoadModel(xml, StandardPrimitives(), o);
    const LoopPoint p = OpenLoopAt(m, c.at);
    const LoopMargins g = Margins(m, p, c.lowest, c.highest, 4);
    ASSERT_EQ(g.unity_gain.size(), 1u) << c.at;
    EXPECT_GT(g.unity_gain[0].f_hz, c.lowest) << c.at;
    EXPECT_LT(g.unity_gain[0].f_hz, c.highest) << c.at;
    EXPECT_GT(g.unity_gain[0].margin, c.margin) << c.at;
  }
  EXPECT_EQ(Stability(Eigenvalues(Linearize(LoadModel(xml, StandardPrimitives(), o), {}, {}))),
            Eigenvalue::kStable);

  const std::string out = TempDir() + "/prfpmi.csv";
  ASSERT_EQ(RunCli("run " + xml +
                   " --quiet --duration 4 --probe ifo.F_prm ifo.F_bs ifo.F_itmx ifo.F_itmy "
                   "ifo.F_etmx ifo.F_etmy -o " +
                   out)
                .status,
            0);
  const CsvTable t = ReadCsv(out, true);
  const auto& time = t.columns[0];
  auto at0 = [&](const char* name) { return t.columns[t.Find(name)][0]; };
  for (const auto& [probe, param] :
       std::vector<std::pair<const char*, const char*>>{{"ifo.F_prm", "F_prm"},
                                                        {"ifo.F_bs", "F_bs"},
                                                        {"ifo.F_itmx", "F_itm"},
                                                        {"ifo.F_itmy", "F_itm"},
                                                        {"ifo.F_etmx", "F_etm"},
                                                        {"ifo.F_etmy", "F_etm"},
                                                        {"AS_DC", "P_as"}})
    EXPECT_NEAR(at0(probe), ParamIn(xml, param), 1e-7 * at0(probe)) << probe;
  const double p_as = ParamIn(xml, "P_as");
  size_t rows = 0;
  for (const char* name : {"TRX", "TRY", "POP_DC", "AS_DC"}) {
    const auto& v = t.columns[t.Find(name)];
    const double start = v[0];
    double lowest = INFINITY, highest = -INFINITY;
    rows = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      if (time[k] < 0.5 || std::isnan(v[k])) continue;  // the probes' every="16"
      lowest = std::min(lowest, v[k]);
      highest = std::max(highest, v[k]);
      ++rows;
    }
    if (std::string(name) == "AS_DC") {
      EXPECT_GT(lowest, 0.6 * p_as);
      EXPECT_LT(highest, 1.4 * p_as);
    } else {
      EXPECT_GT(lowest, 0.98 * start) << name;
      EXPECT_LT(highest, 1.02 * start) << name;
    }
  }
  EXPECT_GT(rows, 3.4 * 1024);
}
}  // namespace e2e::test

namespace e2e::test {

TEST(Docs, CatalogueIsTheOutputOfList) {
  std::ifstream in(std::string(E2ESIM_SOURCE_DIR) + "/docs/catalogue.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const auto open = doc.find("```\n");
  const auto close = doc.rfind("```");
  ASSERT_NE(open, std::string::npos);
  const CliResult r = RunCli("list");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(doc.substr(open + 4, close - open - 4), r.out)
      << "docs/catalogue.md is out of date: run tools/catalogue";
}

// examples/multirate_sos.xml: the x loop with its controller at 2048 Hz
// against the same loop at one rate, C₆₅₅₃₆(e^{iω})·G(ω). Read in the
// controller's 2048 Hz frame, the slow loop is C₂₀₄₈(e^{i32ω}) times the
// fast path folded by the sampling onto ω: Σ_m U(ω_m)·G(ω_m)·F(ω_m) over
// the images ω_m = ω + 2πm/32 — with the real-time code's filters
// U = 32·F/32 (zero padding ×32, then F), with filter="none" U = the hold
// (1/32)(1 − e^{−i32ω})/(1 − e^{−iω}), F = 1, whose delay of 15.5 steps at
// 65536 Hz is the sampling theory's. G(ω_m) from the single-rate loop.
TEST(Examples, MultirateLoopIsTheSampledLoop) {
  ModelOptions o;
  o.need_duration = false;
  // The pitch and yaw loops open too: closed, they would run at 2048 Hz in
  // one diagram and at 65536 Hz in the other, and x couples to pitch.
  o.sets = {{"close", "0"}, {"g_pitch", "0"}, {"g_yaw", "0"}};
  auto loop = [&](std::map<std::string, std::string> more, const std::vector<double>& f) {
    ModelOptions m = o;
    for (auto& [k, v] : more) m.sets[k] = v;
    Model model = LoadModel(E2ESIM_EXAMPLES "/multirate_sos.xml", StandardPrimitives(), m);
    return FrequencyResponse(model, model.FindInputs("ctrl.output.C1"),
                             *model.FindAnyOutput("ctrl.control.C1"), f);
  };
  using Cx = std::complex<double>;
  const std::vector<double> f = {0.3, 3, 30, 100, 300};
  std::vector<double> images;
  for (double x : f)
    for (int m = 0; m < 32; ++m) images.push_back(x + 2048.0 * m);
  const auto single = loop({{"ctrl_rate", "65536"}, {"rate_filter", "none"}}, images);
  const auto rcg = loop({}, f);
  const auto held = loop({{"rate_filter", "none"}}, f);
  Cascade fir;
  ASSERT_TRUE(RcgDecimationFilter(32, &fir));
  const std::string design = "zpk([0],[30;30],6.283185307179586,\"n\")";
  const Cascade slow = Bilinear(ParseDesign(design, 2048), 2048),
                fast = Bilinear(ParseDesign(design, 65536), 65536);
  auto hold = [](double hz) {
    const double w = 2 * M_PI * hz / 65536;
    return (1.0 - std::exp(Cx(0, -32 * w))) / (32.0 * (1.0 - std::exp(Cx(0, -w))));
  };
  for (size_t j = 0; j < f.size(); ++j) {
    Cx with_filters = 0, with_hold = 0;
    for (int m = 0; m < 32; ++m) {
      const double fm = images[32 * j + m];
      const Cx g = single[32 * j + m] / fast.Response(fm, 65536);
      const Cx ff = fir.Response(fm, 65536);
      with_filters += ff * g * ff;
      with_hold += hold(fm) * g;
    }
    const Cx cs = slow.Response(f[j], 2048);
    // To 2e-6 at 0.3 Hz, 1e-8 at 30 Hz: the lifted solve's rounding, its
    // states spanning counts to nanometres (not yet balanced), at low f.
    EXPECT_LT(std::abs(rcg[j] / (cs * with_filters) - 1.0), 1e-9) << f[j];
    EXPECT_LT(std::abs(held[j] / (cs * with_hold) - 1.0), 1e-9) << f[j];
  }
  // The hold's phase at 100 Hz is its delay, −ω·15.5 (−8.5°).
  EXPECT_NEAR(std::arg(hold(100)), -15.5 * 2 * M_PI * 100 / 65536, 1e-12);
  // And it runs: damped, the mirror follows the ground at 0.9 Hz.
  ASSERT_EQ(RunCli("run " E2ESIM_EXAMPLES "/multirate_sos.xml --duration 2 --quiet -o " +
                   TempDir() + "/m.csv")
                .status,
            0);
}

}  // namespace e2e::test

namespace e2e::test {

// docs/multirate.md quotes the phase the 2048 Hz loop's real-time filters
// add at 42 and 100 Hz against the single-rate loop (the x loop, as
// `e2esim tf examples/multirate_sos.xml --set close=0 --in ctrl.output.C1
// --out ctrl.control.C1` gives it): these numbers.
TEST(Examples, TheMultirateLoopsPhaseIsTheOneTheDocsQuote) {
  auto phase = [](std::map<std::string, std::string> sets, double f) {
    ModelOptions o;
    o.need_duration = false;
    o.sets = {{"close", "0"}};
    for (auto& [k, v] : sets) o.sets[k] = v;
    Model model = LoadModel(E2ESIM_EXAMPLES "/multirate_sos.xml", StandardPrimitives(), o);
    const auto h = FrequencyResponse(model, model.FindInputs("ctrl.output.C1"),
                                     *model.FindAnyOutput("ctrl.control.C1"), {f});
    return std::arg(h[0]) * 180 / M_PI;
  };
  const std::map<std::string, std::string> one_rate = {{"ctrl_rate", "65536"},
                                                       {"rate_filter", "none"}};
  EXPECT_NEAR(phase({}, 42) - phase(one_rate, 42), -9.67, 0.005);
  EXPECT_NEAR(phase({}, 100) - phase(one_rate, 100), -23.30, 0.005);
}

}  // namespace e2e::test
