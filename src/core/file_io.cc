#include "thor/core/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "thor/core/error.h"

namespace thor {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(Str("cannot write '", path, "' (its temporary '", tmp, "'): ", std::strerror(errno)));
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error(Str("cannot write '", path, "': ", reason, " (the old file, if any, is kept)"));
    }
    written += static_cast<size_t>(n);
  }
  // fsync before rename, so that a crash leaves either the old file or the whole new one
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error(Str("cannot write '", path, "': ", reason, " when flushing (the old file, if any, is kept)"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error(Str("cannot rename '", tmp, "' to '", path, "': ", reason));
  }
  // the rename lives in the directory: without this a power loss may bring back the old file
  const std::string dir = std::filesystem::path(path).parent_path().string();
  SyncDirectory(dir.empty() ? "." : dir);
}

void SyncDirectory(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) throw Error(Str("cannot open directory '", path, "' to sync it: ", std::strerror(errno)));
  // EINVAL: a file system without directory sync (some network and FUSE ones), nothing more to do
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    throw Error(Str("cannot sync directory '", path, "': ", reason));
  }
  ::close(fd);
}

std::vector<std::string> RemoveStaleTemporaries(const std::string& dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 == name.size()) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = pid_t(std::stol(digits));
    // a writer still running (this process, or another one writing here) keeps its file
    if (pid > 0 && (::kill(pid, 0) == 0 || errno != ESRCH)) continue;
    std::error_code remove_ec;
    if (std::filesystem::remove(entry.path(), remove_ec)) removed.push_back(name);
  }
  return removed;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Str("cannot read '", path, "': ", std::strerror(errno)));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(Str("error while reading '", path, "'"));
  return buffer.str();
}

void MakeDirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw Error(Str("cannot create directory '", path, "': ", ec.message()));
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

}  // namespace thor
