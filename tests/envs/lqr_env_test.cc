#include "envs/lqr_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thor/core/error.h"

namespace thor::testing {
namespace {

// Return of the feedback u_t = -gains[t] x_t from x0 over the whole episode (checks the time limit).
double FeedbackReturn(LqrEnv& env, double x0, const std::vector<double>& gains) {
  Vec obs(1);
  env.Reset(0, obs);
  env.SetState(Vec::Constant(1, x0));
  env.Observe(obs);
  double total = 0;
  for (int t = 0; t < env.horizon(); ++t) {
    const envs::StepResult r = env.Step(Vec::Constant(1, -gains[t] * obs[0]), obs);
    total += r.reward;
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == env.horizon() - 1);
  }
  return total;
}

std::vector<double> OptimalGains(const LqrEnv& env) {
  std::vector<double> gains;
  for (int t = 0; t < env.horizon(); ++t) gains.push_back(env.OptimalGain(t));
  return gains;
}

TEST(LqrEnvTest, OneStepDynamicsAndReward) {
  LqrEnv env;  // a = 1, b = 0.5, q = 1, r = 0.1
  Vec obs(1);
  env.SetState(Vec::Constant(1, 0.7));
  const envs::StepResult r = env.StepRaw(Vec::Constant(1, 0.3), obs);
  EXPECT_DOUBLE_EQ(obs[0], 0.7 + 0.5 * 0.3);
  EXPECT_DOUBLE_EQ(r.reward, -(0.49 + 0.1 * 0.09));
  EXPECT_EQ(env.GetState()[0], obs[0]);
  // actions outside any bound are taken as given
  env.SetState(Vec::Constant(1, 0.0));
  env.StepRaw(Vec::Constant(1, 100.0), obs);
  EXPECT_EQ(obs[0], 50.0);
}

TEST(LqrEnvTest, RiccatiByHandForTwoSteps) {
  // H = 2: P_2 = 0, K_1 = 0, P_1 = q = 1; K_0 = a b P_1 / (r + b^2 P_1) = 0.5 / 0.35,
  // P_0 = q + a^2 P_1 - (a b P_1)^2 / (r + b^2 P_1) = 2 - 0.25 / 0.35
  LqrConfig config;
  config.horizon = 2;
  LqrEnv env(config);
  EXPECT_EQ(env.RiccatiP(2), 0.0);
  EXPECT_EQ(env.OptimalGain(1), 0.0);
  EXPECT_DOUBLE_EQ(env.RiccatiP(1), 1.0);
  EXPECT_DOUBLE_EQ(env.OptimalGain(0), 0.5 / 0.35);
  EXPECT_DOUBLE_EQ(env.RiccatiP(0), 2.0 - 0.25 / 0.35);
}

TEST(LqrEnvTest, RolloutOfTheOptimalFeedbackEarnsTheRiccatiValue) {
  LqrEnv env;
  for (double x0 : {1.0, -0.6, 0.25}) {
    const double optimal = FeedbackReturn(env, x0, OptimalGains(env));
    EXPECT_NEAR(optimal, env.OptimalReturn(x0), 1e-12 * std::abs(optimal)) << x0;
    EXPECT_NEAR(optimal, -env.RiccatiP(0) * x0 * x0, 1e-12) << x0;
  }
  // the recursion is the optimum, not just a value: from step t the remaining problem is the LQR of
  // horizon H - t (the dynamics do not depend on t), whose P_0 is P_t; changing its first gain from x = 1
  // costs return (about (r + b^2 P_{t+1}) 0.05^2 >= 2.5e-4)
  for (int t = 0; t < env.horizon(); ++t) {
    LqrConfig rest;
    rest.horizon = env.horizon() - t;
    LqrEnv tail(rest);
    EXPECT_NEAR(tail.RiccatiP(0), env.RiccatiP(t), 1e-15) << t;
    EXPECT_NEAR(tail.OptimalGain(0), env.OptimalGain(t), 1e-15) << t;
    const double optimal = FeedbackReturn(tail, 1.0, OptimalGains(tail));
    for (double delta : {-0.05, 0.05}) {
      std::vector<double> gains = OptimalGains(tail);
      gains[0] += delta;
      EXPECT_LT(FeedbackReturn(tail, 1.0, gains), optimal - 2e-4) << "t " << t << " delta " << delta;
    }
  }
  // no feedback at all is much worse: x stays at x0, cost H x0^2
  EXPECT_DOUBLE_EQ(FeedbackReturn(env, 1.0, std::vector<double>(20, 0.0)), -20.0);
  EXPECT_GT(env.OptimalReturn(1.0), -2.0);
}

TEST(LqrEnvTest, StationaryFeedbackValueAndTheExpectedOptimum) {
  LqrEnv env;
  // the stationary value matches a rollout of u = -k x from x0 = 1 (E[x0^2] = 1/3 scales it)
  for (double k : {0.5, 1.2, 1.6}) {
    const double rollout = FeedbackReturn(env, 1.0, std::vector<double>(20, k));
    EXPECT_NEAR(env.StationaryExpectedReturn(k) * 3.0, rollout, 1e-12) << k;
    EXPECT_LT(env.StationaryExpectedReturn(k), env.OptimalExpectedReturn()) << k;
  }
  // the Riccati gain converges over the long horizon, and the stationary feedback with K_0 is within
  // 1e-6 of the time-varying optimum
  EXPECT_NEAR(env.OptimalGain(0), env.OptimalGain(5), 1e-9);
  EXPECT_NEAR(env.StationaryExpectedReturn(env.OptimalGain(0)), env.OptimalExpectedReturn(), 1e-6);
  // the expected optimum over the start distribution U(-1, 1): -P_0 E[x0^2], against resets
  Vec obs(1);
  double mean = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    env.Reset(uint64_t(i), obs);
    EXPECT_LE(std::abs(obs[0]), 1.0);
    mean += env.OptimalReturn(obs[0]) / n;
  }
  EXPECT_DOUBLE_EQ(env.OptimalExpectedReturn(), -env.RiccatiP(0) / 3.0);
  EXPECT_NEAR(mean, env.OptimalExpectedReturn(), 0.02 * std::abs(env.OptimalExpectedReturn()));
}

TEST(LqrEnvTest, BadConfigsThrowNamingTheField) {
  LqrConfig config;
  config.r = 0.0;
  try {
    LqrEnv env(config);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("r must be > 0, got 0"), std::string::npos) << e.what();
  }
  config = LqrConfig{};
  config.b = 0.0;
  EXPECT_THROW(LqrEnv{config}, Error);
}

}  // namespace
}  // namespace thor::testing
