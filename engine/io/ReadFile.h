// Reading an input file whole, with the checks every reader needs: "-" is
// standard input; a folder, a missing or unreadable file, and a file larger
// than `limit` are refused with a DiagramError that says which, at `from`
// (the place that named the file; none: "e2esim: error:").
#pragma once

#include <cstddef>
#include <string>

#include "engine/core/Error.h"

namespace e2e {

constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;  // 256 MiB

std::string ReadInputFile(const std::string& path, const SourceLocation& from,
                          std::size_t limit = kMaxInputBytes);

}  // namespace e2e

namespace e2e {

// Whether `path` names a regular file (a folder); false for names the system
// refuses (too long, bad characters) rather than an exception.
bool IsRegularFile(const std::string& path);
bool IsFolder(const std::string& path);

}  // namespace e2e
