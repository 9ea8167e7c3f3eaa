// An advisory lock on a file while a process writes it, so that a second
// e2esim writing the same file (another sweep, a merge onto it) is refused
// instead of truncating the first one's results.
//
// The lock is Linux's open-file-description lock (fcntl F_OFD_SETLK): it
// belongs to the descriptor this object holds, so the HDF5 library opening
// and closing the same file meanwhile does not release it, and it goes with
// the process however that ends (kill -9 included).
#pragma once

#include <string>

namespace e2e {

class WriteLock {
 public:
  enum class Create { kYes, kNo };
  // Locks `path` for writing, creating an empty file when it is missing and
  // `create` says so (never truncating it). Throws DiagramError at `path`
  // when another process holds the lock, naming it; RunError when the file
  // cannot be opened. With Create::kNo and no file, holds nothing.
  WriteLock(const std::string& path, Create create);
  ~WriteLock();
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace e2e
