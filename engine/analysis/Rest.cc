#include "engine/analysis/Rest.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/analysis/Linearize.h"
#include "engine/core/Error.h"
#include "engine/run/Simulator.h"

namespace e2e {

RunState RestState(const Model& model, std::optional<std::uint64_t> seed) {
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
  std::vector<int> at;
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    const FlatBlock& fb = model.blocks[b];
    if (fb.block->inputs().empty()) continue;
    for (size_t i = 0; i < fb.block->state_names().size(); ++i)
      at.push_back(sim.state_offset(static_cast<int>(b)) + static_cast<int>(i));
  }
  const int n = static_cast<int>(at.size());
  if (n == 0) return start;
  const LinearModel lin = Linearize(model, {}, {});
  if (lin.A.rows() != n) throw RunError("the linearization does not match the diagram's states");
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) - lin.A;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(m);
  RunState s = start;
  auto residual = [&]() {
    sim.Restore(s);
    sim.Step();
    Eigen::VectorXd r(n);
    for (int i = 0; i < n; ++i) r(i) = sim.states()[at[i]] - s.x[at[i]];
    return r;
  };
  auto scale = [&]() {
    double v = 0;
    for (int i : at) v = std::max(v, std::fabs(s.x[i]));
    return v;
  };
  Eigen::VectorXd r = residual();
  // Relative to the largest state, or to the first step's change where the
  // rest is at 0.
  const double first = std::max(scale(), r.cwiseAbs().maxCoeff());
  auto at_rest = [&] { return r.cwiseAbs().maxCoeff() <= 1e-12 * std::max(scale(), first); };
  for (int iter = 0; iter < 50; ++iter) {
    if (at_rest()) return s;
    const Eigen::VectorXd step =
        lu.isInvertible() ? Eigen::VectorXd(lu.solve(r)) : Eigen::VectorXd(cod.solve(r));
    if (!lu.isInvertible() && (m * step - r).norm() > 1e-9 * r.norm())
      throw RunError(
          "the diagram has a mode at z = 1 that its initial inputs drive (an "
          "integrator, a free mass): it never comes to rest");
    for (int i = 0; i < n; ++i) s.x[at[i]] += step(i);
    const double before = r.cwiseAbs().maxCoeff();
    r = residual();
    if (at_rest()) return s;
    if (!(r.cwiseAbs().maxCoeff() < before) && iter > 2) break;
  }
  throw RunError(
      fmt::format("no state at rest found (a step still changes a "
                  "state by {:.3g} of the largest)",
                  r.cwiseAbs().maxCoeff() / std::max(scale(), 1e-300)));
}

}  // namespace e2e
