#include "engine/io/ReadFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace e2e {

std::string ReadInputFile(const std::string& path, const SourceLocation& from, std::size_t limit) {
  const bool stdin_ = path == "-";
  const std::string name = stdin_ ? "standard input" : "'" + path + "'";
  int fd = stdin_ ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw DiagramError(from, "cannot read " + name + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (!stdin_) ::close(fd);
    throw DiagramError(from, "cannot read " + name + ": it is a folder");
  }
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      if (!stdin_) ::close(fd);
      throw DiagramError(from, "cannot read " + name + ": " + std::strerror(e));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
    if (text.size() > limit) {
      if (!stdin_) ::close(fd);
      throw DiagramError(from, name + " is larger than " + std::to_string(limit >> 20) +
                                   " MiB, the most an input file may have");
    }
  }
  if (!stdin_) ::close(fd);
  return text;
}

}  // namespace e2e

namespace e2e {

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool IsFolder(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace e2e
