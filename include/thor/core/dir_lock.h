// An exclusive lock on a directory, held by one open of it at a time: a run holds its run directory's
// for as long as it writes there, so that a second process started on the same directory (a sweep
// launched twice, a `thor train` beside a sweep) neither resumes nor clears a run that is going on.
// flock(2) on the directory itself: it leaves no file behind, and the kernel releases it when the
// holder ends, however it ends (a killed run leaves no stale lock).
#ifndef THOR_CORE_DIR_LOCK_H_
#define THOR_CORE_DIR_LOCK_H_

#include <optional>
#include <string>

namespace thor {

class DirLock {
 public:
  // Locks the existing directory `dir`; nullopt when another open of it holds the lock (in this
  // process or another). Throws thor::Error when `dir` cannot be opened. On a filesystem without
  // flock the lock holds nothing: there is nothing it could protect there.
  static std::optional<DirLock> TryLock(const std::string& dir);

  DirLock(DirLock&& other) noexcept;
  DirLock& operator=(DirLock&& other) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();

 private:
  explicit DirLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// True when `dir` is a directory whose lock someone holds now (a run going on in it).
bool DirInUse(const std::string& dir);

}  // namespace thor

#endif  // THOR_CORE_DIR_LOCK_H_
