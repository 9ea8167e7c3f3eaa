// Lane kernels the engine knows without knowing a primitive
// (engine/compile/Lanes.h): the fused blocks, and any block that declares
// itself a matrix (MatrixForm) or a filter module (Bank), from what it
// declares.
#include "engine/compile/Fused.h"
#include "engine/compile/Lanes.h"
#include "engine/kernels/LaneMath.h"

namespace e2e {

namespace {

using lanes::Madd;

// out_i = Σ_j a_ij·in_j, from 0, j in order (the GatherKernel's sums);
// inputs nothing drives are skipped.
class MatrixLanes final : public LaneKernel {
 public:
  MatrixLanes(int rows, int cols, const std::vector<std::vector<double>>& a, int stride,
              const LaneOptions& o)
      : rows_(rows), cols_(cols), a_(a, stride) {
    run_ = lanes::Dispatch<MatrixLanes>::Pick(o, a_.uniform());
  }
  void Output(const LaneFrame& f, int n, Tick) const override { run_(*this, f, n, 0); }

  template <bool kFma, bool kUniform, int G>
  E2E_LANE_INLINE static void Body(const MatrixLanes& k, const LaneFrame& f, int n, int) {
    using V = lanes::VecOf<G>;
    const double* a = k.a_.For(f);
    const int as = k.a_.stride();
    for (int g = 0; g < n; g += G)
      for (int i = 0; i < k.rows_; ++i) {
        V s{};
        for (int j = 0; j < k.cols_; ++j)
          if (f.in[j])
            s = Madd<kFma>(lanes::At<kUniform, V>(a, as, i * k.cols_ + j, g),
                           lanes::Load<V>(f.in[j] + g), s);
        lanes::Store(f.out + i * f.stride + g, s);
      }
  }

 private:
  int rows_, cols_;
  LaneConstants a_;
  lanes::Dispatch<MatrixLanes>::Fn run_;
};

// c_k = limit(gain_k·F_k(Σ_j I_kj·in_j + offset_k)), out_i = Σ_k O_ik·c_k.
// Constants per lane: I (channels × inputs), O (outputs × channels), the
// offsets, gains and limits, then each section's b0 c0 c1 d0 d1.
class ControllerLanes final : public LaneKernel {
 public:
  struct Shape {
    int inputs, channels, outputs;
    std::vector<int> first, count;  // each channel's sections
  };
  ControllerLanes(Shape shape, const std::vector<std::vector<double>>& k, int stride,
                  const LaneOptions& o)
      : s_(std::move(shape)), k_(k, stride) {
    run_ = lanes::Dispatch<ControllerLanes>::Pick(o, k_.uniform());
    // Square shapes up to 6 (a filter module alone is 1×1×1; a suspension's
    // degrees of freedom n×n×n) run unrolled (Step<…, n>).
    if (s_.inputs == s_.channels && s_.channels == s_.outputs && s_.inputs <= 6)
      square_ = s_.inputs;
  }
  void Output(const LaneFrame& f, int n, Tick) const override { run_(*this, f, n, 0); }
  void Update(const LaneFrame& f, int n, Tick) const override { run_(*this, f, n, 1); }
  void OutputAndUpdate(const LaneFrame& f, int n, Tick) const override { run_(*this, f, n, 2); }

  template <bool kFma, bool kUniform, int G>
  E2E_LANE_INLINE static void Body(const ControllerLanes& k, const LaneFrame& f, int n, int op) {
    if (k.square_ > 0) {
      bool driven = true;
      for (int j = 0; j < k.square_; ++j) driven = driven && f.in[j] != nullptr;
      if (driven) {
        switch (k.square_) {
          case 1:
            return Square<kFma, kUniform, G, 1>(k, f, n, op);
          case 2:
            return Square<kFma, kUniform, G, 2>(k, f, n, op);
          case 3:
            return Square<kFma, kUniform, G, 3>(k, f, n, op);
          case 4:
            return Square<kFma, kUniform, G, 4>(k, f, n, op);
          case 5:
            return Square<kFma, kUniform, G, 5>(k, f, n, op);
          default:
            return Square<kFma, kUniform, G, 6>(k, f, n, op);
        }
      }
    }
    if (op == 0) {
      Step<kFma, kUniform, G, 0>(k, f, n);
    } else if (op == 1) {
      Step<kFma, kUniform, G, 1>(k, f, n);
    } else {
      Step<kFma, kUniform, G, 2>(k, f, n);
    }
  }

  template <bool kFma, bool kUniform, int G, int kN>
  E2E_LANE_INLINE static void Square(const ControllerLanes& k, const LaneFrame& f, int n, int op) {
    if (op == 0) {
      Step<kFma, kUniform, G, 0, kN>(k, f, n);
    } else if (op == 1) {
      Step<kFma, kUniform, G, 1, kN>(k, f, n);
    } else {
      Step<kFma, kUniform, G, 2, kN>(k, f, n);
    }
  }

  // kN > 0: the shape kN×kN×kN with every input driven, known at compile
  // time, so that the loops over inputs, channels and outputs unroll and
  // their values stay in registers; 0: the shape of s_. The same operations
  // in the same order either way.
  template <bool kFma, bool kUniform, int G, int kOp, int kN = 0>
  E2E_LANE_INLINE static void Step(const ControllerLanes& k, const LaneFrame& f, int n) {
    using V = lanes::VecOf<G>;
    auto At = [](const double* data, int stride, int i, int l)
                  E2E_LANE_INLINE_LAMBDA { return lanes::At<kUniform, V>(data, stride, i, l); };
    const Shape& s = k.s_;
    const double* c = k.k_.For(f);
    const int cs = k.k_.stride();
    // The shape in locals, and the driven inputs listed once (in order, so
    // each sum adds the same terms in the same order): a group loads each
    // input once, not once per channel.
    const int inputs = kN ? kN : s.inputs, channels = kN ? kN : s.channels,
              outputs = kN ? kN : s.outputs;
    constexpr int kMax = kN ? kN : FusedController::kMax;
    const int* const first = s.first.data();
    const int* const count = s.count.data();
    const int o_at = channels * inputs, offset_at = o_at + outputs * channels;
    const int gain_at = offset_at + channels, limit_at = gain_at + channels;
    const int sections_at = limit_at + channels;
    double* const x = f.x;
    double* const scratch = f.scratch;
    double* const out0 = f.out;
    const int sx = f.stride_x, so = f.stride;
    const double* in[kMax];
    int column[kMax], listed = 0;
    if constexpr (kN > 0) {
      for (int j = 0; j < kN; ++j) in[j] = f.in[j];  // every one driven (Body checks)
    } else {
      for (int j = 0; j < inputs; ++j)
        if (f.in[j]) in[listed] = f.in[j], column[listed++] = j;
    }
    const int driven = kN ? kN : listed;
    auto col = [&](int d) E2E_LANE_INLINE_LAMBDA { return kN ? d : column[d]; };
    for (int g = 0; g < n; g += G) {
      if constexpr (kOp == 1) {
#pragma GCC unroll 8
        for (int ch = 0; ch < channels; ++ch)
          lanes::Cascade<kFma, kUniform, 1>(c, cs, sections_at + 5 * first[ch], count[ch], V{},
                                            x + 2 * first[ch] * sx + g,
                                            scratch + first[ch] * sx + g, sx, g);
        continue;
      }
      V u_in[kMax], out[kMax];
#pragma GCC unroll 8
      for (int d = 0; d < driven; ++d) u_in[d] = lanes::Load<V>(in[d] + g);
#pragma GCC unroll 8
      for (int ch = 0; ch < channels; ++ch) {
        V u{};
#pragma GCC unroll 8
        for (int d = 0; d < driven; ++d)
          u = Madd<kFma>(At(c, cs, ch * inputs + col(d), g), u_in[d], u);
        u = u + At(c, cs, offset_at + ch, g);
        u = lanes::Cascade<kFma, kUniform, kOp>(c, cs, sections_at + 5 * first[ch], count[ch], u,
                                                x + 2 * first[ch] * sx + g,
                                                scratch + first[ch] * sx + g, sx, g);
        out[ch] = lanes::Limit(At(c, cs, gain_at + ch, g) * u, At(c, cs, limit_at + ch, g));
      }
#pragma GCC unroll 8
      for (int i = 0; i < outputs; ++i) {
        V y{};
#pragma GCC unroll 8
        for (int ch = 0; ch < channels; ++ch)
          y = Madd<kFma>(At(c, cs, o_at + i * channels + ch, g), out[ch], y);
        lanes::Store(out0 + i * so + g, y);
      }
    }
  }

 private:
  Shape s_;
  LaneConstants k_;
  lanes::Dispatch<ControllerLanes>::Fn run_;
  int square_ = 0;  // n for a shape n×n×n that Step<…, n> runs, else 0
};

int Padded(size_t lanes) {
  return static_cast<int>((lanes + kLaneGroup - 1) / kLaneGroup * kLaneGroup);
}

}  // namespace

std::shared_ptr<const LaneKernel> FusedMatrix::Lanes(const std::vector<const Block*>& lanes,
                                                     const LaneOptions& options) const {
  return MatrixFormLanes(lanes, options);
}

std::shared_ptr<const LaneKernel> MatrixFormLanes(const std::vector<const Block*>& lanes,
                                                  const LaneOptions& options) {
  const Block& first = *lanes[0];
  const int rows = static_cast<int>(first.outputs().size()),
            cols = static_cast<int>(first.inputs().size());
  std::vector<std::vector<double>> a;
  for (const Block* b : lanes) {
    const std::vector<double>* m = b->MatrixForm();
    if (!m || !b->state_names().empty() || b->signature().words != 0 ||
        static_cast<int>(b->outputs().size()) != rows ||
        static_cast<int>(b->inputs().size()) != cols || m->size() != size_t(rows) * cols)
      return nullptr;
    a.push_back(*m);
  }
  return std::make_shared<MatrixLanes>(rows, cols, a, Padded(lanes.size()), options);
}

std::shared_ptr<const LaneKernel> BankLanes(const std::vector<const Block*>& lanes,
                                            const LaneOptions& options) {
  const std::optional<SectionBank> first = lanes[0]->Bank();
  if (!first) return nullptr;
  std::vector<std::vector<double>> k;
  for (const Block* b : lanes) {
    const std::optional<SectionBank> bank = b->Bank();
    // The layout ControllerLanes keeps: two states and one noted input per section.
    if (!bank || bank->count != first->count || b->inputs().size() != 1 ||
        b->outputs().size() != 1 || b->state_names().size() != size_t(2 * bank->count) ||
        b->signature().scratch != bank->count || b->signature().words != 0)
      return nullptr;
    std::vector<double> v = {1.0, 1.0, bank->offset, bank->gain, bank->limit};
    for (int j = 0; j < bank->count; ++j) {
      const Section& s = bank->sections[j];
      v.insert(v.end(), {s.b0, s.c0, s.c1, s.d0, s.d1});
    }
    k.push_back(std::move(v));
  }
  // One channel between 1×1 identity matrices: 0 + 1·u is u, the same numbers.
  return std::make_shared<ControllerLanes>(ControllerLanes::Shape{1, 1, 1, {0}, {first->count}}, k,
                                           Padded(lanes.size()), options);
}

std::shared_ptr<const LaneKernel> FusedController::Lanes(const std::vector<const Block*>& lanes,
                                                         const LaneOptions& options) const {
  ControllerLanes::Shape shape{inputs_, channels_, outputs_, {}, {}};
  for (int ch = 0; ch < channels_; ++ch) {
    shape.first.push_back(channel_[ch].first);
    shape.count.push_back(channel_[ch].count);
  }
  std::vector<std::vector<double>> k;
  for (const Block* b : lanes) {
    const auto* c = dynamic_cast<const FusedController*>(b);
    if (!c || c->inputs_ != inputs_ || c->channels_ != channels_ || c->outputs_ != outputs_ ||
        c->sections_.size() != sections_.size())
      return nullptr;
    std::vector<double> v(c->input_.begin(), c->input_.end());
    v.insert(v.end(), c->output_.begin(), c->output_.end());
    for (int ch = 0; ch < channels_; ++ch) {
      if (c->channel_[ch].first != channel_[ch].first ||
          c->channel_[ch].count != channel_[ch].count)
        return nullptr;
      v.push_back(c->channel_[ch].offset);
    }
    for (int ch = 0; ch < channels_; ++ch) v.push_back(c->channel_[ch].gain);
    for (int ch = 0; ch < channels_; ++ch) v.push_back(c->channel_[ch].limit);
    for (const Section& s : c->sections_) v.insert(v.end(), {s.b0, s.c0, s.c1, s.d0, s.d1});
    k.push_back(std::move(v));
  }
  return std::make_shared<ControllerLanes>(std::move(shape), k, Padded(lanes.size()), options);
}

}  // namespace e2e
