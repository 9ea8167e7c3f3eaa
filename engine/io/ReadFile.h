// Reading an input file whole, with the checks every reader needs: "-" is
// standard input; a folder, a missing or unreadable file, and a file larger
// than `limit` are refused with a DiagramError that says which, at `from`
// (the place that named the file; none: "e2esim: error:").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;  // 256 MiB

std::string ReadInputFile(const std::string& path, const SourceLocation& from,
                          std::size_t limit = kMaxInputBytes);

// Confined reading. When the environment variable E2ESIM_READ_ONLY_UNDER
// holds folders (separated by ':'), every input file — a diagram, an
// include, a FileSource's CSV or HDF5 file, a StateSpace or foton file — must
// be a regular file whose resolved path lies under one of them; any other is
// refused before a byte of it is read, so no message can quote it. HDF5
// files are then read without following external links, external storage
// or virtual datasets. `e2esim serve` sets it to its folder and the box
// library, for itself and for every command it runs. Unset: no limit.
std::vector<std::string> ReadableFolders();

// Throws DiagramError at `from` when reads are confined and `path` may not
// be read; does nothing otherwise.
void CheckReadable(const std::string& path, const SourceLocation& from);

}  // namespace e2e

namespace e2e {

// Whether `path` names a regular file (a folder); false for names the system
// refuses (too long, bad characters) rather than an exception.
bool IsRegularFile(const std::string& path);
bool IsFolder(const std::string& path);

}  // namespace e2e
