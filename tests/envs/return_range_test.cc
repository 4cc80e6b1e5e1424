// The return range of a task from its reward bounds, on hand-computed values: the sparse tasks' single
// reward at H, rewards on every step (CartPole's +1, MountainCar's -1, Acrobot's [-1, 0]), and the
// edges (gamma 0, unbounded rewards, bad arguments).
#include "thor/envs/return_range.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "thor/core/error.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

EnvSpec Bounds(double lo, double hi, bool at_horizon_only = false) {
  EnvSpec spec;
  spec.id = "hand";
  spec.reward_min = lo;
  spec.reward_max = hi;
  spec.reward_at_horizon_only = at_horizon_only;
  return spec;
}

void ExpectRange(const ReturnRange& r, const std::vector<double>& lo, const std::vector<double>& hi) {
  ASSERT_EQ(r.lo.size(), Index(lo.size()));
  ASSERT_EQ(r.hi.size(), Index(hi.size()));
  for (size_t t = 0; t < lo.size(); ++t) {
    EXPECT_DOUBLE_EQ(r.lo[t], lo[t]) << "t = " << t;
    EXPECT_DOUBLE_EQ(r.hi[t], hi[t]) << "t = " << t;
  }
}

TEST(ReturnRangeTest, RewardAtTheHorizonOnlyIsDiscountedFromThere) {
  // [0, gamma^(H-1-t)]: H = 4, gamma 0.5
  ExpectRange(TaskReturnRange(Bounds(0, 1, true), 4, 0.5), {0, 0, 0, 0, 0}, {0.125, 0.25, 0.5, 1, 0});
}

TEST(ReturnRangeTest, RewardsOnEveryStepSumWithEarlyTermination) {
  // CartPole's +1 per step: 1, 1 + 0.5, 1 + 0.5 * 1.5; terminating early returns at least one reward
  ExpectRange(TaskReturnRange(Bounds(0, 1), 3, 0.5), {0, 0, 0, 0}, {1.75, 1.5, 1, 0});
  // MountainCar's -1 per step: a short episode is -1, a long one -1.75
  ExpectRange(TaskReturnRange(Bounds(-1, -1), 3, 0.5), {-1.75, -1.5, -1, 0}, {-1, -1, -1, 0});
  // Acrobot's [-1, 0]
  ExpectRange(TaskReturnRange(Bounds(-1, 0), 3, 1.0), {-3, -2, -1, 0}, {0, 0, 0, 0});
}

TEST(ReturnRangeTest, UnboundedRewardsGiveNoBoundAndGammaZeroOnlyTheStepsOwn) {
  const double inf = std::numeric_limits<double>::infinity();
  const ReturnRange open = TaskReturnRange(Bounds(-inf, inf), 3, 0.9);
  EXPECT_FALSE(open.bounded());
  EXPECT_EQ(open.lo[0], -inf);
  EXPECT_EQ(open.hi[2], inf);
  EXPECT_EQ(open.lo[3], 0.0);
  EXPECT_TRUE(TaskReturnRange(Bounds(-inf, 0), 3, 0.9).bounded());
  // gamma 0: the next step's unbounded reward counts nothing (no NaN from 0 * inf)
  ExpectRange(TaskReturnRange(Bounds(-2, 1), 2, 0.0), {-2, -2, 0}, {1, 1, 0});
  EXPECT_THROW(TaskReturnRange(Bounds(0, 1), 0, 0.5), Error);
  EXPECT_THAT([] {
    try {
      TaskReturnRange(Bounds(0, 1), 5, 1.5);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  }(), ::testing::HasSubstr("discount 1.5 (expected in [0, 1])"));
}

// The registered sparse tasks declare what their rewards do: [0, 1], at the horizon only.
TEST(ReturnRangeTest, SparseTasksAreRewardedAtTheHorizonOnly) {
  for (const char* id : {"SR-CartPole", "SR-InvertedPendulum", "SR-InvertedDoublePendulum"}) {
    SCOPED_TRACE(id);
    if (!BuiltinRegistry().Contains(id)) GTEST_SKIP() << id << " is not built in (no MuJoCo)";
    const EnvSpec& spec = BuiltinRegistry().Spec(id);
    EXPECT_TRUE(spec.reward_at_horizon_only);
    EXPECT_EQ(spec.reward_min, 0.0);
    EXPECT_EQ(spec.reward_max, 1.0);
    const ReturnRange r = TaskReturnRange(spec, 1000, 0.999);
    EXPECT_DOUBLE_EQ(r.hi[0], std::pow(0.999, 999));
    EXPECT_EQ(r.lo.maxCoeff(), 0.0);
  }
  EXPECT_FALSE(BuiltinRegistry().Spec("CartPole-v1").reward_at_horizon_only);
}

}  // namespace
}  // namespace thor::envs
