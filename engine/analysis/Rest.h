// The diagram at rest (`e2esim run --start rest`): the state that a step
// leaves as it is, with every source (a SeismicNoise, a Sine, a Constant, a
// file) held at its value of step 0 — the suspended mirrors where the
// ground is at t = 0, the filters and loops settled to the initial inputs.
//
// Solved exactly for the linear parts: with A the linearized step's state
// matrix (over the states of every block that has inputs), x* solves
// (I − A)·(x* − x) = F(x) − x, F one step from x, I − A equilibrated by
// exact powers of two (a diagram with light is badly scaled: fields of
// ~10 √W beside positions of 1e-10 m); a nonlinear diagram is iterated so
// (the chord method, A kept) until a step changes no state by more than
// 1e-12 of its own block's scale (its states' values, first changes and
// the terms of their next values). The sources' own states stay as the
// run starts them.
#pragma once

#include <cstdint>
#include <optional>

#include "engine/core/Context.h"
#include "engine/model/Model.h"

namespace e2e {

// The run's starting state at rest, for the run call's `start` (engine/run/Run.h). Throws RunError
// when there is none: a mode at z = 1 that the initial inputs drive (an
// integrator, a free mass: it never comes to rest), no convergence, a step
// from the rest found that changes a switching block's state (a
// Threshold's), a diagram of several rates (not yet solved), or a model
// compiled into batches of box instances (solved on the blocks themselves:
// `run --start rest` compiles without batches).
RunState RestState(const Model& model, std::optional<std::uint64_t> seed = {});

}  // namespace e2e
