#include "thor/report/curves.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "exp/sweep_fixture.h"
#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/core/logger.h"
#include "thor/exp/sweep.h"
#include "thor/report/plot.h"

namespace thor::report {
namespace {

using testing::MakeSweep;

TEST(CurvesTest, FinalRewardAndAreaOnHandValues) {
  Curve c;
  for (int i = 0; i < 12; ++i) {
    c.iteration.push_back(i);
    c.reward.push_back(i);
  }
  EXPECT_DOUBLE_EQ(FinalReward(c), 6.5);  // mean of 2..11
  EXPECT_DOUBLE_EQ(FinalReward(c, 3), 10.0);
  EXPECT_DOUBLE_EQ(AreaUnderCurve(c), 5.5);
}

TEST(CurvesTest, SummaryPerConfigurationOverSeeds) {
  const std::string dir = MakeSweep();
  int missing = -1;
  const std::vector<GroupSummary> groups = SummarizeSweep(dir, &missing);
  EXPECT_EQ(missing, 1);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].runs, 2);
  EXPECT_EQ(groups[0].mean, (std::vector<double>{2, 3, 4}));
  EXPECT_EQ(groups[0].std, (std::vector<double>{1, 1, 1}));
  EXPECT_DOUBLE_EQ(groups[0].final_mean, 3.0);  // (2 + 4) / 2
  EXPECT_DOUBLE_EQ(groups[0].final_std, 1.0);
  EXPECT_DOUBLE_EQ(groups[1].auc_mean, 1.0);  // (0 + 2) / 2
  EXPECT_DOUBLE_EQ(groups[1].auc_std, 1.0);
  EXPECT_DOUBLE_EQ(groups[1].std[2], 3.0);
  std::filesystem::remove_all(dir);
}

// The per-seed curves file holds every finished run's rows, so the table can be recomputed from it.
TEST(CurvesTest, CurvesCsvHoldsEveryFinishedRun) {
  const std::string dir = MakeSweep();
  const std::vector<GroupSummary> groups = SummarizeSweep(dir);
  EXPECT_EQ(groups[1].seeds, (std::vector<int>{0, 1}));
  EXPECT_EQ(groups[1].finals, (std::vector<double>{0, 2}));
  const std::string csv = ReadFile(WriteCurvesCsv(dir, groups));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "configuration,seed,iteration,ep_reward_mean");
  EXPECT_NE(csv.find("\ng0,1,2,5\n"), std::string::npos);
  EXPECT_NE(csv.find("\ng1,1,2,6\n"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 3);  // header, 4 runs of 3 rows
  std::filesystem::remove_all(dir);
}

// A diverged run is counted in its configuration and left out of the means; the report says so.
TEST(CurvesTest, DivergedRunsAreCountedNotAveraged) {
  const std::string dir = MakeSweep();
  Json plan = ReadJsonFile(dir + "/sweep.json");
  const std::string run_dir = dir + "/runs/g0_diverged";
  MakeDirs(run_dir);
  WriteFileAtomic(run_dir + "/progress.csv", "iteration,env_steps,ep_reward_mean\n0,10,nan\n");
  WriteFileAtomic(run_dir + "/summary.json", "{\"status\": \"diverged\"}");
  plan["runs"].push_back({{"label", "g0"}, {"legend", "G0"}, {"seed", 7}, {"dir", run_dir}});
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  const std::vector<GroupSummary> groups = SummarizeSweep(dir);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].runs, 2);
  EXPECT_EQ(groups[0].diverged, 1);
  EXPECT_EQ(groups[1].diverged, 0);
  EXPECT_EQ(groups[0].mean, (std::vector<double>{2, 3, 4}));  // as without the diverged run
  const std::string report = ReadFile(WriteReport(dir));
  EXPECT_THAT(report, ::testing::HasSubstr("| G0 | 2 | 3.00 ± 1.00 | 3.00 ± 1.00 | – | 1 |"));
  EXPECT_THAT(report, ::testing::HasSubstr("1 runs diverged"));
  std::filesystem::remove_all(dir);
}

// A run whose every KL step is below kFrozenKl never moved: its configuration counts it as frozen, and
// the report flags it with the largest KL of the configuration's runs.
TEST(CurvesTest, FrozenRunsAreCountedAndFlagged) {
  const std::string dir = MakeSweep();
  Json plan = ReadJsonFile(dir + "/sweep.json");
  for (int seed = 0; seed < 2; ++seed) {
    const std::string run_dir = Str(dir, "/runs/g1_s", seed);
    // g1's seed 0 ends at 0 with steps of at most 1.2e-16 (a frozen policy); seed 1 moves once
    const char* kl = seed == 0 ? "1e-18,1.2e-16,3e-17" : "1e-18,0.01,nan";
    std::string csv = "time/iteration,rollout/ep_reward_mean,train/kl\n";
    const std::vector<std::string> kls = SplitCsvLine(kl);
    for (int i = 0; i < 3; ++i) csv += Str(i, ",", seed == 0 ? 0 : 2 * i, ",", kls[i], "\n");
    WriteFileAtomic(run_dir + "/progress.csv", csv);
  }
  const std::vector<GroupSummary> groups = SummarizeSweep(dir);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].frozen, 0);
  EXPECT_TRUE(std::isnan(groups[0].largest_kl));  // no train/kl column
  EXPECT_EQ(groups[1].frozen, 1);
  EXPECT_DOUBLE_EQ(groups[1].largest_kl, 0.01);
  EXPECT_TRUE(IsFrozen(groups[1].curves[0]));
  EXPECT_FALSE(IsFrozen(groups[1].curves[1]));
  EXPECT_DOUBLE_EQ(LargestKl(groups[1].curves[0]), 1.2e-16);
  const std::string report = ReadFile(WriteReport(dir));
  EXPECT_THAT(report, ::testing::HasSubstr("| G1 | 2 | 1.00 ± 1.00 | 1.00 ± 1.00 | 0.01 | 1 |"));
  EXPECT_THAT(report, ::testing::HasSubstr("1 runs are frozen"));
  std::filesystem::remove_all(dir);
}

TEST(CurvesTest, BrokenProgressFileNamesFileAndColumn) {
  const std::string dir = testing::MakeTempDir("thor_curves_bad_");
  WriteFileAtomic(dir + "/p.csv", "iteration,kl\n0,0.1\n");
  try {
    LoadCurve(dir + "/p.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("ep_reward_mean"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("p.csv"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::report
