// Memoryless arithmetic, all with direct feedthrough.
//
//   Gain     out = k·in
//   Sum      out = Σ_j s_j·in_j,  s_j = ±1 from `signs` ("+-+": three inputs)
//   Product  out = in1·in2                         (not linear)
//   Matrix   out_i = Σ_j rows_ij·in_j,  M×N from `rows` ("1 1 1; 1 -1 0")
#include <fmt/format.h>

#include "engine/Registry.h"
#include "primitives/Matrix.h"
#include "primitives/Primitives.h"

namespace e2e {

namespace {

class Gain : public Block {
 public:
  explicit Gain(double k) : k_(k) {
    AddInput("in", "");
    AddOutput("out", "", true);
  }
  void Output(const double* const* in, double* out, const double*, Tick) override {
    out[0] = k_ * *in[0];
  }

 private:
  double k_;
};

class Sum : public Block {
 public:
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

 private:
  std::vector<double> signs_;
};

class Product : public Block {
 public:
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

MatrixBlock::MatrixBlock(int rows, int cols, std::vector<double> a)
    : rows_(rows), cols_(cols), a_(std::move(a)) {
  for (int j = 0; j < cols; ++j) AddInput(fmt::format("in{}", j + 1), "");
  for (int i = 0; i < rows; ++i) AddOutput(fmt::format("out{}", i + 1), "", true);
}

void MatrixBlock::Output(const double* const* in, double* out, const double*, Tick) {
  const double* a = a_.data();
  for (int i = 0; i < rows_; ++i, a += cols_) {
    double s = 0;
    for (int j = 0; j < cols_; ++j) s += a[j] * *in[j];
    out[i] = s;
  }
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
