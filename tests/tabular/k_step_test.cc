#include "thor/tabular/k_step.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tabular/test_mdps.h"
#include "thor/core/error.h"
#include "thor/core/rng.h"
#include "thor/tabular/garnet.h"

namespace thor::tabular {
namespace {

using ::testing::ElementsAre;
using testing::TwoStateMdp;

FiniteMdp SmallGarnet(uint64_t seed, int states = 6, int actions = 2, double gamma = 0.9) {
  GarnetConfig config;
  config.num_states = states;
  config.num_actions = actions;
  config.branching = 2;
  config.discount = gamma;
  return MakeGarnet(config, seed);
}

TEST(KStepTest, ObjectiveOfHandMdp) {
  // always a0 with V^e = [1, 2], k = 2: s0 pays 1 + 0.9 + 0.81 * 1, s1 pays 0 + 0 + 0.81 * 2
  const FiniteMdp mdp = TwoStateMdp();
  const Vec oracle = (Vec(2) << 1.0, 2.0).finished();
  const Vec w = KStepObjective(mdp, DeterministicPolicy{0, 0}, oracle, /*horizon_k=*/2);
  EXPECT_NEAR(w(0), 2.71, 1e-12);
  EXPECT_NEAR(w(1), 1.62, 1e-12);
  // k = 1 is Q^e(s, pi(s))
  const Vec w1 = KStepObjective(mdp, DeterministicPolicy{1, 1}, oracle, /*horizon_k=*/1);
  EXPECT_NEAR(w1(0), 2.0 + 0.9 * 2.0, 1e-12);
  EXPECT_NEAR(w1(1), 0.0 + 0.9 * 1.0, 1e-12);
}

TEST(KStepTest, ObjectiveOfStochasticPolicyByHand) {
  // by hand at k = 2:
  // pi = uniform on the two-state MDP, V^e = 0: W_1 = c_pi = [1.5, 0],
  // W_2 = c_pi + 0.9 P_pi W_1 = [1.5 + 0.9 (0.5 * 1.5 + 0.5 * 0), 0 + 0.9 (0.5 * 0 + 0.5 * 1.5)]
  const FiniteMdp mdp = TwoStateMdp();
  const Vec w = KStepObjective(mdp, Mat::Constant(2, 2, 0.5), Vec::Zero(2), 2);
  EXPECT_NEAR(w(0), 1.5 + 0.9 * 0.75, 1e-12);
  EXPECT_NEAR(w(1), 0.9 * 0.75, 1e-12);
}

TEST(KStepTest, LookaheadOfHandMdp) {
  // V^e = 0. U_1 = [1, 0]; k = 2 at s0: a0 -> 1 + 0.9 * 1 = 1.9 < a1 -> 2 + 0 = 2 (myopic);
  // U_2 = [1.9, 0]; k = 3 at s0: a0 -> 1 + 0.9 * 1.9 = 2.71 > a1 -> 2 (optimal).
  const FiniteMdp mdp = TwoStateMdp();
  const Vec zero = Vec::Zero(2);
  EXPECT_THAT(LookaheadPolicy(mdp, zero, 1), ElementsAre(0, 0));
  EXPECT_THAT(LookaheadPolicy(mdp, zero, 2), ElementsAre(0, 0));
  EXPECT_THAT(LookaheadPolicy(mdp, zero, 3), ElementsAre(1, 0));
  const Vec u2 = KStepOptimalValues(mdp, zero, 2);
  EXPECT_NEAR(u2(0), 1.9, 1e-12);
  EXPECT_NEAR(u2(1), 0.0, 1e-12);
}

TEST(KStepTest, StationaryOfHandMdp) {
  // uniform weighting, V^e = 0, objectives (nu . W_k) worked out by hand:
  //   k = 2: [0,0] 0.95, [0,1] 1.4, [1,0] 1.0, [1,1] 1.9   -> [0, 0]
  //   k = 3: [0,0] 1.355, [0,1] 2.21, [1,0] 1.0, [1,1] 2.71 -> [1, 0] (optimal)
  const FiniteMdp mdp = TwoStateMdp();
  const Vec zero = Vec::Zero(2), nu = Vec::Constant(2, 0.5);
  const StationaryResult k2 = StationaryKStepPolicy(mdp, zero, 2, nu);
  EXPECT_THAT(k2.policy, ElementsAre(0, 0));
  EXPECT_NEAR(k2.weighted_objective, 0.95, 1e-12);
  EXPECT_EQ(k2.policies_evaluated, 4u);
  EXPECT_TRUE(k2.exact);
  const StationaryResult k3 = StationaryKStepPolicy(mdp, zero, 3, nu);
  EXPECT_THAT(k3.policy, ElementsAre(1, 0));
  EXPECT_NEAR(k3.weighted_objective, 1.0, 1e-12);
  EXPECT_NEAR(KStepObjective(mdp, DeterministicPolicy{1, 1}, zero, 3).mean(), 2.71, 1e-12);
}

TEST(KStepTest, KOneIsTheOneStepGreedyPolicy) {
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const FiniteMdp mdp = SmallGarnet(seed);
    Rng rng(seed + 100);
    const Vec oracle = NoisyOracle(SolveOptimal(mdp).values, 0.5, OracleNoise::kUniform, &rng);
    const DeterministicPolicy greedy = GreedyPolicy(mdp, oracle);
    EXPECT_EQ(LookaheadPolicy(mdp, oracle, 1), greedy);
    // at k = 1 the objective is Q^e(s, pi(s)): separable, so the greedy policy is the minimiser
    const Vec nu = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
    EXPECT_EQ(StationaryKStepPolicy(mdp, oracle, 1, nu).policy, greedy);
  }
}

TEST(KStepTest, ExactOracleMakesEveryKOptimal) {
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const FiniteMdp mdp = SmallGarnet(seed, 6, 3);
    const OptimalSolution opt = SolveOptimal(mdp);
    const Vec nu = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
    for (const int k : {1, 2, 3, 5}) {
      EXPECT_EQ(LookaheadPolicy(mdp, opt.values, k), opt.policy) << "k=" << k;
      const StationaryResult stat = StationaryKStepPolicy(mdp, opt.values, k, nu);
      EXPECT_EQ(stat.policy, opt.policy) << "k=" << k;
      // W_k^{pi*} = V* (V* is the fixed point)
      EXPECT_LT(MaxAbsDiff(stat.objective, opt.values), 1e-10);
    }
  }
}

TEST(KStepTest, LargeKMakesBothPoliciesOptimalWhateverTheOracle) {
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const FiniteMdp mdp = SmallGarnet(seed, 6, 2, /*gamma=*/0.8);
    const OptimalSolution opt = SolveOptimal(mdp);
    Rng rng(seed + 7);
    Vec oracle(mdp.num_states());
    for (Index s = 0; s < oracle.size(); ++s) oracle(s) = rng.Uniform(-50.0, 50.0);  // awful
    const Vec nu = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
    // 0.8^300 * 100 is far below any action gap
    EXPECT_EQ(LookaheadPolicy(mdp, oracle, 300), opt.policy);
    EXPECT_EQ(StationaryKStepPolicy(mdp, oracle, 300, nu).policy, opt.policy);
  }
  const FiniteMdp mdp = SmallGarnet(0, 6, 2, 0.8);
  Vec bad = Vec::Zero(mdp.num_states());
  bad(0) = -100.0;  // a lure
  EXPECT_NE(LookaheadPolicy(mdp, bad, 1), SolveOptimal(mdp).policy);
}

TEST(KStepTest, BoundsHoldOnRandomMdps) {
  // Theorem 2 whenever its premise holds, and the lookahead bound always
  int premise_held = 0;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    const FiniteMdp mdp = SmallGarnet(seed, 7, 2, 0.9);
    const OptimalSolution opt = SolveOptimal(mdp);
    Rng rng(seed + 1000);
    const Vec oracle = NoisyOracle(opt.values, 1.0, OracleNoise::kSign, &rng);
    const double eps = MaxAbsDiff(oracle, opt.values);
    const Vec nu = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
    for (const int k : {1, 2, 3, 5}) {
      const Vec v_look = EvaluatePolicy(mdp, LookaheadPolicy(mdp, oracle, k));
      EXPECT_LE((v_look - opt.values).maxCoeff(), LookaheadBound(0.9, k, eps) + 1e-9);
      const StationaryResult stat = StationaryKStepPolicy(mdp, oracle, k, nu);
      if (BeatsInKStepObjective(mdp, stat.policy, opt.policy, oracle, k, 1e-10)) {
        ++premise_held;
        const Vec v_stat = EvaluatePolicy(mdp, stat.policy);
        EXPECT_LE((v_stat - opt.values).maxCoeff(), StationaryBound(0.9, k, eps) + 1e-9);
      }
    }
  }
  EXPECT_GT(premise_held, 30);  // the check is not vacuous
}

TEST(KStepTest, BoundFormulas) {
  EXPECT_NEAR(StationaryBound(0.9, 2, 0.5), 2 * 0.81 * 0.5 / 0.19, 1e-14);
  EXPECT_NEAR(LookaheadBound(0.9, 2, 0.5), 2 * 0.81 * 0.5 / 0.1, 1e-14);
  EXPECT_DOUBLE_EQ(StationaryBound(0.9, 1, 0.3), LookaheadBound(0.9, 1, 0.3));
  EXPECT_EQ(StationaryBound(0.0, 3, 1.0), 0.0);
}

TEST(KStepTest, LocalSearchIsNoBetterThanExhaustive) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const FiniteMdp mdp = SmallGarnet(seed, 7, 3);
    Rng rng(seed);
    const Vec oracle = NoisyOracle(SolveOptimal(mdp).values, 2.0, OracleNoise::kUniform, &rng);
    const Vec nu = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
    StationaryOptions local;
    local.method = StationaryMethod::kLocalSearch;
    const StationaryResult exact = StationaryKStepPolicy(mdp, oracle, 3, nu);
    const StationaryResult approx = StationaryKStepPolicy(mdp, oracle, 3, nu, local);
    EXPECT_FALSE(approx.exact);
    EXPECT_EQ(exact.policies_evaluated, 2187u);  // 3^7
    EXPECT_GE(approx.weighted_objective, exact.weighted_objective - 1e-12);
    // and the exhaustive minimum is a true minimum over all deterministic policies it enumerated:
    // no single-state change improves it
    for (int s = 0; s < mdp.num_states(); ++s) {
      for (int a = 0; a < 3; ++a) {
        DeterministicPolicy p = exact.policy;
        p[s] = a;
        EXPECT_GE(nu.dot(KStepObjective(mdp, p, oracle, 3)), exact.weighted_objective - 1e-12);
      }
    }
  }
}

TEST(KStepTest, BadInputIsRejected) {
  const FiniteMdp mdp = TwoStateMdp();
  const Vec zero = Vec::Zero(2), nu = Vec::Constant(2, 0.5);
  EXPECT_THROW(KStepObjective(mdp, DeterministicPolicy{0, 0}, zero, 0), Error);
  EXPECT_THROW(LookaheadPolicy(mdp, zero, -1), Error);
  EXPECT_THROW(LookaheadPolicy(mdp, Vec::Zero(3), 1), Error);
  EXPECT_THROW(StationaryKStepPolicy(mdp, zero, 2, Vec::Constant(2, 0.3)), Error);
  StationaryOptions tight;
  tight.max_policies = 3;  // 2^2 = 4 policies exceed it
  EXPECT_THROW(StationaryKStepPolicy(mdp, zero, 2, nu, tight), Error);
}

}  // namespace
}  // namespace thor::tabular
