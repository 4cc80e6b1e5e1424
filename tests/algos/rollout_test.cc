#include "thor/algos/rollout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "testing/thread_ranks.h"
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

// The filter acts during the rollout as it stood at its start, and learns the rollout's observations
// after it: a fresh filter (mean 0, std 1) only clips, and then holds the mean and the sample variance
// of every observation acted on, whichever copy saw it.
TEST(RolloutCollectorTest, TheFilterLearnsTheRolloutAfterIt) {
  for (int copies : {1, 3}) {
    SCOPED_TRACE(::testing::Message() << copies << " copies");
    RolloutCollector collector(CartPoleFactory(), copies, /*num_threads=*/2, /*seed=*/3);
    const nn::Policy policy = MakePolicy(1);
    nn::ObsFilter filter(4, /*clip=*/0.2);
    Batch batch;
    collector.Collect(policy, &filter, /*filter_update=*/true, /*min_steps=*/100, /*iteration=*/0,
                      /*deterministic=*/false, &batch);
    ASSERT_GE(batch.num_steps(), 100);
    EXPECT_EQ(batch.obs, batch.raw_obs.cwiseMax(-0.2).cwiseMin(0.2));
    EXPECT_EQ(batch.obs.cwiseAbs().maxCoeff(), 0.2) << "the clip is exercised";
    EXPECT_EQ(filter.count(), batch.num_steps());
    const Vec mean = batch.raw_obs.rowwise().mean();
    const Vec var = (batch.raw_obs.colwise() - mean).array().square().rowwise().sum() / double(batch.num_steps() - 1);
    EXPECT_LT((filter.mean() - mean).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((filter.Std().array().square() - var.array()).abs().maxCoeff(), 1e-12);
  }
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
  const Index min_steps = 600;
  collector.Collect(policy, &filter, /*filter_update=*/true, min_steps, /*iteration=*/2,
                    /*deterministic=*/false, &batch);
  ASSERT_GE(batch.num_steps(), min_steps);
  EXPECT_EQ(batch.env_steps, batch.num_steps());
  EXPECT_EQ(collector.last_forward_columns(), batch.num_steps());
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

// Every copy starts episodes only while its own steps are below its share of min_steps (45 over 4
// copies: 11, 11, 11, 12), and finishes the last one it started.
TEST(RolloutCollectorTest, NewEpisodesStartOnlyWhileTheCopysShareIsShort) {
  RolloutCollector collector(CartPoleFactory(), /*num_envs=*/4, /*num_threads=*/1, /*seed=*/6);
  const nn::Policy policy = MakePolicy(4);
  nn::ObsFilter filter(4);
  Rollout rollout;
  collector.Collect(policy, &filter, /*filter_update=*/true, /*min_steps=*/45, /*iteration=*/0,
                    /*deterministic=*/false, &rollout);
  ASSERT_EQ(rollout.copies.size(), 4u);
  Index steps = 0;
  int paths = 0;
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(::testing::Message() << "copy " << c);
    const Batch& b = rollout.copies[size_t(c)];
    const Index share = c < 3 ? 11 : 12;
    const int last = b.num_paths() - 1;
    ASSERT_GE(last, 0);
    EXPECT_LT(b.path_start[size_t(last)], share);
    EXPECT_EQ(b.path_start[size_t(last)] + b.path_length[size_t(last)], b.num_steps());
    EXPECT_GE(b.num_steps(), share);
    steps += b.num_steps();
    paths += b.num_paths();
  }
  EXPECT_EQ(rollout.num_steps, steps);
  EXPECT_EQ(rollout.num_paths, paths);
}

// A copy's episodes are a function of the seed, the iteration and its index alone: the same with 1 or
// 3 threads, among 2 copies or 4 (with the same share of the batch), and held by rank 1 of 2 ranks.
TEST(RolloutCollectorTest, ACopysEpisodesDependOnItsIndexAlone) {
  const nn::Policy policy = MakePolicy(6);
  auto collect = [&](int copies, int threads, Comm* comm) {
    nn::ObsFilter filter(4);
    Rollout rollout;
    CopySum split(comm != nullptr ? comm : &SerialComm(), copies, threads);
    RolloutCollector collector(CartPoleFactory(), &split, /*seed=*/9);
    collector.Collect(policy, &filter, /*filter_update=*/true, /*min_steps=*/40 * copies, /*iteration=*/3,
                      /*deterministic=*/false, &rollout);
    return rollout;
  };
  auto expect_same = [](const Batch& a, const Batch& b) {
    EXPECT_EQ(a.raw_obs, b.raw_obs);
    EXPECT_EQ(a.actions, b.actions);
    EXPECT_EQ(a.dist, b.dist);
    EXPECT_EQ(a.rewards, b.rewards);
    EXPECT_EQ(a.path_length, b.path_length);
  };
  const Rollout four = collect(4, 1, nullptr);
  const Rollout threaded = collect(4, 3, nullptr);
  for (int c = 0; c < 4; ++c) expect_same(four.copies[size_t(c)], threaded.copies[size_t(c)]);
  const Rollout two = collect(2, 1, nullptr);
  for (int c = 0; c < 2; ++c) expect_same(two.copies[size_t(c)], four.copies[size_t(c)]);
  EXPECT_NE(four.copies[0].raw_obs, four.copies[1].raw_obs);
  testing::RunOnThreadRanks(2, [&](Comm& comm) {
    const Rollout mine = collect(4, 1, &comm);
    ASSERT_EQ(mine.copies.size(), 2u);
    for (int c = 0; c < 2; ++c) expect_same(mine.copies[size_t(c)], four.copies[size_t(mine.first_copy + c)]);
    // the batch's totals on every rank
    EXPECT_EQ(mine.num_steps, four.num_steps);
    EXPECT_EQ(mine.num_paths, four.num_paths);
    EXPECT_EQ(mine.return_mean, four.return_mean);
    EXPECT_EQ(mine.return_std, four.return_std);
    EXPECT_EQ(mine.return_min, four.return_min);
    EXPECT_EQ(mine.return_max, four.return_max);
  });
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
