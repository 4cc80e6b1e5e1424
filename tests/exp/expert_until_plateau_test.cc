// TrainExpert until its curve plateaus (exp/plateau.h): how long an expert trains.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "testing/run_cli.h"
#include "thor/algos/policy_search.h"
#include "thor/core/json_config.h"
#include "thor/exp/oracle_pipeline.h"
#include "thor/exp/plateau.h"

namespace thor::exp {
namespace {

// An expert trained until it plateaus runs at least 4 windows, stops at the first iteration where the
// rule holds (no earlier one from 4 windows on), and records it; CartPole's ceiling is H.
TEST(ExpertCheckTest, AnExpertUntilPlateauStopsAtTheFirstIterationTheRuleHolds) {
  ExpertOptions o;
  o.env = "CartPole-v1";
  o.horizon = 50;
  o.iterations = 40;
  o.batch = 500;
  o.seed = 3;
  o.overrides = ConfigOverrides<algos::PolicySearchConfig>::FromJson(
      Json{{"policy_hidden", {8}}, {"critic_hidden", {8}}}, "test");
  o.until_plateau = true;
  o.plateau.window = 3;
  o.plateau.min_window = 3;
  o.out = testing::MakeTempDir("thor_expert_plateau_") + "/expert";
  const PlateauRule rule = ExpertPlateauRule(o);
  EXPECT_DOUBLE_EQ(rule.ceiling, 50.0);
  EXPECT_EQ(ExpertMinIterations(rule), 12);
  const algos::RunResult r = TrainExpert(o, "test", nullptr);
  std::vector<double> rewards;
  for (const algos::IterationStats& s : r.curve) rewards.push_back(s.ep_reward_mean);
  ASSERT_GE(rewards.size(), 12u);
  if (r.stopped_at >= 0) {
    EXPECT_EQ(size_t(r.stopped_at), rewards.size());
    EXPECT_TRUE(CheckPlateauAt(rewards, r.stopped_at, rule).plateaued);
    for (int n = 12; n < r.stopped_at; ++n) EXPECT_FALSE(CheckPlateauAt(rewards, n, rule).plateaued) << n;
    EXPECT_EQ(ReadJsonFile(o.out + "/summary.json")["stopped_at"], r.stopped_at);
  } else {
    EXPECT_EQ(rewards.size(), 40u);  // the cap
    for (int n = 12; n < 40; ++n) EXPECT_FALSE(CheckPlateauAt(rewards, n, rule).plateaued) << n;
  }
  std::filesystem::remove_all(std::filesystem::path(o.out).parent_path());
}

}  // namespace
}  // namespace thor::exp
