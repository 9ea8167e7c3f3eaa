#include "engine/compile/Fused.h"

#include <fmt/format.h>

#include <stdexcept>

namespace e2e {

namespace {
Signature MatrixSignature(int cols, const std::vector<std::string>& outputs) {
  Signature s;
  for (int j = 0; j < cols; ++j) s.In(fmt::format("in{}", j + 1));
  for (const std::string& name : outputs) s.Out(name, "", Through::All);
  return s.Linear();
}
}  // namespace

FusedMatrix::FusedMatrix(int cols, const std::vector<double>& a,
                         const std::vector<std::string>& outputs)
    : MatrixBody(MatrixSignature(cols, outputs), static_cast<int>(outputs.size()), cols, a) {
  if (cols < 0 || a.size() != outputs.size() * cols)
    throw std::logic_error("FusedMatrix: a shape fusion does not make");
}

}  // namespace e2e
