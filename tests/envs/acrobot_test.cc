// Acrobot one-step checks worked out by hand from docs/tasks.md §4, and the libm square.
#include "thor/envs/acrobot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/rng.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

constexpr double kPi = 3.141592653589793;

// libm pow, out of the compiler's reach
double (*volatile pow_ptr)(double, double) = &::pow;

Vec State(double a, double b, double c, double d) {
  Vec s(4);
  s << a, b, c, d;
  return s;
}

StepResult StepFrom(Env& env, const Vec& state, int action, Vec* obs) {
  env.Reset(/*seed=*/0, *obs);
  env.SetState(state);
  Vec a(1);
  a[0] = action;
  return env.StepRaw(a, *obs);
}

TEST(AcrobotTest, SpacesAndConstants) {
  std::unique_ptr<Env> env = MakeEnv("Acrobot-v1");
  EXPECT_EQ(env->action_space().n, 3);
  ASSERT_EQ(env->obs_dim(), 6);
  EXPECT_EQ(env->observation_space().high[0], 1.0);
  EXPECT_EQ(env->observation_space().high[4], static_cast<double>(static_cast<float>(4 * kPi)));
  EXPECT_EQ(env->observation_space().high[5], static_cast<double>(static_cast<float>(9 * kPi)));
  EXPECT_EQ(Acrobot::kMaxVel1, 12.566370614359172);
  EXPECT_EQ(Acrobot::kMaxVel2, 28.274333882308138);
  EXPECT_EQ(env->horizon(), 500);
  EXPECT_EQ(MakeEnv("Acrobot-v1", EnvOptions{.horizon = 200})->horizon(), 200);
}

// LibmSquare must be libm's pow(x, 2.0) exactly, including where that differs from x*x.
TEST(AcrobotTest, LibmSquareIsLibmPow) {
  Rng rng(/*seed=*/5);
  int differs_from_product = 0;
  for (int i = 0; i < 400000; ++i) {
    // magnitudes over many binades, like the velocities and d2 of the dynamics
    const double x = (rng.Uniform() - 0.5) * std::ldexp(1.0, static_cast<int>(rng.UniformInt(40)) - 20);
    const double expected = pow_ptr(x, 2.0);
    ASSERT_EQ(LibmSquare(x), expected) << std::hexfloat << x;
    differs_from_product += expected != x * x;
  }
  // pow(x, 2.0) is not x*x in about 0.1% of cases: the test would catch an x*x implementation
  EXPECT_GT(differs_from_product, 50);
  for (double x : {0.0, -0.0, 1.0, -2.0, 0x1p-600, 0x1p+600, 1e-320, double{INFINITY}, -double{INFINITY}})
    EXPECT_EQ(LibmSquare(x), pow_ptr(x, 2.0)) << x;
  EXPECT_TRUE(std::isnan(LibmSquare(NAN)));
}

// At rest with no torque the only forcing is cos(theta - pi/2) at theta = 0, which is
// cos(-pi/2) = 6.12e-17 in floating point, not sin(0) = 0: Gymnasium's Acrobot creeps. By hand,
// with eps = cos(-pi/2): d1 = 4.5, d2 = 1.75, phi2 = 4.9 eps, phi1 = 19.6 eps, ddtheta2 =
// (1.75/4.5·19.6 - 4.9) eps / (1.25 - 1.75²/4.5) = 4.78 eps, ddtheta1 = -(1.75·4.78 + 19.6) eps/4.5
// = -6.21 eps; over 0.2 s dtheta1 ~ -1.24 eps (to first order; gravity feedback is O(dt²·g)).
TEST(AcrobotTest, RestStateCreepsByHand) {
  Acrobot env(FindSpec("Acrobot-v1"));
  Vec obs(6);
  const StepResult r = StepFrom(env, State(0, 0, 0, 0), /*action=*/1, &obs);
  const double eps = std::cos(-kPi / 2);
  ASSERT_GT(eps, 0.0);
  const Vec s = env.GetState();
  EXPECT_LT(s[2], -1.0 * eps);
  EXPECT_GT(s[2], -1.5 * eps);
  EXPECT_LT(s[0], 0.0);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(obs[0], 1.0);  // cos of a tiny angle
}

// Torque +1 from rest: to first order ddtheta2 = 1/(1.25 - 1.75²/4.5) = 1.7561 and ddtheta1 =
// -1.75·1.7561/4.5 = -0.6829, so after 0.2 s dtheta2 ~ 0.351, dtheta1 ~ -0.137 (gravity then
// pulls the links back, shrinking both by a few percent).
TEST(AcrobotTest, TorqueFromRestByHand) {
  Acrobot env(FindSpec("Acrobot-v1"));
  Vec obs(6);
  StepFrom(env, State(0, 0, 0, 0), /*action=*/2, &obs);
  const Vec s = env.GetState();
  EXPECT_NEAR(s[3], 0.2 * 1.0 / (1.25 - 1.75 * 1.75 / 4.5), 0.03);
  EXPECT_NEAR(s[2], -0.2 * 1.75 / 4.5 / (1.25 - 1.75 * 1.75 / 4.5), 0.015);
  // torque -1 mirrors it exactly up to the creep (below 1e-15)
  const Vec plus = s;
  StepFrom(env, State(0, 0, 0, 0), /*action=*/0, &obs);
  EXPECT_NEAR(env.GetState()[3], -plus[3], 1e-15);
}

TEST(AcrobotTest, AnglesWrapAndVelocitiesClamp) {
  Acrobot env(FindSpec("Acrobot-v1"));
  Vec obs(6);
  // theta1 just below pi moving up: wraps to just above -pi
  StepFrom(env, State(kPi - 0.01, 0, 1.0, 0), /*action=*/1, &obs);
  EXPECT_LT(env.GetState()[0], -kPi + 0.3);
  EXPECT_GE(env.GetState()[0], -kPi);
  // a velocity beyond the bound is clamped to it exactly
  StepFrom(env, State(0, 0, 20.0, -40.0), /*action=*/1, &obs);
  EXPECT_EQ(env.GetState()[2], 4 * kPi);
  EXPECT_EQ(env.GetState()[3], -(9 * kPi));
  EXPECT_EQ(obs[4], static_cast<double>(static_cast<float>(4 * kPi)));
  // the observation is float32 of cos/sin of the wrapped angles
  const Vec s = env.GetState();
  EXPECT_EQ(obs[0], static_cast<double>(static_cast<float>(std::cos(s[0]))));
  EXPECT_EQ(obs[3], static_cast<double>(static_cast<float>(std::sin(s[1]))));
}

// Terminal when the free end is more than one link above the pivot: reward 0 there, -1 otherwise.
TEST(AcrobotTest, TerminalAtTheTop) {
  Acrobot env(FindSpec("Acrobot-v1"));
  Vec obs(6);
  // upright (theta1 = pi, theta2 = 0): height 2 > 1, it barely moves in one step
  StepResult r = StepFrom(env, State(kPi, 0, 0, 0), /*action=*/1, &obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  // both links horizontal: height ~0, and falling
  r = StepFrom(env, State(kPi / 2, 0, 0, 0), /*action=*/1, &obs);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);
}

TEST(AcrobotTest, ResetIsFloat32InTheBox) {
  Acrobot env(FindSpec("Acrobot-v1"));
  Vec obs(6);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    env.Reset(seed, obs);
    const Vec s = env.GetState();
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(s[i], static_cast<double>(static_cast<float>(s[i])));
      EXPECT_GE(s[i], -0.1);
      EXPECT_LE(s[i], 0.1);
    }
    EXPECT_EQ(obs[0], static_cast<double>(static_cast<float>(std::cos(s[0]))));
  }
}

}  // namespace
}  // namespace thor::envs
