#include "engine/io/ReadFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace e2e {

std::vector<std::string> ReadableFolders() {
  std::vector<std::string> folders;
  const char* env = std::getenv("E2ESIM_READ_ONLY_UNDER");
  if (!env) return folders;
  std::stringstream in(env);
  for (std::string dir; std::getline(in, dir, ':');) {
    if (dir.empty()) continue;
    std::error_code ec;
    const std::string canonical = std::filesystem::weakly_canonical(dir, ec).string();
    folders.push_back(ec ? dir : canonical);
  }
  if (folders.empty()) folders.push_back("/nonexistent/");  // set, but naming nothing
  return folders;
}

void CheckReadable(const std::string& path, const SourceLocation& from) {
  const std::vector<std::string> folders = ReadableFolders();
  if (folders.empty()) return;
  if (path == "-") throw DiagramError(from, "standard input is not read here");
  std::error_code ec;
  const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  bool inside = false;
  for (const std::string& f : folders)
    inside =
        inside || (!ec && canonical.size() > f.size() && canonical.compare(0, f.size(), f) == 0 &&
                   (f.back() == '/' || canonical[f.size()] == '/'));
  if (!inside)
    throw DiagramError(from, "'" + path +
                                 "' is outside the folders files are read from here (the served "
                                 "folder and the box library): not read");
  struct stat st {};
  if (::stat(canonical.c_str(), &st) != 0)
    throw DiagramError(from, "cannot read '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw DiagramError(from, "'" + path + "' is not a regular file: not read");
}

std::string ReadInputFile(const std::string& path, const SourceLocation& from, std::size_t limit) {
  CheckReadable(path, from);
  const bool stdin_ = path == "-";
  const std::string name = stdin_ ? "standard input" : "'" + path + "'";
  // O_NONBLOCK: opening a FIFO does not wait for a writer (it is refused
  // below when reads are confined; otherwise read as it comes).
  int fd = stdin_ ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw DiagramError(from, "cannot read " + name + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (!stdin_) ::close(fd);
    throw DiagramError(from, "cannot read " + name + ": it is a folder");
  }
  if (!stdin_ && !ReadableFolders().empty() && !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw DiagramError(from, name + " is not a regular file: not read");
  }
  if (!stdin_) {
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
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
