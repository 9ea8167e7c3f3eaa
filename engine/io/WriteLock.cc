#include "engine/io/WriteLock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/core/Error.h"

namespace e2e {

WriteLock::WriteLock(const std::string& path, Create create) {
  fd_ = open(path.c_str(), O_RDWR | O_CLOEXEC | (create == Create::kYes ? O_CREAT : 0), 0666);
  if (fd_ < 0) {
    if (create == Create::kNo && errno == ENOENT) return;
    throw RunError(fmt::format("cannot open '{}' for writing: {}", path, std::strerror(errno)));
  }
  struct flock lock = {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  if (fcntl(fd_, F_OFD_SETLK, &lock) == 0) return;
  const int error = errno;
  struct flock holder = {};
  holder.l_type = F_WRLCK;
  holder.l_whence = SEEK_SET;
  const bool known = fcntl(fd_, F_OFD_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
  close(fd_);
  fd_ = -1;
  if (error == EAGAIN || error == EACCES)
    throw DiagramError({path, 0}, fmt::format("another e2esim is writing this file{}; wait for "
                                              "it to end, or write another file",
                                              known && holder.l_pid > 0
                                                  ? fmt::format(" (process {})", holder.l_pid)
                                                  : std::string()));
  throw RunError(fmt::format("cannot lock '{}' for writing: {}", path, std::strerror(error)));
}

WriteLock::~WriteLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace e2e
