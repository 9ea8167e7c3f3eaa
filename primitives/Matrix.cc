// Matrix: out_i = Σ_j rows_ij·in_j, an M×N gain matrix with direct
// feedthrough, linear. Ports in1 … inN, out1 … outM. The OSEM sensor, input,
// output and coil matrices of a suspension controller are Matrix blocks.
#include <fmt/format.h>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/kernels/Dense.h"

namespace e2e {

namespace {

Signature MatrixSignature(int rows, int cols) {
  Signature s;
  for (int j = 0; j < cols; ++j) s.In(fmt::format("in{}", j + 1));
  for (int i = 0; i < rows; ++i) s.Out(fmt::format("out{}", i + 1), "", Through::All);
  return s.Linear();
}

// Each out_i = Σ_j a_ij·in_j from the first product on, in the order of j
// (engine/kernels/Dense.h).
class Matrix final : public MatrixBody<Matrix> {
 public:
  Matrix(int rows, int cols, const std::vector<double>& a)
      : MatrixBody(MatrixSignature(rows, cols), rows, cols, a) {}
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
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

  return std::make_unique<Matrix>(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()),
                                  std::move(a));
}

}  // namespace

extern const PrimitiveType kMatrix{
    "Matrix",
    "out_i = Σ_j rows_ij·in_j",
    {Required(MatrixParam("rows", "M rows of N entries, e.g. \"1 1 1; 1 -1 0\""))},
    Build,
    {{"rows", "1 1; 1 -1"}},
    "in1 … inN and out1 … outM, N and M from the shape of rows"};

}  // namespace e2e
