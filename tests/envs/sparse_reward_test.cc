// SR-CartPole (docs/tasks.md §10): CartPole-v1 dynamics, horizon 200, reward +1 only on the step that
// reaches the horizon without failure.
#include "thor/envs/sparse_reward.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thor/envs/cartpole.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

Vec Action(int a) {
  Vec v(1);
  v[0] = a;
  return v;
}

// A feedback policy that keeps CartPole up for hundreds of steps from near rest.
int Balance(const Vec& obs) { return obs[2] + 0.5 * obs[3] + 0.01 * obs[1] > 0 ? 1 : 0; }

struct EpisodeResult {
  double ret = 0.0;
  int steps = 0;
  bool terminated = false;
  bool truncated = false;
  int rewarded_step = -1;
};

EpisodeResult RunEpisode(Env& env, uint64_t seed, bool balance) {
  Vec obs(env.obs_dim());
  env.Reset(seed, obs);
  EpisodeResult out;
  while (true) {
    const StepResult r = env.Step(Action(balance ? Balance(obs) : 1), obs);
    ++out.steps;
    out.ret += r.reward;
    if (r.reward != 0.0) out.rewarded_step = out.steps;
    if (r.terminated || r.truncated) {
      out.terminated = r.terminated;
      out.truncated = r.truncated;
      return out;
    }
  }
}

TEST(SparseRewardTest, Spec) {
  std::unique_ptr<Env> env = MakeEnv("SR-CartPole");
  EXPECT_EQ(env->horizon(), 200);
  EXPECT_EQ(env->spec().dense_twin, "CartPole-v1");
  EXPECT_TRUE(std::isnan(env->spec().reward_threshold));
  EXPECT_EQ(env->observation_space().ToString(), MakeEnv("CartPole-v1")->observation_space().ToString());
  EXPECT_EQ(env->action_space().n, 2);
}

TEST(SparseRewardTest, SuccessPaysOneOnTheLastStep) {
  std::unique_ptr<Env> env = MakeEnv("SR-CartPole");
  const EpisodeResult r = RunEpisode(*env, /*seed=*/4, /*balance=*/true);
  EXPECT_EQ(r.steps, 200);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.ret, 1.0);
  EXPECT_EQ(r.rewarded_step, 200);
  // the dense reward of the step is reported in info
  bool found = false;
  for (const auto& [key, value] : env->info()) {
    if (key == "dense_reward") {
      found = true;
      EXPECT_EQ(value, 1.0);
    }
  }
  EXPECT_TRUE(found);
}

TEST(SparseRewardTest, FailureEarnsNothing) {
  std::unique_ptr<Env> env = MakeEnv("SR-CartPole");
  const EpisodeResult r = RunEpisode(*env, /*seed=*/4, /*balance=*/false);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(r.steps, 30);
  EXPECT_EQ(r.ret, 0.0);
}

// Failing on the very step that reaches H is a failure; reaching H one step earlier a success.
TEST(SparseRewardTest, FailureOnTheLastStepIsNoSuccess) {
  // from rest, always pushing right, CartPole terminates on step 9 (golden data)
  for (int horizon : {8, 9}) {
    std::unique_ptr<Env> env = MakeEnv("SR-CartPole", EnvOptions{.horizon = horizon});
    Vec obs(4);
    env->Reset(/*seed=*/0, obs);
    env->SetState(Vec::Zero(4));
    StepResult r;
    double ret = 0.0;
    for (int t = 0; t < horizon; ++t) {
      r = env->Step(Action(1), obs);
      ret += r.reward;
    }
    EXPECT_TRUE(r.truncated);
    EXPECT_EQ(r.terminated, horizon == 9);
    EXPECT_EQ(ret, horizon == 9 ? 0.0 : 1.0);
  }
}

TEST(SparseRewardTest, SameDynamicsAndStartStatesAsTheDenseTwin) {
  std::unique_ptr<Env> sparse = MakeEnv("SR-CartPole");
  std::unique_ptr<Env> dense = MakeEnv("CartPole-v1");
  Vec a(4), b(4);
  sparse->Reset(/*seed=*/17, a);
  dense->Reset(/*seed=*/17, b);
  EXPECT_EQ(a, b);
  for (int t = 0; t < 40; ++t) {
    const StepResult rs = sparse->Step(Action(t % 3 == 0), a);
    const StepResult rd = dense->Step(Action(t % 3 == 0), b);
    ASSERT_EQ(a, b);
    ASSERT_EQ(rs.terminated, rd.terminated);
    ASSERT_EQ(sparse->GetState(), dense->GetState());
    if (rs.terminated) break;
  }
}

TEST(SparseRewardTest, HorizonOverrideMovesTheReward) {
  std::unique_ptr<Env> env = MakeEnv("SR-CartPole", EnvOptions{.horizon = 50});
  const EpisodeResult r = RunEpisode(*env, /*seed=*/2, /*balance=*/true);
  EXPECT_EQ(r.steps, 50);
  EXPECT_EQ(r.ret, 1.0);
  EXPECT_EQ(r.rewarded_step, 50);
}

}  // namespace
}  // namespace thor::envs
