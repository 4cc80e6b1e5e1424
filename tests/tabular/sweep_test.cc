#include "thor/tabular/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "thor/core/error.h"

namespace thor::tabular {
namespace {

using ::testing::HasSubstr;

SweepConfig SmallSweep() {
  SweepConfig config;
  config.garnet.num_states = 6;
  config.garnet.num_actions = 2;
  config.garnet.branching = 2;
  config.num_seeds = 12;
  config.horizons = {1, 2, 4, 40};
  config.eps = 0.5;
  config.noise = OracleNoise::kSign;
  return config;
}

TEST(SweepTest, RowsAreConsistentWithTheTheory) {
  const SweepResult r = RunSweep(SmallSweep());
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_TRUE(r.stationary_exact);
  // k = 1: both k-step policies are the one-step greedy policy
  EXPECT_DOUBLE_EQ(r.rows[0].gap_lookahead_mean, r.gap_greedy_mean);
  EXPECT_DOUBLE_EQ(r.rows[0].gap_stationary_mean, r.gap_greedy_mean);
  EXPECT_GT(r.gap_greedy_mean, 0.0);  // eps = 0.5 sign noise hurts the greedy policy
  for (const SweepRow& row : r.rows) {
    // sign noise: measured eps equals the nominal one
    EXPECT_NEAR(row.eps_mean, 0.5, 1e-12);
    // Theorem 2 is a theorem, the lookahead bound too
    EXPECT_EQ(row.theorem2_violations, 0) << "k=" << row.horizon_k;
    EXPECT_EQ(row.lookahead_over_lookahead_bound, 0) << "k=" << row.horizon_k;
    EXPECT_GE(row.gap_lookahead_mean, -1e-12);
    EXPECT_GE(row.gap_stationary_mean, -1e-12);
    EXPECT_LE(row.gap_lookahead_mean, row.gap_lookahead_max + 1e-15);
  }
  // k = 40 with gamma = 0.9: gamma^k eps ~ 0.007, every seed optimal
  EXPECT_EQ(r.rows[3].lookahead_optimal, 12);
  EXPECT_EQ(r.rows[3].stationary_optimal, 12);
}

TEST(SweepTest, DeterministicAndSeeded) {
  const SweepResult a = RunSweep(SmallSweep());
  const SweepResult b = RunSweep(SmallSweep());
  EXPECT_EQ(SweepToCsv(a), SweepToCsv(b));
  SweepConfig other = SmallSweep();
  other.base_seed = 99;
  EXPECT_NE(SweepToCsv(RunSweep(other)), SweepToCsv(a));
}

TEST(SweepTest, CsvAndTableShapes) {
  const SweepResult r = RunSweep(SmallSweep());
  const std::string csv = SweepToCsv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_THAT(csv, HasSubstr("k,eps_measured_mean,gap_lookahead_mean"));
  EXPECT_THAT(FormatSweepTable(r), HasSubstr("exhaustive search"));
}

TEST(SweepTest, FallsBackToLocalSearchBeyondTheLimit) {
  SweepConfig config = SmallSweep();
  config.max_policies = 10;  // 2^6 = 64 > 10
  config.num_seeds = 2;
  const SweepResult r = RunSweep(config);
  EXPECT_FALSE(r.stationary_exact);
  EXPECT_THAT(FormatSweepTable(r), HasSubstr("NOT exact"));
}

TEST(SweepTest, RejectsBadConfigs) {
  SweepConfig config = SmallSweep();
  config.horizons = {2, 0};
  EXPECT_THROW(RunSweep(config), Error);
  config = SmallSweep();
  config.num_seeds = 0;
  EXPECT_THROW(RunSweep(config), Error);
  config = SmallSweep();
  config.eps = -0.1;
  EXPECT_THROW(RunSweep(config), Error);
}

}  // namespace
}  // namespace thor::tabular
