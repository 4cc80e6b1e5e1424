#include "thor/report/expert_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "thor/algos/policy_search.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"

namespace thor::report {
namespace {

using ::testing::HasSubstr;

// A figure's results: an Acrobot expert whose curve is `expert_rewards`, and a sweep of one TRPO-GAE
// configuration over two seeds ending at `baseline` (each seed's 10 iterations at baseline -/+ 1).
std::string MakeResults(const std::vector<double>& expert_rewards, double baseline) {
  const std::string dir = testing::MakeTempDir("thor_expert_check_");
  const std::string expert = dir + "/oracle/expert";
  MakeDirs(expert);
  algos::PolicySearchConfig config;
  config.env = "Acrobot-v1";
  config.horizon = 500;
  WriteFileAtomic(expert + "/config.json", Json{{"commit", std::string(40, 'a')}, {"config", config.ToJson()}}.dump());
  std::string csv = "time/iteration,rollout/ep_reward_mean\n";
  for (size_t i = 0; i < expert_rewards.size(); ++i) csv += Str(i, ",", FormatShort(expert_rewards[i], 17), "\n");
  WriteFileAtomic(expert + "/progress.csv", csv);
  Json plan = {{"config", {{"env", "Acrobot-v1"}}}, {"runs", Json::array()}};
  for (int seed = 0; seed < 2; ++seed) {
    const std::string run = Str(dir, "/sweep/runs/trpo_s", seed);
    MakeDirs(run);
    std::string progress = "time/iteration,rollout/ep_reward_mean\n";
    for (int i = 0; i < 10; ++i) progress += Str(i, ",", FormatShort(baseline + (seed ? 1 : -1), 17), "\n");
    WriteFileAtomic(run + "/progress.csv", progress);
    WriteFileAtomic(run + "/summary.json", "{\"status\": \"complete\"}");
    algos::PolicySearchConfig trpo = config;
    plan["runs"].push_back(
        {{"label", "trpo"}, {"legend", "TRPO-GAE"}, {"seed", seed}, {"dir", run}, {"config", trpo.ToJson()}});
  }
  WriteFileAtomic(dir + "/sweep/sweep.json", plan.dump());
  return dir;
}

// 40 iterations rising from -200 to -90, then 60 alternating -82 -/+ 1: flat over the last windows.
std::vector<double> Converged(double level) {
  std::vector<double> r;
  for (int i = 0; i < 40; ++i) r.push_back(-200 + (level + 200) * i / 40.0);
  for (int i = 0; i < 60; ++i) r.push_back(level + (i % 2 ? 1 : -1));
  return r;
}

TEST(ExpertCheckTest, APlateauedExpertAboveTheBaselinePasses) {
  const std::string dir = MakeResults(Converged(-78), /*baseline=*/-80);
  const ExpertCheck c = CheckExpert(dir);
  EXPECT_EQ(c.expert_env, "Acrobot-v1");
  EXPECT_EQ(c.task, "Acrobot-v1");
  EXPECT_FALSE(c.sparse);
  EXPECT_EQ(c.iterations, 100);
  EXPECT_DOUBLE_EQ(c.expert_final, -78.0);  // 5 of each of -79 and -77
  EXPECT_EQ(c.plateau.window, 25);
  EXPECT_TRUE(c.plateau.plateaued);
  EXPECT_EQ(c.baseline, "TRPO-GAE");
  EXPECT_DOUBLE_EQ(c.baseline_final, -80.0);
  EXPECT_EQ(c.baseline_seeds, 2);
  EXPECT_TRUE(c.passes) << c.why;
  EXPECT_THAT(ExpertTableMarkdown({c}), HasSubstr("| -78 | – | -80 (2) | yes: gain 0.08 ± "));
  std::filesystem::remove_all(dir);
}

TEST(ExpertCheckTest, AnExpertBelowTheBaselineOrStillRisingFails) {
  const std::string below = MakeResults(Converged(-83), /*baseline=*/-80);
  const ExpertCheck b = CheckExpert(below);
  EXPECT_TRUE(b.plateau.plateaued);
  EXPECT_FALSE(b.passes);
  EXPECT_EQ(b.why, "final -83 below TRPO-GAE's -80");
  // judged against another results directory's baselines instead (its sweep at -90)
  const std::string other = MakeResults(Converged(-78), /*baseline=*/-90);
  const ExpertCheck against = CheckExpert(below, other);
  EXPECT_DOUBLE_EQ(against.baseline_final, -90.0);
  EXPECT_TRUE(against.passes) << against.why;
  std::filesystem::remove_all(other);
  std::filesystem::remove_all(below);
  // rising by 1 per iteration to the end: the last window is 25 above the one before
  std::vector<double> rising;
  for (int i = 0; i < 100; ++i) rising.push_back(-180 + i);
  const std::string dir = MakeResults(rising, /*baseline=*/-100);
  const ExpertCheck r = CheckExpert(dir);
  EXPECT_FALSE(r.plateau.plateaued);
  EXPECT_FALSE(r.passes);
  EXPECT_THAT(r.why, HasSubstr("not plateaued (still rising"));
  EXPECT_THAT(ExpertTableMarkdown({r}), HasSubstr("**no**: not plateaued"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::report
