// The primitive's contract with the engine.
//
// A Block is built once from its parameters and declares its ports, its
// numeric state and the constants it needs (discretized matrices, filter
// coefficients). The engine owns the values: the signal buffer every output
// port writes into and the state vector x. One step of the engine is
//
//   y_k     = output(u_k, x_k, t_k)      for every block, in schedule order
//   x_{k+1} = update(u_k, x_k, t_k)      for every block, after all outputs
//
// so a block reads its inputs (pointers into the signal buffer), writes its
// outputs, and reads or rewrites only its own state. (The Simulator may run
// a block's update before other blocks' outputs of the same step, as soon as
// the block's own inputs are computed; since no block sees another's state,
// the result is the same.) Update(k) always comes
// after Output(k) with the same state, so a block with feedthrough may keep
// what Output computed from its inputs (a filter's section inputs) for
// Update; a block without feedthrough has its Output called before its
// inputs are known and must not. Sources of randomness or
// files keep a small cursor of their own, reset by Start().
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace e2e {

struct PortSpec {
  std::string name;
  std::string unit;
  bool feedthrough = true;  // outputs only: depends directly on the current inputs
};

// What a block needs to know about the run it is built for.
struct BuildContext {
  double rate = 16384;            // Hz
  long steps = 0;                 // N = round(duration * rate)
  std::string dir;                // folder of the file that declares the block
  std::uint64_t seed_offset = 0;  // --seed

  // A file named by a parameter: as given if absolute, else relative to dir.
  std::string Resolve(const std::string& name) const;
};

struct Tick {
  long k;
  double t;
};

class Block {
 public:
  // Blocks may be placed in an arena (see BlockArena); deleting one placed
  // there runs its destructor only.
  static void* operator new(std::size_t size);
  static void operator delete(void* p);

  Block();
  Block(const Block& other);
  Block& operator=(const Block&) = delete;
  virtual ~Block();

  const std::vector<PortSpec>& inputs() const { return meta_->inputs; }
  const std::vector<PortSpec>& outputs() const { return meta_->outputs; }
  const std::vector<std::string>& state_names() const { return meta_->state_names; }
  bool HasFeedthrough() const;

  // Called before each run (and before a linearization): rewind cursors.
  virtual void Start() {}
  virtual void InitialState(double* x) const;
  virtual void Output(const double* const* in, double* out, const double* x, Tick tick) = 0;
  virtual void Update(const double* const* in, double* x, Tick tick);
  // Output then Update of the same step, called instead of the two when
  // every input is known by the time the output is due. A block may do both
  // in one pass; the result must be that of Output then Update.
  virtual void OutputAndUpdate(const double* const* in, double* out, double* x, Tick tick) {
    Output(in, out, x, tick);
    Update(in, x, tick);
  }

  // True when Output and Update are affine in (inputs, state): the
  // linearization then takes exact unit differences instead of small ones.
  virtual bool IsLinear() const { return true; }

  // Memoryless linear blocks (Gain, Sum, Matrix) describe their map
  // out = M·in here (row-major, rows = outputs), so that load-time fusion
  // can fold chains of them into one matrix.
  virtual bool LinearMap(std::vector<double>* /*m*/) const { return false; }
  // Blocks whose output never changes give it here (Constant).
  virtual bool ConstantOutput(double* /*value*/) const { return false; }

  // A copy of the block, for relocating the blocks of a model next to each
  // other in execution order before a run (see Simulator::Relocate);
  // nullptr: this block stays where it is.
  virtual std::unique_ptr<Block> Clone() const { return nullptr; }

  // A line of characteristic numbers for `check` and `modes` (e.g. a
  // mirror's natural frequencies); empty for most blocks.
  virtual std::string Describe() const { return ""; }

 protected:
  void AddInput(std::string name, std::string unit);
  void AddOutput(std::string name, std::string unit, bool feedthrough);
  void AddState(std::string name);

 private:
  // Names and units are kept out of line, so that the constants a block
  // reads every step start right after its vtable pointer and its binding.
  struct Meta {
    std::vector<PortSpec> inputs;
    std::vector<PortSpec> outputs;
    std::vector<std::string> state_names;
  };
  // Where the Simulator that runs the block keeps its inputs, outputs and
  // state. Held in the block, next to the vtable pointer, so that a step
  // reads no table of its own besides the list of blocks.
  friend class Simulator;
  struct Binding {
    const double* const* in = nullptr;
    double* out = nullptr;
    double* x = nullptr;
  };
  std::unique_ptr<Meta> meta_;
  Binding bound_;
};

// A contiguous store for the blocks of a model, filled in execution order so
// that a step reads their constants front to back. While an arena is
// active on this thread, new blocks are placed in it, packed at 16-byte
// alignment; its memory is freed with the arena (deleting a block placed
// there only runs its destructor).
class BlockArena {
 public:
  BlockArena() = default;
  ~BlockArena();
  BlockArena(const BlockArena&) = delete;
  BlockArena& operator=(const BlockArena&) = delete;
  void* Allocate(std::size_t size);
  // Makes this arena the current one for the lifetime of the returned guard.
  struct Active {
    explicit Active(BlockArena* a);
    ~Active();
    BlockArena* previous;
  };
  static BlockArena* current();
  // Whether p lies in the memory of an arena that is still alive.
  static bool Holds(const void* p);

 private:
  std::vector<std::unique_ptr<char[]>> chunks_;
  char* next_ = nullptr;
  std::size_t left_ = 0;
};

// Constants of a block that it reads every step and whose size is known only
// at run time (matrices, filter sections). When the block is copied into an
// arena (Simulator::Relocate), the copy's array is placed in the arena too,
// right after the block, so that the block and its constants make one run of
// memory; otherwise it is on the heap. For trivially copyable T.
template <class T>
class ArenaArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  ArenaArray() = default;
  explicit ArenaArray(const std::vector<T>& v) { Assign(v.data(), v.size()); }
  ArenaArray(const ArenaArray& other) { Assign(other.data_, other.size_); }
  ArenaArray& operator=(const ArenaArray&) = delete;
  ~ArenaArray() {
    if (heap_) delete[] data_;
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  void Assign(const T* first, std::size_t n) {
    size_ = static_cast<std::uint32_t>(n);
    if (n == 0) return;
    if (BlockArena* a = BlockArena::current()) {
      data_ = static_cast<T*>(a->Allocate(n * sizeof(T)));
    } else {
      data_ = new T[n];
      heap_ = true;
    }
    std::copy(first, first + n, data_);
  }
  T* data_ = nullptr;
  std::uint32_t size_ = 0;
  bool heap_ = false;
};

// Implements Clone() for a block class that is copyable.
#define E2E_CLONEABLE(Class) \
  std::unique_ptr<Block> Clone() const override { return std::make_unique<Class>(*this); }

}  // namespace e2e
