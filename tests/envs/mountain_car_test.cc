// MountainCar one-step physics against values worked out by hand from docs/tasks.md §3.
#include "thor/envs/mountain_car.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "thor/core/error.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

StepResult StepFrom(Env& env, double position, double velocity, int action) {
  Vec obs(2), s(2), a(1);
  env.Reset(/*seed=*/0, obs);
  s << position, velocity;
  env.SetState(s);
  a[0] = action;
  return env.StepRaw(a, obs);
}

TEST(MountainCarTest, SpacesAreGymnasiums) {
  std::unique_ptr<Env> env = MakeEnv("MountainCar-v0");
  EXPECT_EQ(env->action_space().n, 3);
  EXPECT_EQ(env->observation_space().low[0], static_cast<double>(-1.2f));
  EXPECT_EQ(env->observation_space().high[1], static_cast<double>(0.07f));
  EXPECT_EQ(env->horizon(), 200);
}

// At the valley bottom x = -pi/6, cos(3x) = cos(-pi/2) ~ 6e-17: gravity vanishes and the action
// alone sets the velocity to (a - 1)·0.001 (plus the tiny gravity term).
TEST(MountainCarTest, ValleyBottomByHand) {
  MountainCar env(FindSpec("MountainCar-v0"));
  const double bottom = -3.141592653589793 / 6;
  StepFrom(env, bottom, 0.0, /*action=*/2);
  const Vec s = env.GetState();
  EXPECT_NEAR(s[1], 0.001, 1e-18);
  EXPECT_EQ(s[0], bottom + s[1]);  // the new velocity moves the car
  StepFrom(env, bottom, 0.0, /*action=*/0);
  EXPECT_NEAR(env.GetState()[1], -0.001, 1e-18);
}

// From rest at -0.5, no push: velocity = cos(-1.5)·(-0.0025) with cos(1.5) = 0.0707372016677029.
TEST(MountainCarTest, GravityByHand) {
  MountainCar env(FindSpec("MountainCar-v0"));
  const StepResult r = StepFrom(env, -0.5, 0.0, /*action=*/1);
  const Vec s = env.GetState();
  EXPECT_NEAR(s[1], -0.0025 * 0.0707372016677029, 1e-18);
  EXPECT_EQ(s[0], -0.5 + s[1]);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
}

TEST(MountainCarTest, SpeedIsClipped) {
  MountainCar env(FindSpec("MountainCar-v0"));
  StepFrom(env, -0.5, 0.0695, /*action=*/2);  // 0.0695 + 0.001 + small > 0.07
  EXPECT_EQ(env.GetState()[1], 0.07);
  EXPECT_EQ(env.GetState()[0], -0.5 + 0.07);
  StepFrom(env, -0.5, -0.0695, /*action=*/0);
  EXPECT_EQ(env.GetState()[1], -0.07);
}

TEST(MountainCarTest, LeftWallIsInelastic) {
  MountainCar env(FindSpec("MountainCar-v0"));
  StepFrom(env, -1.19, -0.05, /*action=*/0);
  EXPECT_EQ(env.GetState()[0], -1.2);
  EXPECT_EQ(env.GetState()[1], 0.0);
  // at the wall with a positive velocity nothing is zeroed
  StepFrom(env, -1.2, 0.0, /*action=*/2);
  EXPECT_GT(env.GetState()[1], 0.0);
  EXPECT_GT(env.GetState()[0], -1.2);
}

TEST(MountainCarTest, RightEdgeKeepsVelocityAndGoalTerminates) {
  MountainCar env(FindSpec("MountainCar-v0"));
  const StepResult r = StepFrom(env, 0.59, 0.06, /*action=*/2);
  EXPECT_EQ(env.GetState()[0], 0.6);
  EXPECT_GT(env.GetState()[1], 0.06);  // not zeroed at the right edge
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);  // -1 also on the goal step
  // stepping on: still -1 and terminated
  Vec a(1), obs(2);
  a[0] = 2;
  const StepResult again = env.StepRaw(a, obs);
  EXPECT_TRUE(again.terminated);
  EXPECT_EQ(again.reward, -1.0);
  // beyond 0.5 but moving left: not terminated
  EXPECT_FALSE(StepFrom(env, 0.55, -0.01, /*action=*/0).terminated);
}

TEST(MountainCarTest, GoalVelocity) {
  MountainCar env(FindSpec("MountainCar-v0"), MountainCarConfig{.goal_velocity = 0.05});
  EXPECT_FALSE(StepFrom(env, 0.55, 0.02, /*action=*/2).terminated);
  EXPECT_TRUE(StepFrom(env, 0.55, 0.06, /*action=*/2).terminated);
}

TEST(MountainCarTest, ConfigValidates) {
  std::string error;
  EXPECT_TRUE(MountainCarConfig{}.Validate(&error));
  EXPECT_FALSE(MountainCarConfig{.goal_velocity = NAN}.Validate(&error));
  EXPECT_NE(error.find("goal_velocity"), std::string::npos);
  EXPECT_THROW(MountainCar(FindSpec("MountainCar-v0"), MountainCarConfig{.goal_velocity = INFINITY}),
               Error);
}

TEST(MountainCarTest, ResetDrawsPositionWithZeroVelocity) {
  // position U(-0.6, -0.4), velocity 0: 1000 draws stay inside and reach into the outer 0.008 at both
  // ends, which no box narrower by that much can (all 1000 miss one end's 0.008 with chance
  // 0.96^1000 = 2e-18), with the uniform's mean
  MountainCar env(FindSpec("MountainCar-v0"));
  Vec obs(2);
  const int n = 1000;
  double lo = 0, hi = -1, sum = 0;
  for (uint64_t seed = 0; seed < uint64_t(n); ++seed) {
    env.Reset(seed, obs);
    const double x = env.GetState()[0];
    EXPECT_GE(x, -0.6);
    EXPECT_LT(x, -0.4);
    EXPECT_EQ(env.GetState()[1], 0.0);
    EXPECT_EQ(obs[0], static_cast<double>(static_cast<float>(x)));
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  EXPECT_LT(lo, -0.592);
  EXPECT_GT(hi, -0.408);
  EXPECT_NEAR(sum / n, -0.5, 8e-3);  // std of the mean 0.2 / sqrt(12 n) = 1.8e-3
}

}  // namespace
}  // namespace thor::envs
