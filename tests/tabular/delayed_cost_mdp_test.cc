#include "thor/tabular/delayed_cost_mdp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/error.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

using ::testing::Each;
using ::testing::Eq;

DelayedCostConfig Config(int k, double gamma) {
  DelayedCostConfig config;
  config.horizon_k = k;
  config.discount = gamma;
  config.eps = 0.5;
  config.delta = 1e-3;
  return config;
}

TEST(DelayedCostMdpTest, RegisterDynamicsByHand) {
  // k = 2: states b = b_1 + 2 b_2; a1 shifts, a2 shifts and sets b_2
  const DelayedCostMdp d = MakeDelayedCostMdp(Config(2, 0.9));
  EXPECT_EQ(d.mdp.num_states(), 4);
  EXPECT_DOUBLE_EQ(d.cost, 0.999);
  EXPECT_EQ(d.mdp.transitions[0](3, 1), 1.0);  // (1,1) -> (1,0)
  EXPECT_EQ(d.mdp.transitions[1](1, 2), 1.0);  // (1,0) -> (0,1)
  EXPECT_EQ(d.mdp.costs(1, 0), 0.999);
  EXPECT_EQ(d.mdp.costs(2, 1), 0.0);
  // V* = [0, C, gamma C, C (1 + gamma)]; oracle -eps where b_1 = 1, else +eps
  const OptimalSolution opt = SolveOptimal(d.mdp);
  const Vec v_star = (Vec(4) << 0.0, 0.999, 0.9 * 0.999, 0.999 * 1.9).finished();
  EXPECT_LT(MaxAbsDiff(opt.values, v_star), 1e-12);
  EXPECT_THAT(opt.policy, Each(Eq(0)));
  EXPECT_NEAR(d.oracle(0), 0.5, 1e-15);
  EXPECT_NEAR(d.oracle(1), 0.499, 1e-15);
  EXPECT_NEAR(MaxAbsDiff(d.oracle, opt.values), 0.5, 1e-12);
}

TEST(DelayedCostMdpTest, LookaheadAttainsItsBoundAndExceedsTheorem2s) {
  for (const int k : {2, 3, 4}) {
    for (const double gamma : {0.5, 0.9}) {
      const DelayedCostMdp d = MakeDelayedCostMdp(Config(k, gamma));
      const DeterministicPolicy look = LookaheadPolicy(d.mdp, d.oracle, k);
      EXPECT_THAT(look, Each(Eq(1))) << "lures everywhere, k=" << k;
      const double j = Performance(d.mdp, EvaluatePolicy(d.mdp, look));
      EXPECT_NEAR(j, d.cost * std::pow(gamma, k) / (1.0 - gamma), 1e-10);
      EXPECT_GT(j, StationaryBound(gamma, k, 0.5));  // Theorem 2's bound does not cover it
      EXPECT_LE(j, LookaheadBound(gamma, k, 0.5));
      EXPECT_GT(j, 0.99 * LookaheadBound(gamma, k, 0.5));  // tight up to delta
    }
  }
}

TEST(DelayedCostMdpTest, StationaryMinimiserMeetsThePremiseAndTheBound) {
  for (const int k : {2, 3}) {
    const double gamma = 0.9;
    const DelayedCostMdp d = MakeDelayedCostMdp(Config(k, gamma));
    const OptimalSolution opt = SolveOptimal(d.mdp);
    const int n = d.mdp.num_states();
    // the always-lure lookahead policy breaks the premise (at the empty register its window ends
    // on b = (1, 1, ...), V^e = V* - eps > eps)
    const DeterministicPolicy always_lure(static_cast<size_t>(n), 1);
    EXPECT_FALSE(BeatsInKStepObjective(d.mdp, always_lure, opt.policy, d.oracle, k));
    const StationaryResult stat =
        StationaryKStepPolicy(d.mdp, d.oracle, k, Vec::Constant(n, 1.0 / n));
    EXPECT_TRUE(BeatsInKStepObjective(d.mdp, stat.policy, opt.policy, d.oracle, k));
    const Vec v = EvaluatePolicy(d.mdp, stat.policy);
    EXPECT_LE((v - opt.values).maxCoeff(), StationaryBound(gamma, k, 0.5) + 1e-12);
    EXPECT_GT((v - opt.values).maxCoeff(), 0.0);  // it does lure somewhere
  }
}

TEST(DelayedCostMdpTest, RejectsBadConfigs) {
  DelayedCostConfig config = Config(2, 0.9);
  config.delta = 1.0;  // = 2 eps
  EXPECT_THROW(MakeDelayedCostMdp(config), Error);
  EXPECT_THROW(MakeDelayedCostMdp(Config(0, 0.9)), Error);
  EXPECT_THROW(MakeDelayedCostMdp(Config(17, 0.9)), Error);
  EXPECT_THROW(MakeDelayedCostMdp(Config(2, 1.0)), Error);
}

}  // namespace
}  // namespace thor::tabular
