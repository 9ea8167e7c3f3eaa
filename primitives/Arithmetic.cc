// Memoryless arithmetic, all with direct feedthrough.
//
//   Gain     out = k·in
//   Sum      out = Σ_j s_j·in_j,  s_j = ±1 from `signs` ("+-+": three inputs)
//   Product  out = in1·in2                         (not linear)
//   Matrix   out_i = Σ_j rows_ij·in_j,  M×N from `rows` ("1 1 1; 1 -1 0")
#include <fmt/format.h>

#include <array>
#include <utility>

#include "engine/Registry.h"
#include "primitives/Matrix.h"
#include "primitives/Primitives.h"

namespace e2e {

namespace {

class Gain : public Block {
 public:
  E2E_CLONEABLE(Gain)
  explicit Gain(double k) : k_(k) {
    AddInput("in", "");
    AddOutput("out", "", true);
  }
  void Output(const double* const* in, double* out, const double*, Tick) override {
    out[0] = k_ * *in[0];
  }
  bool LinearMap(std::vector<double>* m) const override {
    *m = {k_};
    return true;
  }

 private:
  double k_;
};

class Sum : public Block {
 public:
  E2E_CLONEABLE(Sum)
  explicit Sum(const std::string& signs) {
    for (size_t j = 0; j < signs.size(); ++j) {
      AddInput(fmt::format("in{}", j + 1), "");
      signs_.push_back(signs[j] == '+' ? 1.0 : -1.0);
    }
    AddOutput("out", "", true);
  }
  void Output(const double* const* in, double* out, const double*, Tick) override {
    double s = 0;
    for (size_t j = 0; j < signs_.size(); ++j) s += signs_[j] * *in[j];
    out[0] = s;
  }
  bool LinearMap(std::vector<double>* m) const override {
    *m = signs_;
    return true;
  }

 private:
  std::vector<double> signs_;
};

class Product : public Block {
 public:
  E2E_CLONEABLE(Product)
  Product() {
    AddInput("in1", "");
    AddInput("in2", "");
    AddOutput("out", "", true);
  }
  void Output(const double* const* in, double* out, const double*, Tick) override {
    out[0] = *in[0] * *in[1];
  }
  bool IsLinear() const override { return false; }
};

}  // namespace

namespace {

// out_i = Σ_j a_ij·in_j, summed in order j = 0, 1, … whatever the shape.
void AnyShape(const double* a, const double* const* in, double* out, int rows, int cols) {
  for (int i = 0; i < rows; ++i, a += cols) {
    double s = 0;
    for (int j = 0; j < cols; ++j) s += a[j] * *in[j];
    out[i] = s;
  }
}

// The same on contiguous inputs.
void AnyDense(const double* a, const double* u, double* out, int rows, int cols) {
  for (int i = 0; i < rows; ++i, a += cols) {
    double s = 0;
    for (int j = 0; j < cols; ++j) s += a[j] * u[j];
    out[i] = s;
  }
}

// Unrolled for R × C; the kernels' rows and cols arguments are then unused.
template <int R, int C>
struct DenseRun {
  static void Run(const double* a, const double* u, double* out, int, int) {
    for (int i = 0; i < R; ++i, a += C) {
      double s = 0;
      for (int j = 0; j < C; ++j) s += a[j] * u[j];
      out[i] = s;
    }
  }
};
template <int R, int C>
struct FixedRun {
  static void Run(const double* a, const double* const* in, double* out, int, int) {
    double u[C];
    for (int j = 0; j < C; ++j) u[j] = *in[j];
    DenseRun<R, C>::Run(a, u, out, R, C);
  }
};

template <class K, template <int, int> class F>
struct Table {
  template <int R, int... C>
  static constexpr std::array<K, sizeof...(C)> Row(std::integer_sequence<int, C...>) {
    return {&F<R, C + 1>::Run...};
  }
};

// Kernels for shapes up to 4×4, by [rows − 1][cols − 1].
template <class K, template <int, int> class F>
K Select(int rows, int cols, K any) {
  using Cols = std::make_integer_sequence<int, 4>;
  using T = Table<K, F>;
  static const std::array<std::array<K, 4>, 4> table = {
      T::template Row<1>(Cols{}), T::template Row<2>(Cols{}), T::template Row<3>(Cols{}),
      T::template Row<4>(Cols{})};
  if (rows >= 1 && rows <= 4 && cols >= 1 && cols <= 4) return table[rows - 1][cols - 1];
  return any;
}

MatrixBlock::Kernel KernelFor(int rows, int cols) {
  return Select<MatrixBlock::Kernel, FixedRun>(rows, cols, &AnyShape);
}

}  // namespace

DenseKernel DenseKernelFor(int rows, int cols) {
  return Select<DenseKernel, DenseRun>(rows, cols, &AnyDense);
}

MatrixBlock::MatrixBlock(int rows, int cols, std::vector<double> a)
    : rows_(rows), cols_(cols), kernel_(KernelFor(rows, cols)), small_{}, a_(std::move(a)) {
  if (a_.size() <= 16) std::copy(a_.begin(), a_.end(), small_);
  for (int j = 0; j < cols; ++j) AddInput(fmt::format("in{}", j + 1), "");
  for (int i = 0; i < rows; ++i) AddOutput(fmt::format("out{}", i + 1), "", true);
}

void MatrixBlock::Output(const double* const* in, double* out, const double*, Tick) {
  kernel_(rows_ * cols_ <= 16 ? small_ : a_.data(), in, out, rows_, cols_);
}

std::unique_ptr<Block> MakeGain(const Params& p, const BuildContext&) {
  return std::make_unique<Gain>(p.Number("k"));
}

std::unique_ptr<Block> MakeSum(const Params& p, const BuildContext&) {
  const std::string& signs = p.Text("signs");
  if (signs.empty()) throw ParamError("signs", "signs must have at least one + or -");
  for (char c : signs)
    if (c != '+' && c != '-')
      throw ParamError("signs", fmt::format("signs must be made of + and - only, not '{}'", c));
  return std::make_unique<Sum>(signs);
}

std::unique_ptr<Block> MakeProduct(const Params&, const BuildContext&) {
  return std::make_unique<Product>();
}

std::unique_ptr<Block> MakeMatrix(const Params& p, const BuildContext&) {
  const auto& rows = p.Matrix("rows");
  if (rows.empty() || rows[0].empty())
    throw ParamError("rows", "rows must have at least one entry");
  std::vector<double> a;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != rows[0].size())
      throw ParamError("rows", fmt::format("Matrix rows of unequal length: row 1 has {} entries, "
                                           "row {} has {}",
                                           rows[0].size(), i + 1, rows[i].size()));
    a.insert(a.end(), rows[i].begin(), rows[i].end());
  }
  return std::make_unique<MatrixBlock>(static_cast<int>(rows.size()),
                                       static_cast<int>(rows[0].size()), std::move(a));
}

}  // namespace e2e
