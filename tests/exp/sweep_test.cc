#include "thor/exp/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include "testing/run_cli.h"
#include "thor/core/dir_lock.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/run_dir.h"

namespace thor::exp {
namespace {

// Reads --config and --out of `thor train --config FILE --out DIR`, and the seed from FILE.
constexpr const char* kParseArgs =
    "while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift;; --config) config=$2; shift;; esac; shift; done\n"
    "seed=$(sed -n 's/.*\"seed\": *\\([0-9]*\\).*/\\1/p' \"$config\")\n";

// A stand-in for `thor train`: deterministic output per seed, slow enough to be interrupted, and it
// writes summary.json last, as the real command does.
std::string WriteFakeTrainer(const std::string& dir) {
  const std::string path = dir + "/fake_train.sh";
  WriteFileAtomic(path,
                  std::string("#!/bin/sh\n") + kParseArgs +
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
    run.config.seed = uint64_t(seed);
    runs.push_back(run);
  }
  return runs;
}

// Options of a sweep that runs `binary` in place of `thor train`, `jobs` at a time, without a progress line.
SweepOptions FakeSweepOptions(const std::string& binary, int jobs) {
  SweepOptions options;
  options.jobs = jobs;
  options.show_progress = false;
  options.thor_binary = binary;
  return options;
}

int CountFinished(const std::vector<RunSpec>& runs) {
  int n = 0;
  for (const RunSpec& run : runs) n += RunDir::IsFinished(run.dir);
  return n;
}

TEST(SweepTest, KilledSweepResumesToTheResultsOfAnUninterruptedOne) {
  const std::string root = testing::MakeTempDir("thor_sweep_");
  SweepOptions options = FakeSweepOptions(WriteFakeTrainer(root), 2);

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
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(ReadFile(runs[i].dir + "/progress.csv"), ReadFile(reference[i].dir + "/progress.csv"));
    EXPECT_EQ(ReadFile(runs[i].dir + "/progress.csv"), Str("iteration,ep_reward_mean\n0,", i, "\n1,", 2 * i, "\n"));
    // the run directory holds the config the run was started with
    EXPECT_EQ(ReadJsonFile(runs[i].dir + "/run_config.json"), algos::RunConfigJson(runs[i].config, runs[i].oracle_file));
  }
  std::filesystem::remove_all(root);
}

TEST(SweepTest, FailingRunIsReportedAndOthersGoOn) {
  const std::string root = testing::MakeTempDir("thor_sweep_fail_");
  const std::string script = root + "/fail.sh";
  WriteFileAtomic(script,
                  std::string("#!/bin/sh\n") + kParseArgs +
                  "[ \"$seed\" = 1 ] && exit 3\n"
                  "mkdir -p \"$out\"; echo '{\"status\": \"complete\"}' > \"$out/summary.json\"\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  const SweepOptions options = FakeSweepOptions(script, 2);
  const SweepOutcome outcome = RunSweep(MakeRuns(root, 3), options);
  EXPECT_EQ(outcome.completed, 2);
  EXPECT_EQ(outcome.failed, 1);
  ASSERT_EQ(outcome.failed_dirs.size(), 1u);
  EXPECT_EQ(outcome.failed_dirs[0], root + "/runs/r1");
  std::filesystem::remove_all(root);
}

// A run another process is running (its directory's lock held here) is neither cleared nor started
// by the sweep: it waits for it, and counts it as finished elsewhere once that process finishes it.
TEST(SweepTest, ARunGoingOnInAnotherProcessIsLeftToItAndCountedWhenItFinishes) {
  const std::string root = testing::MakeTempDir("thor_sweep_in_use_");
  const std::vector<RunSpec> runs = MakeRuns(root, 3);
  MakeDirs(runs[1].dir);
  WriteFileAtomic(runs[1].dir + "/progress.csv", "the other process's\n");  // no state.json yet
  std::optional<DirLock> lock = DirLock::TryLock(runs[1].dir);
  ASSERT_TRUE(lock.has_value());
  std::thread other([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    WriteFileAtomic(runs[1].dir + "/summary.json", "{\"status\": \"complete\"}");
    lock.reset();
  });
  const SweepOutcome outcome = RunSweep(runs, FakeSweepOptions(WriteFakeTrainer(root), 2));
  other.join();
  EXPECT_EQ(outcome.completed, 2);
  EXPECT_EQ(outcome.elsewhere, 1);
  EXPECT_EQ(outcome.failed, 0);
  EXPECT_EQ(ReadFile(runs[1].dir + "/progress.csv"), "the other process's\n");
  std::filesystem::remove_all(root);
}

// A run whose process let go of it unfinished is run here once it is free; one whose run process
// found it taken (exit kExitRunDirInUse) is looked at again, not counted as failed.
TEST(SweepTest, ARunFreedUnfinishedOrFoundTakenIsRunHere) {
  const std::string root = testing::MakeTempDir("thor_sweep_freed_");
  const std::vector<RunSpec> runs = MakeRuns(root, 3);
  MakeDirs(runs[0].dir);
  WriteFileAtomic(runs[0].dir + "/left.txt", "kept\n");
  std::optional<DirLock> lock = DirLock::TryLock(runs[0].dir);
  ASSERT_TRUE(lock.has_value());
  std::thread other([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    lock.reset();
  });
  // seed 2's first start finds its directory taken
  const std::string script = root + "/taken_once.sh";
  WriteFileAtomic(script, std::string("#!/bin/sh\n") + kParseArgs +
                              Str("if [ \"$seed\" = 2 ] && [ ! -e ", root, "/taken ]; then touch ", root,
                                  "/taken; exit ", kExitRunDirInUse, "; fi\n") +
                              "mkdir -p \"$out\"; echo '{\"status\": \"complete\"}' > \"$out/summary.json\"\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  const SweepOutcome outcome = RunSweep(runs, FakeSweepOptions(script, 2));
  other.join();
  EXPECT_EQ(outcome.completed, 3);
  EXPECT_EQ(outcome.elsewhere, 0);
  EXPECT_EQ(outcome.failed, 0);
  EXPECT_EQ(ReadFile(runs[0].dir + "/left.txt"), "kept\n");  // not cleared while it was taken
  EXPECT_EQ(CountFinished(runs), 3);
  std::filesystem::remove_all(root);
}

// A finished run is kept only for the config it ran: a sweep planned with another one stops, naming
// the run and the key, before it starts anything; the same plan keeps it.
TEST(SweepTest, FinishedRunOfAnotherConfigStopsTheSweep) {
  const std::string root = testing::MakeTempDir("thor_sweep_changed_");
  const SweepOptions options = FakeSweepOptions(WriteFakeTrainer(root), 1);
  std::vector<RunSpec> runs = MakeRuns(root, 2);
  ASSERT_EQ(RunSweep(runs, options).completed, 2);
  EXPECT_EQ(RunSweep(runs, options).skipped, 2);
  runs[1].config.discount = 0.9;
  try {
    RunSweep(runs, options);
    ADD_FAILURE() << "a finished run of another config was kept";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(root + "/runs/r1 finished with another config"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("discount 0.995 -> 0.9"), std::string::npos) << e.what();
  }
  // a config recorded before a key existed is read with the key's default: not a change
  Json recorded = ReadJsonFile(runs[0].dir + "/run_config.json");
  recorded.erase("critic_standardize");
  WriteFileAtomic(runs[0].dir + "/run_config.json", recorded.dump(2) + "\n");
  runs[1].config.discount = runs[0].config.discount;
  EXPECT_EQ(RunSweep(runs, options).skipped, 2);
  std::filesystem::remove_all(root);
}

// The plan resolves every run once: one config per (configuration, seed), named as `thor train` names it.
TEST(SweepTest, PlanHoldsResolvedRunConfigs) {
  const Json j = {{"figure", "t"}, {"env", "CartPole-v1"}, {"horizon", 200}, {"k_values", {1, 10, 200}},
                  {"baselines", {"trpo"}}, {"batch", 300}, {"iterations", 2}, {"train", {{"discount", 0.99}}}};
  const ExperimentConfig config = ExperimentConfig::FromJson(j, "t.json");
  const std::vector<RunSpec> runs = PlanSweep(config, "/s", "o.json", 2);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].dir, "/s/runs/CartPole-v1__thor__k1__s0");
  EXPECT_EQ(runs[3].dir, "/s/runs/CartPole-v1__thor__k10__s1");
  EXPECT_EQ(runs[5].dir, "/s/runs/CartPole-v1__thor__kH__s1");
  EXPECT_EQ(runs[7].dir, "/s/runs/CartPole-v1__trpo__kH__s1");
  for (const RunSpec& run : runs) {
    EXPECT_EQ(run.config.horizon, 200);
    EXPECT_EQ(run.config.discount, 0.99);
    EXPECT_EQ(run.config.timesteps_per_batch, 300);
    EXPECT_EQ(run.config.iterations, 2);
    EXPECT_EQ(run.config.seed, uint64_t(run.seed));
    EXPECT_EQ(run.oracle_file, run.label == "trpo" ? "" : "o.json");
  }
  EXPECT_EQ(runs[2].config.horizon_k, 10);
  EXPECT_EQ(runs[4].config.horizon_k, 200);
  EXPECT_EQ(runs[6].config.algo, algos::Algo::kTrpo);
}

// A configuration at its own discount is shaped with the oracle fitted at that discount, beside train's.
TEST(SweepTest, AConfigurationAtItsOwnDiscountTakesItsOracle) {
  const Json j = {{"figure", "t"}, {"env", "CartPole-v1"}, {"horizon", 200}, {"k_values", {1, 10}},
                  {"baselines", {"trpo"}}, {"batch", 300}, {"iterations", 2}, {"train", {{"discount", 0.999}}},
                  {"train_by_configuration", {{"thor_k1", {{"discount", 0.995}}}, {"trpo", {{"discount", 0.99}}}}},
                  {"oracle", {{"discounts", {0.995, 0.999}}}}};
  const ExperimentConfig config = ExperimentConfig::FromJson(j, "t.json");
  const std::vector<RunSpec> runs = PlanSweep(config, "/s", "/r/oracle/oracle_gamma0.999.json", 1);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].label, "thor_k1");
  EXPECT_EQ(runs[0].config.discount, 0.995);
  EXPECT_EQ(runs[0].oracle_file, "/r/oracle/oracle_gamma0.995.json");
  EXPECT_EQ(runs[1].config.discount, 0.999);
  EXPECT_EQ(runs[1].oracle_file, "/r/oracle/oracle_gamma0.999.json");
  EXPECT_EQ(runs[2].config.discount, 0.99);
  EXPECT_EQ(runs[2].oracle_file, "");
}

// A copy of a sweep reads its own runs, even where the plan's paths (as the original sweep named them)
// still name the original's: comparing a copy with its original must not compare the original twice.
TEST(SweepTest, ACopiedSweepReadsItsOwnRunsNotThoseItsPlanNames) {
  const std::string root = testing::MakeTempDir("thor_plan_copy_");
  const ExperimentConfig config = ExperimentConfig::FromJson(
      {{"figure", "t"}, {"env", "CartPole-v1"}, {"horizon", 200}, {"baselines", {"trpo"}}, {"batch", 300}, {"iterations", 2}},
      "t.json");
  const std::string original = root + "/original/sweep";
  WritePlan(config, PlanSweep(config, original, "", 1), original);
  const std::string copy = root + "/copy/sweep";
  std::filesystem::create_directories(copy);
  std::filesystem::copy_file(original + "/sweep.json", copy + "/sweep.json");
  const std::string name = "CartPole-v1__trpo__kH__s0";
  MakeDirs(original + "/runs/" + name);  // the plan's own path exists, and is not the copy's run
  const std::vector<RunSpec> runs = ReadPlan(copy);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].dir, copy + "/runs/" + name);
  EXPECT_EQ(ReadPlan(original)[0].dir, original + "/runs/" + name);
}

// A seed offset moves the expert's seed and every run's, and names the runs by their seeds.
TEST(SweepTest, SeedOffsetMovesExpertAndRunSeeds) {
  const Json j = {{"figure", "t"}, {"env", "CartPole-v1"}, {"horizon", 200}, {"k_values", {10}},
                  {"batch", 300}, {"iterations", 2}, {"oracle", {{"expert_seed", 4}}}};
  const ExperimentConfig config = ExperimentConfig::FromJson(j, "t.json").WithSeedOffset(100);
  EXPECT_EQ(config.oracle.expert_seed, 104u);
  const std::vector<RunSpec> runs = PlanSweep(config, "/s", "o.json", 2);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].seed, 100);
  EXPECT_EQ(runs[1].config.seed, 101u);
  EXPECT_EQ(runs[1].dir, "/s/runs/CartPole-v1__thor__k10__s101");
  EXPECT_THROW(config.WithSeedOffset(-1), Error);
}

}  // namespace
}  // namespace thor::exp
