#include "thor/exp/curves.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "exp/sweep_fixture.h"
#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/exp/sweep.h"

namespace thor::exp {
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
}  // namespace thor::exp
