#include "thor/algos/rollout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "thor/envs/registry.h"

namespace thor::algos {
namespace {

constexpr int kHorizon = 12;  // CartPole with a short time limit: episodes both terminate and truncate

envs::VectorEnv::Factory CartPoleFactory() {
  return [] { return envs::MakeEnv("CartPole-v1", envs::EnvOptions{kHorizon}); };
}

nn::Policy MakePolicy(uint64_t seed) {
  nn::Policy policy(nn::PolicyKind::kCategorical, /*obs_dim=*/4, /*action_size=*/2, {8}, nn::Activation::kTanh);
  Rng rng(seed);
  policy.Init(rng, /*output_scale=*/1.0);
  return policy;
}

// clip((x - mean) / (std + 1e-8)) with the two-pass mean and sample std (1 below two samples) of the
// columns 0..last of `raw`: the filter's output after it has seen exactly those columns.
Vec Standardised(const Mat& raw, Index last, double clip) {
  const Index count = last + 1;
  const Vec mean = raw.leftCols(count).rowwise().mean();
  Vec std = Vec::Ones(raw.rows());
  if (count >= 2) std = ((raw.leftCols(count).colwise() - mean).array().square().rowwise().sum() / double(count - 1)).sqrt();
  return ((raw.col(last) - mean).array() / (std.array() + 1e-8)).max(-clip).min(clip).matrix();
}

TEST(RolloutCollectorTest, FilterIsUpdatedWithAnObservationBeforeItIsApplied) {
  RolloutCollector collector(CartPoleFactory(), /*num_envs=*/1, /*num_threads=*/1, /*seed=*/3);
  const nn::Policy policy = MakePolicy(1);
  nn::ObsFilter filter(4, /*clip=*/1.5);
  Batch batch;
  collector.Collect(policy, &filter, /*filter_update=*/true, /*min_steps=*/100, /*iteration=*/0,
                    /*deterministic=*/false, &batch);
  ASSERT_GE(batch.num_steps(), 100);
  // one copy: the batch is the filter's update order, and the first filtered observation is exactly 0
  EXPECT_EQ(batch.obs.col(0), Vec::Zero(4));
  EXPECT_GT(batch.raw_obs.col(0).cwiseAbs().minCoeff(), 0.0);
  for (Index j = 0; j < batch.num_steps(); ++j) {
    const Vec expected = Standardised(batch.raw_obs, j, 1.5);
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(batch.obs(i, j), expected[i], 1e-9) << "column " << j << " row " << i;
  }
  EXPECT_EQ(filter.count(), batch.num_steps());
  // the clip (1.5 here) is reached on some columns, so it is exercised
  EXPECT_EQ(batch.obs.cwiseAbs().maxCoeff(), 1.5);
}

TEST(RolloutCollectorTest, AFrozenFilterIsAppliedAndLeftUnchanged) {
  RolloutCollector collector(CartPoleFactory(), /*num_envs=*/2, /*num_threads=*/1, /*seed=*/4);
  const nn::Policy policy = MakePolicy(2);
  nn::ObsFilter filter(4, /*clip=*/5.0);
  Vec mean(4), m2(4);
  mean << 0.01, -0.02, 0.03, 0.1;
  m2 << 0.5, 2.0, 0.02, 3.0;
  filter.SetState(/*count=*/11, mean, m2);
  Batch batch;
  collector.Collect(policy, &filter, /*filter_update=*/false, /*min_steps=*/60, /*iteration=*/0,
                    /*deterministic=*/false, &batch);
  EXPECT_EQ(filter.count(), 11);
  EXPECT_EQ(filter.mean(), mean);
  const Vec inv_std = ((m2 / 10.0).cwiseSqrt().array() + 1e-8).inverse();
  for (Index j = 0; j < batch.num_steps(); ++j) {
    const Vec expected = ((batch.raw_obs.col(j) - mean).array() * inv_std.array()).max(-5.0).min(5.0).matrix();
    ASSERT_EQ(batch.obs.col(j), expected) << "column " << j;
  }
  EXPECT_NE(batch.obs, batch.raw_obs);
}

TEST(RolloutCollectorTest, WholeEpisodesReplayStepByStep) {
  RolloutCollector collector(CartPoleFactory(), /*num_envs=*/3, /*num_threads=*/1, /*seed=*/5);
  EXPECT_EQ(collector.horizon(), kHorizon);
  const nn::Policy policy = MakePolicy(3);
  nn::ObsFilter filter(4);
  Batch batch;
  const Index min_steps = 150;
  collector.Collect(policy, &filter, /*filter_update=*/true, min_steps, /*iteration=*/2,
                    /*deterministic=*/false, &batch);
  ASSERT_GE(batch.num_steps(), min_steps);
  EXPECT_EQ(batch.env_steps, batch.num_steps());
  EXPECT_EQ(collector.last_forward_columns() % 3, 0);
  // the policy's stored distribution is the one it acted with on the filtered observations
  nn::PolicyWorkspace ws;
  policy.Forward(batch.obs, &ws);
  EXPECT_LT((ws.dist - batch.dist).cwiseAbs().maxCoeff(), 1e-12);
  // every path is a whole episode: t = 0, 1, ...; the replay of each step from the stored raw
  // observation (CartPole's observation is its state, rounded to float32) gives the next stored
  // observation and the reward, and the path ends exactly when the episode does
  std::unique_ptr<envs::Env> env = envs::MakeEnv("CartPole-v1", envs::EnvOptions{kHorizon});
  Vec obs(4);
  Index at = 0;
  int terminated = 0, truncated = 0;
  for (int p = 0; p < batch.num_paths(); ++p) {
    SCOPED_TRACE(::testing::Message() << "path " << p);
    ASSERT_EQ(batch.path_start[p], at);
    const Index len = batch.path_length[p];
    ASSERT_GE(len, 1);
    ASSERT_LE(len, kHorizon);
    double ret = 0;
    for (Index i = 0; i < len; ++i) {
      const Index j = at + i;
      ASSERT_EQ(batch.time_steps[j], i);
      env->SetState(batch.raw_obs.col(j));
      const envs::StepResult r = env->StepRaw(batch.actions.col(j), obs);
      ASSERT_EQ(r.reward, batch.rewards[j]);
      ret += batch.rewards[j];
      const bool last = i == len - 1;
      if (!last) {
        ASSERT_FALSE(r.terminated) << "step " << i;
        ASSERT_LT((obs - batch.raw_obs.col(j + 1)).cwiseAbs().maxCoeff(), 1e-5) << "step " << i;
      } else {
        ASSERT_EQ(r.terminated, batch.path_terminated[p] == 1);
        ASSERT_TRUE(r.terminated || len == kHorizon);
        (r.terminated ? terminated : truncated)++;
      }
    }
    EXPECT_EQ(batch.episode_returns[p], ret);
    at += len;
  }
  EXPECT_EQ(at, batch.num_steps());
  EXPECT_GT(terminated, 0);
  EXPECT_GT(truncated, 0);
}

TEST(RolloutCollectorTest, NewEpisodesStartOnlyWhileTheBatchIsShort) {
  // one copy: every episode but the last started below min_steps, and the last one ended at or past it
  RolloutCollector collector(CartPoleFactory(), /*num_envs=*/1, /*num_threads=*/1, /*seed=*/6);
  const nn::Policy policy = MakePolicy(4);
  nn::ObsFilter filter(4);
  Batch batch;
  const Index min_steps = 45;
  collector.Collect(policy, &filter, /*filter_update=*/true, min_steps, /*iteration=*/0,
                    /*deterministic=*/false, &batch);
  const int last = batch.num_paths() - 1;
  EXPECT_LT(batch.path_start[last], min_steps);
  EXPECT_GE(batch.path_start[last] + batch.path_length[last], min_steps);
}

TEST(RolloutCollectorTest, DeterministicModeActsWithTheModeAndSameSeedsRepeat) {
  const nn::Policy policy = MakePolicy(5);
  auto collect = [&](uint64_t seed, uint64_t iteration, bool deterministic) {
    RolloutCollector collector(CartPoleFactory(), /*num_envs=*/2, /*num_threads=*/1, seed);
    nn::ObsFilter filter(4);
    Batch batch;
    collector.Collect(policy, &filter, /*filter_update=*/true, /*min_steps=*/80, iteration, deterministic, &batch);
    return batch;
  };
  const Batch mode = collect(7, 0, true);
  Mat expected(1, mode.num_steps());
  policy.Mode(mode.dist, expected);
  EXPECT_EQ(mode.actions, expected);
  // sampling differs from the mode somewhere; the same seed and iteration repeat exactly, another
  // iteration resets the copies differently
  const Batch sampled = collect(7, 0, false);
  Mat sampled_mode(1, sampled.num_steps());
  policy.Mode(sampled.dist, sampled_mode);
  EXPECT_NE(sampled.actions, sampled_mode);
  const Batch again = collect(7, 0, false);
  EXPECT_EQ(again.raw_obs, sampled.raw_obs);
  EXPECT_EQ(again.actions, sampled.actions);
  EXPECT_EQ(again.rewards, sampled.rewards);
  EXPECT_NE(collect(7, 1, false).raw_obs.col(0), sampled.raw_obs.col(0));
}

}  // namespace
}  // namespace thor::algos
