#include "thor/exp/curves.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/exp/plot.h"
#include "thor/exp/sweep.h"

namespace thor::exp {
namespace {

// A finished sweep on disk with two configurations of two seeds each, curves chosen by hand.
std::string MakeSweep() {
  const std::string dir = testing::MakeTempDir("thor_curves_");
  Json plan = {{"config", {{"title", "test sweep"}, {"env", "X"}, {"horizon", 5}, {"batch", 10},
                           {"iterations", 3}, {"seeds", 25}}},  // as if run with --seeds 3
               {"runs", Json::array()}};
  const double rewards[2][2][3] = {{{1, 2, 3}, {3, 4, 5}}, {{0, 0, 0}, {0, 0, 6}}};
  for (int g = 0; g < 2; ++g) {
    for (int seed = 0; seed < 2; ++seed) {
      const std::string run_dir = Str(dir, "/runs/g", g, "_s", seed);
      MakeDirs(run_dir);
      std::string csv = "iteration,env_steps,ep_reward_mean\n";
      for (int i = 0; i < 3; ++i) csv += Str(i, ",", 10 * (i + 1), ",", rewards[g][seed][i], "\n");
      WriteFileAtomic(run_dir + "/progress.csv", csv);
      WriteFileAtomic(run_dir + "/summary.json", "{\"status\": \"complete\"}");
      plan["runs"].push_back({{"label", Str("g", g)}, {"legend", Str("G", g)}, {"seed", seed},
                              {"dir", run_dir}, {"args", Json::array()}});
    }
  }
  // a planned run that never finished
  plan["runs"].push_back({{"label", "g1"}, {"legend", "G1"}, {"seed", 2}, {"dir", dir + "/runs/never"},
                          {"args", Json::array()}});
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  return dir;
}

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

TEST(CurvesTest, PlotAndReportAreWritten) {
  const std::string dir = MakeSweep();
  const FigurePaths paths = PlotSweep(dir);
  EXPECT_GT(std::filesystem::file_size(paths.png), 1000u);
  EXPECT_THAT(ReadFile(paths.svg), ::testing::HasSubstr("<svg"));
  const std::string report = ReadFile(WriteReport(dir));
  EXPECT_THAT(report, ::testing::HasSubstr("| G0 | 2 | 3.00 ± 1.00 | 3.00 ± 1.00 |"));
  EXPECT_THAT(report, ::testing::HasSubstr("| G1 | 2 | 1.00 ± 1.00 | 1.00 ± 1.00 |"));
  EXPECT_THAT(report, ::testing::HasSubstr("3 seeds planned"));  // the plan's, not the config's 25
  EXPECT_THAT(report, ::testing::HasSubstr("1 runs not finished"));
  EXPECT_THAT(report, ::testing::HasSubstr("figure.png"));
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
