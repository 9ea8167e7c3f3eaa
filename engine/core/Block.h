// The primitive's contract with the engine: what a built instance of a
// primitive declares, and the arithmetic of one step.
//
// A Block is built once from its parameters (engine/core/Catalogue.h) and is
// never changed afterwards: every member function is const, and a block's
// own data are constants (discretized matrices, filter coefficients). All
// that changes during a run lives in storage the run owns (a Context,
// engine/core/Context.h) and reaches the block through a Frame:
//
//   in[i]    the value of input i (a pointer to its driver's output)
//   out[j]   output j, written by Output
//   x        the block's continuous state, declared by name; linearized
//   words    the block's discrete state (a random generator's), declared by count
//   scratch  per-step working values, valid only from Output to Update of one step
//
// One step of a run is, for every block in schedule order,
//
//   y_k     = Output(u_k, x_k, t_k)
//   x_{k+1} = Update(u_k, x_k, t_k)     (after Output of the same step)
//
// where a block reads its inputs, writes its outputs, and reads or rewrites
// only its own state. Output must not change x; it may advance `words` (a
// random source draws its sample there) and note values in `scratch` for
// Update. A block whose output has no direct feedthrough has its Output
// called before its inputs of the step are known and must not read them
// there. The run decides when each call happens (engine/run/Simulator.h);
// the block only declares what depends on what.
//
// What a block declares (its Signature) is everything the loader, the
// scheduler, the linearization and `e2esim list` know about it: ports with
// units, which inputs each output reads directly, state names, the counts
// of words and scratch, and whether the block is linear. Nothing is assumed:
// a block that does not declare itself linear is linearized by small
// differences.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace e2e {

using Complex = std::complex<double>;

struct PortSpec {
  std::string name;
  std::string unit;
  // Outputs only: the inputs this output depends on directly (feedthrough).
  std::vector<int> reads;
  bool feedthrough() const { return !reads.empty(); }
  // Inputs of a nonlinear block: the step of the linearization's central
  // differences (0: the default, 1e-6·max(1, |value|)); a block whose inputs
  // live on another scale (a mirror position against a wavelength) says so.
  double difference_step = 0;
  // Inputs only: one that is normally left open (a load hanging from a
  // body that has none): `check` does not warn when nothing drives it.
  bool optional = false;
  // Inputs only: driven inside the block itself (a continuous group's member
  // input that another member drives): it reads 0 from outside, and what is
  // given there adds to the coupling — an excitation, not a free input.
  bool coupled = false;
};

// Which inputs an output reads directly.
enum class Through { None, All };

class Signature {
 public:
  Signature& In(std::string name, std::string unit = "");
  Signature& In(std::string name, std::string unit, double difference_step);
  // An input that is normally left open (PortSpec::optional).
  Signature& OptionalIn(std::string name, std::string unit = "");
  // Through::All means every input declared so far and later.
  Signature& Out(std::string name, std::string unit, Through through);
  Signature& Out(std::string name, std::string unit, std::vector<int> reads);
  Signature& State(std::string name, double difference_step = 0);
  Signature& Words(int count);
  Signature& Scratch(int count);
  // Output and Update are affine in (inputs, state): the linearization then
  // takes exact unit differences.
  Signature& Linear(bool linear = true);
  // A random source (noise): a measured transfer function switches it off.
  Signature& Noise();
  // A rate changer by `factor` (primitives/Converters.cc): a Decimate's
  // readers run at its rate / factor; an Upsample reads a signal at its
  // rate / factor, and its Output depends on its step index (zero padding),
  // so the linearization takes its Jacobians at every step.
  Signature& Decimates(long factor);
  Signature& Upsamples(long factor);
  // A sampler: a block without state that still stands for a sampled
  // signal (an ADC's quantizer, a sample-and-hold). Like any block with
  // discrete state, it bounds continuous groups (engine/model/Continuous.h):
  // what it reads is sampled at the step, what it drives is held.
  Signature& Samples();
  // An optical port (engine/core/Optics.h): light both ways, joined to
  // another component's optical port by a connection.
  Signature& Optical(std::string name);

  std::vector<PortSpec> inputs, outputs;
  std::vector<std::string> optical;
  std::vector<std::string> states;
  std::vector<double> state_steps;  // as PortSpec::difference_step, per state (0: default)
  int words = 0, scratch = 0;
  bool linear = false;
  bool noise = false;
  long decimates = 0, upsamples = 0;
  bool samples = false;

 private:
  friend class Block;
  void Resolve();  // Through::All into the list of inputs
  std::vector<bool> all_inputs_;
};

// What an input nothing drives reads in a run (always 0): a body may skip
// its terms (engine/core/Body.h, e.open).
extern const double kOpenInput;

// Where one block's values are during one run.
struct Frame {
  const double* const* in;
  double* out;
  double* x;
  std::uint64_t* words;
  double* scratch;
  // The run's random stream for this block (engine/core/Streams.h), set
  // before Initialize; a block that draws random numbers seeds from it.
  std::uint64_t stream;
  // The run's seed itself, for a block that holds others (a batch,
  // engine/compile/Batch.h) and derives their streams from their paths.
  std::uint64_t run_seed = 0;
};

struct Tick {
  long k;
  double t;
};

struct ContinuousForm;
struct OpticalPart;
struct BodyTable;

class Block {
 public:
  virtual ~Block() = default;
  Block& operator=(const Block&) = delete;

  const Signature& signature() const { return *signature_; }
  const std::vector<PortSpec>& inputs() const { return signature_->inputs; }
  const std::vector<PortSpec>& outputs() const { return signature_->outputs; }
  const std::vector<std::string>& state_names() const { return signature_->states; }
  bool linear() const { return signature_->linear; }
  bool HasFeedthrough() const;
  // Whether some output reads input i directly.
  bool ReadsDirectly(int input) const;

  // The state at the start of a run: x and words (default: zeros).
  virtual void Initialize(const Frame& f) const;
  virtual void Output(const Frame& f, Tick tick) const = 0;
  virtual void Update(const Frame& f, Tick tick) const;
  // Output then Update of the same step in one call, for when the inputs
  // are known by the time the output is due. The result must be that of
  // Output then Update; a block may do both in one pass.
  virtual void OutputAndUpdate(const Frame& f, Tick tick) const {
    Output(f, tick);
    Update(f, tick);
  }

  // Continuous physics (engine/core/Continuous.h): dx/dt = A·x + B·u,
  // y = C·x + D·u over the declared states, inputs and outputs. A block that
  // gives it is continuous: its Output and Update are the exact zero-order
  // hold of that system over one step, and where it is coupled to other
  // continuous blocks through blocks without state, the model steps the
  // whole coupled system instead (engine/model/Continuous.h).
  virtual const ContinuousForm* Continuous() const { return nullptr; }

  // An optical component (engine/core/Optics.h): what its light does. Such
  // a block is never run itself; the optical network it belongs to
  // (engine/model/Optics.h) is.
  virtual const OpticalPart* Optics() const { return nullptr; }

  // The primitive's body (engine/core/Body.h): its step as lanes and its
  // exact Jacobians; nullptr for a block written only as Output and Update.
  const BodyTable* body() const { return body_; }

  // The block's transfer matrix at frequency f (Hz) in a diagram at `rate`,
  // about its steady state for the constant inputs u0 (ignored by a linear
  // block), as outputs × inputs row-major into *g — where the block can
  // evaluate it better than the frequency responses would from its step's
  // Jacobians: a filter, the product of its sections; a cavity, its delays
  // exact, which its sampled step can only approach. The frequency
  // responses (tf, loop, budget) take it where a block gives it; modes and
  // linearize, which are the step's, take the step's Jacobians. One
  // virtual for every such block, linear or not.
  virtual bool ResponseAt(double /*f*/, double /*rate*/, const double* /*u0*/,
                          std::vector<Complex>* /*g*/) const {
    return false;
  }

  // A noise source's one-sided amplitude spectral density at output `port`,
  // at frequency f (Hz) for a diagram at `rate`, in units/√Hz, into *asd;
  // false for a block that is not one (engine/analysis/Budget.h).
  virtual bool NoiseAsd(int /*port*/, double /*f*/, double /*rate*/, double* /*asd*/) const {
    return false;
  }

  // A linear block with this one's ports that stands for it in the
  // linearization (a quantizer's mean gain: rounding is a noise, not a
  // gain of 0 between steps of one count), or nullptr: the block itself.
  virtual const Block* SmallSignal() const { return nullptr; }

  // A line of characteristic numbers for `check` and `modes` (e.g. a
  // mirror's natural frequencies); empty for most blocks.
  virtual std::string Describe() const { return ""; }

  // A copy of the block in `memory` (Size() bytes, aligned to Align()), for
  // a run plan that keeps its blocks side by side. Given by Primitive<T>.
  virtual Block* CopyInto(void* memory) const = 0;
  virtual std::size_t Size() const = 0;
  virtual std::size_t Align() const = 0;
  // A copy of the block on its own (a model copied to be compiled, Model::Copy).
  std::unique_ptr<const Block> Clone() const;

 protected:
  explicit Block(Signature signature);
  Block(const Block&) = default;
  void SetBody(const BodyTable* body) { body_ = body; }

 private:
  std::shared_ptr<const Signature> signature_;
  const BodyTable* body_ = nullptr;
};

// The base of every primitive class T: gives the copy the run plan makes.
template <class T>
class Primitive : public Block {
 protected:
  using Block::Block;

 private:
  Block* CopyInto(void* memory) const final { return new (memory) T(static_cast<const T&>(*this)); }
  std::size_t Size() const final { return sizeof(T); }
  std::size_t Align() const final { return alignof(T); }
};

}  // namespace e2e
