#include "envs/identity_env.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "thor/core/error.h"

namespace thor::testing {
namespace {

int Argmax(const Vec& obs) {
  Index i = 0;
  obs.maxCoeff(&i);
  return int(i);
}

TEST(IdentityEnvTest, SpacesAndOneHotCue) {
  IdentityEnv env(IdentityConfig{/*num_cues=*/3, /*horizon=*/10});
  EXPECT_EQ(env.horizon(), 10);
  EXPECT_TRUE(env.action_space().is_discrete());
  EXPECT_EQ(env.action_space().n, 3);
  EXPECT_EQ(env.obs_dim(), 3);
  Vec obs(3);
  for (int cue = 0; cue < 3; ++cue) {
    env.SetState(Vec::Constant(1, cue));
    env.Observe(obs);
    Vec expected = Vec::Zero(3);
    expected[cue] = 1.0;
    EXPECT_EQ(obs, expected);
    EXPECT_TRUE(env.observation_space().Contains(obs));
  }
}

TEST(IdentityEnvTest, RewardOneExactlyWhenTheActionNamesTheCue) {
  IdentityEnv env(IdentityConfig{/*num_cues=*/3, /*horizon=*/10});
  Vec obs(3);
  env.Reset(1, obs);
  for (int t = 0; t < 30; ++t) {
    const int cue = env.cue();
    for (int a = 0; a < 3; ++a) {
      env.SetState(Vec::Constant(1, cue));
      const envs::StepResult r = env.StepRaw(Vec::Constant(1, a), obs);
      EXPECT_EQ(r.reward, a == cue ? 1.0 : 0.0);
      EXPECT_FALSE(r.terminated);
    }
  }
}

TEST(IdentityEnvTest, OptimalPolicyEarnsTheHorizonAndCuesDoNotDependOnActions) {
  IdentityEnv copy, wrong;
  Vec obs(2), obs_wrong(2);
  copy.Reset(7, obs);
  wrong.Reset(7, obs_wrong);
  double best = 0, worst = 0;
  int ones = 0;
  for (int t = 0; t < 10; ++t) {
    ASSERT_EQ(obs, obs_wrong) << "step " << t;  // the same cues whatever the actions
    ones += Argmax(obs);
    const envs::StepResult r = copy.Step(Vec::Constant(1, Argmax(obs)), obs);
    const envs::StepResult w = wrong.Step(Vec::Constant(1, 1 - Argmax(obs_wrong)), obs_wrong);
    best += r.reward;
    worst += w.reward;
    EXPECT_EQ(r.truncated, t == 9);
    EXPECT_FALSE(r.terminated);
  }
  EXPECT_EQ(best, copy.OptimalReturn());
  EXPECT_EQ(best, 10.0);
  EXPECT_EQ(worst, 0.0);
  EXPECT_GT(ones, 0);
  EXPECT_LT(ones, 10);
}

TEST(IdentityEnvTest, RandomPolicyExpectsHorizonOverN) {
  // 4000 episodes of H = 10 with n = 2: per-episode std sqrt(10 / 4), so the mean is within 0.1 of 5
  IdentityEnv env;
  Rng policy_rng(3);
  Vec obs(2);
  double total = 0;
  const int episodes = 4000;
  for (int e = 0; e < episodes; ++e) {
    env.Reset(uint64_t(100 + e), obs);
    for (int t = 0; t < 10; ++t) total += env.Step(Vec::Constant(1, double(policy_rng.UniformInt(2))), obs).reward;
  }
  EXPECT_EQ(env.RandomReturn(), 5.0);
  EXPECT_NEAR(total / episodes, env.RandomReturn(), 0.1);
}

TEST(IdentityEnvTest, SeedsAndStateRoundTrip) {
  IdentityEnv a(IdentityConfig{/*num_cues=*/5, /*horizon=*/10}), b(IdentityConfig{5, 10});
  Vec oa(5);
  auto cues = [](IdentityEnv& env, uint64_t seed) {
    Vec obs(5);
    env.Reset(seed, obs);
    std::vector<int> out;
    for (int t = 0; t < 10; ++t) {
      out.push_back(env.cue());
      env.Step(Vec::Constant(1, 0.0), obs);
    }
    return out;
  };
  EXPECT_EQ(cues(a, 4), cues(b, 4));
  EXPECT_NE(cues(a, 4), cues(b, 5));
  a.SetState(Vec::Constant(1, 3.0));
  EXPECT_EQ(a.GetState(), Vec::Constant(1, 3.0));
  a.Observe(oa);
  EXPECT_EQ(oa[3], 1.0);
}

TEST(IdentityEnvTest, BadConfigsThrowNamingTheField) {
  EXPECT_THROW(IdentityEnv(IdentityConfig{/*num_cues=*/1, /*horizon=*/10}), Error);
  try {
    IdentityEnv env(IdentityConfig{/*num_cues=*/2, /*horizon=*/0});
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("horizon must be >= 1, got 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thor::testing
