#include "thor/exp/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/core/run_dir.h"

namespace thor::exp {
namespace {

// A stand-in for `thor train`: deterministic output per seed, slow enough to be interrupted, and it
// writes summary.json last, as the real command does.
std::string WriteFakeTrainer(const std::string& dir) {
  const std::string path = dir + "/fake_train.sh";
  WriteFileAtomic(path,
                  "#!/bin/sh\n"
                  "while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift;; --seed) seed=$2; shift;; esac; shift; done\n"
                  "mkdir -p \"$out\"\n"
                  "printf 'iteration,ep_reward_mean\\n0,%s\\n1,%s\\n' $seed $((seed * 2)) > \"$out/progress.csv\"\n"
                  "sleep 0.4\n"
                  "echo '{\"status\": \"complete\"}' > \"$out/summary.json\"\n");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

std::vector<RunSpec> MakeRuns(const std::string& sweep_dir, int n) {
  std::vector<RunSpec> runs;
  for (int seed = 0; seed < n; ++seed) {
    RunSpec run;
    run.label = "cfg";
    run.legend = "cfg";
    run.seed = seed;
    run.dir = sweep_dir + "/runs/r" + std::to_string(seed);
    run.args = {"train", "--seed", std::to_string(seed), "--out", run.dir};
    runs.push_back(run);
  }
  return runs;
}

int CountFinished(const std::vector<RunSpec>& runs) {
  int n = 0;
  for (const RunSpec& run : runs) n += RunDir::IsFinished(run.dir);
  return n;
}

TEST(SweepTest, KilledSweepResumesToTheResultsOfAnUninterruptedOne) {
  const std::string root = testing::MakeTempDir("thor_sweep_");
  SweepOptions options;
  options.jobs = 2;
  options.show_progress = false;
  options.thor_binary = WriteFakeTrainer(root);

  // uninterrupted reference
  const std::vector<RunSpec> reference = MakeRuns(root + "/ref", 6);
  const SweepOutcome ref_outcome = RunSweep(reference, options);
  EXPECT_EQ(ref_outcome.completed, 6);
  EXPECT_EQ(ref_outcome.failed, 0);

  // interrupted: kill the sweep process once some runs finished and others are under way
  const std::vector<RunSpec> runs = MakeRuns(root + "/resumed", 6);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunSweep(runs, options);
    ::_exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (CountFinished(runs) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  const int finished_before = CountFinished(runs);
  ASSERT_GE(finished_before, 2);
  ASSERT_LT(finished_before, 6) << "the sweep finished before it could be interrupted";
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // orphans would finish now
  EXPECT_EQ(CountFinished(runs), finished_before) << "runs outlived the killed sweep";

  const SweepOutcome resumed = RunSweep(runs, options);
  EXPECT_EQ(resumed.skipped, finished_before);
  EXPECT_EQ(resumed.completed, 6 - finished_before);
  EXPECT_EQ(resumed.failed, 0);
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(ReadFile(runs[i].dir + "/progress.csv"), ReadFile(reference[i].dir + "/progress.csv"));
  std::filesystem::remove_all(root);
}

TEST(SweepTest, FailingRunIsReportedAndOthersGoOn) {
  const std::string root = testing::MakeTempDir("thor_sweep_fail_");
  const std::string script = root + "/fail.sh";
  WriteFileAtomic(script,
                  "#!/bin/sh\n"
                  "while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift;; --seed) seed=$2; shift;; esac; shift; done\n"
                  "[ \"$seed\" = 1 ] && exit 3\n"
                  "mkdir -p \"$out\"; echo '{\"status\": \"complete\"}' > \"$out/summary.json\"\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  SweepOptions options;
  options.jobs = 2;
  options.show_progress = false;
  options.thor_binary = script;
  const SweepOutcome outcome = RunSweep(MakeRuns(root, 3), options);
  EXPECT_EQ(outcome.completed, 2);
  EXPECT_EQ(outcome.failed, 1);
  ASSERT_EQ(outcome.failed_dirs.size(), 1u);
  EXPECT_EQ(outcome.failed_dirs[0], root + "/runs/r1");
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor::exp
