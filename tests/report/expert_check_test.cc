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
#include "thor/data/demonstrations.h"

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

// An episode of SR-CartPole (H = 200) from step `t0`, `length` steps long, ending as `end` says
// ('s': success at H, 'f': a failure, 'c': cut before its end).
data::Episode SparseEpisode(int64_t id, int t0, int length, char end) {
  data::Episode e;
  e.id = id;
  e.observations = Mat::Zero(4, length + 1);
  e.actions = Mat::Zero(1, length);
  e.rewards = Vec::Zero(length);
  e.terminations.assign(size_t(length), 0);
  e.truncations.assign(size_t(length), 0);
  for (int j = 0; j <= length; ++j) e.time_steps.push_back(t0 + j);
  if (end == 's') {
    e.rewards[length - 1] = 1.0;
    e.truncations.back() = 1;
  }
  if (end == 'f') e.terminations.back() = 1;
  return e;
}

TEST(ExpertCheckTest, TheSuccessRateCountsTheExpertsEpisodesFromAResetNotCoverageEpisodes) {
  const std::string dir = MakeResults(Converged(-78), /*baseline=*/-80);
  algos::PolicySearchConfig config;
  config.env = "CartPole-v1";
  config.horizon = 200;
  WriteFileAtomic(dir + "/oracle/expert/config.json",
                  Json{{"commit", std::string(40, 'a')}, {"config", config.ToJson()}}.dump());
  Json plan = ReadJsonFile(dir + "/sweep/sweep.json");
  plan["config"]["env"] = "SR-CartPole";
  WriteFileAtomic(dir + "/sweep/sweep.json", plan.dump());
  data::Demonstrations d;
  d.info.env_id = "SR-CartPole";
  d.info.horizon = 200;
  d.info.obs_dim = 4;
  d.info.act_dim = 1;
  d.info.action_n = 2;
  // the expert's own: one success, one failure; coverage: one failure from t = 50, one cut at t = 60
  d.episodes = {SparseEpisode(0, 0, 200, 's'), SparseEpisode(1, 0, 30, 'f'), SparseEpisode(2, 50, 10, 'f'),
                SparseEpisode(3, 60, 50, 'c')};
  data::SaveDemonstrations(dir + "/oracle/demos.h5", d);
  const ExpertCheck c = CheckExpert(dir);
  EXPECT_TRUE(c.sparse);
  EXPECT_DOUBLE_EQ(c.success, 0.5);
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
