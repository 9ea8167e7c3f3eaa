#include "engine/core/Error.h"

namespace e2e {

namespace {
std::string Format(const SourceLocation& where, const std::string& message) {
  std::string out = where.file.empty() ? std::string("e2esim") : where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line);
  return out + ": error: " + message;
}
}  // namespace

DiagramError::DiagramError(SourceLocation where, const std::string& message)
    : std::runtime_error(Format(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace e2e
