// Env API semantics shared by every task: registry, spaces, time limit, seeding, state round trip.
#include "thor/envs/env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/error.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

Vec Action(int a) {
  Vec v(1);
  v[0] = a;
  return v;
}

// A fixed pseudo-random action for step t of a run (no policy, no RNG shared with the env): an index
// for a discrete space, a point inside the bounds for a box.
Vec ActionAt(const Env& env, int t) {
  const Space& space = env.action_space();
  if (space.is_discrete()) return Action((t * 7 + t / 3) % space.n);
  Vec a(space.dim());
  for (int i = 0; i < space.dim(); ++i) {
    const double u = std::fmod(0.618033988749895 * (t * space.dim() + i + 1), 1.0);
    a[i] = space.low[i] + u * (space.high[i] - space.low[i]);
  }
  return a;
}

TEST(RegistryTest, ListsTheClassicTasks) {
  const std::vector<std::string> ids = BuiltinRegistry().Ids();
  ASSERT_GE(ids.size(), 5u);
  EXPECT_THAT(std::vector<std::string>(ids.begin(), ids.begin() + 5),
              ElementsAre("CartPole-v1", "CartPole-v0", "MountainCar-v0", "Acrobot-v1", "SR-CartPole"));
  EXPECT_EQ(FindSpec("CartPole-v1").max_episode_steps, 500);
  EXPECT_EQ(FindSpec("CartPole-v1").reward_threshold, 475.0);
  EXPECT_EQ(FindSpec("CartPole-v0").max_episode_steps, 200);
  EXPECT_EQ(FindSpec("CartPole-v0").reward_threshold, 195.0);
  EXPECT_EQ(FindSpec("MountainCar-v0").max_episode_steps, 200);
  EXPECT_EQ(FindSpec("MountainCar-v0").reward_threshold, -110.0);
  EXPECT_EQ(FindSpec("Acrobot-v1").max_episode_steps, 500);
  EXPECT_EQ(FindSpec("Acrobot-v1").reward_threshold, -100.0);
  EXPECT_EQ(FindSpec("SR-CartPole").max_episode_steps, 200);
  EXPECT_EQ(FindSpec("SR-CartPole").dense_twin, "CartPole-v1");
}

TEST(RegistryTest, UnknownIdAndBadHorizonAreErrors) {
  try {
    MakeEnv("CartPole-v9");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CartPole-v9"));
    EXPECT_THAT(e.what(), HasSubstr("CartPole-v1"));  // lists the known ids
  }
  EXPECT_THROW(MakeEnv("Acrobot-v1", EnvOptions{.horizon = -3}), Error);
}

// Conformance of every registered task: shapes, bounds, finite rewards in the declared range (and
// on the horizon's step only, where the task says so).
TEST(EnvConformanceTest, EveryTask) {
  for (const std::string& id : BuiltinRegistry().Ids()) {
    SCOPED_TRACE(id);
    std::unique_ptr<Env> env = MakeEnv(id);
    const EnvSpec& spec = env->spec();
    EXPECT_EQ(env->horizon(), spec.max_episode_steps);
    EXPECT_FALSE(spec.reference.empty());
    EXPECT_FALSE(spec.reward_summary.empty());
    EXPECT_EQ(static_cast<int>(env->state_names().size()), env->state_dim());
    Vec obs(env->obs_dim());
    env->Reset(/*seed=*/3, obs);
    EXPECT_TRUE(env->observation_space().Contains(obs));
    EXPECT_EQ(env->GetState().size(), env->state_dim());
    for (int t = 0; t < 300; ++t) {
      const StepResult r = env->Step(ActionAt(*env, t), obs);
      ASSERT_TRUE(std::isfinite(r.reward));
      ASSERT_GE(r.reward, spec.reward_min);
      ASSERT_LE(r.reward, spec.reward_max);
      if (spec.reward_at_horizon_only && !r.truncated) {
        ASSERT_EQ(r.reward, 0.0);
      }
      ASSERT_TRUE(obs.allFinite());
      if (r.terminated || r.truncated) env->Reset(obs);
    }
  }
}

// TimeLimit: truncated once the step count reaches H, whether or not the step also terminates.
TEST(TimeLimitTest, TruncatesAtTheHorizon) {
  std::unique_ptr<Env> env = MakeEnv("MountainCar-v0");  // never reaches the goal without pushing
  Vec obs(2);
  env->Reset(/*seed=*/0, obs);
  for (int t = 1; t < 200; ++t) {
    const StepResult r = env->Step(Action(1), obs);
    ASSERT_FALSE(r.truncated) << t;
    ASSERT_FALSE(r.terminated);
    ASSERT_EQ(env->elapsed_steps(), t);
  }
  EXPECT_TRUE(env->Step(Action(1), obs).truncated);
  // stepping on keeps reporting truncation, as TimeLimit does; reset starts the count again
  EXPECT_TRUE(env->Step(Action(1), obs).truncated);
  env->Reset(obs);
  EXPECT_EQ(env->elapsed_steps(), 0);
  EXPECT_FALSE(env->Step(Action(1), obs).truncated);
}

TEST(TimeLimitTest, OverrideAndSameStepTermination) {
  // CartPole from rest, always pushing right, terminates on step 9 (golden data)
  std::unique_ptr<Env> env = MakeEnv("CartPole-v1", EnvOptions{.horizon = 9});
  EXPECT_EQ(env->horizon(), 9);
  Vec obs(4);
  env->Reset(/*seed=*/0, obs);
  env->SetState(Vec::Zero(4));
  for (int t = 1; t < 9; ++t) ASSERT_FALSE(env->Step(Action(1), obs).truncated);
  const StepResult last = env->Step(Action(1), obs);
  EXPECT_TRUE(last.terminated);
  EXPECT_TRUE(last.truncated);
  EXPECT_EQ(last.reward, 1.0);

  env->set_horizon(3);
  env->Reset(obs);
  env->Step(Action(0), obs);
  env->Step(Action(1), obs);
  EXPECT_TRUE(env->Step(Action(0), obs).truncated);
  EXPECT_THROW(env->set_horizon(0), Error);
}

TEST(TimeLimitTest, StepRawIgnoresTheLimit) {
  std::unique_ptr<Env> env = MakeEnv("MountainCar-v0", EnvOptions{.horizon = 2});
  Vec obs(2);
  env->Reset(/*seed=*/0, obs);
  for (int t = 0; t < 5; ++t) EXPECT_FALSE(env->StepRaw(Action(1), obs).truncated);
  EXPECT_EQ(env->elapsed_steps(), 0);
}

// Observations of one episode with fixed actions.
std::vector<Vec> Episode(Env& env, uint64_t seed, int steps) {
  std::vector<Vec> out;
  Vec obs(env.obs_dim());
  env.Reset(seed, obs);
  out.push_back(obs);
  for (int t = 0; t < steps; ++t) {
    env.StepRaw(ActionAt(env, t), obs);
    out.push_back(obs);
  }
  return out;
}

TEST(SeedingTest, SameSeedSameEpisodeOtherSeedOther) {
  for (const std::string& id : BuiltinRegistry().Ids()) {
    SCOPED_TRACE(id);
    std::unique_ptr<Env> a = MakeEnv(id), b = MakeEnv(id);
    EXPECT_EQ(Episode(*a, 11, 30), Episode(*b, 11, 30));
    EXPECT_NE(Episode(*a, 11, 30)[0], Episode(*b, 12, 30)[0]);
    // reset without a seed continues the stream: a new start state, reproducible from the seed
    Vec o1(a->obs_dim()), o2(a->obs_dim()), o3(a->obs_dim());
    a->Reset(5, o1);
    a->Reset(o2);
    EXPECT_NE(o1, o2);
    b->Reset(5, o3);
    b->Reset(o3);
    EXPECT_EQ(o2, o3);
  }
}

TEST(StateTest, GetSetRoundTripReplaysExactly) {
  for (const std::string& id : BuiltinRegistry().Ids()) {
    SCOPED_TRACE(id);
    std::unique_ptr<Env> env = MakeEnv(id);
    Vec obs(env->obs_dim()), obs2(env->obs_dim());
    env->Reset(/*seed=*/21, obs);
    for (int t = 0; t < 7; ++t) env->StepRaw(ActionAt(*env, t), obs);
    const Vec saved = env->GetState();
    const Vec saved_obs = obs;
    // (CartPole's count of steps past termination is not part of the state, as in Gymnasium,
    // so the rewards after a termination may differ; the dynamics and flags may not)
    std::vector<Vec> states;
    std::vector<bool> terminated;
    for (int t = 0; t < 20; ++t) {
      terminated.push_back(env->StepRaw(ActionAt(*env, t), obs).terminated);
      states.push_back(env->GetState());
    }
    // into a fresh copy: same observation and the same continuation
    std::unique_ptr<Env> copy = MakeEnv(id);
    copy->Reset(/*seed=*/99, obs2);
    copy->SetState(saved);
    EXPECT_EQ(copy->GetState(), saved);
    copy->Observe(obs2);
    EXPECT_EQ(obs2, saved_obs);
    for (int t = 0; t < 20; ++t) {
      ASSERT_EQ(copy->StepRaw(ActionAt(*copy, t), obs2).terminated, terminated[t]);
      ASSERT_EQ(copy->GetState(), states[t]);
    }
  }
}

TEST(StateTest, RestoreSetsTheStepCountSoTheTimeLimitFallsWhereItWould) {
  constexpr int kHorizon = 30, kAt = 12;
  for (const std::string& id : BuiltinRegistry().Ids()) {
    SCOPED_TRACE(id);
    std::unique_ptr<Env> env = MakeEnv(id, EnvOptions{kHorizon});
    Vec obs(env->obs_dim()), obs2(env->obs_dim());
    env->Reset(/*seed=*/21, obs);
    Vec full_state;
    std::vector<Vec> observations;
    std::vector<StepResult> results;
    for (int t = 0; t < kHorizon; ++t) {
      if (t == kAt) full_state = env->GetFullState();
      const StepResult r = env->Step(ActionAt(*env, t), obs);
      if (t >= kAt) {
        observations.push_back(obs);
        results.push_back(r);
      }
    }
    std::unique_ptr<Env> copy = MakeEnv(id, EnvOptions{kHorizon});
    copy->Reset(/*seed=*/99, obs2);
    copy->Restore(full_state, kAt);
    // up to the first termination (CartPole's rewards after one depend on a count outside the state)
    for (int t = kAt; t < kHorizon; ++t) {
      const StepResult r = copy->Step(ActionAt(*copy, t), obs2);
      const StepResult& want = results[size_t(t - kAt)];
      ASSERT_EQ(obs2, observations[size_t(t - kAt)]) << "step " << t;
      ASSERT_EQ(r.reward, want.reward) << "step " << t;
      ASSERT_EQ(r.terminated, want.terminated) << "step " << t;
      ASSERT_EQ(r.truncated, t + 1 == kHorizon) << "step " << t;
      if (r.terminated) break;
    }
    EXPECT_THROW(copy->Restore(full_state, kHorizon), Error);
  }
}

TEST(SpaceTest, ContainsAndToString) {
  const Space d = Space::Discrete(3);
  EXPECT_TRUE(d.Contains(Action(2)));
  EXPECT_FALSE(d.Contains(Action(3)));
  EXPECT_FALSE(d.Contains(Action(-1)));
  Vec half(1);
  half[0] = 0.5;
  EXPECT_FALSE(d.Contains(half));
  EXPECT_EQ(d.ToString(), "Discrete(3)");
  EXPECT_THAT(MakeEnv("MountainCar-v0")->observation_space().ToString(), HasSubstr("Box(2"));
}

}  // namespace
}  // namespace thor::envs
