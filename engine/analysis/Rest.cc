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

void CheckSolvable(const Model& model) {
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
}

// Newton's method on x = step(x) over the states of the blocks with inputs,
// with the Jacobian of the diagram linearized at its start.
class RestSolver {
 public:
  RestSolver(const Model& model, std::optional<std::uint64_t> seed) : model_(model), sim_(model) {
    if (seed)
      sim_.Reset(*seed);
    else
      sim_.Reset();
    start_ = sim_.Save();
    s_ = start_;
    // The states solved for: those of every block with inputs, in the order
    // of the linearization's.
    for (size_t b = 0; b < model.blocks.size(); ++b) {
      const FlatBlock& fb = model.blocks[b];
      if (fb.block->inputs().empty()) continue;
      for (size_t i = 0; i < fb.block->state_names().size(); ++i) {
        at_.push_back(sim_.state_offset(static_cast<int>(b)) + static_cast<int>(i));
        owner_.push_back(static_cast<int>(b));
      }
    }
    n_ = static_cast<int>(at_.size());
    // The discrete states of the blocks with inputs (a Threshold's, say; not
    // a noise generator's, which go on): a step at rest leaves them too.
    for (size_t b = 0; b < model.blocks.size(); ++b) {
      const Signature& sig = model.blocks[b].block->signature();
      if (!model.blocks[b].block->inputs().empty() && !sig.noise && sig.words > 0)
        switching_.push_back({sim_.word_offset(static_cast<int>(b)), sig.words});
    }
  }

  RunState Solve() {
    if (n_ == 0) return start_;
    Factor();
    r_ = Residual();
    Scales();
    for (int iter = 0; iter < 50; ++iter) {
      if (AtRest()) return Polish();
      Advance();
      const double before = Worst();
      r_ = Residual();
      if (AtRest()) return Polish();
      if (!(Worst() < before) && iter > 2) break;
    }
    const double w = Worst();
    if (w <= 1e-12 && words_changed_)
      throw RunError(
          "no state at rest: at the one the solve finds, a step changes the state of a switching "
          "block (a Threshold, a trigger: their states are not continuous, and the solve holds "
          "them as the run starts them)");
    const std::string name =
        worst_state_ < static_cast<int>(state_names_.size()) ? state_names_[worst_state_] : "?";
    throw RunError(fmt::format(
        "no state at rest found: a step still changes the state {} by {:.3g} of its block's scale "
        "(the solve takes the diagram linearized at its start, and the step of the whole diagram "
        "from each try; one whose rest is far from its start, or whose light or switches make it "
        "strongly nonlinear there, is not solved)",
        name, w));
  }

 private:
  // I − A of the linearization, equilibrated: R·(I − A)·C with R and C
  // diagonal powers of two (so exact), rows and columns of comparable size.
  // A diagram with light has fields of ~10 √W beside positions of 1e-10 m:
  // unbalanced, I − A's condition can reach 1e22 and an LU of it finds a
  // false singularity.
  void Factor() {
    const LinearModel lin = Linearize(model_, {}, {});
    if (lin.A.rows() != n_) throw RunError("the linearization does not match the diagram's states");
    state_names_ = lin.state_names;
    eq_ = Equilibrate(Eigen::MatrixXd::Identity(n_, n_) - lin.A);
    lu_.compute(eq_.m);
    cod_.compute(eq_.m);
  }

  // What one step from s_ changes in each state solved for; notes whether
  // it changed a switching block's words.
  Eigen::VectorXd Residual() {
    sim_.Restore(s_);
    sim_.Step();
    Eigen::VectorXd r(n_);
    for (int i = 0; i < n_; ++i) r(i) = sim_.states()[at_[i]] - s_.x[at_[i]];
    const RunState after = sim_.Save();
    words_changed_ = false;
    for (const auto& [first, count] : switching_)
      words_changed_ |= !std::equal(after.words.begin() + first,
                                    after.words.begin() + first + count, s_.words.begin() + first);
    return r;
  }

  // At rest when no step changes a state by more than 1e-12 of its block's
  // scale — the largest of its states' values at the start and now, and of
  // the changes the first step made to them — plus a rounding floor of
  // 1e-15 of the largest signal that reaches the block through blocks
  // without state (a filter fed by an OSEM combination in which 1e-6 m
  // cancel rounds at 1e-22 whatever its own values). A mirror's velocity is
  // so judged against the mirror's own motion and the forces on it, never
  // against the light's fields (~10 √W beside 1e-10 m); a state that
  // wandered far (a solve gone astray) against its own value.
  void Scales() {
    fixed_.assign(model_.blocks.size(), 0.0);
    for (int i = 0; i < n_; ++i)
      fixed_[owner_[i]] =
          std::max({fixed_[owner_[i]], std::fabs(start_.x[at_[i]]), std::fabs(r_(i))});
    // Each block's feeding signals, through blocks without state.
    feeding_.assign(model_.blocks.size(), {});
    for (size_t b = 0; b < model_.blocks.size(); ++b) {
      std::vector<int> todo{static_cast<int>(b)};
      std::vector<char> seen(model_.blocks.size(), 0);
      while (!todo.empty()) {
        const int v = todo.back();
        todo.pop_back();
        for (const SignalRef& d : model_.blocks[v].drivers) {
          if (!d.connected()) continue;
          feeding_[b].push_back(d);
          if (model_.blocks[d.block].block->state_names().empty() && !seen[d.block]++)
            todo.push_back(d.block);
        }
        if (feeding_[b].size() > 4096) break;  // enough to know the scale
      }
    }
  }

  // The largest change, as a fraction of its tolerance times 1e-12.
  double Worst() {
    std::vector<double> scale = fixed_, floor(model_.blocks.size(), 0.0);
    for (int i = 0; i < n_; ++i)
      scale[owner_[i]] = std::max(scale[owner_[i]], std::fabs(s_.x[at_[i]]));
    for (int i = 0; i < n_; ++i)
      if (floor[owner_[i]] == 0)
        for (const SignalRef& d : feeding_[owner_[i]])
          floor[owner_[i]] = std::max(floor[owner_[i]], std::fabs(*sim_.Signal(d)));
    double w = 0;
    for (int i = 0; i < n_; ++i) {
      const double tolerance = 1e-12 * scale[owner_[i]] + 1e-15 * floor[owner_[i]];
      const double e = std::fabs(r_(i));
      const double v = tolerance > 0 ? 1e-12 * e / tolerance : (e > 0 ? HUGE_VAL : 0.0);
      if (v > w) w = v, worst_state_ = i;
    }
    return w;
  }

  // The largest change relative to its state's own block.
  double Largest() const {
    std::vector<double> scale = fixed_;
    for (int i = 0; i < n_; ++i)
      scale[owner_[i]] = std::max(scale[owner_[i]], std::fabs(s_.x[at_[i]]));
    double w = 0;
    for (int i = 0; i < n_; ++i)
      if (scale[owner_[i]] > 0) w = std::max(w, std::fabs(r_(i)) / scale[owner_[i]]);
    return w;
  }

  bool AtRest() { return Worst() <= 1e-12 && !words_changed_; }

  // One Newton step: s_ += (I − A)⁻¹·r.
  void Advance() {
    const Eigen::VectorXd rhs = eq_.row.asDiagonal() * r_;
    const Eigen::VectorXd y =
        lu_.isInvertible() ? Eigen::VectorXd(lu_.solve(rhs)) : Eigen::VectorXd(cod_.solve(rhs));
    if (!lu_.isInvertible() && (eq_.m * y - rhs).norm() > 1e-9 * rhs.norm())
      throw RunError(fmt::format(
          "the diagram has a mode at z = 1 that its initial inputs drive (an integrator, a free "
          "mass): it never comes to rest (I − A, equilibrated, has rank {} of {})",
          lu_.rank(), n_));
    const Eigen::VectorXd step = eq_.col.asDiagonal() * y;
    for (int i = 0; i < n_; ++i) s_.x[at_[i]] += step(i);
  }

  // Polished once at rest: further steps while they still shrink the
  // largest change (relative to its state's own block) by half, down to
  // rounding, so that a mirror's velocity is zero to rounding rather than
  // to the tolerance; the best state is kept.
  RunState Polish() {
    for (int extra = 0; extra < 10; ++extra) {
      const RunState best = s_;
      const Eigen::VectorXd best_r = r_;
      const double before = Largest();
      Advance();
      r_ = Residual();
      if (words_changed_ || !(Largest() < 0.5 * before)) {
        s_ = best;
        r_ = best_r;
        words_changed_ = false;
        break;
      }
    }
    return s_;
  }

  const Model& model_;
  Simulator sim_;
  RunState start_, s_;
  std::vector<int> at_, owner_;  // each state's place, and its block
  int n_ = 0;
  std::vector<std::pair<int, int>> switching_;
  std::vector<std::string> state_names_;
  Equilibrated eq_;
  Eigen::FullPivLU<Eigen::MatrixXd> lu_;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod_;
  Eigen::VectorXd r_;
  bool words_changed_ = false;
  std::vector<double> fixed_;
  std::vector<std::vector<SignalRef>> feeding_;
  int worst_state_ = 0;
};

}  // namespace

RunState RestState(const Model& model, std::optional<std::uint64_t> seed) {
  CheckSolvable(model);
  return RestSolver(model, seed).Solve();
}

}  // namespace e2e
