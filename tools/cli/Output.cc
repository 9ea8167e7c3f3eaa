#include "tools/cli/Output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

namespace fs = std::filesystem;

OutputTarget::OutputTarget(const std::string& path, Kind kind) : shown_(path) {
  if (kind == Kind::kFile && (path.empty() || path == "-"))
    throw DiagramError(AtSetting("output"), "HDF5 cannot go to standard output; give -o FILE.h5");
  if (path.empty() || path == "-") {
    fd_ = STDOUT_FILENO;
    shown_ = "standard output";
    return;
  }
  const SourceLocation option = AtSetting("output");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    throw DiagramError(option, "'" + path + "' is a folder; give a file name");
  const bool special = path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0;
  if (kind == Kind::kFile && ((exists && !S_ISREG(st.st_mode)) || special))
    throw DiagramError(option, "'" + path + "' is not a regular file; HDF5 is written in place");
  if ((exists && !S_ISREG(st.st_mode)) || special) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw DiagramError(option, "cannot write '" + path + "': " + std::strerror(errno));
    return;
  }
  // A regular file (or none yet): the final name, through symbolic links.
  std::error_code ec;
  fs::path final_path = exists ? fs::canonical(path, ec) : fs::absolute(path, ec);
  if (ec) throw DiagramError(option, "cannot write '" + path + "': " + ec.message());
  const fs::path dir = final_path.parent_path();
  if (!fs::is_directory(dir, ec))
    throw DiagramError(option,
                       "cannot write '" + path + "': there is no folder '" + dir.string() + "'");
  final_ = final_path.string();
  std::string pattern = (dir / ("." + final_path.filename().string() + ".XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) throw DiagramError(option, "cannot write '" + path + "': " + std::strerror(errno));
  temp_ = name.data();
  // The permissions an ordinary new file would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
  if (kind == Kind::kFile) Close();  // the library opens it by name
}

OutputTarget::~OutputTarget() {
  if (!done_) {
    Close();
    if (!temp_.empty()) ::unlink(temp_.c_str());
  }
}

void OutputTarget::Close() {
  if (fd_ >= 0 && fd_ != STDOUT_FILENO) ::close(fd_);
  fd_ = -1;
}

void OutputTarget::Write(const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw RunError("cannot write " + shown_ + ": " + std::strerror(n < 0 ? errno : EIO));
    data += n;
    size -= static_cast<size_t>(n);
  }
}

void OutputTarget::Commit() {
  if (!temp_.empty() && fd_ < 0) {  // kFile: written and closed by its library
    if (::rename(temp_.c_str(), final_.c_str()) != 0)
      throw RunError("cannot write " + shown_ + ": " + std::strerror(errno));
  } else if (!temp_.empty()) {
    if (::fsync(fd_) != 0 && errno != EINVAL)
      throw RunError("cannot write " + shown_ + ": " + std::strerror(errno));
    if (::close(fd_) != 0) {
      fd_ = -1;
      throw RunError("cannot write " + shown_ + ": " + std::strerror(errno));
    }
    fd_ = -1;
    if (::rename(temp_.c_str(), final_.c_str()) != 0)
      throw RunError("cannot write " + shown_ + ": " + std::strerror(errno));
  } else if (fd_ != STDOUT_FILENO) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw RunError("cannot write " + shown_ + ": " + std::strerror(errno));
  }
  done_ = true;
}

std::string OutputTarget::KeepPartial(const std::string& last_line) {
  if (fd_ >= 0 || temp_.empty()) Write(last_line + "\n");
  if (temp_.empty()) {
    Commit();
    return shown_;
  }
  const std::string partial = final_ + ".partial";
  Close();
  if (::rename(temp_.c_str(), partial.c_str()) != 0)
    throw RunError("cannot write '" + partial + "': " + std::strerror(errno));
  done_ = true;
  return partial;
}

}  // namespace e2e
