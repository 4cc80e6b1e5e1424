#include "thor/tabular/finite_mdp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tabular/test_mdps.h"
#include "thor/core/error.h"
#include "thor/core/rng.h"
#include "thor/tabular/garnet.h"

namespace thor::tabular {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ThreeStateMdp;
using testing::TwoStateMdp;

std::string ValidationError(const FiniteMdp& mdp) {
  std::string error;
  EXPECT_FALSE(mdp.Validate(&error));
  return error;
}

TEST(FiniteMdpTest, ValidateAcceptsHandMdps) {
  std::string error;
  EXPECT_TRUE(TwoStateMdp().Validate(&error)) << error;
  EXPECT_TRUE(ThreeStateMdp().Validate(&error)) << error;
}

TEST(FiniteMdpTest, ValidateNamesTheBadEntry) {
  FiniteMdp mdp = ThreeStateMdp();
  mdp.transitions[0](0, 1) = 0.6;  // row (s0, a0) now sums to 1.1
  EXPECT_THAT(ValidationError(mdp), HasSubstr("state 0, action 0 sums to 1.1"));

  mdp = ThreeStateMdp();
  mdp.transitions[1](2, 2) = -1.0;
  EXPECT_THAT(ValidationError(mdp), HasSubstr(">= 0"));

  mdp = ThreeStateMdp();
  mdp.discount = 1.0;
  EXPECT_THAT(ValidationError(mdp), HasSubstr("gamma must be in [0, 1)"));

  mdp = ThreeStateMdp();
  mdp.transitions.pop_back();
  EXPECT_THAT(ValidationError(mdp), HasSubstr("one transition matrix per action"));

  mdp = ThreeStateMdp();
  mdp.initial(0) = 0.5;
  EXPECT_THAT(ValidationError(mdp), HasSubstr("initial distribution sums to 0.5"));

  EXPECT_THROW(RequireValid(FiniteMdp{}), Error);
}

TEST(FiniteMdpTest, EvaluatesPoliciesExactly) {
  const FiniteMdp mdp = TwoStateMdp();
  // always a0: s0 pays 1 forever, s1 pays 0
  const Vec v0 = EvaluatePolicy(mdp, DeterministicPolicy{0, 0});
  EXPECT_NEAR(v0(0), 10.0, 1e-12);
  EXPECT_NEAR(v0(1), 0.0, 1e-12);
  // uniform random policy, solved by hand: V1 = (9/11) V0, V0 = 1.5 / (2/11) = 8.25
  const Mat uniform = Mat::Constant(2, 2, 0.5);
  const Vec v = EvaluatePolicy(mdp, uniform);
  EXPECT_NEAR(v(0), 8.25, 1e-12);
  EXPECT_NEAR(v(1), 6.75, 1e-12);
  EXPECT_NEAR(Performance(mdp, v), 8.25, 1e-12);
}

TEST(FiniteMdpTest, OptimalSolutionOfHandMdps) {
  const OptimalSolution two = SolveOptimal(TwoStateMdp());
  EXPECT_NEAR(two.values(0), 2.0, 1e-12);
  EXPECT_NEAR(two.values(1), 0.0, 1e-12);
  EXPECT_THAT(two.policy, ElementsAre(1, 0));
  EXPECT_NEAR(two.q_values(0, 0), 2.8, 1e-12);
  EXPECT_NEAR(two.q_values(0, 1), 2.0, 1e-12);
  EXPECT_NEAR(two.q_values(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(two.q_values(1, 1), 1.8, 1e-12);

  const FiniteMdp three_mdp = ThreeStateMdp();
  const OptimalSolution three = SolveOptimal(three_mdp);
  EXPECT_NEAR(three.values(0), 1.0, 1e-12);
  EXPECT_NEAR(three.values(1), 0.0, 1e-12);
  EXPECT_NEAR(three.values(2), 2.0, 1e-12);
  EXPECT_EQ(three.policy[0], 1);
  EXPECT_NEAR(three.q_values(0, 0), 1.5, 1e-12);
  EXPECT_NEAR(three.q_values(0, 1), 1.0, 1e-12);
  // the other policy at s0: 1 + 0.5 * (0 + 2) / 2 = 1.5
  EXPECT_NEAR(EvaluatePolicy(three_mdp, DeterministicPolicy{0, 0, 0})(0), 1.5, 1e-12);
}

TEST(FiniteMdpTest, GreedyPolicyOfZeroOracleIsMyopic) {
  // Q = c at V = 0: s0 prefers a0 (1 < 2); s1 ties (0 = 0) and takes the lowest index
  EXPECT_THAT(GreedyPolicy(TwoStateMdp(), Vec::Zero(2)), ElementsAre(0, 0));
}

TEST(FiniteMdpTest, ValueIterationMeetsItsErrorBound) {
  GarnetConfig config;
  config.num_states = 30;
  config.num_actions = 3;
  config.branching = 4;
  config.discount = 0.95;
  const FiniteMdp mdp = MakeGarnet(config, /*seed=*/7);
  const OptimalSolution opt = SolveOptimal(mdp);
  const ValueIterationResult vi = ValueIteration(mdp, /*tolerance=*/1e-8);
  ASSERT_TRUE(vi.converged);
  EXPECT_GT(vi.iterations, 100);  // gamma = 0.95 needs hundreds of backups
  EXPECT_LE(MaxAbsDiff(vi.values, opt.values), vi.error_bound + 1e-12);
  EXPECT_LE(vi.error_bound, 1e-8);
  EXPECT_EQ(vi.policy, opt.policy);
  // V* is a fixed point of the Bellman optimality operator
  EXPECT_LT(MaxAbsDiff(QValues(mdp, opt.values).rowwise().minCoeff(), opt.values), 1e-12);
}

TEST(FiniteMdpTest, ValueIterationCapsIterations) {
  const ValueIterationResult vi = ValueIteration(TwoStateMdp(), /*tolerance=*/1e-12,
                                                 /*max_iterations=*/3);
  EXPECT_FALSE(vi.converged);
  EXPECT_EQ(vi.iterations, 3);
}

TEST(FiniteMdpTest, ShapingShiftsValuesByThePotentialAndKeepsRankings) {
  GarnetConfig config;
  config.num_states = 12;
  config.num_actions = 3;
  config.branching = 3;
  const FiniteMdp mdp = MakeGarnet(config, /*seed=*/3);
  const OptimalSolution opt = SolveOptimal(mdp);
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    Vec potential(mdp.num_states());
    for (Index s = 0; s < potential.size(); ++s) potential(s) = rng.Uniform(-5.0, 5.0);
    const FiniteMdp shaped = ShapeCosts(mdp, potential);
    // V'^pi = V^pi - Phi for any policy (telescoping)
    const DeterministicPolicy arbitrary(static_cast<size_t>(mdp.num_states()), trial % 3);
    EXPECT_LT(MaxAbsDiff(EvaluatePolicy(shaped, arbitrary),
                         EvaluatePolicy(mdp, arbitrary) - potential),
              1e-10);
    // same optimal policy, and the same advantages Q* - V* (hence the same ranking)
    const OptimalSolution shaped_opt = SolveOptimal(shaped);
    EXPECT_EQ(shaped_opt.policy, opt.policy);
    const Mat adv = opt.q_values.colwise() - opt.values;
    const Mat shaped_adv = shaped_opt.q_values.colwise() - shaped_opt.values;
    EXPECT_LT((adv - shaped_adv).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(FiniteMdpTest, ShapingWithVStarMakesOneStepGreedyOptimal) {
  // eq. 3: with Phi = V*, V*_M = 0 and pi*_M(s) = argmin_a c'(s, a)
  GarnetConfig config;
  config.num_states = 15;
  config.num_actions = 4;
  config.branching = 3;
  const FiniteMdp mdp = MakeGarnet(config, /*seed=*/5);
  const OptimalSolution opt = SolveOptimal(mdp);
  const FiniteMdp shaped = ShapeCosts(mdp, opt.values);
  const OptimalSolution shaped_opt = SolveOptimal(shaped);
  EXPECT_LT(shaped_opt.values.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(GreedyPolicy(shaped, Vec::Zero(mdp.num_states())), opt.policy);
  EXPECT_EQ(GreedyPolicy(mdp, opt.values), opt.policy);
}

}  // namespace
}  // namespace thor::tabular
