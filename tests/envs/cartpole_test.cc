// CartPole one-step physics against values worked out by hand from docs/tasks.md §2.
#include "thor/envs/cartpole.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

Vec State(double x, double x_dot, double theta, double theta_dot) {
  Vec s(4);
  s << x, x_dot, theta, theta_dot;
  return s;
}

StepResult StepFrom(Env& env, const Vec& state, int action, Vec* obs) {
  env.Reset(/*seed=*/0, *obs);
  env.SetState(state);
  Vec a(1);
  a[0] = action;
  return env.StepRaw(a, *obs);
}

TEST(CartPoleTest, Constants) {
  // 12 * 2 * pi / 360 left to right, not radians(12) (which is 0.20943951023931956)
  EXPECT_EQ(CartPole::kThetaThreshold, 0.20943951023931953);
  EXPECT_EQ(CartPole::kTotalMass, 1.1);
  EXPECT_EQ(CartPole::kPoleMassLength, 0.05);
}

TEST(CartPoleTest, SpacesAreGymnasiums) {
  std::unique_ptr<Env> env = MakeEnv("CartPole-v1");
  ASSERT_TRUE(env->action_space().is_discrete());
  EXPECT_EQ(env->action_space().n, 2);
  const Space& obs = env->observation_space();
  ASSERT_EQ(obs.dim(), 4);
  EXPECT_EQ(obs.high[0], static_cast<double>(4.8f));
  EXPECT_EQ(obs.high[2], static_cast<double>(0.41887903f));
  EXPECT_TRUE(std::isinf(obs.high[1]) && std::isinf(obs.high[3]));
  EXPECT_EQ(obs.low[0], -obs.high[0]);
}

// From rest (cos = 1, sin = 0): temp = F/1.1, thetaacc = -temp / (0.5 (4/3 - 0.1/1.1)) = -60F/41 per
// unit force... for F = 10: thetaacc = -600/41, xacc = 100/11 + 0.05·(600/41)/1.1 = 4400/451.
TEST(CartPoleTest, FirstStepFromRestByHand) {
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  StepFrom(env, State(0, 0, 0, 0), /*action=*/1, &obs);
  const Vec s = env.GetState();
  EXPECT_EQ(s[0], 0.0);  // explicit Euler: x advances with the old velocity 0
  EXPECT_EQ(s[2], 0.0);
  EXPECT_NEAR(s[1], 0.02 * 4400.0 / 451.0, 1e-16);
  EXPECT_NEAR(s[3], -0.02 * 600.0 / 41.0, 1e-16);
  // pushing left mirrors it exactly
  StepFrom(env, State(0, 0, 0, 0), /*action=*/0, &obs);
  EXPECT_EQ(env.GetState()[1], -s[1]);
  EXPECT_EQ(env.GetState()[3], -s[3]);
}

// Explicit Euler moves x and theta with the old velocities; the velocities themselves change by
// tau times the accelerations, which for theta = 0 do not depend on theta_dot (sin = 0).
TEST(CartPoleTest, EulerUsesOldVelocities) {
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  StepFrom(env, State(0.1, 0.5, 0.0, -0.25), /*action=*/1, &obs);
  const Vec s = env.GetState();
  EXPECT_EQ(s[0], 0.1 + 0.02 * 0.5);
  EXPECT_EQ(s[2], 0.02 * -0.25);
  EXPECT_NEAR(s[1], 0.5 + 0.02 * 4400.0 / 451.0, 1e-15);
  EXPECT_NEAR(s[3], -0.25 - 0.02 * 600.0 / 41.0, 1e-15);

  CartPole semi(FindSpec("CartPole-v1"), CartPoleConfig{.semi_implicit_euler = true});
  StepFrom(semi, State(0.1, 0.5, 0.0, -0.25), /*action=*/1, &obs);
  const Vec t = semi.GetState();
  EXPECT_EQ(t[1], s[1]);
  EXPECT_EQ(t[0], 0.1 + 0.02 * t[1]);  // semi-implicit: the new velocity
  EXPECT_EQ(t[2], 0.02 * t[3]);
}

TEST(CartPoleTest, ObservationIsFloat32OfState) {
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  const Vec start = State(0.1, 0.2, 0.03, 0.4);
  StepFrom(env, start, /*action=*/0, &obs);
  const Vec s = env.GetState();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(obs[i], static_cast<double>(static_cast<float>(s[i])));
  EXPECT_NE(obs[0], s[0]);  // 0.1 + 0.004 is not a float32
}

// The failure test is strict and on the float64 state.
TEST(CartPoleTest, TerminationThresholds) {
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  // x lands exactly on 2.4 (x_dot = 0): not terminated; just beyond: terminated
  EXPECT_FALSE(StepFrom(env, State(2.4, 0, 0, 0), 1, &obs).terminated);
  EXPECT_TRUE(StepFrom(env, State(std::nextafter(2.4, 3.0), 0, 0, 0), 1, &obs).terminated);
  EXPECT_FALSE(StepFrom(env, State(-2.4, 0, 0, 0), 0, &obs).terminated);
  EXPECT_TRUE(StepFrom(env, State(-std::nextafter(2.4, 3.0), 0, 0, 0), 0, &obs).terminated);
  // theta exactly at the threshold with theta_dot = 0 stays at it: not terminated
  EXPECT_FALSE(StepFrom(env, State(0, 0, CartPole::kThetaThreshold, 0), 1, &obs).terminated);
  EXPECT_TRUE(
      StepFrom(env, State(0, 0, std::nextafter(CartPole::kThetaThreshold, 1.0), 0), 1, &obs)
          .terminated);
  // the float32 observation of a theta just beyond the threshold may round inside: the float64 test
  // decides, as in Gymnasium
  EXPECT_TRUE(StepFrom(env, State(0, 0, -std::nextafter(CartPole::kThetaThreshold, 1.0), 0), 0, &obs)
                  .terminated);
}

// Reward 1 on the terminating step, 0 on every step after it (until reset), even if the state
// comes back inside the bounds; Sutton-Barto: 0 while alive, -1 on and after termination.
TEST(CartPoleTest, RewardPastTermination) {
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  Vec right(1), left(1);
  right[0] = 1;
  left[0] = 0;
  EXPECT_EQ(StepFrom(env, State(2.45, 0, 0, 0), 1, &obs).reward, 1.0);
  EXPECT_EQ(env.StepRaw(right, obs).reward, 0.0);
  // come back inside the track: not terminated, reward 1 again (Gymnasium's `if not terminated`)
  env.SetState(State(0, 0, 0, 0));
  const StepResult back = env.StepRaw(left, obs);
  EXPECT_FALSE(back.terminated);
  EXPECT_EQ(back.reward, 1.0);
  // still counted as past termination: the next terminal step gives 0
  env.SetState(State(3, 0, 0, 0));
  EXPECT_EQ(env.StepRaw(left, obs).reward, 0.0);
  // reset clears the count
  env.Reset(obs);
  env.SetState(State(3, 0, 0, 0));
  EXPECT_EQ(env.StepRaw(left, obs).reward, 1.0);

  CartPole sb(FindSpec("CartPole-v1"), CartPoleConfig{.sutton_barto_reward = true});
  EXPECT_EQ(StepFrom(sb, State(0, 0, 0, 0), 1, &obs).reward, 0.0);
  EXPECT_EQ(StepFrom(sb, State(3, 0, 0, 0), 1, &obs).reward, -1.0);
  EXPECT_EQ(sb.StepRaw(right, obs).reward, -1.0);
}

TEST(CartPoleTest, ResetDrawsUniformlyOverTheWholeBox) {
  // every coordinate U(-0.05, 0.05): 1000 draws stay inside and reach beyond +-0.046, which no box
  // narrower than that can (all 1000 miss one end's outer 0.004 with chance 0.96^1000 = 2e-18), with
  // the uniform's mean and variance
  CartPole env(FindSpec("CartPole-v1"));
  Vec obs(4);
  const int n = 1000;
  Vec lo = Vec::Constant(4, 1.0), hi = Vec::Constant(4, -1.0), sum = Vec::Zero(4), sq = Vec::Zero(4);
  for (uint64_t seed = 0; seed < uint64_t(n); ++seed) {
    env.Reset(seed, obs);
    const Vec s = env.GetState();
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(s[i], -0.05);
      EXPECT_LT(s[i], 0.05);
      EXPECT_EQ(obs[i], static_cast<double>(static_cast<float>(s[i])));
    }
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
    sum += s;
    sq += s.cwiseProduct(s);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(lo[i], -0.046) << i;
    EXPECT_GT(hi[i], 0.046) << i;
    // mean 0 (std of the mean 0.1 / sqrt(12 n) = 9e-4), variance 0.01 / 12 = 8.3e-4 (std about 2.4e-5)
    EXPECT_NEAR(sum[i] / n, 0.0, 4e-3) << i;
    EXPECT_NEAR(sq[i] / n, 0.01 / 12, 1.2e-4) << i;
  }
  // the four coordinates are separate draws
  env.Reset(3, obs);
  EXPECT_NE(obs[0], obs[1]);
  EXPECT_NE(obs[2], obs[3]);
}

}  // namespace
}  // namespace thor::envs
