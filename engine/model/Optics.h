// Optical networks: components joined by light are one block.
//
// When a model is built, every set of optical components (blocks that
// declare optical ports, engine/core/Optics.h) joined by connections between
// their optical ports becomes one block, an optical network, which steps the
// fields of all of them together (docs/optics.md, "Interferometers from
// components"):
//
//   beams     each optical port of each component has the light leaving it;
//             the light entering a port is what leaves the port joined to it;
//   paths     the light leaving a port now is a sum over the paths back to
//             where it was stored or emitted: through instantaneous
//             couplings (reflections, transmissions, modulation) and spaces,
//             each an exact delay, every surface's displacement and the
//             laser's frequency read at the time the light was there;
//   storage   every loop of light is cut at one beam (the first on it from
//             the laser), held on a grid of P sub-steps per step whose
//             history is the block's state and read between grid points by
//             six-point Lagrange interpolation; P makes each stored path at
//             least six grid points long;
//   response  tf, loop and budget take the network's exact small-signal
//             response (every delay e^{−sτ}) about its steady state.
//
// The network keeps the diagram's names: its ports are its members'
// ("itm.x", "refl.I"), relative to the innermost box instance holding them
// all, as a continuous group's are.
#pragma once

#include <vector>

#include "engine/core/Error.h"
#include "engine/model/Model.h"

namespace e2e {

// A connection between optical port `port_a` of block `block_a` and
// `port_b` of `block_b` (indices into the model and the blocks' optical
// ports).
struct OpticalLink {
  int block_a = -1, port_a = -1, block_b = -1, port_b = -1;
  SourceLocation where;
};

// Replaces every set of optical components joined by `links` by an optical
// network block. Throws DiagramError for a network that cannot be (no
// laser, two, a loop of light with no space on it, …).
void FormOpticalNetworks(Model& model, const std::vector<OpticalLink>& links);

}  // namespace e2e
