// --start rest: a suspension on moving ground starts where the ground is,
// with no start transient.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/analysis/Rest.h"
#include "engine/io/ReadFile.h"
#include "engine/run/Run.h"
#include "engine/run/Simulator.h"
#include "engine/run/Sinks.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace {

std::string Suspension(const std::string& more = "") {
  return fmt::format(R"(<diagram name="rest" rate="1024" duration="200">
    <include file="{}/boxes/suspension.xml"/>
    <block name="ground" type="SeismicNoise"><param name="model" value="NLNM"/>
      <param name="seed" value="3"/></block>
    <block name="sus" type="SuspensionSOS"><param name="g_x" value="2"/></block>
    <connect from="ground.out" to="sus.x_sp"/>{}
    <probe name="ground" signal="ground.out"/><probe name="x" signal="sus.x"/></diagram>)",
                     E2ESIM_SOURCE_DIR, more);
}

// The RMS of the mirror's motion relative to the ground over each 10 s.
std::vector<double> WindowRms(Model& m, bool rest) {
  const Program program = Compile(m, AsBuilt());
  Simulator sim(program);
  std::optional<RunState> start;
  if (rest) start = RestState(m);
  std::vector<double> sum(20, 0.0);
  RowSink rms([&](const Row& r) { sum[r.k / 10240] += std::pow(r.value(1) - r.value(0), 2); });
  RunControl control;
  control.start = start ? &*start : nullptr;
  Run(program, sim, {&rms}, control);
  for (double& s : sum) s = std::sqrt(s / 10240);
  return sum;
}

}  // namespace

TEST(Rest, ASuspensionStartedAtRestHasNoStartTransient) {
  Model m = BuildXml(Suspension());
  const std::vector<double> rest = WindowRms(m, true), initial = WindowRms(m, false);
  // The later windows' spread, from 50 s on (the start forgotten either way).
  const auto [lo, hi] = std::minmax_element(rest.begin() + 5, rest.end());
  EXPECT_GE(rest[0], 0.7 * *lo);
  EXPECT_LE(rest[0], 1.4 * *hi);
  // Started from the diagram's own state (the mirror at 0, the ground at
  // 0.6 µm), the first 10 s ring far above it.
  EXPECT_GT(initial[0], 10 * *hi);
  // Later, both runs are the same motion.
  EXPECT_NEAR(initial[19], rest[19], 1e-6 * rest[19]);
}

TEST(Rest, AStateAtRestIsOneAStepLeavesAsItIs) {
  Model m = BuildXml(Suspension());
  const RunState rest = RestState(m);
  Simulator sim(m);
  sim.Reset();
  sim.Restore(rest);
  const double* x = sim.Signal(m.probes[1].signal);
  const double* g = sim.Signal(m.probes[0].signal);
  sim.ComputeOutputs();
  EXPECT_NEAR(*x, *g, 1e-12 * std::fabs(*g));  // the mirror where the ground is
  // A step from it moves none of the states of the blocks with inputs (the
  // ground's own filter goes on: it is not held).
  sim.Step();
  double worst = 0, largest = 0;
  for (size_t b = 0; b < m.blocks.size(); ++b) {
    if (m.blocks[b].block->inputs().empty()) continue;
    for (size_t i = 0; i < m.blocks[b].block->state_names().size(); ++i) {
      const int at = sim.state_offset(static_cast<int>(b)) + static_cast<int>(i);
      worst = std::max(worst, std::fabs(sim.states()[at] - rest.x[at]));
      largest = std::max(largest, std::fabs(rest.x[at]));
    }
  }
  EXPECT_GT(largest, 0);
  EXPECT_LT(worst, 1e-3 * largest);  // the ground moves on by a step's worth only
  // An integrator driven by a constant never rests: refused, saying why.
  Model open = BuildXml(R"(<diagram name="i" rate="64" duration="1">
    <block name="c" type="Constant"><param name="value" value="1"/></block>
    <block name="i" type="Integrator"/>
    <connect from="c.out" to="i.in"/><probe name="y" signal="i.out"/></diagram>)");
  try {
    RestState(open);
    ADD_FAILURE() << "an integrator of a constant came to rest";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("never comes to rest"), std::string::npos) << e.what();
  }
  const std::string d = WriteTemp("rest.xml", Suspension());
  const CliResult r = RunCli("run " + d + " --start rest --duration 1 --quiet -o -");
  EXPECT_EQ(r.status, 0) << r.err;
  const CliResult bad = RunCli("run " + d + " --start still --duration 1 --quiet -o -");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("must be initial or rest"), std::string::npos) << bad.err;
}

}  // namespace e2e::test

namespace e2e::test {

// The locked arm (examples/arm_lock.xml started on resonance with its
// servo engaged): the light's push on each mirror balanced by the servo and
// the suspensions. Its fields (~10 √W) and positions (1e-11 m) are twenty
// orders apart, so at rest each state is judged against its own block, and
// I − A is solved equilibrated.
TEST(Rest, TheLockedArmStartsWithItsMirrorsAtRest) {
  ModelOptions o;
  o.sets = {{"offset", "0"}, {"trigger.initial", "high"}};
  o.duration = 1.0;
  Model m =
      BuildXml(ReadInputFile(std::string(E2ESIM_SOURCE_DIR) + "/examples/arm_lock.xml", {}), o);
  Simulator sim(m);
  sim.Reset();
  const RunState initial = sim.Save();
  const RunState rest = RestState(m);
  // Each mirror's coordinates (x, pitch, yaw) and their velocities: after a
  // step from the start (the light's push and the servo's first force) and
  // at rest, before and after a step.
  sim.Restore(initial);
  sim.Step();
  const RunState after_initial = sim.Save();
  sim.Restore(rest);
  sim.Step();
  const RunState after_rest = sim.Save();
  const double dt = 1 / m.rate;
  double pushed = 0, stepped = 0;
  int coordinates = 0;
  for (size_t b = 0; b < m.blocks.size(); ++b) {
    const auto& names = m.blocks[b].block->state_names();
    if (m.blocks[b].path.find("mirror") == std::string::npos) continue;
    const int first = sim.state_offset(static_cast<int>(b));
    for (size_t i = 0; i < names.size(); ++i) {
      const auto dot = std::find(names.begin(), names.end(), names[i] + "_dot");
      if (dot == names.end()) continue;
      const int q = first + static_cast<int>(i), v = first + static_cast<int>(dot - names.begin());
      // In a step at rest a mirror moves by less than 1e-12 of where it is
      // (a velocity of 1e-18 m/s is the resolution of a position of 1e-6 m).
      EXPECT_LE(std::fabs(rest.x[v]) * dt, 1e-12 * std::fabs(rest.x[q]) + 1e-300)
          << m.blocks[b].path << "." << names[i] << ": " << rest.x[v] << " at " << rest.x[q];
      pushed = std::max(pushed, std::fabs(after_initial.x[v] - initial.x[v]));
      stepped = std::max(stepped, std::fabs(after_rest.x[v] - rest.x[v]));
      ++coordinates;
    }
  }
  EXPECT_EQ(coordinates, 6);  // x, pitch, yaw of the ITM and the ETM
  EXPECT_GT(pushed, 1e-10);   // the start is pushed: it is not at rest
  EXPECT_NE(rest.x, initial.x);
  // A step from rest changes their velocities by less than 1e-12 of the
  // push a step from the start gives them (the ground goes on in a step:
  // the sources are held at their first values only in the solve).
  EXPECT_LE(stepped, 1e-12 * pushed) << stepped << " " << pushed;
  // And the run from there stays locked for its second, the servo holding
  // the light's push: the length within 1e-10 m, the transmitted power near
  // its peak.
  const Program program = Compile(m, AsBuilt());
  const auto probe = [&](const std::string& name) {
    for (size_t i = 0; i < program.probes().size(); ++i)
      if (program.probes()[i].name == name) return i;
    ADD_FAILURE() << "no probe " << name;
    return size_t{0};
  };
  const size_t length = probe("length"), power = probe("P_trans");
  double worst_length = 0, least_power = HUGE_VAL;
  RowSink extremes([&](const Row& r) {
    worst_length = std::max(worst_length, std::fabs(r.value(length)));
    least_power = std::min(least_power, r.value(power));
  });
  Simulator locked(program);
  RunControl control;
  control.start = &rest;
  e2e::Run(program, locked, {&extremes}, control);
  EXPECT_LT(worst_length, 1e-10);
  EXPECT_GT(least_power, 0.99 * 6.27e-4);
}

}  // namespace e2e::test
