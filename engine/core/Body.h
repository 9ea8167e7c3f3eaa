// One body per primitive: the arithmetic of a step written once, as
// templates over an evaluation E, which the engine instantiates
//
//   for the scalar engine     (E::T double: Output, Update of a Block),
//   for lanes of a batch      (E::T a vector of 4 or 8 doubles: a LaneKernel,
//                              engine/core/Lanes.h, exact or with fused
//                              multiply-adds, chosen for the machine),
//   for the linearization     (E::T Dual: exact Jacobians, forward mode).
//
// A primitive D derives from Bodied<D> and writes
//
//   template <class E> E2E_INLINE void Out(E& e) const;   // the outputs
//   template <class E> E2E_INLINE void Next(E& e) const;  // the next state
//                                                         // (optional)
//   template <class E> E2E_INLINE void OutNext(E& e) const;  // both at once
//                                         // (optional: Out then Next)
//
// reading and writing only through e:
//
//   e.in(i)             input i (0 where nothing drives it)
//   e.open(i)           whether nothing drives input i (in every lane): its
//                       terms may be skipped, which changes at most the sign
//                       of a zero
//   e.out(j, v)         output j
//   e.x(s), e.set_x(s, v)              state s
//   e.scratch(s), e.set_scratch(s, v)  scratch s (from Out to Next of a step)
//   e.word(i), e.set_word(i, w)        word i (E::U: a word per lane)
//   e.k(i)              constant i of the block (E::K: per lane)
//   e.t(), e.step()     the step's time and index
//   e.read(j)           whether anything reads output j (may skip it)
//
// Everything that may differ between instances of one structure is a
// constant (given to the Bodied constructor or SetConstants as doubles). A
// body reads its own members only for structure — counts, which inputs
// exist, a switch between formulas — and returns them from Structure(), so
// that only blocks of one structure are batched as lanes. It never
// branches on a value (lanes differ): it selects (engine/core/Number.h).
//
// The evaluations are the same operations in the same order for every E,
// so lanes in exact mode give the scalar engine's numbers to the bit. A
// lane kernel is compiled for its instruction set with the body inlined
// into it: the body's functions, and any function template they call, are
// declared E2E_INLINE (engine/core/Number.h). Without it the numbers are
// the same, only slower (the body then runs on the baseline's registers).
#pragma once

#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "engine/core/Arena.h"
#include "engine/core/Block.h"
#include "engine/core/LaneMath.h"
#include "engine/core/Lanes.h"
#include "engine/core/Number.h"

namespace e2e {

// The Jacobians of one step about (x0, u0): row-major,
//   y = C·x + D·u,   x⁺ = A·x + B·u.
struct Jacobians {
  std::vector<double> a, b, c, d;
};

// What the engine holds of a primitive's body besides its scalar step.
struct BodyTable {
  // The blocks `lanes` as one kernel, or nullptr when they are not all of
  // this type and of one structure.
  std::shared_ptr<const LaneKernel> (*lanes)(const std::vector<const Block*>& lanes,
                                             const LaneOptions& options);
  // The step's Jacobians at state x0, inputs u0, words w0.
  Jacobians (*jacobians)(const Block& block, const double* x0, const double* u0,
                         const std::uint64_t* w0, Tick tick);
  // Whether Out reads the step's time or index (a block without inputs,
  // state or words that does not is a constant).
  bool (*reads_time)(const Block& block);
};

// ---- The evaluations --------------------------------------------------------

struct ScalarEval {
  using T = double;
  using K = double;
  using U = std::uint64_t;
  const Frame& f;
  Tick tick;
  const double* konst;
  bool* timed = nullptr;  // set when the time is read (BodyTable::reads_time)

  T in(int i) const { return *f.in[i]; }
  bool open(int i) const { return f.in[i] == &kOpenInput; }
  void out(int j, T v) const { f.out[j] = v; }
  T x(int s) const { return f.x[s]; }
  void set_x(int s, T v) const { f.x[s] = v; }
  T scratch(int s) const { return f.scratch[s]; }
  void set_scratch(int s, T v) const { f.scratch[s] = v; }
  U word(int i) const { return f.words[i]; }
  void set_word(int i, U w) const { f.words[i] = w; }
  K k(int i) const { return konst[i]; }
  double t() const {
    if (timed) *timed = true;
    return tick.t;
  }
  long step() const {
    if (timed) *timed = true;
    return tick.k;
  }
  bool read(int) const { return true; }
};

// Lanes [g, g + W) of a lane frame; constants per lane, or once (kUniform).
template <bool kUniform, int W>
struct LaneEval {
  using T = lanes::VecOf<W>;
  using K = T;
  using U = lanes::WordsOf<W>;
  const LaneFrame& f;
  int g;
  const double* konst;
  int ks;
  const LaneOptions& options;
  Tick tick;

  E2E_LANE_INLINE T in(int i) const { return lanes::Load<T>(f.in[i] + g); }
  E2E_LANE_INLINE bool open(int i) const { return f.in[i] == kOpenLanes; }
  E2E_LANE_INLINE void out(int j, T v) const { lanes::Store(f.out + j * f.stride + g, v); }
  E2E_LANE_INLINE T x(int s) const { return lanes::Load<T>(f.x + s * f.stride_x + g); }
  E2E_LANE_INLINE void set_x(int s, T v) const { lanes::Store(f.x + s * f.stride_x + g, v); }
  E2E_LANE_INLINE T scratch(int s) const {
    return lanes::Load<T>(f.scratch + s * f.stride_scratch + g);
  }
  E2E_LANE_INLINE void set_scratch(int s, T v) const {
    lanes::Store(f.scratch + s * f.stride_scratch + g, v);
  }
  E2E_LANE_INLINE U word(int i) const {
    return lanes::LoadAt<U>(f.words + static_cast<long>(i) * f.stride_x + g);
  }
  E2E_LANE_INLINE void set_word(int i, U w) const {
    lanes::StoreAt(f.words + static_cast<long>(i) * f.stride_x + g, w);
  }
  E2E_LANE_INLINE K k(int i) const { return lanes::At<kUniform, T>(konst, ks, i, g); }
  E2E_LANE_INLINE double t() const { return tick.t; }
  E2E_LANE_INLINE long step() const { return tick.k; }
  E2E_LANE_INLINE bool read(int j) const { return options.Read(j); }
};

// One direction of the linearization: values with their derivatives.
struct DualEval {
  using T = Dual;
  using K = double;
  using U = std::uint64_t;
  const Dual* u;
  Dual* y;
  Dual* xs;
  Dual* scratches;
  std::uint64_t* words;
  const double* konst;
  Tick tick;

  T in(int i) const { return u[i]; }
  bool open(int) const { return false; }
  void out(int j, T v) const { y[j] = v; }
  T x(int s) const { return xs[s]; }
  void set_x(int s, T v) const { xs[s] = v; }
  T scratch(int s) const { return scratches[s]; }
  void set_scratch(int s, T v) const { scratches[s] = v; }
  U word(int i) const { return words[i]; }
  void set_word(int i, U w) const { words[i] = w; }
  K k(int i) const { return konst[i]; }
  double t() const { return tick.t; }
  long step() const { return tick.k; }
  bool read(int) const { return true; }
};

// ---- The primitive's base ---------------------------------------------------

template <class D>
class BodyLanes;

template <class D>
class Bodied : public Primitive<D> {
 public:
  void Output(const Frame& f, Tick tick) const final {
    ScalarEval e{f, tick, k_.data()};
    self().Out(e);
  }
  void Update(const Frame& f, Tick tick) const final {
    ScalarEval e{f, tick, k_.data()};
    self().Next(e);
  }
  void OutputAndUpdate(const Frame& f, Tick tick) const final {
    ScalarEval e{f, tick, k_.data()};
    self().OutNext(e);
  }

  // The defaults a body may hide.
  template <class E>
  E2E_INLINE void Next(E&) const {}
  template <class E>
  E2E_INLINE void OutNext(E& e) const {
    self().Out(e);
    self().Next(e);
  }
  std::vector<long> Structure() const { return {}; }

  const ArenaArray<double>& constants() const { return k_; }

 protected:
  explicit Bodied(Signature s, const std::vector<double>& k = {})
      : Primitive<D>(std::move(s)), k_(k) {
    this->SetBody(&kTable);
  }
  void SetConstants(const std::vector<double>& k) { k_.Reset(k); }

 private:
  const D& self() const { return static_cast<const D&>(*this); }

  static std::shared_ptr<const LaneKernel> MakeLanes(const std::vector<const Block*>& lanes,
                                                     const LaneOptions& options);
  static Jacobians MakeJacobians(const Block& block, const double* x0, const double* u0,
                                 const std::uint64_t* w0, Tick tick);
  static bool ReadsTime(const Block& block);
  static inline const BodyTable kTable{&MakeLanes, &MakeJacobians, &ReadsTime};

  ArenaArray<double> k_;
};

// The lane kernel of a body: the groups of a call one after another, each
// the body on vectors of W lanes.
template <class D>
class BodyLanes final : public LaneKernel {
 public:
  BodyLanes(const D& first, const std::vector<std::vector<double>>& k, int stride,
            const LaneOptions& o)
      : first_(first), k_(k, stride), options_(o) {
    run_ = lanes::Dispatch<BodyLanes>::Pick(o, k_.uniform());
  }
  void Output(const LaneFrame& f, int n, Tick tick) const override { run_(*this, f, n, 0, tick); }
  void Update(const LaneFrame& f, int n, Tick tick) const override { run_(*this, f, n, 1, tick); }
  void OutputAndUpdate(const LaneFrame& f, int n, Tick tick) const override {
    run_(*this, f, n, 2, tick);
  }
  bool WordsByRow() const override { return true; }

  template <bool kFma, bool kUniform, int W>
  E2E_LANE_INLINE static void Body(const BodyLanes& k, const LaneFrame& frame, int n, int op,
                                   Tick tick) {
    // A copy the groups read: nothing they store can change it, so its
    // pointers and strides stay in registers.
    const LaneFrame f = frame;
    const double* c = k.k_.For(f);
    const int cs = k.k_.stride();
    const D& d = k.first_;
    switch (op) {
      case 0:
        for (int g = 0; g < n; g += W) {
          LaneEval<kUniform, W> e{f, g, c, cs, k.options_, tick};
          d.Out(e);
        }
        break;
      case 1:
        for (int g = 0; g < n; g += W) {
          LaneEval<kUniform, W> e{f, g, c, cs, k.options_, tick};
          d.Next(e);
        }
        break;
      default:
        for (int g = 0; g < n; g += W) {
          LaneEval<kUniform, W> e{f, g, c, cs, k.options_, tick};
          d.OutNext(e);
        }
    }
  }

 private:
  const D& first_;  // the batch keeps its blocks while it runs
  LaneConstants k_;
  LaneOptions options_;
  typename lanes::Dispatch<BodyLanes>::Fn run_;
};

template <class D>
std::shared_ptr<const LaneKernel> Bodied<D>::MakeLanes(const std::vector<const Block*>& lanes,
                                                       const LaneOptions& options) {
  const D* first = lanes.empty() ? nullptr : dynamic_cast<const D*>(lanes[0]);
  if (!first) return nullptr;
  const std::vector<long> structure = first->Structure();
  std::vector<std::vector<double>> k;
  for (const Block* b : lanes) {
    const D* d = dynamic_cast<const D*>(b);
    if (!d || d->Structure() != structure || d->k_.size() != first->k_.size() ||
        d->inputs().size() != first->inputs().size() ||
        d->outputs().size() != first->outputs().size() ||
        d->state_names().size() != first->state_names().size() ||
        d->signature().words != first->signature().words ||
        d->signature().scratch != first->signature().scratch)
      return nullptr;
    k.emplace_back(d->k_.begin(), d->k_.end());
  }
  const int stride = static_cast<int>((lanes.size() + kLaneGroup - 1) / kLaneGroup * kLaneGroup);
  return std::make_shared<BodyLanes<D>>(*first, k, stride, options);
}

template <class D>
Jacobians Bodied<D>::MakeJacobians(const Block& block, const double* x0, const double* u0,
                                   const std::uint64_t* w0, Tick tick) {
  const D& d = static_cast<const D&>(block);
  const Signature& s = block.signature();
  const int nx = static_cast<int>(s.states.size()), nu = static_cast<int>(s.inputs.size());
  const int ny = static_cast<int>(s.outputs.size());
  Jacobians j;
  j.a.assign(static_cast<size_t>(nx) * nx, 0.0);
  j.b.assign(static_cast<size_t>(nx) * nu, 0.0);
  j.c.assign(static_cast<size_t>(ny) * nx, 0.0);
  j.d.assign(static_cast<size_t>(ny) * nu, 0.0);
  std::vector<Dual> u(nu + 1), y(ny + 1), x(nx + 1), scratch(s.scratch + 1);
  std::vector<std::uint64_t> words(s.words + 1);
  for (int dir = 0; dir < nx + nu; ++dir) {
    for (int i = 0; i < nu; ++i) u[i] = Dual(u0[i], dir == nx + i ? 1.0 : 0.0);
    for (int i = 0; i < nx; ++i) x[i] = Dual(x0[i], dir == i ? 1.0 : 0.0);
    std::fill(scratch.begin(), scratch.end(), Dual());
    std::copy(w0, w0 + s.words, words.begin());
    DualEval e{u.data(), y.data(), x.data(), scratch.data(), words.data(), d.k_.data(), tick};
    d.Out(e);
    d.Next(e);
    for (int r = 0; r < ny; ++r)
      (dir < nx ? j.c[static_cast<size_t>(r) * nx + dir]
                : j.d[static_cast<size_t>(r) * nu + dir - nx]) = y[r].d;
    for (int r = 0; r < nx; ++r)
      (dir < nx ? j.a[static_cast<size_t>(r) * nx + dir]
                : j.b[static_cast<size_t>(r) * nu + dir - nx]) = x[r].d;
  }
  return j;
}

template <class D>
bool Bodied<D>::ReadsTime(const Block& block) {
  const D& d = static_cast<const D&>(block);
  const Signature& s = block.signature();
  std::vector<double> zeros(s.inputs.size() + 1, 0.0), out(s.outputs.size() + 1),
      x(s.states.size() + 1), scratch(s.scratch + 1);
  std::vector<const double*> in(s.inputs.size() + 1, zeros.data());
  std::vector<std::uint64_t> words(s.words + 1);
  const Frame f{in.data(), out.data(), x.data(), words.data(), scratch.data(), 0};
  bool timed = false;
  ScalarEval e{f, Tick{0, 0.0}, d.k_.data(), &timed};
  d.Out(e);
  return timed;
}

// ---- What follows from a body ----------------------------------------------

// A body without state, words, scratch or noise, at one rate, that does not
// read the time: its outputs are a function of its inputs of the step.
bool MemorylessBody(const Block& block);
// Its outputs for inputs 0.
std::vector<double> OutputsAtZero(const Block& block);
// The value of a block with one output that never changes: a memoryless
// body without inputs.
std::optional<double> ConstantValue(const Block& block);

}  // namespace e2e
