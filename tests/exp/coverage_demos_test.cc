// Coverage demonstrations: expert episodes started, with their step index, at states a perturbed
// expert visits; every recorded step is the expert's own and replays in the task.
#include "thor/exp/coverage_demos.h"

#include <gtest/gtest.h>

#include <memory>

#include "thor/core/error.h"
#include "walk_env.h"
#include "thor/core/rng.h"
#include "thor/envs/registry.h"

namespace thor::exp {
namespace {

// The integer walk of walk_env.h, horizon 8, ended at +4 and at -4.
struct Walk : testing::Walk {
  Walk() : testing::Walk(8, /*both_ends=*/true) {}
};

// Action 0 (left), almost surely: the logit of action 0 is 40 tanh(1) through a hidden unit's bias.
nn::Policy AlwaysLeft() {
  nn::Policy policy(nn::PolicyKind::kCategorical, 1, 2, {4});
  Vec p = Vec::Zero(policy.num_params());
  const nn::Mlp& net = policy.net();
  p[net.bias_offset(0)] = 1.0;         // hidden unit 0 = tanh(1)
  p[net.weight_offset(1) + 0] = 40.0;  // W2(0, 0): logit of action 0
  policy.SetParams(p);
  return policy;
}

TEST(CoverageDemosTest, TheExpertActsFromStatesTheRandomSourceReachedAtTheirStepIndex) {
  Walk env;
  const nn::Policy expert = AlwaysLeft();
  const nn::ObsFilter filter(1);
  // epsilon 1: the source's actions are uniformly random at its largest level
  const CoverageConfig config{.fraction = 0.5, .action_noise = 0.0, .epsilon = 1.0};
  CoverageSummary summary;
  const std::vector<data::Episode> episodes =
      RollOutCoverage(env, expert, filter, config, /*min_steps=*/200, /*seed=*/3, /*first_id=*/7, &summary);
  ASSERT_FALSE(episodes.empty());
  EXPECT_EQ(summary.episodes, int(episodes.size()));
  EXPECT_GT(summary.source_steps, 0);
  int64_t steps = 0;
  bool some_start_later = false, some_start_off_the_reset = false;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const data::Episode& ep = episodes[e];
    EXPECT_EQ(ep.id, 7 + int64_t(e));
    steps += ep.length();
    // the expert's own actions only, the time steps from the restored index up to H at most
    for (int t = 0; t < ep.length(); ++t) EXPECT_EQ(ep.actions(0, t), 0.0);
    const int64_t t0 = ep.time_steps.front();
    EXPECT_GE(t0, 0);
    EXPECT_LT(t0, 8);
    EXPECT_EQ(ep.time_steps.back(), t0 + ep.length());
    EXPECT_TRUE(ep.Finished(8));
    some_start_later |= t0 > 0;
    const double x0 = ep.observations(0, 0);
    some_start_off_the_reset |= !(x0 == 0 || x0 == 1 || x0 == 2);
    // the episode replays from its first state restored at its step index: a truncation falls at H
    Walk replay;
    Vec obs(1);
    replay.Restore(ep.observations.col(0), int(t0));
    for (int t = 0; t < ep.length(); ++t) {
      const envs::StepResult r = replay.Step(ep.actions.col(t), obs);
      ASSERT_EQ(obs(0), ep.observations(0, t + 1));
      ASSERT_EQ(r.reward, ep.rewards(t));
      ASSERT_EQ(r.terminated, ep.terminations[t] != 0);
      ASSERT_EQ(r.truncated, ep.truncations[t] != 0);
    }
  }
  EXPECT_EQ(summary.steps, steps);
  EXPECT_GE(steps, 200);
  EXPECT_TRUE(some_start_later);
  EXPECT_TRUE(some_start_off_the_reset);
}

TEST(CoverageDemosTest, SeededOnAMujocoTaskWithActionNoise) {
  const std::unique_ptr<envs::Env> env = envs::MakeEnv("SR-InvertedPendulum", envs::EnvOptions{60});
  nn::Policy expert(nn::PolicyKind::kGaussian, env->obs_dim(), env->act_dim(), {8}, nn::Activation::kTanh,
                    /*init_log_std=*/-1.0);
  Rng rng(4);
  expert.Init(rng);
  const nn::ObsFilter filter(env->obs_dim());
  const CoverageConfig config{.fraction = 0.3, .action_noise = 1.0, .epsilon = 0.0};
  auto run = [&](uint64_t seed) {
    return RollOutCoverage(*env, expert, filter, config, /*min_steps=*/100, seed, /*first_id=*/0);
  };
  const std::vector<data::Episode> a = run(1), b = run(1), c = run(2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t e = 0; e < a.size(); ++e) {
    EXPECT_EQ(a[e].observations, b[e].observations);
    EXPECT_EQ(a[e].actions, b[e].actions);
    EXPECT_EQ(a[e].time_steps, b[e].time_steps);
  }
  EXPECT_TRUE(a.size() != c.size() || a[0].observations != c[0].observations);
}

TEST(CoverageDemosTest, MaxStepsCutsTheEpisodesNeitherTerminatedNorTruncated) {
  const std::unique_ptr<envs::Env> env = envs::MakeEnv("SR-InvertedPendulum", envs::EnvOptions{200});
  nn::Policy expert(nn::PolicyKind::kGaussian, env->obs_dim(), env->act_dim(), {8}, nn::Activation::kTanh,
                    /*init_log_std=*/-3.0);
  Rng rng(4);
  expert.Init(rng, /*output_scale=*/0.0);  // the mean action is 0: the pendulum stays up for a while
  const CoverageConfig config{.fraction = 0.5, .action_noise = 0.1, .epsilon = 0.0, .max_steps = 3};
  CoverageSummary summary;
  const std::vector<data::Episode> episodes =
      RollOutCoverage(*env, expert, nn::ObsFilter(env->obs_dim()), config, /*min_steps=*/30, /*seed=*/5, 0, &summary);
  int cut = 0;
  for (const data::Episode& ep : episodes) {
    EXPECT_LE(ep.length(), 3);
    const bool ended = ep.terminations.back() || ep.truncations.back();
    if (!ended) {
      EXPECT_EQ(ep.length(), 3);
      EXPECT_FALSE(ep.Finished(200));
      ++cut;
    }
  }
  EXPECT_EQ(summary.cut, cut);
  EXPECT_GT(cut, 0);
}

TEST(CoverageDemosTest, RefusesAConfigThatPerturbsNothingOrDoesNotFitTheActions) {
  std::string error;
  EXPECT_TRUE(CoverageConfig{}.Validate(&error));
  EXPECT_FALSE((CoverageConfig{.fraction = 0.5}).Validate(&error));
  EXPECT_NE(error.find("action_noise and epsilon are both 0"), std::string::npos) << error;
  EXPECT_FALSE((CoverageConfig{.fraction = 1.0, .epsilon = 0.5}).Validate(&error));
  EXPECT_FALSE((CoverageConfig{.fraction = 0.5, .epsilon = 1.5}).Validate(&error));
  Walk env;
  const nn::Policy expert = AlwaysLeft();
  EXPECT_THROW(RollOutCoverage(env, expert, nn::ObsFilter(1), CoverageConfig{.fraction = 0.5, .action_noise = 0.1},
                               10, 0, 0),
               Error);
  EXPECT_THROW(RollOutCoverage(env, expert, nn::ObsFilter(1), CoverageConfig{}, 10, 0, 0), Error);
}

}  // namespace
}  // namespace thor::exp
