// Continuous groups: connected continuous blocks are one system.
//
// A physical coupling is not a controller. When a model is built, every set
// of continuous blocks (Block::Continuous: a RigidBody, a continuous
// StateSpace or TransferFunction) joined through blocks without state of
// their own — Gain, Matrix, Sum, Product, Saturation, a direct connection —
// becomes one block, a ContinuousGroup, stepped as one continuous system:
//
//   members     the continuous blocks, and every block without state that
//               lies on a path from a continuous block's output to a
//               continuous block's input through blocks without state, all
//               at one rate;
//   boundary    where a block with discrete state (a Filter, a Delay, an
//               Integrator, a FabryPerot, …) or a sampler (an ADC, a DAC,
//               SampleHold) reads the group, it samples a group output at
//               the step; where it drives the group, its output is held over
//               the step (zero-order hold). A digital loop stays digital.
//
// A linear group (every member linear) is assembled into
//
//   dx/dt = Ā·x + B̄·w + ē,   y = C̄·x + D̄·w + ȳ
//
// over the members' states x, the inputs w from outside the group and all
// the members' outputs y, solving the couplings u = w + G·y inside the group
// (a linear algebraic loop among the members is solved; a singular one is an
// error), and is discretized exactly for w held: a conservative loop keeps
// |z| = 1 to rounding. A nonlinear group is integrated by the diagram's
// integrator (`<diagram integrator="rk4" substeps="N">`: the classical
// fourth-order Runge–Kutta over N equal sub-steps of each step, inputs
// held), evaluating its members in order; an algebraic loop in it is
// refused, naming the cycle, as elsewhere.
//
// The group keeps the diagram's names: its ports and states are its
// members', named by their paths relative to the innermost box instance
// that holds them all (the group's path), so "sus.mirror.x" still names the
// mirror's output and state, and "sus.mirror.F_x" its input. Every member
// input is an input of the group: one driven from outside reads its driver;
// one driven inside reads 0 there and adds to the coupling (an excitation,
// for `tf` and `linearize`). A continuous block alone, coupled to nothing,
// stays as it is and steps itself with the same exact hold.
#pragma once

#include <string>
#include <vector>

#include "engine/model/Model.h"

namespace e2e {

// Replaces the model's continuous groups by ContinuousGroup blocks, remaps
// drivers, probes and box ports, and records each group in model.groups.
// Called by BuildModel before scheduling.
void FormContinuousGroups(Model& model);

}  // namespace e2e
