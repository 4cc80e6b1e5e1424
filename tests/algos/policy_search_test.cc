// Integration tests of the one policy-search loop on CartPole-v1: determinism, independence of the
// thread count, the THOR identities of spec §3 (k >= H with V^e = 0 is TRPO-GAE for both tails), an
// oracle actually changing the run, and the config's JSON round trip and validation.
#include "thor/algos/policy_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "testing/run_cli.h"
#include "thor/algos/oracle.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"

namespace thor::algos {
namespace {

// progress.csv without the wall-clock column.
std::string ProgressWithoutTime(const std::string& dir) {
  std::istringstream in(ReadFile(dir + "/progress.csv"));
  std::string line, out;
  int wall = -1;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (header) {
      for (size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "wall_s") wall = int(i);
      header = false;
    }
    for (size_t i = 0; i < cells.size(); ++i)
      if (int(i) != wall) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

PolicySearchConfig SmallConfig() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 3;
  c.timesteps_per_batch = 600;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = 11;
  return c;
}

std::string RunSearch(const PolicySearchConfig& c, const std::string& name, const CostToGoOracle* oracle = nullptr) {
  const std::string dir = testing::MakeTempDir("thor_ps_") + "/" + name;
  RunPolicySearch(c, oracle, dir, "test", false);
  return dir;
}

TEST(PolicySearchTest, SameSeedSameProgressAndThreadCountDoesNotMatter) {
  PolicySearchConfig c = SmallConfig();
  const std::string a = ProgressWithoutTime(RunSearch(c, "a"));
  const std::string b = ProgressWithoutTime(RunSearch(c, "b"));
  EXPECT_EQ(a, b);
  c.num_threads = 3;
  EXPECT_EQ(ProgressWithoutTime(RunSearch(c, "c")), a);
  c.num_threads = 1;
  c.seed = 12;
  EXPECT_NE(ProgressWithoutTime(RunSearch(c, "d")), a);
  // columns the issue asks for
  EXPECT_THAT(a, ::testing::StartsWith("iteration,env_steps,ep_reward_mean,ep_reward_std,ep_count,"));
  EXPECT_THAT(a, ::testing::HasSubstr(",kl,entropy,"));
  EXPECT_THAT(a, ::testing::HasSubstr(",ep_reward_min,ep_reward_max,"));
}

// CartPole pays 1 per step and a batch holds whole episodes, so the returns sum to the batch's
// steps; the worst and best episode bracket the mean (strictly, as episodes differ in length).
TEST(PolicySearchTest, IterationReportsTheBatchsEpisodeRewards) {
  PolicySearch search(SmallConfig(), nullptr);
  for (int it = 0; it < 2; ++it) {
    const IterationReport r = search.Iterate(it, nullptr);
    EXPECT_DOUBLE_EQ(r.ep_reward_mean * r.ep_count, double(r.steps));
    ASSERT_GT(r.ep_reward_std, 0.0);
    EXPECT_LT(r.ep_reward_min, r.ep_reward_mean);
    EXPECT_GT(r.ep_reward_max, r.ep_reward_mean);
    EXPECT_GE(r.ep_reward_min, 1.0);
    EXPECT_LE(r.ep_reward_max, 500.0);
    EXPECT_EQ(r.ep_reward_min, std::floor(r.ep_reward_min));
    EXPECT_EQ(r.ep_reward_max, std::floor(r.ep_reward_max));
  }
}

// float32 networks: deterministic too, a different run from float64 (the arithmetic is used), and
// learning at the same pace (CartPole at 32-32, the benchmark's size, 8 iterations of 2000 steps).
TEST(PolicySearchTest, Float32NetworksAreDeterministicAndLearn) {
  PolicySearchConfig c = SmallConfig();
  c.precision = "float32";
  const std::string a = ProgressWithoutTime(RunSearch(c, "f32a"));
  EXPECT_EQ(ProgressWithoutTime(RunSearch(c, "f32b")), a);
  c.precision = "float64";
  EXPECT_NE(ProgressWithoutTime(RunSearch(c, "f64")), a);
  for (const char* precision : {"float64", "float32"}) {
    PolicySearchConfig l = SmallConfig();
    l.precision = precision;
    l.policy_hidden = l.critic_hidden = {32, 32};
    l.iterations = 8;
    l.timesteps_per_batch = 2000;
    const PolicySearchResult r = RunPolicySearch(l, nullptr, testing::MakeTempDir("thor_ps_") + "/learn", "test", false);
    // a random policy scores about 22; measured at seed 11 (after the critic fix of issue #12): 119 at
    // iteration 4 for both precisions, then 313 (float64) and 362 (float32) at iteration 7; seeds 12-14
    // give 131-147 and 340-452. An update that does not learn stays near 22, one that learns slowly (the
    // old bar was 80) fails the second check
    ASSERT_EQ(r.curve.size(), 8u);
    EXPECT_GT(r.curve[4].ep_reward_mean, 90.0) << precision;
    EXPECT_GT(r.curve.back().ep_reward_mean, 250.0) << precision;
  }
}

TEST(PolicySearchTest, ThorWithoutTruncationOrOracleIsTrpoForBothTails) {
  PolicySearchConfig trpo = SmallConfig();
  const std::string ref = ProgressWithoutTime(RunSearch(trpo, "trpo"));
  for (const char* tail : {"none", "critic"}) {
    for (int k : {0, 500, 100000}) {
      PolicySearchConfig thor = SmallConfig();
      thor.algo = "thor";
      thor.horizon_k = k;
      thor.tail = tail;
      EXPECT_EQ(ProgressWithoutTime(RunSearch(thor, std::string("thor_") + tail + std::to_string(k))), ref)
          << "tail " << tail << " k " << k;
    }
  }
  // an explicit zero oracle gives the same run too (r' = r + gamma 0 - 0)
  PolicySearchConfig thor = SmallConfig();
  thor.algo = "thor";
  ZeroOracle zero(4);
  EXPECT_EQ(ProgressWithoutTime(RunSearch(thor, "thor_zero", &zero)), ref);
  // truncation changes the run
  thor.horizon_k = 5;
  EXPECT_NE(ProgressWithoutTime(RunSearch(thor, "thor_k5")), ref);
}

// A known oracle: V^e(s, t) = 1 - |theta| * 10 - t / 500.
class HandOracle final : public CostToGoOracle {
 public:
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& t,
              Eigen::Ref<Vec> out) const override {
    for (Index j = 0; j < raw_obs.cols(); ++j) out[j] = 1.0 - 10.0 * std::abs(raw_obs(2, j)) - t[j] / 500.0;
  }
  int obs_dim() const override { return 4; }
};

TEST(PolicySearchTest, OracleShapingChangesTheRunButNotTheReportedReward) {
  PolicySearchConfig c = SmallConfig();
  c.iterations = 1;
  const std::string plain = RunSearch(c, "plain");
  c.algo = "aggrevated";
  c.oracle = "hand-made";  // the loop uses the oracle object; the name is recorded only
  HandOracle oracle;
  const std::string shaped = RunSearch(c, "shaped", &oracle);
  // the first batch is collected before any update: same episodes, same task reward
  const Json p = ReadJsonFile(plain + "/summary.json"), s = ReadJsonFile(shaped + "/summary.json");
  EXPECT_EQ(p["final_ep_reward_mean"], s["final_ep_reward_mean"]);
  EXPECT_NE(ProgressWithoutTime(plain), ProgressWithoutTime(shaped));
  // a mismatched oracle is refused
  class Wrong final : public CostToGoOracle {
    void Values(const Eigen::Ref<const Mat>&, const Eigen::Ref<const IVec>&, Eigen::Ref<Vec> out) const override {
      out.setZero();
    }
    int obs_dim() const override { return 3; }
  } wrong;
  EXPECT_THROW(RunSearch(c, "wrong", &wrong), Error);
}

TEST(PolicySearchConfigTest, JsonRoundTripOverridesAndValidation) {
  PolicySearchConfig c;
  c.policy_hidden = {32, 32};
  c.max_kl = 0.02;
  const PolicySearchConfig back = PolicySearchConfig::FromJson(c.ToJson(), "t");
  EXPECT_EQ(back.ToJson(), c.ToJson());
  c.ApplyOverrides({"horizon_k=20", "tail=critic", "gae_lambda=1.0"});
  EXPECT_EQ(c.horizon_k, 20);
  EXPECT_EQ(c.tail, "critic");
  EXPECT_EQ(c.gae_lambda, 1.0);
  EXPECT_THROW(c.ApplyOverrides({"no_such_key=1"}), Error);
  EXPECT_THROW(c.ApplyOverrides({"max_kl=\"big\""}), Error);
  std::string error;
  PolicySearchConfig bad;
  bad.max_kl = -1;
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("max_kl"));
  bad = PolicySearchConfig();
  bad.env = "NoSuchEnv-v0";
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("NoSuchEnv-v0"));
  bad = PolicySearchConfig();
  bad.precision = "float16";
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("float16"));
  bad = PolicySearchConfig();
  bad.algo = "aggrevated";
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("oracle"));
  EXPECT_EQ(RunName(PolicySearchConfig()), "CartPole-v1__trpo__kH__s0");
}

TEST(TrainCliTest, TrainEvalAndBrokenCheckpoint) {
  const std::string dir = testing::MakeTempDir("thor_cli_") + "/run";
  testing::CliResult r = testing::RunCli("train --env CartPole-v1 --algo trpo --iters 2 --batch 300 --hidden 8,8 --seed 3 --out " +
                                         dir + " --set num_envs=4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(FileExists(dir + "/policy.bin"));
  EXPECT_TRUE(FileExists(dir + "/summary.json"));
  const Json config = ReadJsonFile(dir + "/config.json");
  EXPECT_EQ(config["config"]["num_envs"], 4);
  EXPECT_EQ(config["config"]["policy_hidden"], Json::array({8, 8}));
  r = testing::RunCli("eval --run " + dir + " --episodes 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("ep_reward_mean"));
  // truncate the checkpoint: a clear error and exit 2
  const std::string bytes = ReadFile(dir + "/policy.bin");
  WriteFileAtomic(dir + "/policy.bin", bytes.substr(0, bytes.size() / 2));
  r = testing::RunCli("eval --run " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("truncated"));
  // bad input names the problem
  r = testing::RunCli("train --env CartPole-v1 --iters 1 --set max_kl=-1 --out " + dir + "2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("max_kl"));
  r = testing::RunCli("train --env CartPole-v1 --hidden 64,x --out " + dir + "3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("--hidden"));
  // a value that is not a count is refused, never replaced by the default
  for (const std::string flag : {"--iters 0", "--batch -5", "--seed -1", "--k -2", "--num-envs 0"}) {
    r = testing::RunCli("train --env CartPole-v1 " + flag + " --out " + dir + "4");
    EXPECT_NE(r.exit_code, 0) << flag;
    EXPECT_THAT(r.err, ::testing::HasSubstr(flag.substr(0, flag.find(' ')))) << flag;
    EXPECT_FALSE(std::filesystem::exists(dir + "4")) << flag;
  }
}

}  // namespace
}  // namespace thor::algos
