#include "engine/analysis/Rest.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/analysis/Linearize.h"
#include "engine/compile/Batch.h"
#include "engine/core/Error.h"
#include "engine/run/Simulator.h"

namespace e2e {

namespace {

// m as R·m·C, R and C diagonal powers of two.
struct Equilibrated {
  Eigen::MatrixXd m;
  Eigen::VectorXd row, col;
};

double PowerOfTwoNear(double v) { return v > 0 ? std::ldexp(1.0, -std::ilogb(v)) : 1.0; }

// Rows, then columns, scaled to largest entries in [1, 2), a few rounds
// (Ruiz-like), so that no scaling of the result is left to gain.
Equilibrated Equilibrate(const Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  Equilibrated e{m, Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n)};
  for (int round = 0; round < 4; ++round) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double f = PowerOfTwoNear(e.m.row(i).cwiseAbs().maxCoeff());
      e.m.row(i) *= f;
      e.row(i) *= f;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double f = PowerOfTwoNear(e.m.col(j).cwiseAbs().maxCoeff());
      e.m.col(j) *= f;
      e.col(j) *= f;
    }
  }
  return e;
}

}  // namespace

RunState RestState(const Model& model, std::optional<std::uint64_t> seed) {
  for (const FlatBlock& fb : model.blocks)
    if (IsBatch(*fb.block))
      throw RunError(
          "the state at rest is solved for a model without batches of box instances (compile it "
          "with batching off)");
  for (const FlatBlock& fb : model.blocks)
    if (fb.period != 1)
      throw RunError(
          "the diagram runs blocks at several rates; the state at rest "
          "is solved for one rate only");
  Simulator sim(model);
  if (seed)
    sim.Reset(*seed);
  else
    sim.Reset();
  const RunState start = sim.Save();
  // The states solved for: those of every block with inputs, in the order
  // of the linearization's.
  std::vector<int> at, owner;  // each state's place, and its block
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    const FlatBlock& fb = model.blocks[b];
    if (fb.block->inputs().empty()) continue;
    for (size_t i = 0; i < fb.block->state_names().size(); ++i) {
      at.push_back(sim.state_offset(static_cast<int>(b)) + static_cast<int>(i));
      owner.push_back(static_cast<int>(b));
    }
  }
  const int n = static_cast<int>(at.size());
  if (n == 0) return start;
  const LinearModel lin = Linearize(model, {}, {});
  if (lin.A.rows() != n) throw RunError("the linearization does not match the diagram's states");
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) - lin.A;
  // Solved equilibrated: R·(I − A)·C with R and C diagonal powers of two
  // (so exact), rows and columns of comparable size. A diagram with light
  // has fields of ~10 √W beside positions of 1e-10 m: unbalanced, I − A's
  // condition can reach 1e22 and an LU of it finds a false singularity.
  const Equilibrated eq = Equilibrate(m);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(eq.m);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(eq.m);
  RunState s = start;
  // The discrete states of the blocks with inputs (a Threshold's, say; not
  // a noise generator's, which go on): a step at rest leaves them too.
  std::vector<std::pair<int, int>> switching;
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    const Signature& sig = model.blocks[b].block->signature();
    if (!model.blocks[b].block->inputs().empty() && !sig.noise && sig.words > 0)
      switching.push_back({sim.word_offset(static_cast<int>(b)), sig.words});
  }
  bool words_changed = false;
  auto residual = [&]() {
    sim.Restore(s);
    sim.Step();
    Eigen::VectorXd r(n);
    for (int i = 0; i < n; ++i) r(i) = sim.states()[at[i]] - s.x[at[i]];
    const RunState after = sim.Save();
    words_changed = false;
    for (const auto& [first, count] : switching)
      words_changed |= !std::equal(after.words.begin() + first, after.words.begin() + first + count,
                                   s.words.begin() + first);
    return r;
  };
  Eigen::VectorXd r = residual();
  // At rest when no step changes a state by more than 1e-12 of its block's
  // scale — the largest of its states' values at the start and now, and of
  // the changes the first step made to them — plus a rounding floor of
  // 1e-15 of the largest signal that reaches the block through blocks
  // without state (a filter fed by an OSEM combination in which 1e-6 m
  // cancel rounds at 1e-22 whatever its own values). A mirror's velocity is
  // so judged against the mirror's own motion and the forces on it, never
  // against the light's fields (~10 √W beside 1e-10 m); a state that
  // wandered far (a solve gone astray) against its own value.
  std::vector<double> fixed(model.blocks.size(), 0.0);
  for (int i = 0; i < n; ++i)
    fixed[owner[i]] = std::max({fixed[owner[i]], std::fabs(start.x[at[i]]), std::fabs(r(i))});
  // Each block's feeding signals, through blocks without state.
  std::vector<std::vector<SignalRef>> feeding(model.blocks.size());
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    std::vector<int> todo{static_cast<int>(b)};
    std::vector<char> seen(model.blocks.size(), 0);
    while (!todo.empty()) {
      const int v = todo.back();
      todo.pop_back();
      for (const SignalRef& d : model.blocks[v].drivers) {
        if (!d.connected()) continue;
        feeding[b].push_back(d);
        if (model.blocks[d.block].block->state_names().empty() && !seen[d.block]++)
          todo.push_back(d.block);
      }
      if (feeding[b].size() > 4096) break;  // enough to know the scale
    }
  }
  int worst_state = 0;
  auto worst = [&]() {
    std::vector<double> scale = fixed, floor(model.blocks.size(), 0.0);
    for (int i = 0; i < n; ++i) scale[owner[i]] = std::max(scale[owner[i]], std::fabs(s.x[at[i]]));
    for (int i = 0; i < n; ++i)
      if (floor[owner[i]] == 0)
        for (const SignalRef& d : feeding[owner[i]])
          floor[owner[i]] = std::max(floor[owner[i]], std::fabs(*sim.Signal(d)));
    double w = 0;
    for (int i = 0; i < n; ++i) {
      const double tolerance = 1e-12 * scale[owner[i]] + 1e-15 * floor[owner[i]];
      const double e = std::fabs(r(i));
      const double v = tolerance > 0 ? 1e-12 * e / tolerance : (e > 0 ? HUGE_VAL : 0.0);
      if (v > w) w = v, worst_state = i;
    }
    return w;
  };
  auto Largest = [&](const Eigen::VectorXd& res, const RunState& state) {
    std::vector<double> scale = fixed;
    for (int i = 0; i < n; ++i)
      scale[owner[i]] = std::max(scale[owner[i]], std::fabs(state.x[at[i]]));
    double w = 0;
    for (int i = 0; i < n; ++i)
      if (scale[owner[i]] > 0) w = std::max(w, std::fabs(res(i)) / scale[owner[i]]);
    return w;
  };
  auto at_rest = [&] { return worst() <= 1e-12 && !words_changed; };
  auto solve = [&]() -> Eigen::VectorXd {
    const Eigen::VectorXd rhs = eq.row.asDiagonal() * r;
    const Eigen::VectorXd y =
        lu.isInvertible() ? Eigen::VectorXd(lu.solve(rhs)) : Eigen::VectorXd(cod.solve(rhs));
    if (!lu.isInvertible() && (eq.m * y - rhs).norm() > 1e-9 * rhs.norm())
      throw RunError(fmt::format(
          "the diagram has a mode at z = 1 that its initial inputs drive (an integrator, a free "
          "mass): it never comes to rest (I − A, equilibrated, has rank {} of {})",
          lu.rank(), n));
    return eq.col.asDiagonal() * y;
  };
  // Polished once at rest: further steps while they still shrink the
  // largest change (relative to its state's own block) by half, down to
  // rounding, so that a mirror's velocity is zero to rounding rather than
  // to the tolerance; the best state is kept.
  auto polish = [&]() {
    for (int extra = 0; extra < 10; ++extra) {
      const RunState best = s;
      const Eigen::VectorXd best_r = r;
      const double before = Largest(r, s);
      const Eigen::VectorXd step = solve();
      for (int i = 0; i < n; ++i) s.x[at[i]] += step(i);
      r = residual();
      if (words_changed || !(Largest(r, s) < 0.5 * before)) {
        s = best;
        r = best_r;
        words_changed = false;
        break;
      }
    }
    return s;
  };
  for (int iter = 0; iter < 50; ++iter) {
    if (at_rest()) return polish();
    const Eigen::VectorXd step = solve();
    for (int i = 0; i < n; ++i) s.x[at[i]] += step(i);
    const double before = worst();
    r = residual();
    if (at_rest()) return polish();
    if (!(worst() < before) && iter > 2) break;
  }
  const double w = worst();
  if (w <= 1e-12 && words_changed)
    throw RunError(
        "no state at rest: at the one the solve finds, a step changes the state of a switching "
        "block (a Threshold, a trigger: their states are not continuous, and the solve holds "
        "them as the run starts them)");
  const std::string name =
      worst_state < static_cast<int>(lin.state_names.size()) ? lin.state_names[worst_state] : "?";
  throw RunError(fmt::format(
      "no state at rest found: a step still changes the state {} by {:.3g} of its block's scale "
      "(the solve takes the diagram linearized at its start, and the step of the whole diagram "
      "from each try; one whose rest is far from its start, or whose light or switches make it "
      "strongly nonlinear there, is not solved)",
      name, w));
}

}  // namespace e2e
