#include "thor/core/dir_lock.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/core/error.h"

namespace thor {
namespace {

TEST(DirLockTest, OneOpenHoldsItUntilItIsDestroyed) {
  const std::string dir = testing::MakeTempDir("thor_dir_lock_");
  EXPECT_FALSE(DirInUse(dir));
  {
    std::optional<DirLock> lock = DirLock::TryLock(dir);
    ASSERT_TRUE(lock.has_value());
    EXPECT_TRUE(DirInUse(dir));
    EXPECT_FALSE(DirLock::TryLock(dir).has_value());  // another open, in this process too
    // a moved lock still holds it
    DirLock moved = std::move(*lock);
    lock.reset();
    EXPECT_TRUE(DirInUse(dir));
  }
  EXPECT_FALSE(DirInUse(dir));
  EXPECT_TRUE(DirLock::TryLock(dir).has_value());
  std::filesystem::remove_all(dir);
}

TEST(DirLockTest, AMissingDirectoryIsAnErrorToLockAndNotInUse) {
  const std::string dir = testing::MakeTempDir("thor_dir_lock_") + "/missing";
  try {
    DirLock::TryLock(dir);
    FAIL() << "a missing directory was locked";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  EXPECT_FALSE(DirInUse(dir));
}

// A process started while the lock is held (a sweep's run) does not inherit it: once the holder
// lets go, the directory is free though that process still lives.
TEST(DirLockTest, AStartedProcessDoesNotInheritTheLock) {
  const std::string dir = testing::MakeTempDir("thor_dir_lock_");
  std::optional<DirLock> lock = DirLock::TryLock(dir);
  ASSERT_TRUE(lock.has_value());
  // a close-on-exec pipe tells when the child has exec'd (before, it holds a copy of every descriptor)
  int exec_pipe[2];
  ASSERT_EQ(::pipe2(exec_pipe, O_CLOEXEC), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl("/bin/sleep", "sleep", "3", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(exec_pipe[1]);
  char byte = 0;
  EXPECT_EQ(::read(exec_pipe[0], &byte, 1), 0);  // end of file: the child exec'd
  ::close(exec_pipe[0]);
  lock.reset();
  EXPECT_FALSE(DirInUse(dir));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor
