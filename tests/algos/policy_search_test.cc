// Integration tests of the one policy-search loop on CartPole-v1: determinism, independence of the
// thread count, the THOR identities of docs/method.md §4.4 (k >= H with V^e = 0 is TRPO-GAE for both tails), an
// oracle actually changing the run, and the config's JSON round trip and validation.
#include "thor/algos/policy_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include "envs/step_fn_env.h"
#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/oracle.h"
#include "thor/algos/run_callback.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/run_dir.h"

namespace thor::algos {
namespace {

using testing::ProgressWithoutTime;

PolicySearchConfig SmallConfig() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 3;
  c.timesteps_per_batch = 600;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = 11;
  return c;
}

std::string RunSearch(const PolicySearchConfig& c, const std::string& name, const RunOracle& oracle = {},
                      int num_threads = 1) {
  RunOptions options;
  options.out_dir = testing::MakeTempDir("thor_ps_") + "/" + name;
  options.schedule.num_threads = num_threads;
  RunPolicySearch(c, BuiltinEnvFactory(c), oracle, options);
  return options.out_dir;
}

TEST(PolicySearchTest, SameSeedSameProgressAndThreadCountDoesNotMatter) {
  PolicySearchConfig c = SmallConfig();
  const std::string a = ProgressWithoutTime(RunSearch(c, "a"));
  const std::string b = ProgressWithoutTime(RunSearch(c, "b"));
  EXPECT_EQ(a, b);
  // every phase over 1, 2 or 3 threads: the same progress and the same final policy
  c.num_envs = 5;
  const std::string one_thread = RunSearch(c, "t1");
  for (int threads : {2, 3}) {
    const std::string dir = RunSearch(c, Str("t", threads), {}, threads);
    EXPECT_EQ(ProgressWithoutTime(dir), ProgressWithoutTime(one_thread)) << threads << " threads";
    EXPECT_EQ(ReadFile(dir + "/policy.bin"), ReadFile(one_thread + "/policy.bin")) << threads << " threads";
  }
  EXPECT_NE(ProgressWithoutTime(one_thread), a);
  c.num_envs = 1;
  c.seed = 12;
  EXPECT_NE(ProgressWithoutTime(RunSearch(c, "d")), a);
  // columns the issue asks for
  EXPECT_THAT(a, ::testing::StartsWith("time/iteration,time/env_steps,rollout/ep_reward_mean,rollout/ep_reward_std,"
                                       "rollout/ep_count,"));
  EXPECT_THAT(a, ::testing::HasSubstr(",train/kl,train/entropy,"));
  EXPECT_THAT(a, ::testing::HasSubstr(",rollout/ep_reward_min,rollout/ep_reward_max,"));
}

// CartPole pays 1 per step and a batch holds whole episodes, so the returns sum to the batch's
// steps; the worst and best episode bracket the mean (strictly, as episodes differ in length).
TEST(PolicySearchTest, IterationReportsTheBatchsEpisodeRewards) {
  PolicySearch search(SmallConfig(), BuiltinEnvFactory(SmallConfig()), nullptr);
  for (int it = 0; it < 2; ++it) {
    const IterationStats r = search.Iterate(it);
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
  c.precision = nn::Precision::kFloat32;
  const std::string a = ProgressWithoutTime(RunSearch(c, "f32a"));
  EXPECT_EQ(ProgressWithoutTime(RunSearch(c, "f32b")), a);
  c.precision = nn::Precision::kFloat64;
  EXPECT_NE(ProgressWithoutTime(RunSearch(c, "f64")), a);
  for (const nn::Precision precision : {nn::Precision::kFloat64, nn::Precision::kFloat32}) {
    PolicySearchConfig l = SmallConfig();
    l.precision = precision;
    l.policy_hidden = l.critic_hidden = {32, 32};
    l.iterations = 8;
    l.timesteps_per_batch = 2000;
    RunOptions options;
    options.out_dir = testing::MakeTempDir("thor_ps_") + "/learn";
    const RunResult r = RunPolicySearch(l, BuiltinEnvFactory(l), nullptr, options);
    // a random policy scores about 22; measured at seed 11 (the critic with plain Glorot init and L2 on
    // its biases, each copy rolled out alone on the filter of the iteration's start): 132 at iteration 4
    // for both precisions, then 212 (float64) and 359 (float32) at iteration 7; seeds 12-14 give
    // 135-170 and 290-451. An update that does not learn stays near 22, one that learns slowly (the old
    // bar was 80) fails the second check
    ASSERT_EQ(r.curve.size(), 8u);
    EXPECT_GT(r.curve[4].ep_reward_mean, 90.0) << EnumName(precision);
    EXPECT_GT(r.curve.back().ep_reward_mean, 190.0) << EnumName(precision);
  }
}

TEST(PolicySearchTest, ThorWithoutTruncationOrOracleIsTrpoForBothTails) {
  PolicySearchConfig trpo = SmallConfig();
  const std::string ref = ProgressWithoutTime(RunSearch(trpo, "trpo"));
  for (const Tail tail : {Tail::kNone, Tail::kCritic}) {
    for (int k : {0, 500, 100000}) {
      PolicySearchConfig thor = SmallConfig();
      thor.algo = Algo::kThor;
      thor.horizon_k = k;
      thor.tail = tail;
      EXPECT_EQ(ProgressWithoutTime(RunSearch(thor, Str("thor_", EnumName(tail), k))), ref)
          << "tail " << EnumName(tail) << " k " << k;
    }
  }
  // an explicit zero oracle gives the same run too (r' = r + gamma 0 - 0)
  PolicySearchConfig thor = SmallConfig();
  thor.algo = Algo::kThor;
  ZeroOracle zero(4);
  EXPECT_EQ(ProgressWithoutTime(RunSearch(thor, "thor_zero", RunOracle::Object(&zero, "zero"))), ref);
  // truncation changes the run
  thor.horizon_k = 5;
  EXPECT_NE(ProgressWithoutTime(RunSearch(thor, "thor_k5")), ref);
}

// A known oracle: V^e(s, t) = 1 - |theta| * 10 - t / 500.
double HandValue(double theta, int t) { return 1.0 - 10.0 * std::abs(theta) - t / 500.0; }
class HandOracle final : public CostToGoOracle {
 public:
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& t,
              Eigen::Ref<Vec> out) const override {
    for (Index j = 0; j < raw_obs.cols(); ++j) out[j] = HandValue(raw_obs(2, j), t[j]);
  }
  int obs_dim() const override { return 4; }
};

// Eq. 1 on every step of the batch: r' = r + gamma V(s', t+1) - V(s, t), V = 0 after a path's end,
// with V(column) the oracle's value the test expects there.
template <class Value>
void ExpectShapedBy(const Batch& batch, const AdvantageTerms& terms, double gamma, Value&& V) {
  for (int p = 0; p < batch.num_paths(); ++p) {
    const Index s0 = batch.path_start[p], L = batch.path_length[p];
    for (Index i = 0; i < L; ++i) {
      const Index t = s0 + i;
      const double next = i + 1 < L ? V(t + 1) : 0.0;
      ASSERT_NEAR(terms.shaped[t], batch.rewards[t] + gamma * next - V(t), 1e-12) << "step " << t;
    }
  }
}

TEST(PolicySearchTest, OracleShapingChangesTheRunButNotTheReportedReward) {
  PolicySearchConfig c = SmallConfig();
  c.iterations = 1;
  const std::string plain = RunSearch(c, "plain");
  c.algo = Algo::kAggrevated;
  HandOracle oracle;
  const std::string shaped = RunSearch(c, "shaped", RunOracle::Object(&oracle, "hand-made"));
  // the first batch is collected before any update: same episodes, same task reward
  const Json p = ReadJsonFile(plain + "/summary.json"), s = ReadJsonFile(shaped + "/summary.json");
  EXPECT_EQ(p["final_ep_reward_mean"], s["final_ep_reward_mean"]);
  EXPECT_NE(ProgressWithoutTime(plain), ProgressWithoutTime(shaped));
  // config.json names the object by its label, beside the config (which has no oracle file)
  const Json record = ReadJsonFile(shaped + "/config.json");
  EXPECT_EQ(record["oracle_object"], "hand-made");
  EXPECT_EQ(record["config"]["oracle"], "");
  EXPECT_FALSE(record.contains("oracle_checksum"));
  // an object that says which task it was fitted for is checked like a file
  HandOracle other_task;
  try {
    RunSearch(c, "other_task", RunOracle::Object(&other_task, "hand-made", OracleTask{"Acrobot-v1", c.discount, 500}));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("oracle object 'hand-made': fitted for task 'Acrobot-v1', the run is on "
                                               "'CartPole-v1'"));
  }
  EXPECT_NO_THROW(RunSearch(c, "same_task", RunOracle::Object(&other_task, "hand-made",
                                                              OracleTask{"SR-CartPole", c.discount, 500})));
  // a mismatched oracle is refused
  class Wrong final : public CostToGoOracle {
    void Values(const Eigen::Ref<const Mat>&, const Eigen::Ref<const IVec>&, Eigen::Ref<Vec> out) const override {
      out.setZero();
    }
    int obs_dim() const override { return 3; }
  } wrong;
  EXPECT_THROW(RunSearch(c, "wrong", RunOracle::Object(&wrong, "wrong")), Error);
}

// The loop's shaped rewards and advantages on one batch against r + gamma V(s', t+1) - V(s, t) from
// the hand-written oracle on raw observations (0 after the path's end), and with k = 1 and tail none
// against A = r' - b.
TEST(PolicySearchTest, ShapedRewardsAndAdvantagesFollowTheOracle) {
  PolicySearchConfig c = SmallConfig();
  c.algo = Algo::kAggrevated;
  c.obs_clip = 0.5;  // filtered observations differ visibly from raw ones
  HandOracle oracle;
  PolicySearch search(c, BuiltinEnvFactory(c), RunOracle::Object(&oracle, "hand-made"));
  Rollout rollout;
  search.Collect(0, &rollout);
  ASSERT_EQ(rollout.copies.size(), 1u);  // one env copy, one rank
  const Batch& batch = rollout.copies[0];
  AdvantageTerms terms;
  search.ComputeAdvantages(batch, &terms);
  ASSERT_GT(batch.num_paths(), 1);
  ExpectShapedBy(batch, terms, c.discount,
                 [&](Index col) { return HandValue(batch.raw_obs(2, col), batch.time_steps[col]); });
  for (Index t = 0; t < batch.num_steps(); ++t) {
    ASSERT_NEAR(terms.advantages[t], terms.shaped[t] - terms.values[t], 1e-12) << "step " << t;
    ASSERT_NEAR(terms.returns[t], terms.shaped[t], 1e-12) << "step " << t;
  }
  // the oracle saw raw observations, not the filtered ones
  EXPECT_GT((batch.raw_obs - batch.obs).cwiseAbs().maxCoeff(), 0.1);
}

// With oracle_clip, the loop shapes SR-CartPole's rewards with the hand oracle clamped to
// [0, gamma^(H-1-t)] (its values run from about 1 down to below 0, so both bounds act); a task without
// finite reward bounds, and TRPO-GAE, refuse the key.
TEST(PolicySearchTest, OracleClipShapesWithTheOracleInTheTasksReturnRange) {
  PolicySearchConfig c = SmallConfig();
  c.env = "SR-CartPole";
  c.algo = Algo::kAggrevated;
  c.oracle_clip = true;
  HandOracle oracle;
  PolicySearch search(c, BuiltinEnvFactory(c), RunOracle::Object(&oracle, "hand-made"));
  Rollout rollout;
  search.Collect(0, &rollout);
  const Batch& batch = rollout.copies[0];
  AdvantageTerms terms;
  search.ComputeAdvantages(batch, &terms);
  const int H = search.horizon();
  ASSERT_EQ(H, 200);
  int below = 0, above = 0;
  ExpectShapedBy(batch, terms, c.discount, [&](Index col) {
    const int t = batch.time_steps[col];
    const double v = HandValue(batch.raw_obs(2, col), t), hi = std::pow(c.discount, H - 1 - t);
    below += v < 0;
    above += v > hi;
    return std::clamp(v, 0.0, hi);
  });
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);

  PolicySearchConfig trpo = SmallConfig();
  trpo.oracle_clip = true;
  std::string error;
  EXPECT_FALSE(trpo.Validate(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("oracle_clip"));
  PolicySearchConfig no_oracle = c;
  no_oracle.algo = Algo::kThor;
  EXPECT_THROW(PolicySearch(no_oracle, BuiltinEnvFactory(no_oracle), nullptr), Error);
#ifdef THOR_WITH_MUJOCO
  PolicySearchConfig unbounded = c;
  unbounded.env = "Swimmer-v4";
  class SwimmerOracle final : public CostToGoOracle {
    void Values(const Eigen::Ref<const Mat>&, const Eigen::Ref<const IVec>&, Eigen::Ref<Vec> out) const override {
      out.setZero();
    }
    int obs_dim() const override { return 8; }
  } swimmer_oracle;
  try {
    PolicySearch(unbounded, BuiltinEnvFactory(unbounded), RunOracle::Object(&swimmer_oracle, "zero"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("task 'Swimmer-v4' declares no finite reward bound"));
  }
#endif
}

// The shaped reward's means inside and before the last window, on hand values.
TEST(PolicySearchTest, ShapedRewardByWindowSplitsAtTheWindowStart) {
  IVec t(5);
  t << 0, 1, 7, 8, 9;
  Vec r(5);
  r << 1, 3, 10, 20, 60;
  double before = 0, last = 0;
  const Vec sums = ShapedRewardWindowSums(t, r, /*window_start=*/8);  // H = 10, k = 2
  EXPECT_EQ(sums, (Vec(4) << 14, 3, 80, 2).finished());
  ShapedRewardWindowMeans(sums, &before, &last);
  EXPECT_DOUBLE_EQ(before, (1 + 3 + 10) / 3.0);
  EXPECT_DOUBLE_EQ(last, 40.0);
  // two pieces of a batch: their sums add up to the whole batch's
  const Vec pieces = ShapedRewardWindowSums(t.head(3), r.head(3), 8) + ShapedRewardWindowSums(t.tail(2), r.tail(2), 8);
  EXPECT_EQ(pieces, sums);
  ShapedRewardWindowMeans(ShapedRewardWindowSums(t, r, /*window_start=*/0), &before, &last);  // k = H
  EXPECT_TRUE(std::isnan(before));
  EXPECT_DOUBLE_EQ(last, 94.0 / 5);
}

// A task whose reward turns NaN after `after` steps over all its copies: the run stops at that
// iteration, marked diverged, with the rows before it.
std::unique_ptr<envs::Env> NanRewardEnv(std::shared_ptr<int> steps, int after) {
  return std::make_unique<testing::StepFnEnv>(
      "NanReward-v0",
      [steps, after] {
        envs::StepResult r;
        r.reward = ++*steps > after ? std::nan("") : 1.0;
        return r;
      },
      /*obs=*/0.5);
}

// A task whose steps sleep: its copies' stepping is most of the rollout's wall time.
std::unique_ptr<envs::Env> SlowStepEnv() {
  return std::make_unique<testing::StepFnEnv>("SlowStep-v0", [] {
    std::this_thread::sleep_for(std::chrono::microseconds(300));
    envs::StepResult r;
    r.reward = 1.0;
    return r;
  });
}

// The env stepping is a share of the rollout's wall time: two copies stepping side by side on two
// threads sum to about twice the rollout, their threads' mean to less than it.
TEST(PolicySearchTest, EnvSteppingIsAShareOfTheRolloutsWallTime) {
  PolicySearchConfig c = SmallConfig();
  c.env = "SlowStep-v0";
  c.num_envs = 2;
  c.timesteps_per_batch = 100;
  PolicySearch search(c, [] { return SlowStepEnv(); }, RunOracle(), /*comm=*/nullptr,
                      /*num_threads=*/2);
  const IterationStats stats = search.Iterate(0);
  EXPECT_GT(stats.env_s, 0.5 * 50 * 300e-6);  // each copy's 50 steps sleep at least this long
  EXPECT_LE(stats.env_s, stats.rollout_s);
}

TEST(PolicySearchTest, NonFiniteRewardsStopTheRunMarkedDiverged) {
  PolicySearchConfig c = SmallConfig();
  c.env = "NanReward-v0";
  c.iterations = 10;
  c.timesteps_per_batch = 100;
  auto steps = std::make_shared<int>(0);
  RunOptions options;
  options.out_dir = testing::MakeTempDir("thor_ps_nan_") + "/run";
  const RunResult r = RunPolicySearch(c, [steps] { return NanRewardEnv(steps, 350); }, nullptr, options);
  EXPECT_TRUE(r.diverged);
  ASSERT_EQ(r.curve.size(), 4u);  // iterations 0-2 are finite, iteration 3 holds the NaN
  EXPECT_TRUE(std::isnan(r.curve.back().ep_reward_mean));
  const Json summary = ReadJsonFile(options.out_dir + "/summary.json");
  EXPECT_EQ(summary["status"], "diverged");
  EXPECT_EQ(summary["iterations"], 4);
  EXPECT_TRUE(RunDir::IsFinished(options.out_dir));  // a sweep counts it and goes on
  EXPECT_FALSE(FileExists(options.out_dir + "/state.json"));
}

// Stops after the iteration that makes the curve `at` long, noting the curve's length each time.
class StopAtLength : public RunCallback {
 public:
  StopAtLength(size_t at, std::vector<size_t>* seen) : at_(at), seen_(seen) {}
  RunControl AfterIteration(const RunProgress& run) override {
    seen_->push_back(run.curve.size());
    return run.curve.size() == at_ ? RunControl::kStop : RunControl::kContinue;
  }

 private:
  size_t at_;
  std::vector<size_t>* seen_;
};

// A run that a callback stops ends there, finished, with the iteration in its summary; the callback
// sees the curve so far, and the rows before the stop are the uninterrupted run's.
TEST(PolicySearchTest, ACallbackThatStopsEndsTheRunFinished) {
  PolicySearchConfig c = SmallConfig();
  c.iterations = 5;
  std::vector<size_t> seen;
  RunOptions options;
  options.out_dir = testing::MakeTempDir("thor_ps_stop_") + "/run";
  options.callbacks.push_back(std::make_shared<StopAtLength>(2, &seen));
  const RunResult r = RunPolicySearch(c, BuiltinEnvFactory(c), nullptr, options);
  EXPECT_EQ(r.curve.size(), 2u);
  EXPECT_EQ(r.stopped_at, 2);
  EXPECT_EQ(seen, (std::vector<size_t>{1, 2}));
  const Json summary = ReadJsonFile(options.out_dir + "/summary.json");
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["iterations"], 2);
  EXPECT_EQ(summary["stopped_at"], 2);
  EXPECT_TRUE(RunDir::IsFinished(options.out_dir));
  EXPECT_FALSE(FileExists(options.out_dir + "/state.json"));
  PolicySearchConfig two = c;
  two.iterations = 2;
  EXPECT_EQ(ProgressWithoutTime(options.out_dir), ProgressWithoutTime(RunSearch(two, "two")));
  // a run that is never told to stop has no stopped_at
  EXPECT_FALSE(ReadJsonFile(RunSearch(two, "plain") + "/summary.json").contains("stopped_at"));
}

TEST(PolicySearchConfigTest, JsonRoundTripOverridesAndValidation) {
  PolicySearchConfig c;
  c.policy_hidden = {32, 32};
  c.max_kl = 0.02;
  const PolicySearchConfig back = PolicySearchConfig::FromJson(c.ToJson(), "t");
  EXPECT_EQ(back.ToJson(), c.ToJson());
  EXPECT_EQ(c.ToJson()["algo"], "trpo");  // enums travel by name
  EXPECT_EQ(c.ToJson()["precision"], "float32");  // the default since float32 matched float64 on Figures 1a and 1b
  // typed overrides, from the user's key=value text as the CLI makes them
  ConfigOverrides<PolicySearchConfig>::FromAssignments({"horizon_k=20", "tail=critic", "gae_lambda=1.0",
                                                        "precision=float64"},
                                                       "--set")
      .ApplyTo(&c, "t");
  EXPECT_EQ(c.horizon_k, 20);
  EXPECT_EQ(c.tail, Tail::kCritic);
  EXPECT_EQ(c.gae_lambda, 1.0);
  EXPECT_EQ(c.precision, nn::Precision::kFloat64);
  auto message = [&](const std::vector<std::string>& sets) {
    try {
      ConfigOverrides<PolicySearchConfig>::FromAssignments(sets, "--set");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({"no_such_key=1"}), ::testing::HasSubstr("unknown key 'no_such_key'"));
  EXPECT_THAT(message({"max_kl=\"big\""}), ::testing::HasSubstr("'max_kl' has the wrong type"));
  EXPECT_THAT(message({"max_kl=-1"}), ::testing::HasSubstr("key 'max_kl' must be > 0, got -1"));
  EXPECT_THAT(message({"precision=float16"}),
              ::testing::HasSubstr("precision must be 'float64' or 'float32', got 'float16'"));
  EXPECT_THAT(message({"algo=sarsa"}), ::testing::HasSubstr("'trpo', 'thor' or 'aggrevated'"));
  EXPECT_THAT(message({"policy_hidden=[64,0]"}), ::testing::HasSubstr("policy_hidden' must be >= 1"));
  EXPECT_THAT(message({"discount=1.5"}), ::testing::HasSubstr("discount' must be in [0, 1], got 1.5"));
  EXPECT_THAT(message({"critic_mix=0"}), ::testing::HasSubstr("critic_mix' must be in (0, 1], got 0"));
  EXPECT_THAT(message({"critic_output_scale=-1"}), ::testing::HasSubstr("critic_output_scale' must be >= 0, got -1"));
  // the key list comes from the same table as ToJson
  std::vector<std::string> keys;
  const Json as_json = c.ToJson();
  for (auto it = as_json.begin(); it != as_json.end(); ++it) keys.push_back(it.key());
  std::vector<std::string> table = ConfigKeys<PolicySearchConfig>();
  std::sort(table.begin(), table.end());
  EXPECT_EQ(keys, table);
  EXPECT_EQ(table.size(), 29u);
  // the schedule's keys are not the learner's
  for (const std::string& key : ConfigKeys<RunSchedule>()) {
    EXPECT_TRUE(IsScheduleKey(key)) << key;
    EXPECT_EQ(std::count(table.begin(), table.end(), key), 0) << key;
  }
  EXPECT_EQ(ConfigKeys<RunSchedule>().size(), 5u);
  EXPECT_FALSE(IsScheduleKey("max_kl"));

  std::string error;
  PolicySearchConfig bad;
  bad.max_kl = -1;
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_EQ(error, "max_kl must be > 0, got -1.0");
}

// The rules between the algo and its oracle are the search's: the oracle goes beside the config.
TEST(PolicySearchConfigTest, TheAlgoDecidesWhetherAnOracleIsTaken) {
  PolicySearchConfig c = SmallConfig();
  c.iterations = 1;
  c.algo = Algo::kAggrevated;
  try {
    PolicySearch(c, BuiltinEnvFactory(c), nullptr);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("algo 'aggrevated' needs an oracle"));
  }
  c.algo = Algo::kTrpo;
  HandOracle oracle;
  try {
    PolicySearch(c, BuiltinEnvFactory(c), RunOracle::Object(&oracle, "hand-made"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'trpo' takes no oracle"));
  }
}

// Run files of every version keep the oracle's path under "oracle", beside the config's keys: it is read
// as the oracle's file, not as a config key.
TEST(PolicySearchConfigTest, ARunFilesOracleKeyIsTheOraclesFile) {
  const std::string committed_path =
      std::string(THOR_SOURCE_DIR) + "/docs/results/fig1b-quick/sweep/runs/SR-CartPole__thor__k10__s0/config.json";
  const RunConfigFile committed = ReadRunConfigFile(committed_path);
  EXPECT_EQ(committed.oracle_file, "docs/results/fig1b-quick/oracle/oracle.json");
  EXPECT_EQ(committed.oracle_object, "");
  EXPECT_EQ(committed.config.env, "SR-CartPole");
  EXPECT_EQ(committed.config.horizon_k, 10);
  // written back in the same form
  const Json again = RunConfigJson(committed.config, committed.oracle_file);
  EXPECT_EQ(again["oracle"], committed.oracle_file);
  EXPECT_EQ(RunConfigFromJson(again, "again").config.ToJson(), committed.config.ToJson());
  EXPECT_EQ(RunConfigFromJson(Json{{"env", "Acrobot-v1"}}, "plain").oracle_file, "");
  try {
    RunConfigFromJson(Json{{"oracle", 3}}, "bad.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("bad.json"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("oracle"));
  }
  // a run directory's run shaped by an oracle object: its label, from the provenance
  const std::string dir = testing::MakeTempDir("thor_run_file_");
  WriteFileAtomic(dir + "/config.json", Json{{"commit", "abc"},
                                             {"oracle_object", "walk-right"},
                                             {"config", RunConfigJson(PolicySearchConfig(), "")}}
                                            .dump());
  EXPECT_EQ(ReadRunConfigFile(dir + "/config.json").oracle_object, "walk-right");
}

TEST(PolicySearchConfigTest, ResolveMakesHorizonAndKExplicit) {
  PolicySearchConfig c;  // CartPole-v1, H = 500
  PolicySearchConfig r = ResolveBuiltin(c);
  EXPECT_EQ(r.horizon, 500);
  EXPECT_EQ(r.horizon_k, 500);
  EXPECT_EQ(RunName(r), "CartPole-v1__trpo__kH__s0");
  EXPECT_EQ(ResolveBuiltin(r).ToJson(), r.ToJson());  // resolving twice changes nothing
  c.algo = Algo::kThor;
  c.horizon = 200;
  c.horizon_k = 50;
  c.seed = 7;
  r = ResolveBuiltin(c);
  EXPECT_EQ(r.horizon, 200);
  EXPECT_EQ(r.horizon_k, 50);
  EXPECT_EQ(RunName(r), "CartPole-v1__thor__k50__s7");
  c.horizon_k = 999;  // k >= H: no truncation, spelt H
  EXPECT_EQ(ResolveBuiltin(c).horizon_k, 200);
  EXPECT_EQ(RunName(ResolveBuiltin(c)), "CartPole-v1__thor__kH__s7");
  c.algo = Algo::kAggrevated;
  c.horizon_k = 0;
  EXPECT_EQ(ResolveBuiltin(c).horizon_k, 1);
  c.horizon_k = 5;  // AggreVaTeD is k = 1
  EXPECT_THROW(ResolveBuiltin(c), Error);
  c.algo = Algo::kTrpo;
  c.horizon_k = 10;  // TRPO-GAE is k >= H
  EXPECT_THROW(ResolveBuiltin(c), Error);
  c.env = "NoSuchEnv-v0";
  try {
    ResolveBuiltin(c);
    ADD_FAILURE() << "an unknown task was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("NoSuchEnv-v0"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CartPole-v1"));  // the known ids
  }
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
  for (const std::string flag : {"--iters 0", "--batch -5", "--seed -1", "--k -2", "--k 0", "--num-envs 0"}) {
    r = testing::RunCli("train --env CartPole-v1 " + flag + " --out " + dir + "4");
    EXPECT_NE(r.exit_code, 0) << flag;
    EXPECT_THAT(r.err, ::testing::HasSubstr(flag.substr(0, flag.find(' ')))) << flag;
    EXPECT_FALSE(std::filesystem::exists(dir + "4")) << flag;
  }
}

// `thor train --config RUN/config.json` takes the config.json a run wrote and repeats the run bit for bit.
TEST(TrainCliTest, ConfigJsonOfARunReproducesIt) {
  const std::string root = testing::MakeTempDir("thor_cli_");
  testing::CliResult r = testing::RunCli("train --env CartPole-v1 --algo thor --k 7 --iters 2 --batch 300 --hidden 8,8 "
                                         "--seed 5 --out " + root + "/a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json config = ReadJsonFile(root + "/a/config.json");
  EXPECT_EQ(config["config"]["horizon"], 500);  // resolved
  EXPECT_EQ(config["config"]["horizon_k"], 7);
  EXPECT_EQ(config["config"]["algo"], "thor");
  EXPECT_TRUE(config.contains("command_line"));
  r = testing::RunCli("train --config " + root + "/a/config.json --out " + root + "/b");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ProgressWithoutTime(root + "/b"), ProgressWithoutTime(root + "/a"));
  EXPECT_EQ(ReadJsonFile(root + "/b/config.json")["config"], config["config"]);
  // a typo in a plain config file is refused, naming the file and the key
  WriteFileAtomic(root + "/bad.json", R"({"env": "CartPole-v1", "max_kll": 0.01})");
  r = testing::RunCli("train --config " + root + "/bad.json --out " + root + "/c");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr(root + "/bad.json: unknown key 'max_kll'"));
}

}  // namespace
}  // namespace thor::algos
