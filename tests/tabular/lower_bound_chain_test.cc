#include "thor/tabular/lower_bound_chain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/error.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

using ::testing::Each;
using ::testing::Eq;

ChainConfig Chain(double gamma, double delta, int horizon) {
  ChainConfig config;
  config.discount = gamma;
  config.delta = delta;
  config.horizon = horizon;
  return config;
}

TEST(LowerBoundChainTest, PaperExampleGammaPointNine) {
  // the acceptance numbers: gamma = 0.9, delta = 0.01, infinite chain
  for (const int k : {2, 3, 5, 10}) {
    const LowerBoundReport r = AnalyseLowerBoundChain(Chain(0.9, 0.01, 0), k);
    EXPECT_NEAR(r.j_optimal, 0.0, 1e-12);
    EXPECT_NEAR(r.j_greedy, 9.0, 1e-9);
    EXPECT_NEAR(r.j_lookahead, 0.0, 1e-12) << "k=" << k;
    EXPECT_NEAR(r.j_stationary, 0.0, 1e-12) << "k=" << k;
    EXPECT_NEAR(r.epsilon, 0.51, 1e-12);
    EXPECT_TRUE(r.stationary_exact);
  }
}

TEST(LowerBoundChainTest, QValuesMatchTheAppendix) {
  const double gamma = 0.8, delta = 0.05;
  const LowerBoundChain chain = MakeLowerBoundChain(Chain(gamma, delta, 0));
  const OptimalSolution opt = SolveOptimal(chain.mdp);
  // Q*(s, a1) = 0, Q*(s, a2) = gamma, Q*(s', a1) = 1, Q*(s', a2) = 1 + gamma
  EXPECT_NEAR(opt.q_values(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(opt.q_values(0, 1), gamma, 1e-12);
  EXPECT_NEAR(opt.q_values(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(opt.q_values(1, 1), 1.0 + gamma, 1e-12);
  // Q^e(s, a1) = gamma (0.5 + delta) > Q^e(s, a2) = gamma (0.5 - delta): greedy picks a2 strictly
  const Mat qe = QValues(chain.mdp, chain.oracle);
  EXPECT_NEAR(qe(0, 0), gamma * (0.5 + delta), 1e-12);
  EXPECT_NEAR(qe(0, 1), gamma * (0.5 - delta), 1e-12);
  EXPECT_NEAR(qe(1, 0), 1.0 + gamma * (0.5 + delta), 1e-12);
  EXPECT_NEAR(qe(1, 1), 1.0 + gamma * (0.5 - delta), 1e-12);
  EXPECT_THAT(GreedyPolicy(chain.mdp, chain.oracle), Each(Eq(1)));
  EXPECT_THAT(opt.policy, Each(Eq(0)));
}

TEST(LowerBoundChainTest, InfiniteChainForSeveralGammas) {
  for (const double gamma : {0.3, 0.5, 0.9, 0.95, 0.99}) {
    for (const double delta : {1e-12, 1e-6, 0.01, 0.2}) {
      const LowerBoundReport k1 = AnalyseLowerBoundChain(Chain(gamma, delta, 0), 1);
      const double expected = gamma / (1.0 - gamma);
      EXPECT_NEAR(k1.j_greedy, expected, 1e-9 * (1.0 + expected)) << gamma;
      // at k = 1 both k-step policies are the greedy policy
      EXPECT_NEAR(k1.j_lookahead, expected, 1e-9 * (1.0 + expected));
      EXPECT_NEAR(k1.j_stationary, expected, 1e-9 * (1.0 + expected));
      for (const int k : {2, 4, 7}) {
        const LowerBoundReport r = AnalyseLowerBoundChain(Chain(gamma, delta, 0), k);
        EXPECT_NEAR(r.j_optimal, 0.0, 1e-12);
        EXPECT_NEAR(r.j_lookahead, 0.0, 1e-12) << gamma << " k=" << k;
        EXPECT_NEAR(r.j_stationary, 0.0, 1e-12) << gamma << " k=" << k;
        EXPECT_NEAR(r.epsilon, 0.5 + delta, 1e-12);
      }
    }
  }
}

TEST(LowerBoundChainTest, FiniteChain) {
  for (const double gamma : {0.5, 0.9}) {
    for (const int h : {1, 3, 6}) {
      const LowerBoundChain chain = MakeLowerBoundChain(Chain(gamma, 0.01, h));
      EXPECT_EQ(chain.mdp.num_states(), 2 * h + 2);
      const LowerBoundReport k1 = AnalyseLowerBoundChain(Chain(gamma, 0.01, h), 1);
      const double expected = gamma * (1.0 - std::pow(gamma, h)) / (1.0 - gamma);
      EXPECT_NEAR(k1.j_greedy, expected, 1e-12) << "H=" << h;
      EXPECT_NEAR(k1.greedy_gap_formula, expected, 1e-12);
      EXPECT_NEAR(k1.epsilon, 0.51, 1e-12);
      for (const int k : {2, 3, 8}) {
        const LowerBoundReport r = AnalyseLowerBoundChain(Chain(gamma, 0.01, h), k);
        EXPECT_NEAR(r.j_optimal, 0.0, 1e-12);
        EXPECT_NEAR(r.j_lookahead, 0.0, 1e-12) << "H=" << h << " k=" << k;
        EXPECT_NEAR(r.j_stationary, 0.0, 1e-12) << "H=" << h << " k=" << k;
      }
    }
  }
}

TEST(LowerBoundChainTest, GreedyRidesTheBottomLineOnTheFiniteChain) {
  // H = 2: states s0 s1 s2 | s'1 s'2 | end; greedy takes a2 wherever the successors differ
  const LowerBoundChain chain = MakeLowerBoundChain(Chain(0.9, 0.01, 2));
  const DeterministicPolicy greedy = GreedyPolicy(chain.mdp, chain.oracle);
  EXPECT_EQ(greedy[0], 1);  // s0
  EXPECT_EQ(greedy[1], 1);  // s1
  EXPECT_EQ(greedy[3], 1);  // s'1
  const Vec v = EvaluatePolicy(chain.mdp, greedy);
  EXPECT_NEAR(v(0), 0.9 + 0.81, 1e-12);
}

TEST(LowerBoundChainTest, RejectsBadConfigs) {
  EXPECT_THROW(MakeLowerBoundChain(Chain(1.0, 0.01, 0)), Error);
  EXPECT_THROW(MakeLowerBoundChain(Chain(-0.1, 0.01, 0)), Error);
  EXPECT_THROW(MakeLowerBoundChain(Chain(0.9, 0.0, 0)), Error);
  EXPECT_THROW(MakeLowerBoundChain(Chain(0.9, 1e-20, 0)), Error);
  EXPECT_THROW(MakeLowerBoundChain(Chain(0.9, 0.01, -2)), Error);
  EXPECT_THROW(AnalyseLowerBoundChain(Chain(0.9, 0.01, 0), 0), Error);
}

}  // namespace
}  // namespace thor::tabular
