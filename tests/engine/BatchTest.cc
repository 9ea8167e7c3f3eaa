#include <algorithm>
// Batches of identical box instances (engine/compile/Batch.h): the scalar
// engine's numbers bit for bit (exact), on any number of threads, fast mode
// within its stated rounding, and the cases that must stay scalar.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>

#include "engine/compile/Batch.h"
#include "engine/compile/Fuse.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {
namespace {

// n seismically driven suspensions; instance i has its own gains, noise
// level, seed and damping filter (same section count, other corners).
std::string Suspensions(int n, const std::string& extra = "", bool vary = true) {
  std::string x = R"(<diagram name="b" rate="16384" duration="0.25">
  <include file="suspension.xml"/>
  <box name="Driven">
    <param name="g" value="12"/><param name="sigma" value="1e-9"/><param name="seed" value="0"/>
    <param name="damper" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <output name="x"/><input name="push"/>
    <block name="ground" type="WhiteNoise">
      <param name="sigma" value="sigma"/><param name="seed" value="seed"/></block>
    <block name="sus" type="SuspendedMirror">
      <param name="pitch0" value="1e-6"/><param name="yaw0" value="2e-6"/>
      <param name="g_x" value="g"/><param name="g_pitch" value="9.7"/><param name="g_yaw" value="g/2"/>
      <param name="filter_x" value="damper"/>
    </block>
    <connect from="ground.out" to="sus.x_sp"/>
    <connect from="push" to="sus.F_x"/>
    <connect from="sus.x" to="x"/>
  </box>
)";
  for (int i = 0; i < n; ++i) {
    x += "  <block name=\"d" + std::to_string(i) + "\" type=\"Driven\">";
    if (vary)
      x += "<param name=\"g\" value=\"" + std::to_string(8 + i % 7) + "\"/><param name=\"sigma\" " +
           "value=\"" + std::to_string(1 + i % 3) + "e-9\"/><param name=\"damper\" " +
           "value='zpk([0],[" + std::to_string(25 + i % 11) + ";" + std::to_string(25 + i % 11) +
           "],6.283185307179586,\"n\")'/>";
    x += "<param name=\"seed\" value=\"" + std::to_string(i) + "\"/></block>\n";
  }
  return x + extra + "</diagram>\n";
}

const char* kProbes = R"(  <probe signal="d0.x"/><probe signal="d1.sus.mirror.pitch"/>
  <probe signal="d2.sus.mirror.x_dot"/><probe signal="d3.ground.out"/>
  <probe signal="d12.sus.mirror.yaw"/><probe signal="d11.sus.mirror.yaw_dot"/>
)";

Model Load(const std::string& xml, bool batch, bool fma = false, BatchReport* report = nullptr,
           bool wide = true) {
  Model m = BuildXml(xml);
  FuseLinearBlocks(m);
  if (batch) {
    LaneOptions o;
    o.fma = fma;
    o.wide = wide;
    const BatchReport r = BatchInstances(m, o);
    if (report) *report = r;
  }
  return m;
}

// Every probe at every step, run on `threads` threads; `flush`: with
// subnormals flushed from after the threads start, as `run` does it.
std::vector<std::vector<double>> Record(const Model& m, int threads, long steps = -1,
                                        bool flush = false) {
  Simulator sim(m, threads);
  std::optional<FlushSubnormals> flushing;
  if (flush) flushing.emplace();
  std::vector<const double*> at;
  for (const Probe& p : m.probes)
    at.push_back(p.is_state() ? sim.states().data() + sim.state_offset(p.signal.block) + p.state
                              : sim.Signal(p.signal));
  std::vector<std::vector<double>> out(m.probes.size());
  if (steps < 0) steps = m.steps;
  for (long k = 0; k < steps; ++k) {
    sim.Step();
    for (size_t i = 0; i < at.size(); ++i) out[i].push_back(*at[i]);
  }
  return out;
}

// Every probe of an exact batch (b) equal to the scalar engine's (a), of a
// fast one (c) within `tolerance` (1e-12) of its largest value, and each moved.
void ExpectExactAndFast(const Model& scalar, const std::vector<std::vector<double>>& a,
                        const std::vector<std::vector<double>>& b,
                        const std::vector<std::vector<double>>& c, double tolerance = 1e-12) {
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p], b[p]) << scalar.probes[p].name;
    double scale = 0, worst = 0;
    for (size_t k = 0; k < a[p].size(); ++k) {
      scale = std::max(scale, std::fabs(a[p][k]));
      worst = std::max(worst, std::fabs(a[p][k] - c[p][k]));
    }
    EXPECT_GT(scale, 0) << scalar.probes[p].name;
    EXPECT_LT(worst, tolerance * scale) << scalar.probes[p].name;
  }
}

TEST(Batch, IdenticalInstancesRunAsOneBlockWithTheScalarNumbers) {
  // 13 lanes: not a whole number of vector groups (padding lanes).
  const std::string xml = Suspensions(13, kProbes);
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report);
  ASSERT_EQ(report.batched.size(), 1u);
  EXPECT_EQ(report.batched[0].box, "Driven");
  EXPECT_EQ(report.batched[0].instances, 13);
  // noise, mirror, two fused matrices, three filters
  EXPECT_EQ(report.batched[0].blocks, 7);
  EXPECT_EQ(batched.blocks.size(), 1u);
  const auto a = Record(scalar, 1), b = Record(batched, 1);
  ASSERT_EQ(a.size(), 6u);
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p], b[p]) << scalar.probes[p].name;
    EXPECT_GT(std::fabs(a[p].back()), 0) << scalar.probes[p].name;  // something moved
  }
  // The probes keep the diagram's names.
  EXPECT_EQ(batched.ProbeTarget(batched.probes[2]), "d2.sus.mirror.x_dot");
}

TEST(Batch, TheMirrorsReactionOutputsGiveTheScalarNumbers) {
  // F_sp reads the noise at x_sp; the lanes compute it with the scalar
  // expression (RigidBody::Reactions).
  const std::string probes =
      "<probe signal=\"d0.sus.mirror.F_sp\"/><probe signal=\"d12.sus.mirror.F_sp\"/>"
      "<probe signal=\"d5.sus.mirror.tau_yaw_sp\"/><probe signal=\"d7.sus.mirror.x_low\"/>";
  const std::string xml = Suspensions(13, probes);
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report),
              fast = Load(xml, true, true);
  ASSERT_EQ(report.batched.size(), 1u);
  const auto a = Record(scalar, 1), b = Record(batched, 1), c = Record(fast, 1);
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p], b[p]) << p;
    double scale = 0;
    for (double v : a[p]) scale = std::max(scale, std::fabs(v));
    EXPECT_GT(scale, 0) << p;
    for (size_t k = 0; k < a[p].size(); ++k) EXPECT_NEAR(a[p][k], c[p][k], 1e-12 * scale);
  }
}

TEST(Batch, ManyChunksAndTwoThreadsGiveTheSameBits) {
  // 600 lanes: ten chunks of 64, shared between two threads.
  const std::string xml = Suspensions(600, kProbes + std::string(R"(  <probe signal="d599.x"/>
  <probe signal="d333.sus.mirror.pitch_dot"/>
)"));
  const Model scalar = Load(xml, false), batched = Load(xml, true);
  const long steps = 600;
  const auto a = Record(scalar, 1, steps), one = Record(batched, 1, steps),
             two = Record(batched, 2, steps);
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p], one[p]) << scalar.probes[p].name;
    EXPECT_EQ(one[p], two[p]) << scalar.probes[p].name;
  }
}

TEST(Batch, WorkerThreadsComputeInTheCallersArithmeticMode) {
  // Motions decaying through the subnormal range: flushed to zero on every
  // thread as on the caller's (as `run` does), or the lanes on the worker
  // would take other values.
  // Probes on lanes of the second thread's half (lanes 320 … 599).
  std::string xml = Suspensions(600,
                                "<probe signal=\"d599.sus.mirror.pitch\"/>"
                                "<probe signal=\"d450.sus.mirror.yaw\"/>"
                                "<probe signal=\"d400.sus.mirror.yaw_dot\"/>",
                                false);
  const std::string initial =
      R"(<param name="pitch0" value="1e-6"/><param name="yaw0" value="2e-6"/>)";
  xml.replace(xml.find(initial), initial.size(),
              R"(<param name="pitch0" value="1e-305"/><param name="yaw0" value="1e-307"/>)");
  const std::string noise = R"(name="sigma" value="1e-9")";
  xml.replace(xml.find(noise), noise.size(), R"(name="sigma" value="0")");
  const Model scalar = Load(xml, false), batched = Load(xml, true);
  const auto a = Record(scalar, 1, 4000, true), two = Record(batched, 2, 4000, true);
  bool near_subnormal = false;
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p], two[p]) << scalar.probes[p].name;
    for (double v : a[p]) near_subnormal |= v != 0 && std::fabs(v) < 1e-306;
  }
  EXPECT_TRUE(near_subnormal);  // the run reaches the range the test is about
}

TEST(Batch, FastModeDiffersOnlyByRounding) {
  // 13 lanes: a group of 8, one of 4 and one lane alone (the vector
  // Gaussians' three paths); 16: two whole groups of 8. Vectors of 4 and,
  // where the machine has AVX-512, of 8.
  for (const int lanes : {13, 16}) {
    const std::string xml = Suspensions(lanes, kProbes);
    const Model exact = Load(xml, true);
    const auto a = Record(exact, 1);
    std::vector<std::vector<std::vector<double>>> by_width;
    for (const bool wide : {false, true}) {
      const Model fast = Load(xml, true, true, nullptr, wide);
      const auto b = Record(fast, 1);
      bool any_difference = false;
      for (size_t p = 0; p < a.size(); ++p) {
        double scale = 0, worst = 0;
        for (size_t k = 0; k < a[p].size(); ++k) {
          scale = std::max(scale, std::fabs(a[p][k]));
          worst = std::max(worst, std::fabs(a[p][k] - b[p][k]));
        }
        EXPECT_LT(worst, 1e-12 * scale)
            << exact.probes[p].name << " lanes " << lanes << " wide " << wide;
        any_difference |= worst > 0;
      }
      // On a machine with FMA the fast kernels do round differently.
      if (HaveFma()) {
        EXPECT_TRUE(any_difference);
      }
      by_width.push_back(b);
    }
    // Without AVX-512 the two are one path, the same to the bit.
    if (!HaveAvx512()) {
      EXPECT_EQ(by_width[0], by_width[1]);
    }
  }
}

TEST(Batch, ItsValuesStartOnCacheLines) {
  // A batch's rows are shared out among threads by chunks of 64 lanes: each
  // row starts on a 64-byte line, so no line holds two threads' values.
  // Here after a scalar block, whose values come first.
  std::string xml = Suspensions(13, kProbes);
  xml.insert(xml.rfind("</diagram>"), R"(  <block name="lone" type="Integrator"/>
)");
  const Model batched = Load(xml, true);
  Simulator sim(batched);
  int checked = 0;
  for (size_t b = 0; b < batched.blocks.size(); ++b) {
    if (batched.blocks[b].type != "Batch") continue;
    ++checked;
    const auto line = [](const void* p) { return reinterpret_cast<std::uintptr_t>(p) % 64; };
    EXPECT_EQ(line(sim.states().data() + sim.state_offset(static_cast<int>(b))), 0u);
    EXPECT_EQ(line(sim.Signal({static_cast<int>(b), 0})), 0u);
  }
  EXPECT_EQ(checked, 1);
}

TEST(Batch, InstancesOfAnotherStructureStayApartAndCorrect) {
  // d5 has a four-pole damping filter: another structure, alone, scalar.
  std::string xml = Suspensions(13, kProbes, false);
  const std::string d5 = "<block name=\"d5\" type=\"Driven\">";
  xml.insert(xml.find(d5) + d5.size(),
             "<param name=\"damper\" value='zpk([0],[30;30;300;300],6.283185307179586,\"n\")'/>");
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report);
  ASSERT_EQ(report.batched.size(), 1u);
  EXPECT_EQ(report.batched[0].instances, 12);
  const auto a = Record(scalar, 1), b = Record(batched, 1);
  for (size_t p = 0; p < a.size(); ++p) EXPECT_EQ(a[p], b[p]) << scalar.probes[p].name;
}

TEST(Batch, CouplingThroughOutsideBlocks) {
  // Each mirror's position, sampled, pushes the next suspension (no
  // feedthrough in the mirror: the batch as one block closes no loop) ...
  // Sampled: through a Gain alone the push would be a physical coupling,
  // and the six mirrors one continuous system (engine/model/Continuous.h).
  std::string extra;
  for (int i = 0; i < 6; ++i) {
    const std::string n = std::to_string(i), next = std::to_string((i + 1) % 6);
    extra += "<block name=\"h" + n + "\" type=\"SampleHold\"/><block name=\"k" + n +
             "\" type=\"Gain\"><param name=\"k\" value=\"-3\"/></block><connect from=\"d" + n +
             ".x\" to=\"h" + n + ".in\"/><connect from=\"h" + n + ".out\" to=\"k" + n +
             ".in\"/><connect from=\"k" + n + ".out\" to=\"d" + next + ".push\"/>\n";
  }
  const std::string xml =
      Suspensions(6, extra + "<probe signal=\"d0.x\"/><probe signal=\"d5.x\"/>");
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report);
  ASSERT_EQ(report.batched.size(), 1u);
  const auto a = Record(scalar, 1), b = Record(batched, 1);
  for (size_t p = 0; p < a.size(); ++p) EXPECT_EQ(a[p], b[p]);
  EXPECT_GT(std::fabs(a[0].back()), 0);
}

// Controllers (matrix, filter modules, matrix) of several shapes, some with
// an input nothing drives. Each gives the scalar engine's numbers in
// exact mode and differs only by rounding in fast mode.
TEST(Batch, ControllersOfEveryShapeGiveTheScalarNumbers) {
  struct Shape {
    const char* in_rows;  // the input matrix (channels × inputs)
    int channels;
    const char* out_rows;  // the output matrix (outputs × channels)
    bool second_input;     // the box's second input connected
  };
  const Shape shapes[] = {{"1", 1, "1", true},
                          {"1 2; 3 -1", 2, "1 1; 1 -1", true},
                          {"1 2; 3 -1", 2, "1 1; 1 -1", false},
                          {"1 2; 0.5 1; -1 1", 3, "1 -2 1", true},
                          {"1 2 1; -1 1 0.5; 1 1 -2", 3, "1 0.5 2; 0.25 1 -1; 2 1 1", true}};
  for (const Shape& shape : shapes) {
    const std::string rows = shape.in_rows;
    const int inputs = 1 + static_cast<int>(std::count(rows.begin(), rows.end(), ' ')) /
                               std::max(1, shape.channels);
    const std::string out_rows = shape.out_rows;
    const int outputs = 1 + static_cast<int>(std::count(out_rows.begin(), out_rows.end(), ';'));
    std::string box = R"(<box name="C"><param name="p" value="10"/>)";
    for (int j = 1; j <= 3; ++j) box += "<input name=\"u" + std::to_string(j) + "\"/>";
    for (int i = 1; i <= outputs; ++i) box += "<output name=\"y" + std::to_string(i) + "\"/>";
    box += R"(
    <block name="in" type="Matrix"><param name="rows" value=")" +
           std::string(shape.in_rows) + R"("/></block>
    <block name="out" type="Matrix"><param name="rows" value=")" +
           std::string(shape.out_rows) + "\"/></block>\n";
    for (int ch = 1; ch <= shape.channels; ++ch) {
      const std::string f = "f" + std::to_string(ch);
      box += "<block name=\"" + f + "\" type=\"Filter\"><param name=\"design\" value='zpk([p*" +
             std::to_string(ch) + "],[p;30;50],10,\"n\")'/></block>\n<connect from=\"in.out" +
             std::to_string(ch) + "\" to=\"" + f + ".in\"/><connect from=\"" + f +
             ".out\" to=\"out.in" + std::to_string(ch) + "\"/>\n";
    }
    for (int j = 1; j <= inputs; ++j)
      if (j == 1 || shape.second_input)
        box += "<connect from=\"u" + std::to_string(j) + "\" to=\"in.in" + std::to_string(j) +
               "\"/>\n";
    for (int i = 1; i <= outputs; ++i)
      box +=
          "<connect from=\"out.out" + std::to_string(i) + "\" to=\"y" + std::to_string(i) + "\"/>";
    box += "</box>\n";
    std::string xml = R"(<diagram name="c" rate="2048" duration="0.2">
)" + box;
    for (int i = 0; i < 11; ++i) {
      const std::string d = "d" + std::to_string(i);
      xml += "<block name=\"" + d + "\" type=\"C\"><param name=\"p\" value=\"" +
             std::to_string(5 + i) + "\"/></block>\n";
      for (int j = 1; j <= 3; ++j) {
        const std::string sine = "s" + std::to_string(i) + "_" + std::to_string(j);
        xml += "<block name=\"" + sine + "\" type=\"Sine\"><param name=\"frequency\" value=\"" +
               std::to_string(3 + i + 7 * j) + "\"/></block><connect from=\"" + sine +
               ".out\" to=\"" + d + ".u" + std::to_string(j) + "\"/>\n";
      }
      for (int o = 1; o <= outputs; ++o)
        xml += "<probe signal=\"" + d + ".y" + std::to_string(o) + "\"/>\n";
    }
    xml += "</diagram>\n";
    SCOPED_TRACE(shape.in_rows + std::string(" / ") + shape.out_rows);
    BatchReport report;
    const Model scalar = Load(xml, false), exact = Load(xml, true, false, &report),
                fast = Load(xml, true, true);
    ASSERT_EQ(report.batched.size(), 1u);
    // the filters, and the matrices that are not identities, each a body
    EXPECT_GE(report.batched[0].blocks, shape.channels);
    EXPECT_LE(report.batched[0].blocks, shape.channels + 2);
    const auto a = Record(scalar, 1), b = Record(exact, 1), c = Record(fast, 1);
    ExpectExactAndFast(scalar, a, b, c);
  }
}

TEST(Batch, AFeedthroughLoopAcrossInstancesKeepsThemScalar) {
  // A box whose output reads its input directly; instance a feeds b and b
  // feeds a through a delay: as one block the batch would read its own output.
  const std::string xml = R"(<diagram name="l" rate="1000" duration="0.05">
  <box name="Pass"><input name="in"/><output name="out"/>
    <block name="f" type="Filter"><param name="design" value='zpk([20],[10],0.5,"n")'/></block>
    <connect from="in" to="f.in"/><connect from="f.out" to="out"/>
  </box>
  <block name="a" type="Pass"/><block name="b" type="Pass"/>
  <block name="one" type="Constant"><param name="value" value="1"/></block>
  <block name="s" type="Sum"><param name="signs" value="++"/></block>
  <block name="z" type="Delay"/>
  <connect from="one.out" to="s.in1"/><connect from="z.out" to="s.in2"/>
  <connect from="s.out" to="a.in"/><connect from="a.out" to="b.in"/><connect from="b.out" to="z.in"/>
  <probe signal="b.out"/>
</diagram>)";
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report);
  EXPECT_TRUE(report.batched.empty());
  bool said = false;
  for (const auto& [box, why] : report.scalar) said |= why.find("loop") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_EQ(Record(scalar, 1), Record(batched, 1));
}

TEST(Batch, ABlockWithoutABodyKeepsTheBoxScalarAndSaysWhich) {
  // A FileSource is data, not a body (one table per instance).
  std::string rows = "u\n";
  for (int k = 0; k < 40; ++k) rows += std::to_string(k) + "\n";
  const std::string csv = WriteTemp("u.csv", rows);
  const std::string xml = R"(<diagram name="l" rate="1000" duration="0.02">
  <box name="Held"><output name="out"/>
    <block name="n" type="FileSource"><param name="file" value=")" +
                          csv + R"("/>
      <param name="column" value="u"/></block><block name="z" type="Delay"/>
    <connect from="n.out" to="z.in"/><connect from="z.out" to="out"/>
  </box>
  <block name="a" type="Held"/><block name="b" type="Held"/>
  <probe signal="a.out"/>
</diagram>)";
  BatchReport report;
  const Model m = Load(xml, true, false, &report);
  EXPECT_TRUE(report.batched.empty());
  ASSERT_FALSE(report.scalar.empty());
  EXPECT_NE(report.scalar[0].second.find("(FileSource) is not written as a body"),
            std::string::npos)
      << report.scalar[0].second;
  EXPECT_EQ(m.blocks.size(), 4u);
}

// Any box of identical instances batches: a Delay's body needs nothing more
// of its author; instances of another structure (another length) say so.
TEST(Batch, ABodyBatchesWithoutMoreAndAnotherStructureSaysSo) {
  const std::string xml = R"(<diagram name="l" rate="1000" duration="0.05">
  <box name="Held"><output name="out"/><param name="n" value="2"/>
    <block name="n" type="WhiteNoise"/><block name="z" type="Delay"><param name="samples" value="n"/></block>
    <connect from="n.out" to="z.in"/><connect from="z.out" to="out"/>
  </box>
  <block name="a" type="Held"/><block name="b" type="Held"/><block name="c" type="Held"/>
  <probe signal="a.out"/><probe signal="c.out"/>
</diagram>)";
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report);
  ASSERT_EQ(report.batched.size(), 1u);
  EXPECT_EQ(report.batched[0].instances, 3);
  EXPECT_EQ(Record(scalar, 1), Record(batched, 1));
  std::string other = xml;
  other.replace(other.find(R"(<block name="c" type="Held"/>)"), 29,
                R"(<block name="c" type="Held"><param name="n" value="3"/></block>)");
  BatchReport r2;
  const Model apart = Load(other, true, false, &r2), apart_scalar = Load(other, false);
  // a and b still batch; c, of another length, runs apart, as it should.
  ASSERT_EQ(r2.batched.size(), 1u);
  EXPECT_EQ(r2.batched[0].instances, 2);
  EXPECT_EQ(Record(apart_scalar, 1), Record(apart, 1));
}

// A continuous group is a body: instances of a multistage suspension (the
// quadruple's 24 states as one linear group, other test masses and wire
// lengths per instance, each damped by a digital filter at its top mass)
// batch as lanes, the scalar numbers to the bit, fast mode within 1e-12.
TEST(Batch, MultistageSuspensionsBatchAsLanes) {
  std::string xml = R"(<diagram name="q" rate="2048" duration="0.5">
  <include file="multistage.xml"/>
  <box name="Damped"><param name="m3" value="39.6"/><param name="l3" value="0.6"/>
    <param name="seed" value="1"/><output name="x"/>
    <block name="ground" type="WhiteNoise"><param name="sigma" value="1e-7"/>
      <param name="seed" value="seed"/></block>
    <block name="sus" type="QuadPendulum"><param name="m3" value="m3"/><param name="l3" value="l3"/></block>
    <block name="damp" type="Filter"><param name="design" value='zpk([0],[5;5],-2000,"n")'/></block>
    <connect from="ground.out" to="sus.x_sp"/>
    <connect from="sus.x_top" to="damp.in"/><connect from="damp.out" to="sus.F_top"/>
    <connect from="sus.x_tm" to="x"/>
  </box>
)";
  for (int i = 0; i < 9; ++i)
    xml += "<block name=\"d" + std::to_string(i) +
           "\" type=\"Damped\"><param name=\"m3\" value=\"" + std::to_string(30 + i) +
           "\"/><param name=\"l3\" value=\"" + std::to_string(0.5 + 0.02 * i) +
           "\"/><param name=\"seed\" value=\"" + std::to_string(i + 1) + "\"/></block>\n";
  xml += R"(<probe signal="d0.x"/><probe signal="d8.x"/><probe signal="d3.sus.top.body.pitch"/>
  <probe signal="d5.sus.uim.body.x_dot"/><probe signal="d7.damp.out"/></diagram>)";
  BatchReport report;
  const Model scalar = Load(xml, false), batched = Load(xml, true, false, &report),
              fast = Load(xml, true, true);
  ASSERT_EQ(report.batched.size(), 1u);
  EXPECT_EQ(report.batched[0].instances, 9);
  EXPECT_TRUE(report.scalar.empty());
  const auto a = Record(scalar, 1), b = Record(batched, 1), c = Record(fast, 1);
  ASSERT_EQ(a.size(), 5u);
  ExpectExactAndFast(scalar, a, b, c);
  // Other test masses are other numbers: the lanes are not copies.
  EXPECT_NE(a[0], a[1]);
}

// When the machine gives fewer threads than asked (here a limit on address
// space: each thread's stack), the run fails saying so, exit status 1 —
// it deadlocked, ignoring SIGTERM, when the team was half started.
TEST(Batch, ThreadsTheMachineCannotGiveAreAnErrorNotAHang) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#endif
  const std::string xml = WriteTemp("many.xml", Suspensions(600, "<probe signal=\"d0.x\"/>"));
  const std::string err = TempDir() + "/threads.err";
  const std::string cmd = "ulimit -v 700000; exec timeout -s KILL 120 " + std::string(E2ESIM_EXE) +
                          " run " + xml +
                          " --threads 150 --duration 0.01 --quiet -o /dev/null 2> " + err;
  const int status = std::system(("sh -c '" + cmd + "'").c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed: it hung";
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(err);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("error: cannot start 150 threads (the machine gave"), std::string::npos)
      << said;
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
}

TEST(Batch, CommandLine) {
  const std::string dir = TempDir();
  const std::string file = WriteTemp("s.xml", Suspensions(13, kProbes));
  ASSERT_EQ(RunCli("run " + file + " --quiet --batch off -o " + dir + "/off.csv").status, 0);
  ASSERT_EQ(RunCli("run " + file + " --quiet -o " + dir + "/on.csv").status, 0);
  ASSERT_EQ(RunCli("run " + file + " --quiet --threads 2 -o " + dir + "/two.csv").status, 0);
  auto read = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(read(dir + "/off.csv"), read(dir + "/on.csv"));
  EXPECT_EQ(read(dir + "/on.csv"), read(dir + "/two.csv"));
  EXPECT_GT(read(dir + "/on.csv").size(), 1000u);
  // Threads with nothing to share: said.
  const std::string lone = WriteTemp("lone.xml", Suspensions(1, "<probe signal=\"d0.x\"/>"));
  const CliResult w = RunCli("run " + lone + " --threads 2 -o " + dir + "/lone.csv");
  EXPECT_EQ(w.status, 0);
  EXPECT_NE(w.err.find("--threads 2 shares nothing"), std::string::npos) << w.err;
  // Bad values: refused before anything runs.
  for (const char* bad : {"--batch quick", "--threads 0", "--threads x"}) {
    const CliResult r = RunCli("run " + file + " " + bad + " -o " + dir + "/bad.csv");
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("error"), std::string::npos) << bad << ": " << r.err;
  }
}

// Every probe of `m` compiled with `options`, through the one run call (which
// applies the events).
std::vector<std::vector<double>> Compiled(const Model& m, CompileOptions options,
                                          CompileReport* report = nullptr) {
  const Program program = Compile(m, options);
  if (report) *report = program.report();
  Simulator sim(program);
  MemorySink memory(program);
  e2e::Run(program, sim, {&memory});
  return memory.series();
}

// An event changes only the blocks whose values it changes: the other
// instances still batch and fuse, the changed one runs by itself as drawn,
// and every probe equals the run as built (no fusion, no batches) to the
// bit. An event at t = 0 runs as the diagram built with its value.
TEST(Batch, AnEventLeavesTheInstancesItDoesNotChangeBatched) {
  const std::string events = R"ev(  <event time="0.1" set="d5.g=20"/>
  <event time="0.15" set="d7.damper=zpk([0],[40;40],6.283185307179586,&quot;n&quot;)"/>
  <probe signal="d5.x"/><probe signal="d7.x"/>
)ev";
  const Model m = BuildXml(Suspensions(13, std::string(kProbes) + events));
  ASSERT_EQ(m.events.size(), 2u);
  for (const Event& e : m.events) {
    ASSERT_FALSE(e.changed.empty());
    const std::string instance = e.name.substr(0, e.name.find('.') + 1);
    for (const auto& [path, index] : e.changed)
      EXPECT_EQ(path.rfind(instance, 0), 0u) << e.name << " changes " << path;
  }
  CompileReport report;
  const auto batched = Compiled(m, CompileOptions{}, &report);
  // d5 and d7 by themselves; what their events leave alone in them (the
  // coil drivers, the input matrix) batched as the pair of them.
  ASSERT_FALSE(report.batches.batched.empty());
  EXPECT_EQ(report.batches.batched[0].box, "Driven");
  EXPECT_EQ(report.batches.batched[0].instances, 11);
  for (size_t g = 1; g < report.batches.batched.size(); ++g)
    EXPECT_EQ(report.batches.batched[g].instances, 2) << report.batches.batched[g].box;
  EXPECT_GT(report.fused, 0);
  // Exact lanes: the fused scalar run to the bit; fusion: the run as built
  // within rounding (a gain an event changes folded into a matrix would
  // be off by its change).
  CompileOptions scalar;
  scalar.batching = CompileOptions::Batching::kOff;
  const auto fused = Compiled(m, scalar);
  const auto built = Compiled(m, AsBuilt());
  ASSERT_EQ(batched.size(), built.size());
  ExpectExactAndFast(m, fused, batched, built, 1e-9);
  // d5 and d7 move otherwise after their events; d12 as without them.
  const Model plain = BuildXml(
      Suspensions(13, std::string(kProbes) + "<probe signal=\"d5.x\"/><probe signal=\"d7.x\"/>"));
  const auto without = Compiled(plain, AsBuilt());
  EXPECT_EQ(without[4], built[4]);
  for (size_t p : {6u, 7u}) {
    const long from = p == 6 ? 1639 : 2458;  // the events' first steps, at 16384 Hz
    EXPECT_EQ(std::vector<double>(without[p].begin(), without[p].begin() + from),
              std::vector<double>(built[p].begin(), built[p].begin() + from));
    EXPECT_NE(without[p].back(), built[p].back());
  }
  // At t = 0 the changed blocks are those of the diagram built so.
  ModelOptions set;
  set.sets["d5.g"] = "20";
  const Model at_zero =
      BuildXml(Suspensions(13, std::string(kProbes) + "<event time=\"0\" set=\"d5.g=20\"/>"));
  const Model given = BuildXml(Suspensions(13, kProbes), set);
  EXPECT_EQ(Compiled(at_zero, CompileOptions{}), Compiled(given, CompileOptions{}));
}

}  // namespace
}  // namespace e2e::test
