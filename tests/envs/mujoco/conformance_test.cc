// Env conformance for every MuJoCo task id through the generic Env API and the registry: shapes, bounds,
// finite rewards, the time limit, state round trip, same seed -> equal, other seed -> different; and the
// sparse-reward variants.
#include <gtest/gtest.h>

#include <cmath>

#include "mujoco_test_util.h"
#include "thor/core/error.h"
#include "thor/envs/sparse_reward.h"

namespace thor::envs {
namespace {

using testing::MujocoRegistry;
using testing::RandomAction;

class MujocoConformanceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MujocoConformanceTest, SpaceShapesAndBounds) {
  std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam());
  EXPECT_EQ(env->id(), GetParam());
  EXPECT_EQ(env->horizon(), 1000);
  EXPECT_FALSE(env->action_space().is_discrete());
  EXPECT_EQ(env->observation_space().low.size(), env->obs_dim());
  for (int i = 0; i < env->act_dim(); ++i) {
    EXPECT_LT(env->action_space().low[i], 0.0);
    EXPECT_EQ(env->action_space().low[i], -env->action_space().high[i]);
  }
  EXPECT_EQ(static_cast<int>(env->state_names().size()), env->state_dim());
  Vec obs = Vec::Constant(env->obs_dim(), std::nan(""));
  env->Reset(0, obs);
  EXPECT_TRUE(obs.allFinite());
  EXPECT_TRUE(env->observation_space().Contains(obs));
}

TEST_P(MujocoConformanceTest, TimeLimitFiniteRewardsAndAutoReset) {
  std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam(), {/*horizon=*/25});
  ASSERT_EQ(env->horizon(), 25);
  Vec obs(env->obs_dim());
  env->Reset(1, obs);
  Rng rng(2);
  int episodes = 0;
  for (int t = 0; t < 200; ++t) {
    const StepResult r = env->Step(RandomAction(*env, rng), obs);
    EXPECT_TRUE(std::isfinite(r.reward));
    EXPECT_TRUE(obs.allFinite());
    EXPECT_EQ(r.truncated, env->elapsed_steps() >= 25);
    for (const auto& [key, value] : env->info()) EXPECT_TRUE(std::isfinite(value)) << key;
    if (r.terminated || r.truncated) {
      ++episodes;
      env->Reset(obs);
      EXPECT_EQ(env->elapsed_steps(), 0);
    }
  }
  EXPECT_GE(episodes, 8);
}

TEST_P(MujocoConformanceTest, StateRoundTrip) {
  std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam());
  Vec obs(env->obs_dim()), obs2(env->obs_dim());
  env->Reset(5, obs);
  Rng rng(6);
  for (int t = 0; t < 5; ++t) env->StepRaw(RandomAction(*env, rng), obs);
  const Vec state = env->GetState();
  ASSERT_EQ(state.size(), env->state_dim());
  env->SetState(state);
  EXPECT_EQ(env->GetState(), state);
  // a second copy set to the same state continues identically
  std::unique_ptr<Env> other = MujocoRegistry().Make(GetParam());
  other->SetState(state);
  env->SetState(state);
  for (int t = 0; t < 10; ++t) {
    const Vec action = RandomAction(*env, rng);
    const StepResult a = env->StepRaw(action, obs), b = other->StepRaw(action, obs2);
    ASSERT_EQ(obs, obs2) << t;
    ASSERT_EQ(a.reward, b.reward) << t;
  }
}

// A step of a trajectory, everything the caller sees of it.
struct Seen {
  Vec obs;
  StepResult result;
};

TEST_P(MujocoConformanceTest, RestoreThenStepIsTheTrajectorysContinuationBitForBit) {
  // a trajectory with the time limit inside it, so that truncation and a sparse task's reward at H
  // are part of what the restored copy must reproduce; small actions keep the pendulums up longer
  constexpr int kHorizon = 120, kAt = 70;
  std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam());
  env->set_horizon(kHorizon);
  Vec obs(env->obs_dim());
  env->Reset(21, obs);
  Rng rng(22);
  std::vector<Vec> actions;
  for (int t = 0; t < kHorizon; ++t) actions.push_back(0.2 * RandomAction(*env, rng));
  Vec full_state;
  std::vector<Seen> original;
  for (int t = 0; t < kHorizon; ++t) {
    if (t == kAt) full_state = env->GetFullState();
    const StepResult r = env->Step(actions[size_t(t)], obs);
    if (t >= kAt) original.push_back({obs, r});
  }
  ASSERT_EQ(full_state.size(), env->full_state_dim());
  ASSERT_TRUE(original.back().result.truncated);

  // another copy with a history of its own (time, warm start), restored at step kAt
  std::unique_ptr<Env> restored = MujocoRegistry().Make(GetParam());
  restored->set_horizon(kHorizon);
  Vec obs2(restored->obs_dim());
  restored->Reset(99, obs2);
  for (int t = 0; t < 30; ++t) restored->Step(RandomAction(*restored, rng), obs2);
  restored->Restore(full_state, kAt);
  EXPECT_EQ(restored->elapsed_steps(), kAt);
  EXPECT_EQ(restored->GetFullState(), full_state);
  for (int t = kAt; t < kHorizon; ++t) {
    const StepResult r = restored->Step(actions[size_t(t)], obs2);
    const Seen& want = original[size_t(t - kAt)];
    ASSERT_EQ(obs2, want.obs) << "step " << t;
    ASSERT_EQ(r.reward, want.result.reward) << "step " << t;
    ASSERT_EQ(r.terminated, want.result.terminated) << "step " << t;
    ASSERT_EQ(r.truncated, want.result.truncated) << "step " << t;
  }
}

TEST_P(MujocoConformanceTest, RestoreRefusesAWrongLengthOrStepCount) {
  std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam());
  Vec obs(env->obs_dim());
  env->Reset(1, obs);
  const Vec full_state = env->GetFullState();
  EXPECT_THROW(env->Restore(full_state.head(full_state.size() - 1), 0), Error);
  EXPECT_THROW(env->Restore(full_state, -1), Error);
  EXPECT_THROW(env->Restore(full_state, env->horizon()), Error);
  env->Restore(full_state, env->horizon() - 1);
  EXPECT_EQ(env->elapsed_steps(), env->horizon() - 1);
}

TEST_P(MujocoConformanceTest, SameSeedEqualOtherSeedDifferent) {
  auto rollout = [&](uint64_t seed) {
    std::unique_ptr<Env> env = MujocoRegistry().Make(GetParam());
    Vec obs(env->obs_dim());
    env->Reset(seed, obs);
    Vec trace = obs;
    Rng rng(100);
    for (int t = 0; t < 30; ++t) {
      const StepResult r = env->Step(RandomAction(*env, rng), obs);
      trace = testing::Concat(trace, obs);
      trace = testing::Concat(trace, Vec::Constant(1, r.reward));
      if (r.terminated) env->Reset(obs);
    }
    return trace;
  };
  const Vec a = rollout(7), b = rollout(7), c = rollout(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.head(a.size() / 30), c.head(c.size() / 30));
}

INSTANTIATE_TEST_SUITE_P(AllTasks, MujocoConformanceTest, ::testing::ValuesIn(testing::MujocoIds()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

TEST(MujocoRegistryTest, SpecsAndTheBuiltinList) {
  const Registry& registry = MujocoRegistry();
  EXPECT_EQ(registry.Ids(), testing::MujocoIds());
  EXPECT_EQ(registry.Spec("Hopper-v4").reward_threshold, 3800.0);
  EXPECT_EQ(registry.Spec("Swimmer-v5").reward_threshold, 360.0);
  EXPECT_EQ(registry.Spec("InvertedPendulum-v5").reward_threshold, 950.0);
  EXPECT_EQ(registry.Spec("InvertedDoublePendulum-v4").reward_threshold, 9100.0);
  EXPECT_EQ(registry.Spec("SR-InvertedPendulum").dense_twin, "InvertedPendulum-v4");
  EXPECT_EQ(registry.Spec("SR-InvertedDoublePendulum").dense_twin, "InvertedDoublePendulum-v4");
  EXPECT_EQ(registry.Spec("SR-InvertedDoublePendulum").max_episode_steps, 1000);
  // the built-in registry holds them as well
  EXPECT_TRUE(BuiltinRegistry().Contains("Hopper-v5"));
  EXPECT_EQ(MakeEnv("SR-InvertedPendulum")->obs_dim(), 4);
}

TEST(SparseMujocoTest, RewardOnlyOnReachingTheHorizonWithoutFailure) {
  for (const char* id : {"SR-InvertedPendulum", "SR-InvertedDoublePendulum"}) {
    std::unique_ptr<Env> env = MujocoRegistry().Make(id, {/*horizon=*/5});
    std::unique_ptr<Env> dense = MujocoRegistry().Make(MujocoRegistry().Spec(id).dense_twin, {/*horizon=*/5});
    Vec obs(env->obs_dim()), dense_obs(env->obs_dim());
    env->Reset(3, obs);
    dense->Reset(3, dense_obs);
    EXPECT_EQ(obs, dense_obs);  // same start state from the same seed
    const Vec zero = Vec::Zero(env->act_dim());
    double total = 0.0;
    for (int t = 0; t < 5; ++t) {
      const StepResult r = env->Step(zero, obs);
      const StepResult d = dense->Step(zero, dense_obs);
      EXPECT_EQ(obs, dense_obs);
      EXPECT_EQ(r.reward, t == 4 ? 1.0 : 0.0) << id << " step " << t;
      EXPECT_EQ(testing::InfoValue(env->info(), "dense_reward"), d.reward);
      total += r.reward;
    }
    EXPECT_EQ(total, 1.0);
    // a failing start: terminated before H, return 0
    env->Reset(3, obs);
    const int dim = env->state_dim() / 2;
    Vec state = Vec::Zero(env->state_dim());
    state[1] = 1.2;       // the (first) pole far from upright
    state[dim + 1] = 2.0;  // and falling
    env->SetState(state);
    const StepResult r = env->Step(zero, obs);
    EXPECT_TRUE(r.terminated) << id;
    EXPECT_EQ(r.reward, 0.0);
  }
}

}  // namespace
}  // namespace thor::envs
