#include "testing/kill_harness.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"
#include "thor/core/run_dir.h"

namespace thor::testing {

int KillAndRestart(const std::string& args, const std::string& dir, const std::vector<double>& delays) {
  int hits = 0;
  for (double delay : delays) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null_fd = ::open("/dev/null", O_WRONLY);
      ::dup2(null_fd, STDOUT_FILENO);
      ::dup2(null_fd, STDERR_FILENO);
      ::execl("/bin/sh", "sh", "-c", (std::string("exec ") + THOR_CLI_PATH + " train " + args + " --quiet --out " + dir).c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    hits += ::kill(pid, SIGKILL) == 0 && ::waitpid(pid, nullptr, WNOHANG) == 0;
    ::waitpid(pid, nullptr, 0);
    if (RunDir::IsFinished(dir)) break;
  }
  const CliResult r = RunCli("train " + args + " --quiet --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return hits;
}

void ExpectKillsLeaveTheSameRun(const std::string& args, const std::string& root, int kills) {
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult ref = RunCli("train " + args + " --quiet --out " + root + "/ref");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Rng rng(HashName(args));
  std::vector<double> delays;
  for (int i = 0; i < kills; ++i) delays.push_back(rng.Uniform(0.02, 0.5) * seconds);
  const int hits = KillAndRestart(args, root + "/killed", delays);
  EXPECT_GE(hits, 1) << "no kill hit a running process";
  EXPECT_EQ(ProgressWithoutTime(root + "/killed"), ProgressWithoutTime(root + "/ref")) << args;
  EXPECT_EQ(ReadFile(root + "/killed/policy.bin").size(), ReadFile(root + "/ref/policy.bin").size());
  std::printf("%s: %d kill points, %d hit the running process (run %.2f s)\n", args.c_str(), kills, hits, seconds);
}

}  // namespace thor::testing
