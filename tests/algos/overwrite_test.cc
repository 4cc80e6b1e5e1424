// A finished run directory is never rewritten unless asked: a run of the same learner settings into it
// returns the finished run as it is (bookkeeping keys such as threads and state intervals do not count),
// one of other settings is refused naming each key that differs with both values, and overwrite
// replaces it; through the library and the command line (a sweep's: tests/exp/sweep_finished_test.cc).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/policy_search.h"
#include "thor/core/dir_lock.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/run_dir.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

PolicySearchConfig Small() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 4;
  c.timesteps_per_batch = 300;
  c.policy_hidden = c.critic_hidden = {8, 8};
  c.seed = 3;
  return c;
}

struct Interrupted {};

// Runs `c` in `dir` on `schedule` (throwing out after iteration `stop_after`, -1: never); counts the
// iterations run.
RunResult RunIn(const PolicySearchConfig& c, const std::string& dir, bool overwrite = false, int* iterations = nullptr,
              int stop_after = -1, const RunSchedule& schedule = RunSchedule()) {
  RunOptions options;
  options.out_dir = dir;
  options.schedule = schedule;
  options.overwrite = overwrite;
  options.on_iteration = [&](const IterationStats& s) {
    if (iterations) ++*iterations;
    if (s.iteration == stop_after) throw Interrupted{};
  };
  return RunPolicySearch(c, /*oracle=*/{}, options);
}

std::vector<double> Rewards(const RunResult& r) {
  std::vector<double> out;
  for (const IterationStats& s : r.curve) out.push_back(s.ep_reward_mean);
  return out;
}

TEST(OverwriteTest, TheSameSettingsReturnTheFinishedRunAndTouchNothing) {
  const std::string dir = testing::MakeTempDir("thor_finished_") + "/run";
  // a run that was interrupted and resumed, so that resumed_at comes from its summary
  EXPECT_THROW(RunIn(Small(), dir, false, nullptr, /*stop_after=*/2), Interrupted);
  const RunResult first = RunIn(Small(), dir);
  ASSERT_FALSE(first.already_finished);
  ASSERT_EQ(first.resumed_at, 2);
  const auto before = testing::DirectorySnapshot(dir);
  // the schedule changes no number: not another config
  RunSchedule schedule;
  schedule.num_threads = 2;
  schedule.state_every = 3;
  schedule.checkpoint_every = 1;
  int iterations = 0;
  const RunResult again = RunIn(Small(), dir, false, &iterations, -1, schedule);
  EXPECT_TRUE(again.already_finished);
  EXPECT_EQ(iterations, 0);
  EXPECT_EQ(Rewards(again), Rewards(first));
  EXPECT_EQ(again.resumed_at, 2);
  EXPECT_EQ(again.wall_s, first.wall_s);
  EXPECT_FALSE(again.diverged);
  EXPECT_EQ(again.schedule.num_threads, 1);  // the finished run's own schedule
  EXPECT_EQ(testing::DirectorySnapshot(dir), before);
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

TEST(OverwriteTest, OtherSettingsAreRefusedNamingEachKeyAndBothValues) {
  const std::string dir = testing::MakeTempDir("thor_finished_other_") + "/run";
  RunIn(Small(), dir);
  const auto before = testing::DirectorySnapshot(dir);
  PolicySearchConfig other = Small();
  other.max_kl = 0.02;
  other.seed = 4;
  RunSchedule schedule;
  schedule.num_threads = 2;  // the schedule: not named
  try {
    RunIn(other, dir, false, nullptr, -1, schedule);
    ADD_FAILURE() << "a finished run was replaced by a run of another config";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + " holds a finished run of another config"));
    EXPECT_THAT(e.what(), HasSubstr("key 'max_kl' is 0.01 there, 0.02 here"));
    EXPECT_THAT(e.what(), HasSubstr("key 'seed' is 3 there, 4 here"));
    EXPECT_THAT(e.what(), Not(HasSubstr("num_threads")));
    EXPECT_THAT(e.what(), HasSubstr("--overwrite"));
  }
  EXPECT_EQ(testing::DirectorySnapshot(dir), before);
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

TEST(OverwriteTest, OverwriteReplacesAFinishedOrAnUnfinishedRunOfAnotherConfig) {
  const std::string root = testing::MakeTempDir("thor_overwrite_");
  RunSchedule checkpoints;
  checkpoints.checkpoint_every = 2;
  RunIn(Small(), root + "/run", false, nullptr, -1, checkpoints);
  ASSERT_TRUE(FileExists(root + "/run/policy_iter0002.bin"));
  PolicySearchConfig other = Small();
  other.iterations = 3;
  other.max_kl = 0.02;
  int iterations = 0;
  const RunResult r = RunIn(other, root + "/run", /*overwrite=*/true, &iterations);
  EXPECT_FALSE(r.already_finished);
  EXPECT_EQ(iterations, 3);
  EXPECT_EQ(ReadJsonFile(root + "/run/config.json")["config"]["max_kl"], 0.02);
  EXPECT_EQ(ReadJsonFile(root + "/run/summary.json")["iterations"], 3);
  EXPECT_FALSE(FileExists(root + "/run/policy_iter0002.bin")) << "the old run's checkpoints were left";
  // the same as a fresh run of that config in an empty directory
  RunIn(other, root + "/fresh");
  EXPECT_EQ(testing::ProgressWithoutTime(root + "/run"), testing::ProgressWithoutTime(root + "/fresh"));
  // an unfinished run of another config: refused without overwrite, replaced with it
  EXPECT_THROW(RunIn(Small(), root + "/unfinished", false, nullptr, /*stop_after=*/1), Interrupted);
  EXPECT_THROW(RunIn(other, root + "/unfinished"), Error);
  iterations = 0;
  RunIn(other, root + "/unfinished", /*overwrite=*/true, &iterations);
  EXPECT_EQ(iterations, 3);
  EXPECT_EQ(testing::ProgressWithoutTime(root + "/unfinished"), testing::ProgressWithoutTime(root + "/fresh"));
  std::filesystem::remove_all(root);
}

TEST(OverwriteTest, TheCommandLineSaysFinishedRefusesAnotherConfigAndOverwritesOnlyWhenAsked) {
  const std::string root = testing::MakeTempDir("thor_overwrite_cli_");
  const std::string dir = root + "/D";
  const std::string args = " --iters 2 --batch 200 --hidden 8,8 --quiet --out " + dir;
  const testing::CliResult first = testing::RunCli("train --env CartPole-v1" + args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto before = testing::DirectorySnapshot(dir);
  // the same learner settings, other threads and state interval: finished, exit 0, untouched
  const testing::CliResult same = testing::RunCli("train --env CartPole-v1 --threads 2 --set state_every=0" + args);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_THAT(same.out, HasSubstr(dir + " holds a finished run of this config (2 iterations, final ep_reward_mean "));
  EXPECT_THAT(same.out, HasSubstr("left as it is (--overwrite to run it again)"));
  EXPECT_EQ(testing::DirectorySnapshot(dir), before);
  // another task: refused, exit 2, untouched
  const testing::CliResult other = testing::RunCli("train --env Acrobot-v1" + args);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr(dir + " holds a finished run of another config"));
  EXPECT_THAT(other.err, HasSubstr("key 'env' is \"CartPole-v1\" there, \"Acrobot-v1\" here"));
  EXPECT_EQ(testing::DirectorySnapshot(dir), before);
  // asked: replaced
  const testing::CliResult replaced = testing::RunCli("train --env Acrobot-v1 --overwrite" + args);
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_THAT(replaced.out, Not(HasSubstr("finished run")));
  EXPECT_EQ(ReadJsonFile(dir + "/config.json")["config"]["env"], "Acrobot-v1");
  EXPECT_TRUE(RunDir::IsFinished(dir));
  // the default directory runs/<name> is kept the same way
  const std::string in_root = "cd " + root + " && " + THOR_CLI_PATH + " train --env CartPole-v1 --iters 1 --batch 100 --quiet";
  ASSERT_EQ(testing::RunCli("--version >/dev/null; " + in_root).exit_code, 0);
  const testing::CliResult changed = testing::RunCli("--version >/dev/null; " + in_root + " --set max_kl=0.02");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_THAT(changed.err, HasSubstr("runs/CartPole-v1__trpo__kH__s0 holds a finished run of another config"));
  std::filesystem::remove_all(root);
}

// A run directory another process is running in (its lock held here) is not touched, not even with
// overwrite: the library throws RunDirInUse, the command exits kExitRunDirInUse; a run holds the lock
// while it runs and lets go when it returns.
TEST(OverwriteTest, ADirectoryInUseIsLeftAloneEvenWhenOverwriteIsAsked) {
  const std::string root = testing::MakeTempDir("thor_in_use_");
  const std::string dir = root + "/D";
  bool held_while_running = false;
  {
    RunOptions options;
    options.out_dir = dir;
    options.on_iteration = [&](const IterationStats&) { held_while_running = DirInUse(dir); };
    RunPolicySearch(Small(), /*oracle=*/{}, options);
  }
  EXPECT_TRUE(held_while_running);
  EXPECT_FALSE(DirInUse(dir));
  const auto before = testing::DirectorySnapshot(dir);
  std::optional<DirLock> lock = DirLock::TryLock(dir);
  ASSERT_TRUE(lock.has_value());
  EXPECT_THROW(RunIn(Small(), dir, /*overwrite=*/true), RunDirInUse);
  const testing::CliResult cli =
      testing::RunCli("train --env CartPole-v1 --iters 2 --batch 200 --hidden 8,8 --quiet --overwrite --out " + dir);
  EXPECT_EQ(cli.exit_code, kExitRunDirInUse);
  EXPECT_THAT(cli.err, HasSubstr(dir + " is in use: another process is running in it"));
  EXPECT_EQ(testing::DirectorySnapshot(dir), before);
  lock.reset();
  EXPECT_EQ(RunIn(Small(), dir).curve.size(), 4u);  // free again: the finished run, as it is
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor::algos
