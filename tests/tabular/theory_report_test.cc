#include "thor/tabular/theory_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tabular/test_mdps.h"
#include "thor/core/error.h"

namespace thor::tabular {
namespace {

using ::testing::HasSubstr;

// the report takes a fraction of a second: compute it once for the suite
class TheoryReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { report_ = new TheoryReport(ComputeTheoryReport()); }
  static void TearDownTestSuite() {
    delete report_;
    report_ = nullptr;
  }
  static const TheoryReport& report() { return *report_; }

 private:
  static TheoryReport* report_;
};

TheoryReport* TheoryReportTest::report_ = nullptr;

TEST_F(TheoryReportTest, ChainGreedyPaysTheLowerBoundAndKStepRecoversTheOptimum) {
  const std::vector<ChainCase>& chain = report().chain;
  ASSERT_EQ(chain.size(), 6u);
  const double gamma = 0.9;
  for (const ChainCase& c : chain) {
    SCOPED_TRACE(::testing::Message() << "H = " << c.chain_horizon << ", k = " << c.horizon_k);
    const LowerBoundReport& r = c.result;
    EXPECT_NEAR(r.epsilon, 0.51, 1e-12);  // 0.5 + delta
    EXPECT_NEAR(r.j_optimal, 0.0, 1e-12);
    // infinite chain: gamma / (1 - gamma) = 9; H = 5: gamma (1 - gamma^5) / (1 - gamma) = 3.68559
    const double greedy = c.chain_horizon == 0
                              ? gamma / (1 - gamma)
                              : gamma * (1 - std::pow(gamma, c.chain_horizon)) / (1 - gamma);
    EXPECT_NEAR(r.j_greedy, greedy, 1e-9);
    EXPECT_NEAR(r.greedy_gap_formula, greedy, 1e-12);
    // k = 1 is the greedy policy; every k >= 2 recovers J* = 0
    const double k_step = c.horizon_k == 1 ? greedy : 0.0;
    EXPECT_NEAR(r.j_lookahead, k_step, 1e-9);
    EXPECT_NEAR(r.j_stationary, k_step, 1e-9);
  }
  EXPECT_EQ(chain[0].chain_horizon, 0);
  EXPECT_NEAR(chain[0].result.j_greedy, 9.0, 1e-9);
  EXPECT_EQ(chain[5].chain_horizon, 5);
  EXPECT_EQ(chain[5].horizon_k, 8);
}

TEST_F(TheoryReportTest, SweepsCoverTheThreeNoiseModels) {
  const std::vector<SweepResult>& sweeps = report().sweeps;
  ASSERT_EQ(sweeps.size(), 3u);
  const OracleNoise noises[] = {OracleNoise::kUniform, OracleNoise::kSign,
                                OracleNoise::kAdversarial};
  for (int i = 0; i < 3; ++i) {
    const SweepConfig& c = sweeps[i].config;
    EXPECT_EQ(c.noise, noises[i]);
    EXPECT_EQ(c.num_seeds, 100);
    EXPECT_EQ(c.garnet.num_states, 8);
    EXPECT_EQ(c.garnet.branching, 3);
    EXPECT_DOUBLE_EQ(c.eps, 0.5);
    EXPECT_EQ(c.horizons, (std::vector<int>{1, 2, 4, 8}));
    EXPECT_TRUE(sweeps[i].stationary_exact);  // 2^8 policies, exhaustive
    ASSERT_EQ(sweeps[i].rows.size(), 4u);
  }
  // the uniform sweep's one-step greedy gap as `thor theory report` printed it before the move
  EXPECT_NEAR(sweeps[0].gap_greedy_mean, 0.133671, 5e-7);
}

TEST_F(TheoryReportTest, VerdictMatchesTheSweepsAndThePrintedCounts) {
  const TheoryVerdict& v = report().verdict;
  // recount from the rows
  TheoryVerdict recount;
  for (const SweepResult& s : report().sweeps) {
    for (const SweepRow& row : s.rows) {
      recount.over_lookahead_bound +=
          row.lookahead_over_lookahead_bound + row.stationary_over_lookahead_bound;
      recount.lookahead_over_stationary_bound += row.lookahead_over_stationary_bound;
      recount.stationary_over_stationary_bound += row.stationary_over_stationary_bound;
      recount.theorem2_violations += row.theorem2_violations;
      recount.ratio_lookahead_max = std::max(recount.ratio_lookahead_max, row.ratio_lookahead_max);
      recount.ratio_stationary_max =
          std::max(recount.ratio_stationary_max, row.ratio_stationary_max);
    }
  }
  EXPECT_EQ(v.over_lookahead_bound, recount.over_lookahead_bound);
  EXPECT_EQ(v.lookahead_over_stationary_bound, recount.lookahead_over_stationary_bound);
  EXPECT_EQ(v.stationary_over_stationary_bound, recount.stationary_over_stationary_bound);
  EXPECT_EQ(v.theorem2_violations, recount.theorem2_violations);
  EXPECT_EQ(v.ratio_lookahead_max, recount.ratio_lookahead_max);
  EXPECT_EQ(v.ratio_stationary_max, recount.ratio_stationary_max);
  // the numbers `thor theory report` printed before its code moved into the library
  EXPECT_EQ(v.over_lookahead_bound, 0);
  EXPECT_EQ(v.lookahead_over_stationary_bound, 0);
  EXPECT_EQ(v.stationary_over_stationary_bound, 0);
  EXPECT_EQ(v.theorem2_violations, 0);
  EXPECT_NEAR(v.ratio_lookahead_max, 0.484, 5e-4);
  EXPECT_NEAR(v.ratio_stationary_max, 0.819, 5e-4);
}

TEST_F(TheoryReportTest, DelayedCostLookaheadReachesItsOwnBound) {
  const std::vector<DelayedCostRow>& rows = report().delayed_cost;
  ASSERT_EQ(rows.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const DelayedCostRow& d = rows[i];
    const int k = i + 2;
    SCOPED_TRACE(::testing::Message() << "k = " << k);
    EXPECT_EQ(d.horizon_k, k);
    EXPECT_EQ(d.num_states, 1 << k);
    // 2 g^k e / (1 - g^k) and 2 g^k e / (1 - g) with g = 0.9, e = 0.5
    const double gk = std::pow(0.9, k);
    EXPECT_NEAR(d.bound_stationary, gk / (1 - gk), 1e-12);
    EXPECT_NEAR(d.bound_lookahead, gk / 0.1, 1e-12);
    // the lookahead pays its bound up to O(delta), above Theorem 2's bound
    EXPECT_GT(d.gap_lookahead, d.bound_stationary);
    EXPECT_LT(d.gap_lookahead, d.bound_lookahead);
    EXPECT_NEAR(d.gap_lookahead, d.bound_lookahead, 0.01);
    // the stationary minimiser meets the premise and stays below Theorem 2's bound
    EXPECT_TRUE(d.premise);
    EXPECT_LE(d.sup_gap_stationary, d.bound_stationary);
  }
  EXPECT_NEAR(rows[0].gap_lookahead, 8.091900, 5e-7);  // as printed before the move
}

TEST_F(TheoryReportTest, FormatHasEveryPart) {
  const std::string text = FormatTheoryReport(report());
  EXPECT_THAT(text, HasSubstr("   infinite     1    0.5100    0.0000    9.000000     9.000000"));
  EXPECT_THAT(text, HasSubstr("noise=adversarial seeds=100"));
  EXPECT_THAT(text, HasSubstr("     2       4      8.091900    4.263158    8.100000"));
  EXPECT_THAT(text, HasSubstr("lookahead 0.484, stationary 0.819\n"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("report took")));  // the CLI times it
}

// TwoStateMdp (test_mdps.h) with V^e = 0: at s0, a0 stays for cost 1 and a1 pays 2 once to reach
// the free state s1. V* = [2, 0], J* = 2 (start in s0).
MdpWithOracle TwoStateWithZeroOracle() { return {testing::TwoStateMdp(), Vec::Zero(2)}; }

TEST(SolveMdpWithOracleTest, ZeroOracleMisleadsShortLookaheads) {
  const MdpWithOracle in = TwoStateWithZeroOracle();
  // the k-step lookahead compares sum_{i<k} 0.9^i = 10 (1 - 0.9^k) (a0 k times) with 2 (a1):
  // a0 for k = 1 (1 < 2) and k = 2 (1.9 < 2), then a1 for k = 3 (2.71 > 2)
  for (const int k : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << "k = " << k);
    const SolveReport r = SolveMdpWithOracle(in, k);
    EXPECT_EQ(r.horizon_k, k);
    EXPECT_NEAR(r.optimal_values(0), 2.0, 1e-12);
    EXPECT_NEAR(r.optimal_values(1), 0.0, 1e-12);
    EXPECT_EQ(r.optimal, (DeterministicPolicy{1, 0}));
    EXPECT_NEAR(r.j_optimal, 2.0, 1e-12);
    EXPECT_NEAR(r.epsilon, 2.0, 1e-12);
    // greedy on V^e = 0 takes the cheap self-loop: 1 / (1 - 0.9) = 10
    EXPECT_EQ(r.greedy, (DeterministicPolicy{0, 0}));
    EXPECT_NEAR(r.j_greedy, 10.0, 1e-9);
    EXPECT_EQ(r.lookahead, (DeterministicPolicy{0, 0}));
    EXPECT_NEAR(r.j_lookahead, 10.0, 1e-9);
    EXPECT_TRUE(r.stationary_exact);
  }
  const SolveReport r3 = SolveMdpWithOracle(in, 3);
  EXPECT_EQ(r3.lookahead, (DeterministicPolicy{1, 0}));
  EXPECT_NEAR(r3.j_lookahead, 2.0, 1e-12);
  EXPECT_NEAR(r3.j_greedy, 10.0, 1e-9);  // greedy does not depend on k
}

TEST(SolveMdpWithOracleTest, ExactOracleMakesEveryPolicyOptimal) {
  MdpWithOracle in = TwoStateWithZeroOracle();
  in.oracle << 2, 0;  // V^e = V*
  const SolveReport r = SolveMdpWithOracle(in, 1);
  EXPECT_NEAR(r.epsilon, 0.0, 1e-12);
  EXPECT_EQ(r.greedy, (DeterministicPolicy{1, 0}));
  EXPECT_NEAR(r.j_greedy, 2.0, 1e-12);
  EXPECT_NEAR(r.j_lookahead, 2.0, 1e-12);
  EXPECT_NEAR(r.j_stationary, 2.0, 1e-12);
}

TEST(SolveMdpWithOracleTest, FormatAndBadK) {
  const MdpWithOracle in = TwoStateWithZeroOracle();
  const std::string text = FormatSolveReport(SolveMdpWithOracle(in, 2), in.mdp, "two.json");
  EXPECT_THAT(text, HasSubstr("MDP two.json: S = 2, A = 2, gamma = 0.9, k = 2, eps = "
                              "||Ve - V*||_inf = 2\n"));
  EXPECT_THAT(text, HasSubstr("  V*            [2, 0]\n"));
  EXPECT_THAT(text, HasSubstr("  optimal       21           2\n"));
  EXPECT_THAT(text, HasSubstr("  greedy        11           10\n"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("not exact")));
  EXPECT_THROW(SolveMdpWithOracle(in, 0), Error);
}

TEST(SolveMdpWithOracleTest, FormatPolicyIsOneBased) {
  EXPECT_EQ(FormatPolicy({0, 1, 0, 2}), "1213");
  EXPECT_EQ(FormatPolicy({}), "");
}

}  // namespace
}  // namespace thor::tabular
