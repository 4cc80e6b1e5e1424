// Resumable runs: a run interrupted at any instant continues from its state.json and ends with the
// progress.csv of an uninterrupted run (but for time/wall_s), in process (an exception after a row)
// and across processes (thor train killed with SIGKILL at random instants, then started again).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/kill_harness.h"
#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"
#include "thor/core/run_dir.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

PolicySearchConfig Small() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 6;
  c.timesteps_per_batch = 400;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = 3;
  return c;
}

struct Interrupted {};

// Runs `c` in `dir`, throwing out of the loop after the row of iteration `stop_after` (-1: never).
RunResult RunUntil(const PolicySearchConfig& c, const std::string& dir, int stop_after, int* resumed = nullptr) {
  RunOptions options;
  options.out_dir = dir;
  options.on_iteration = [&](const IterationStats& s) {
    if (s.iteration == stop_after) throw Interrupted{};
  };
  options.on_resume = [&](int it) {
    if (resumed) *resumed = it;
  };
  return RunPolicySearch(c, options);
}

TEST(ResumeTest, InterruptedRunContinuesToTheUninterruptedProgress) {
  const std::string root = testing::MakeTempDir("thor_resume_");
  const RunResult ref = RunUntil(Small(), root + "/ref", -1);
  EXPECT_FALSE(FileExists(root + "/ref/state.json"));  // a finished run keeps no state
  for (const Tail tail : {Tail::kNone, Tail::kCritic}) {
    for (const int stop : {0, 2, 4}) {
      PolicySearchConfig c = Small();
      c.tail = tail;
      const std::string dir = Str(root, "/run_", EnumName(tail), stop);
      const std::string ref_dir = Str(root, "/ref_", EnumName(tail));
      if (!FileExists(ref_dir + "/summary.json")) RunUntil(c, ref_dir, -1);
      EXPECT_THROW(RunUntil(c, dir, stop), Interrupted);
      // the row of `stop` was written after the state of `stop - 1`: the resumed run drops and redoes it
      EXPECT_FALSE(RunDir::IsFinished(dir));
      int resumed = -1;
      const RunResult r = RunUntil(c, dir, -1, &resumed);
      // stopped before the first state: the run starts afresh (and still ends the same)
      const int expected = stop == 0 ? -1 : stop;
      EXPECT_EQ(resumed, expected) << "stop " << stop;
      EXPECT_EQ(r.resumed_at, expected);
      ASSERT_EQ(r.curve.size(), 6u);
      EXPECT_EQ(testing::ProgressWithoutTime(dir), testing::ProgressWithoutTime(ref_dir)) << EnumName(tail) << " stop " << stop;
      EXPECT_EQ(ReadFile(dir + "/policy.bin").size(), ReadFile(ref_dir + "/policy.bin").size());
      EXPECT_EQ(ReadJsonFile(dir + "/summary.json")["final_ep_reward_mean"],
                ReadJsonFile(ref_dir + "/summary.json")["final_ep_reward_mean"]);
    }
  }
  EXPECT_EQ(testing::ProgressWithoutTime(root + "/ref"), testing::ProgressWithoutTime(root + "/ref_none"));
  std::filesystem::remove_all(root);
}

TEST(ResumeTest, AStateOfAnotherConfigOrADamagedStateIsRefused) {
  const std::string dir = testing::MakeTempDir("thor_resume_bad_") + "/run";
  EXPECT_THROW(RunUntil(Small(), dir, 2), Interrupted);
  PolicySearchConfig other = Small();
  other.max_kl = 0.02;
  try {
    RunUntil(other, dir, -1);
    ADD_FAILURE() << "resumed with another config";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'max_kl' is 0.01 there, 0.02 here"));
    EXPECT_THAT(e.what(), HasSubstr(dir));
  }
  std::string state = ReadFile(dir + "/state.json");
  char& digit = state[state.find("\"policy\":\"") + 12];  // one hex digit of one parameter
  digit = digit == '0' ? '1' : '0';
  WriteFileAtomic(dir + "/state.json", state);
  try {
    RunUntil(Small(), dir, -1);
    ADD_FAILURE() << "resumed from a damaged state";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("checksum mismatch"));
  }
}

// An oracle file of CartPole's shape, its weights drawn from `seed`.
void SaveCartPoleOracle(const std::string& path, uint64_t seed) {
  nn::Mlp net(/*in_dim=*/5, {8}, /*out_dim=*/1);
  Rng rng(seed);
  net.InitGlorot(rng, 1.0);
  SaveOracle(path, MlpOracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/0.0, /*target_scale=*/1.0, /*horizon=*/500),
             "CartPole-v1", 0.995, Json::object());
}

// The oracle file's path names no oracle (it can be refitted in place): a run records the file's
// checksum, and resumes only while the path holds that oracle.
TEST(ResumeTest, ARunRecordsItsOraclesChecksumAndResumesOnlyWithThatOracle) {
  const std::string root = testing::MakeTempDir("thor_resume_oracle_");
  const std::string oracle = root + "/oracle.json";
  SaveCartPoleOracle(oracle, 1);
  const std::string first = ReadOracleFile(oracle).checksum;
  SaveCartPoleOracle(oracle + ".other", 2);
  const std::string second = ReadOracleFile(oracle + ".other").checksum;
  ASSERT_EQ(first.size(), 16u);
  ASSERT_NE(first, second);
  PolicySearchConfig c = Small();
  c.algo = Algo::kThor;
  c.horizon_k = 5;
  c.oracle = oracle;
  const std::string dir = root + "/run";
  EXPECT_THROW(RunUntil(c, dir, 2), Interrupted);
  EXPECT_EQ(ReadJsonFile(dir + "/config.json").at("oracle_checksum"), first);
  // the path now holds another oracle: the run does not go on with it
  std::filesystem::copy_file(oracle + ".other", oracle, std::filesystem::copy_options::overwrite_existing);
  try {
    RunUntil(c, dir, -1);
    ADD_FAILURE() << "resumed with another oracle";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shaped by another oracle"));
    EXPECT_THAT(e.what(), HasSubstr(Str("was '", first, "', now '", second, "'")));
    EXPECT_THAT(e.what(), HasSubstr(dir));
  }
  // its own oracle back: it resumes where it stopped
  SaveCartPoleOracle(oracle, 1);
  int resumed = -1;
  EXPECT_EQ(RunUntil(c, dir, -1, &resumed).curve.size(), 6u);
  EXPECT_EQ(resumed, 2);
  EXPECT_EQ(ReadJsonFile(dir + "/config.json").at("oracle_checksum"), first);
  // without an oracle there is nothing to record
  RunUntil(Small(), root + "/trpo", -1);
  EXPECT_FALSE(ReadJsonFile(root + "/trpo/config.json").contains("oracle_checksum"));
  std::filesystem::remove_all(root);
}

// A full disk (here: the file size limit of `ulimit -f`, in 512-byte blocks in /bin/sh) while a run
// writes: a clear error naming the file, exit 2, no temporary file left and no summary, so the run
// is not taken as finished.
TEST(WriteFailureTest, FullDiskNamesTheFileAndLeavesNoHalfWrittenResult) {
  const std::string root = testing::MakeTempDir("thor_full_");
  struct Case {
    std::string limit_kb, sets, file;
  };
  for (const Case& c : {Case{"16", "", "state.json"}, Case{"3", "--set state_every=0", "progress."}}) {
    const std::string dir = root + "/run" + c.limit_kb;
    const testing::CliResult r = testing::RunCli(
        "--version >/dev/null; trap '' XFSZ; ulimit -f " + c.limit_kb + "; exec " + THOR_CLI_PATH +
        " train --env CartPole-v1 --iters 60 --batch 500 --hidden 8,8 --quiet " + c.sets + " --out " + dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot write '" + dir + "/" + c.file)) << r.err;
    EXPECT_FALSE(FileExists(dir + "/summary.json"));
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  std::filesystem::remove_all(root);
}

TEST(ResumeTest, RngStateRoundTrips) {
  Rng a(5);
  a.Normal();  // leaves a spare normal cached
  Rng b(0);
  b.RestoreState(a.SaveState());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_EQ(a.NextU64(), b.NextU64());
  EXPECT_THROW(b.RestoreState("1 2 three"), Error);
}

// A time-input oracle file of the fitted form for a task with 4 observations and horizon H.
std::string SaveToyOracle(const std::string& path, const std::string& env, int horizon) {
  nn::Mlp net(/*in_dim=*/5, {8}, /*out_dim=*/1);
  Rng rng(3);
  net.InitGlorot(rng, 1.0);
  const MlpOracle oracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/0.0, /*target_scale=*/1.0, horizon);
  SaveOracle(path, oracle, env, 0.995, Json::object());
  return path;
}

TEST(KillTest, TrpoAndThorRunsSurviveSigkill) {
  const std::string root = testing::MakeTempDir("thor_kill_");
  testing::ExpectKillsLeaveTheSameRun("--env CartPole-v1 --algo trpo --iters 12 --batch 1000 --hidden 16,16 --seed 2",
                             root + "/trpo", 6);
  SaveToyOracle(root + "/oracle.json", "CartPole-v1", 500);
  testing::ExpectKillsLeaveTheSameRun("--env CartPole-v1 --algo thor --k 10 --oracle " + root + "/oracle.json" +
                                 " --iters 12 --batch 1000 --hidden 16,16 --seed 2",
                             root + "/thor", 6);
  std::filesystem::remove_all(root);
}

#if THOR_WITH_MUJOCO
TEST(KillTest, MujocoTrpoAndThorRunsSurviveSigkill) {
  const std::string root = testing::MakeTempDir("thor_kill_mj_");
  testing::ExpectKillsLeaveTheSameRun("--env InvertedPendulum-v4 --algo trpo --iters 8 --batch 1000 --hidden 16,16 --seed 1",
                             root + "/trpo", 5);
  SaveToyOracle(root + "/oracle.json", "InvertedPendulum-v4", 1000);
  testing::ExpectKillsLeaveTheSameRun("--env InvertedPendulum-v4 --algo thor --k 20 --oracle " + root + "/oracle.json" +
                                          " --iters 8 --batch 1000 --hidden 16,16 --seed 1",
                                      root + "/thor", 5);
  std::filesystem::remove_all(root);
}
#endif

}  // namespace
}  // namespace thor::algos
