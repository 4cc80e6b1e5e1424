#include "thor/tabular/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "testing/csv.h"
#include "thor/core/error.h"

namespace thor::tabular {
namespace {

using ::testing::HasSubstr;
using testing::ParseCsv;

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

double Number(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto it = row.find(column);
  if (it == row.end()) {
    ADD_FAILURE() << "no column " << column;
    return std::nan("");
  }
  return std::stod(it->second);
}

TEST(SweepTest, CsvValuesAreTheRowsOfTheResult) {
  const SweepResult r = RunSweep(SmallSweep());
  const std::string csv = SweepToCsv(r);
  EXPECT_THAT(FormatSweepTable(r), HasSubstr("exhaustive search"));
  const auto rows = ParseCsv(csv);
  ASSERT_EQ(rows.size(), 4u);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const SweepRow& want = r.rows[i];
    SCOPED_TRACE(::testing::Message() << "k = " << want.horizon_k);
    // the configuration, repeated on every row
    EXPECT_EQ(Number(row, "states"), 6);
    EXPECT_EQ(Number(row, "actions"), 2);
    EXPECT_EQ(Number(row, "branching"), 2);
    EXPECT_EQ(Number(row, "gamma"), r.config.garnet.discount);
    EXPECT_EQ(Number(row, "eps"), 0.5);
    EXPECT_EQ(row.at("noise"), "sign");
    EXPECT_EQ(Number(row, "seeds"), 12);
    EXPECT_EQ(Number(row, "stationary_exact"), 1);
    // every measured value, exactly (17 significant digits round-trip)
    EXPECT_EQ(Number(row, "k"), (std::vector<int>{1, 2, 4, 40})[i]);
    EXPECT_EQ(Number(row, "eps_measured_mean"), want.eps_mean);
    EXPECT_EQ(Number(row, "gap_lookahead_mean"), want.gap_lookahead_mean);
    EXPECT_EQ(Number(row, "gap_lookahead_max"), want.gap_lookahead_max);
    EXPECT_EQ(Number(row, "gap_stationary_mean"), want.gap_stationary_mean);
    EXPECT_EQ(Number(row, "gap_stationary_max"), want.gap_stationary_max);
    EXPECT_EQ(Number(row, "bound_stationary_mean"), want.bound_stationary_mean);
    EXPECT_EQ(Number(row, "bound_lookahead_mean"), want.bound_lookahead_mean);
    EXPECT_EQ(Number(row, "ratio_lookahead_max"), want.ratio_lookahead_max);
    EXPECT_EQ(Number(row, "ratio_stationary_max"), want.ratio_stationary_max);
    EXPECT_EQ(Number(row, "lookahead_over_bound_k"), want.lookahead_over_stationary_bound);
    EXPECT_EQ(Number(row, "lookahead_over_bound_1"), want.lookahead_over_lookahead_bound);
    EXPECT_EQ(Number(row, "stationary_over_bound_k"), want.stationary_over_stationary_bound);
    EXPECT_EQ(Number(row, "stationary_over_bound_1"), want.stationary_over_lookahead_bound);
    EXPECT_EQ(Number(row, "theorem2_condition"), want.theorem2_condition);
    EXPECT_EQ(Number(row, "theorem2_violations"), want.theorem2_violations);
    EXPECT_EQ(Number(row, "lookahead_optimal"), want.lookahead_optimal);
    EXPECT_EQ(Number(row, "stationary_optimal"), want.stationary_optimal);
    // and the values themselves are those of the theory checks above: bounds grow as gamma^k shrinks
    EXPECT_NEAR(Number(row, "eps_measured_mean"), 0.5, 1e-12);
    EXPECT_GT(Number(row, "bound_lookahead_mean"), Number(row, "bound_stationary_mean") - 1e-15);
  }
  EXPECT_GT(Number(rows[0], "bound_stationary_mean"), Number(rows[3], "bound_stationary_mean"));
  EXPECT_EQ(Number(rows[3], "lookahead_optimal"), 12);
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
