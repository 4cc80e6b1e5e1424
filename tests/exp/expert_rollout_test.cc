#include "thor/exp/expert_rollout.h"

#include <gtest/gtest.h>

#include <memory>

#include "thor/core/error.h"
#include "walk_env.h"
#include "thor/core/rng.h"

namespace thor::exp {
namespace {

// The integer walk of walk_env.h, horizon 6, ended at +4.
struct Walk : testing::Walk {
  Walk() : testing::Walk(6, /*both_ends=*/false) {}
};

nn::Policy RightLeaning() {
  nn::Policy policy(nn::PolicyKind::kCategorical, 1, 2, {4});
  Rng rng(3);
  policy.Init(rng, 1.0);
  return policy;
}

TEST(ExpertRolloutTest, WholeEpisodesUntilEnoughStepsAndReplayable) {
  Walk env;
  const nn::Policy policy = RightLeaning();
  const nn::ObsFilter filter(1);
  const data::Demonstrations d = RollOutExpert(env, policy, filter, {.min_steps = 50, .seed = 5});
  d.Validate("test");
  EXPECT_EQ(d.info.env_id, "Walk-v0");
  EXPECT_EQ(d.info.horizon, 6);
  EXPECT_EQ(d.info.action_n, 2);
  // at least 50 steps, and the last episode was started below 50
  EXPECT_GE(d.total_steps(), 50);
  EXPECT_LT(d.total_steps() - d.episodes.back().length(), 50);
  bool some_terminated = false, some_truncated = false;
  for (const data::Episode& ep : d.episodes) {
    // each episode ends exactly once, at its last step
    EXPECT_TRUE(ep.terminations.back() || ep.truncations.back());
    some_terminated |= ep.terminations.back() != 0;
    some_truncated |= ep.truncations.back() != 0;
    EXPECT_EQ(ep.time_steps.front(), 0);
    EXPECT_EQ(ep.time_steps.back(), ep.length());
    EXPECT_TRUE(ep.Finished(6));
    // replaying the recorded actions from the recorded seed gives the recorded observations
    Walk replay;
    Vec obs(1);
    replay.Reset(static_cast<uint64_t>(ep.seed), obs);
    EXPECT_EQ(obs(0), ep.observations(0, 0));
    for (int t = 0; t < ep.length(); ++t) {
      const envs::StepResult r = replay.Step(ep.actions.col(t), obs);
      EXPECT_EQ(obs(0), ep.observations(0, t + 1));
      EXPECT_EQ(r.reward, ep.rewards(t));
      EXPECT_EQ(r.terminated, ep.terminations[t] != 0);
      EXPECT_EQ(r.truncated, ep.truncations[t] != 0);
    }
  }
  EXPECT_TRUE(some_terminated);
  EXPECT_TRUE(some_truncated);
}

TEST(ExpertRolloutTest, SeededAndStochastic) {
  Walk env;
  const nn::Policy policy = RightLeaning();
  const nn::ObsFilter filter(1);
  const data::Demonstrations a = RollOutExpert(env, policy, filter, {.min_steps = 40, .seed = 1});
  const data::Demonstrations b = RollOutExpert(env, policy, filter, {.min_steps = 40, .seed = 1});
  const data::Demonstrations c = RollOutExpert(env, policy, filter, {.min_steps = 40, .seed = 2});
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t e = 0; e < a.episodes.size(); ++e) {
    EXPECT_EQ(a.episodes[e].actions, b.episodes[e].actions);
    EXPECT_EQ(a.episodes[e].observations, b.episodes[e].observations);
  }
  bool differs = a.episodes.size() != c.episodes.size();
  for (size_t e = 0; !differs && e < a.episodes.size(); ++e)
    differs = a.episodes[e].actions != c.episodes[e].actions;
  EXPECT_TRUE(differs);
}

TEST(ExpertRolloutTest, RejectsAPolicyForAnotherTask) {
  Walk env;
  const nn::Policy policy(nn::PolicyKind::kCategorical, 1, 3, {4});
  EXPECT_THROW(RollOutExpert(env, policy, nn::ObsFilter(1), {.min_steps = 5}), Error);
  const nn::Policy wide(nn::PolicyKind::kCategorical, 2, 2, {4});
  EXPECT_THROW(RollOutExpert(env, wide, nn::ObsFilter(2), {.min_steps = 5}), Error);
}

// A policy whose action is 1 when its (filtered) input is above 0.5 and 0 below -0.5, almost surely:
// logits (0, 40 tanh(5 input)) through one hidden unit.
nn::Policy SignPolicy() {
  nn::Policy policy(nn::PolicyKind::kCategorical, 1, 2, {4});
  Vec p = Vec::Zero(policy.num_params());
  const nn::Mlp& net = policy.net();
  p[net.weight_offset(0)] = 5.0;           // W1(0, 0): hidden unit 0 = tanh(5 input)
  p[net.weight_offset(1) + 1] = 40.0;      // W2(1, 0) (column-major 2 x 4): logit of action 1
  policy.SetParams(p);
  return policy;
}

TEST(ExpertRolloutTest, TheExpertActsOnFilteredObservationsAndRawOnesAreRecorded) {
  Walk env;
  const nn::Policy policy = SignPolicy();
  for (double mean : {10.0, -10.0}) {
    SCOPED_TRACE(::testing::Message() << "filter mean " << mean);
    // a filter with mean +-10 and std 1 maps every reachable x (in [-6, 4]) beyond +-5, clipped to +-5:
    // the expert always moves left (mean 10) or always right (mean -10), whatever the raw x says
    nn::ObsFilter filter(1);
    filter.SetState(/*count=*/10, Vec::Constant(1, mean), Vec::Constant(1, 9.0));
    const data::Demonstrations d = RollOutExpert(env, policy, filter, {.min_steps = 30, .seed = 2});
    const double action = mean > 0 ? 0.0 : 1.0;
    for (const data::Episode& ep : d.episodes) {
      const double x0 = ep.observations(0, 0);
      EXPECT_TRUE(x0 == 0 || x0 == 1 || x0 == 2) << x0;  // raw, not filtered
      for (int t = 0; t < ep.length(); ++t) {
        EXPECT_EQ(ep.actions(0, t), action) << "t " << t;
        EXPECT_EQ(ep.observations(0, t + 1), x0 + (action == 1 ? t + 1 : -(t + 1)));
      }
      // moving right ends at x = 4 (terminated); moving left never terminates (truncated at H = 6)
      EXPECT_EQ(ep.length(), action == 1 ? 4 - int(x0) : 6);
      EXPECT_EQ(ep.terminations.back() != 0, action == 1);
    }
  }
  // with the identity filter the same expert follows the raw sign: right from x = 1 and 2
  const data::Demonstrations raw = RollOutExpert(env, policy, nn::ObsFilter(1), {.min_steps = 30, .seed = 2});
  for (const data::Episode& ep : raw.episodes) {
    if (ep.observations(0, 0) >= 1) {
      EXPECT_EQ(ep.actions(0, 0), 1.0);
    }
  }
}

}  // namespace
}  // namespace thor::exp
