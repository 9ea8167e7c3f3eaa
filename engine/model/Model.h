// A diagram flattened into primitives named by dotted paths, wired and
// scheduled: what the simulator and the analyses run.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/Block.h"
#include "engine/core/Catalogue.h"
#include "engine/diagram/Diagram.h"

namespace e2e {

// An output port of a flattened block; block < 0 means "not connected".
struct SignalRef {
  int block = -1;
  int port = -1;
  bool connected() const { return block >= 0; }
};

struct FlatBlock {
  std::string path;  // e.g. itmx.sus.mirror
  std::string type;
  std::unique_ptr<const Block> block;
  SourceLocation where;
  // The block runs at rate / period, on the steps k with k % period == 0
  // (rate="…" on the block or an enclosing instance); between them its
  // outputs hold.
  long period = 1;
  std::vector<SignalRef> drivers;            // one per input
  std::vector<SourceLocation> driver_where;  // the connect that drives each input
  // The values it was built from (Params::Digest; a group's, its members'
  // joined); "" when unknown. An event changes the blocks whose digest it
  // changes, and only those.
  std::string digest;

  FlatBlock() = default;
  FlatBlock(FlatBlock&&) = default;
  FlatBlock& operator=(FlatBlock&&) = default;
  // A copy has its own copy of the block (Block::Clone).
  FlatBlock(const FlatBlock& other);
  FlatBlock& operator=(const FlatBlock&) = delete;
};

class Model;
// Per block of `m`: whether an event changes it (found by path and type).
// The compile passes leave those blocks as drawn.
std::vector<bool> EventTargets(const Model& m);

// The digest of a block made of `members` (a continuous group, an optical
// network): theirs joined, or "" if one is unknown.
std::string JoinedDigest(const std::vector<const FlatBlock*>& members);

// What a probe records: an output port (a primitive's, or a box port's
// driver), or one of a block's states (then `state` >= 0, `signal.block` is
// the block and `signal.port` is -1).
struct Probe {
  std::string name;
  SignalRef signal;
  int state = -1;
  long every = 1;
  SourceLocation where;
  // What it records as the diagram names it ("m.out1"), kept when fusion
  // moves `signal` to another block's output (a unit gain becomes a wire);
  // empty until the compile pipeline sets it (Model::ProbeTarget).
  std::string channel, unit;
  // decimate="N" (then every == N): recorded as a DAQ channel stored at
  // rate/N is, through the run's anti-aliasing filter first
  // (engine/run/Daq.h); false: the value of every N-th step as it is.
  bool filtered = false;
  bool is_state() const { return state >= 0; }
};

struct ModelOptions {
  std::map<std::string, std::string> sets;  // --set NAME=VALUE
  std::vector<std::string> events;          // --event T:NAME=VALUE
  std::optional<double> rate;               // --rate
  std::optional<double> duration;           // --duration
  std::uint64_t seed = 0;                   // --seed
  bool need_duration = true;                // `run` needs one; `check`, `modes`, `tf` do not
  // Optical components joined into networks (engine/model/Optics.h); off
  // only to look at one component's own ports (`e2esim list`).
  bool optics = true;
};

// A parameter changed during the run: from step `step` on (the first with
// t ≥ time), the blocks are those of `model`, the diagram built with every
// change up to this one (docs/multirate.md, "Events").
struct Event {
  double time = 0;
  long step = 0;
  std::string name, value;
  SourceLocation where;
  // The diagram built with every change up to this one: its blocks where
  // the event changes them (same blocks and layout as the model's).
  std::shared_ptr<const class Model> model;
  // The paths of the blocks this event changes — those whose values
  // (FlatBlock::digest) differ from the previous event's, or the model's
  // for the first — and their index in `model`. Only these are rebuilt at
  // the event; the compile passes leave them as drawn, and fuse and batch
  // the rest.
  std::vector<std::pair<std::string, int>> changed;
};

// How nonlinear continuous groups are integrated (engine/model/Continuous.h):
// `<diagram integrator="rk4" substeps="N">`.
struct IntegratorSettings {
  std::string method = "rk4";
  int substeps = 1;
};

// One continuous group as `check` prints it.
struct ContinuousGroupInfo {
  std::string path;                  // the innermost box instance holding all members
  std::vector<std::string> members;  // their paths
  bool linear = true;
  int states = 0;
};

class Model {
 public:
  std::string file;
  std::string name;
  double rate = 16384;
  double duration = 0;
  long steps = 0;
  std::vector<FlatBlock> blocks;
  std::vector<int> order;  // execution order (indices into blocks)
  std::vector<Probe> probes;
  std::vector<Event> events;  // in time order
  std::vector<Warning> warnings;
  IntegratorSettings integrator;
  std::vector<ContinuousGroupInfo> groups;  // engine/model/Continuous.h
  // The diagram's own parameters as the run read them (--set applied), in
  // file order, and every --set given; the run's seed offset (--seed).
  std::vector<std::pair<std::string, std::string>> parameters;
  std::map<std::string, std::string> sets;
  std::uint64_t seed = 0;
  // The ports of box instances, by dotted name ("sus.x_sp"): the primitive
  // inputs a box input feeds, and the primitive output a box output stands for.
  std::map<std::string, std::vector<std::pair<int, int>>> box_inputs;
  std::map<std::string, SignalRef> box_outputs;
  // Every box instance's path and its box type ("sus" → "SuspensionSOS").
  std::map<std::string, std::string> box_types;

  Model() = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;
  // A deep copy (each block cloned; the events' models, which are only
  // read, shared): what compiling a model that stays as it was starts from.
  Model Copy() const { return Model(*this); }

  int FindBlock(const std::string& path) const;
  // "a.b.port" -> the output port; nullopt if there is none of that name.
  std::optional<SignalRef> FindOutput(const std::string& dotted) const;
  // "a.b.port" -> (block, input index).
  std::optional<std::pair<int, int>> FindInput(const std::string& dotted) const;
  // Either kind: a primitive's port or a box instance's port (an input of a
  // box can feed several primitive inputs).
  std::vector<std::pair<int, int>> FindInputs(const std::string& dotted) const;
  std::optional<SignalRef> FindAnyOutput(const std::string& dotted) const;
  std::string SignalName(SignalRef s) const;
  // The diagram's name of what `p` records: "sus.mirror.x" (an output) or
  // "sus.mirror.x_dot" (a state).
  std::string ProbeTarget(const Probe& p) const;
  // The unit of what it records ("" for a state), as drawn.
  std::string ProbeUnit(const Probe& p) const;

  // The probes that `pattern` names, `prefix` (a box instance's path and
  // ".", or "") before it: a primitive's output ("sus.mirror.x"), a box
  // instance's port ("sus.x_sp"), a block's state ("sus.mirror.x_dot"), or
  // a wildcard over all of these — '*' matches any run of characters within
  // one dotted part, '**' any run across parts, '?' one character
  // ("sus*.mirror.*"). An exact probe is named `name` (the pattern if
  // empty), a wildcard's matches by their paths. Throws std::invalid_argument
  // with the reason (a missing name with a suggestion, an input, a port
  // nothing drives, a wildcard that matches nothing).
  std::vector<Probe> MatchProbes(const std::string& pattern, const std::string& prefix = "",
                                 const std::string& name = "") const;

 private:
  Model(const Model&) = default;  // Copy(): never by accident
};

// An input port by name (a primitive's, or a box instance's, which may feed
// several primitive inputs) and an output port by name, for the analyses;
// throw std::invalid_argument ("no input port 'x' (did you mean 'y'?)",
// "'x' is an output; …").
std::vector<std::pair<int, int>> RequireInput(const Model& m, const std::string& name);
SignalRef RequireOutput(const Model& m, const std::string& name);

// Adds the probes each pattern names (Model::MatchProbes) to m.probes, named
// by their paths, after the diagram's own; throws std::invalid_argument
// ("PATTERN: why") for one that names nothing or repeats a probe's name.
void AddProbes(Model& m, const std::vector<std::string>& patterns);

// "path.name", or "name" for a block at the top level made at load time
// (a continuous group or a fused block may have the empty path).
inline std::string Dotted(const std::string& path, const std::string& name) {
  return path.empty() ? name : path + "." + name;
}

// Whether `text` matches the probe wildcard `pattern` (see MatchProbes).
bool MatchesWildcard(const std::string& pattern, const std::string& text);

// Flattens, wires, checks and schedules, with the primitive types of
// `primitives`. Throws DiagramError.
Model BuildModel(const Diagram& diagram, const std::string& file, const Catalogue& primitives,
                 const ModelOptions& options);

// Loads and builds in one call.
Model LoadModel(const std::string& file, const Catalogue& primitives,
                const ModelOptions& options = {});

}  // namespace e2e
