#include "thor/core/dir_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "thor/core/error.h"

namespace thor {

std::optional<DirLock> DirLock::TryLock(const std::string& dir) {
  // close-on-exec: a sweep's run processes must not inherit a lock of the sweep's
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw Error(Str("cannot open the directory '", dir, "' to lock it: ", std::strerror(errno)));
  int rc = 0;
  do {
    rc = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc == 0) return DirLock(fd);
  const int error = errno;
  ::close(fd);
  if (error == EWOULDBLOCK) return std::nullopt;
  // no flock here (ENOLCK, EOPNOTSUPP, ...): a lock that holds nothing
  return DirLock(-1);
}

DirLock::DirLock(DirLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

DirLock& DirLock::operator=(DirLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor of the open releases the lock
}

bool DirInUse(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return false;
  try {
    return !DirLock::TryLock(dir).has_value();
  } catch (const Error&) {
    return false;  // gone or unreadable since: nobody runs in it through this lock
  }
}

}  // namespace thor
