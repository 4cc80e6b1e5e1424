// Per-task observations, rewards, termination rules, reset noise and the v4/v5 differences, on states set
// by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mujoco_test_util.h"
#include "thor/envs/mujoco/hopper.h"
#include "thor/envs/mujoco/inverted_double_pendulum.h"
#include "thor/envs/mujoco/inverted_pendulum.h"
#include "thor/envs/mujoco/swimmer.h"

namespace thor::envs {
namespace {

using testing::InfoKeys;
using testing::InfoValue;

Vec V(std::initializer_list<double> values) {
  Vec v(static_cast<Index>(values.size()));
  Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// ---------------------------------------------------------------- InvertedPendulum

InvertedPendulumEnv MakeIp(int version) {
  InvertedPendulumConfig config;
  config.version = version;
  return InvertedPendulumEnv(config);
}

TEST(InvertedPendulumTest, ObservationIsQposQvel) {
  InvertedPendulumEnv env = MakeIp(5);
  env.SetState(V({0.3, -0.1}), V({0.5, 0.7}));
  Vec obs(4);
  env.Observe(obs);
  EXPECT_EQ(obs, V({0.3, -0.1, 0.5, 0.7}));
  EXPECT_EQ(env.action_space().low[0], -3.0);
  EXPECT_EQ(env.action_space().high[0], 3.0);
}

TEST(InvertedPendulumTest, TerminationAndTheTerminatingStepReward) {
  for (int version : {4, 5}) {
    InvertedPendulumEnv env = MakeIp(version);
    Vec obs(4);
    // upright: healthy, reward 1
    env.SetState(V({0.0, 0.0}), V({0.0, 0.0}));
    StepResult r = env.Step(V({0.0}), obs);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.reward, 1.0);
    // leaning 0.3 rad and falling: terminated; v4 still pays 1, v5 pays 0
    env.SetState(V({0.0, 0.3}), V({0.0, 0.5}));
    r = env.Step(V({0.0}), obs);
    EXPECT_TRUE(r.terminated);
    EXPECT_GT(std::abs(obs[1]), 0.2);
    EXPECT_EQ(r.reward, version == 4 ? 1.0 : 0.0) << version;
    if (version == 5) {
      EXPECT_EQ(InfoValue(env.info(), "reward_survive"), 0.0);
    } else {
      EXPECT_TRUE(env.info().empty());
    }
    // just inside the bound after the step: moving back towards upright from 0.21
    env.SetState(V({0.0, 0.21}), V({0.0, -1.0}));
    r = env.Step(V({0.0}), obs);
    EXPECT_LT(std::abs(obs[1]), 0.2);
    EXPECT_FALSE(r.terminated);
  }
}

TEST(InvertedPendulumTest, ResetNoiseIsUniformWithinTheScaleAndSeeded) {
  InvertedPendulumEnv env = MakeIp(5);
  Vec obs(4), first(4);
  double max_abs = 0.0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    env.Reset(seed, obs);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(obs[i], -0.01);
      EXPECT_LT(obs[i], 0.01);
      max_abs = std::max(max_abs, std::abs(obs[i]));
    }
    EXPECT_EQ(obs, env.GetState());
  }
  EXPECT_GT(max_abs, 0.0099);  // the full width is used
  EXPECT_TRUE(env.info().empty());  // Gymnasium's reset info is empty
  env.Reset(42, first);
  env.Reset(42, obs);
  EXPECT_EQ(obs, first);
  env.Reset(43, obs);
  EXPECT_NE(obs, first);
}

// ---------------------------------------------------------------- InvertedDoublePendulum

InvertedDoublePendulumEnv MakeIdp(int version) {
  InvertedDoublePendulumConfig config;
  config.version = version;
  return InvertedDoublePendulumEnv(config);
}

TEST(InvertedDoublePendulumTest, ObservationLayoutV4AndV5) {
  InvertedDoublePendulumEnv v4 = MakeIdp(4), v5 = MakeIdp(5);
  EXPECT_EQ(v4.obs_dim(), 11);
  EXPECT_EQ(v5.obs_dim(), 9);
  const Vec qpos = V({0.2, 0.3, -0.4}), qvel = V({12.0, -0.5, -20.0});
  v4.SetState(qpos, qvel);
  v5.SetState(qpos, qvel);
  Vec o4(11), o5(9);
  v4.Observe(o4);
  v5.Observe(o5);
  const Vec expected_head = V({0.2, std::sin(0.3), std::sin(-0.4), std::cos(0.3), std::cos(-0.4), 10.0, -0.5, -10.0});
  EXPECT_EQ(o4.head(8), expected_head);
  EXPECT_EQ(o5.head(8), expected_head);
  // x = 0.2 is far from the slider limit: no constraint force
  EXPECT_EQ(o4.tail(3), V({0.0, 0.0, 0.0}));
  EXPECT_EQ(o5[8], 0.0);
}

TEST(InvertedDoublePendulumTest, RewardFromTheTipOfTheLastRk4Stage) {
  InvertedDoublePendulumEnv env = MakeIdp(5);
  Vec obs(9);
  // upright at rest: tip at height 1.2, reward ≈ 10 - (1.2 - 2)² = 9.36 after one short step
  env.SetState(V({0.0, 0.0, 0.0}), V({0.0, 0.0, 0.0}));
  StepResult r = env.Step(V({0.0}), obs);
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward, 9.36, 1e-3);

  // a moving state near the slider limit, so that the constraint force is active
  env.SetState(V({0.985, 0.05, -0.1}), V({1.0, 0.4, -0.6}));
  r = env.Step(V({0.7}), obs);
  const mjData* d = env.data();
  const int tip = mj_name2id(env.model(), mjOBJ_SITE, "tip");
  const double x = d->site_xpos[3 * tip], y = d->site_xpos[3 * tip + 2];
  const double v1 = d->qvel[1], v2 = d->qvel[2];
  const double dist = 0.01 * x * x + (y - 2) * (y - 2);
  const double vel = 1e-3 * v1 * v1 + 5e-3 * v2 * v2;
  EXPECT_NEAR(r.reward, 10.0 - dist - vel, 1e-12);
  EXPECT_NEAR(InfoValue(env.info(), "distance_penalty"), -dist, 1e-12);
  EXPECT_NEAR(InfoValue(env.info(), "velocity_penalty"), -vel, 1e-12);
  EXPECT_EQ(InfoValue(env.info(), "reward_survive"), 10.0);
  ASSERT_NE(d->qfrc_constraint[0], 0.0);
  EXPECT_EQ(obs[8], std::clamp(d->qfrc_constraint[0], -10.0, 10.0));

  // a fresh forward pass at the final qpos gives other derived values: the env must not have done one
  testing::DataCopy fresh(env.model(), d);
  mj_forward(env.model(), fresh.data);
  const double fresh_x = fresh.data->site_xpos[3 * tip], fresh_y = fresh.data->site_xpos[3 * tip + 2];
  EXPECT_NE(fresh_x, x);
  EXPECT_NE(fresh_y, y);
  EXPECT_NE(fresh.data->qfrc_constraint[0], d->qfrc_constraint[0]);
  const double fresh_reward = 10.0 - (0.01 * fresh_x * fresh_x + (fresh_y - 2) * (fresh_y - 2)) - vel;
  EXPECT_NE(fresh_reward, r.reward);
}

TEST(InvertedDoublePendulumTest, TerminationWhenTheTipDropsToOne) {
  InvertedDoublePendulumEnv v4 = MakeIdp(4), v5 = MakeIdp(5);
  Vec o4(11), o5(9);
  // first pole nearly horizontal: tip far below 1
  for (InvertedDoublePendulumEnv* env : {&v4, &v5}) env->SetState(V({0.0, 1.5, 0.0}), V({0.0, 0.0, 0.0}));
  const StepResult r4 = v4.Step(V({0.2}), o4), r5 = v5.Step(V({0.2}), o5);
  EXPECT_TRUE(r4.terminated);
  EXPECT_TRUE(r5.terminated);
  EXPECT_EQ(v4.GetState(), v5.GetState());
  EXPECT_NEAR(r4.reward - r5.reward, 10.0, 1e-12);  // v4 still pays the alive bonus
  EXPECT_LT(r5.reward, 0.0);
  // upright: not terminated
  for (InvertedDoublePendulumEnv* env : {&v4, &v5}) env->SetState(V({0.0, 0.0, 0.0}), V({0.0, 0.0, 0.0}));
  EXPECT_FALSE(v5.Step(V({0.0}), o5).terminated);
}

TEST(InvertedDoublePendulumTest, ResetNoiseUniformOnQposNormalOnQvel) {
  InvertedDoublePendulumEnv env = MakeIdp(5);
  Vec obs(9);
  double sum = 0.0, sum_sq = 0.0, max_qpos = 0.0, max_qvel = 0.0;
  int count = 0;
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    env.Reset(seed, obs);
    const Vec s = env.GetState();
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(s[i], -0.1);
      EXPECT_LT(s[i], 0.1);
      max_qpos = std::max(max_qpos, std::abs(s[i]));
      sum += s[3 + i];
      sum_sq += s[3 + i] * s[3 + i];
      max_qvel = std::max(max_qvel, std::abs(s[3 + i]));
      ++count;
    }
  }
  const double mean = sum / count, std_dev = std::sqrt(sum_sq / count - mean * mean);
  EXPECT_GT(max_qpos, 0.099);
  EXPECT_NEAR(mean, 0.0, 0.01);      // 4 standard errors of 0.1/sqrt(6000)
  EXPECT_NEAR(std_dev, 0.1, 0.005);  // ≈ 5 standard errors
  EXPECT_GT(max_qvel, 0.3);          // a normal, not a U(-0.1, 0.1)
}

// ---------------------------------------------------------------- Swimmer

TEST(SwimmerTest, RewardIsForwardVelocityMinusControlCost) {
  for (int version : {4, 5}) {
    SwimmerConfig config;
    config.version = version;
    SwimmerEnv env(config);
    Vec obs(8);
    env.SetState(V({0.1, -0.2, 0.3, 0.4, -0.5}), V({0.3, 0.1, -0.2, 1.0, -1.0}));
    const double x_before = env.GetState()[0];
    const Vec action = V({0.8, -1.5});
    const StepResult r = env.Step(action, obs);
    const Vec s = env.GetState();
    const double x_velocity = (s[0] - x_before) / (0.01 * 4);
    EXPECT_DOUBLE_EQ(r.reward, x_velocity - 1e-4 * (0.64 + 2.25));
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(obs.head(3), s.segment(2, 3));
    EXPECT_EQ(obs.tail(5), s.tail(5));
    const Info info = env.info();
    EXPECT_DOUBLE_EQ(InfoValue(info, "reward_ctrl"), -1e-4 * 2.89);
    EXPECT_DOUBLE_EQ(InfoValue(info, "x_velocity"), x_velocity);
    EXPECT_DOUBLE_EQ(InfoValue(info, "distance_from_origin"), std::hypot(s[0], s[1]));
    if (version == 4) {
      EXPECT_DOUBLE_EQ(InfoValue(info, "reward_fwd"), x_velocity);
      EXPECT_DOUBLE_EQ(InfoValue(info, "forward_reward"), x_velocity);
    } else {
      EXPECT_DOUBLE_EQ(InfoValue(info, "reward_forward"), x_velocity);
      EXPECT_EQ(InfoKeys(info).size(), 7u);
    }
  }
}

TEST(SwimmerTest, TheFluidDragsTransverseMotionMoreThanAxial) {
  SwimmerEnv env;
  Vec obs(8);
  // sliding along the body axis (world x) against sideways (world y), no actuation
  env.SetState(V({0, 0, 0, 0, 0}), V({1.0, 0, 0, 0, 0}));
  env.Step(V({0, 0}), obs);
  const double axial = env.GetState()[5];
  env.SetState(V({0, 0, 0, 0, 0}), V({0, 1.0, 0, 0, 0}));
  env.Step(V({0, 0}), obs);
  const double transverse = env.GetState()[6];
  EXPECT_LT(axial, 1.0);
  EXPECT_GT(axial, 0.0);
  EXPECT_LT(transverse, axial);
}

TEST(SwimmerTest, NeverTerminatesAndFullObservationOption) {
  SwimmerConfig config;
  config.exclude_current_positions = false;
  SwimmerEnv env(config);
  ASSERT_EQ(env.obs_dim(), 10);
  Vec obs(10);
  env.Reset(0, obs);
  EXPECT_EQ(obs, env.GetState());
  Rng rng(1);
  for (int t = 0; t < 200; ++t) EXPECT_FALSE(env.Step(testing::RandomAction(env, rng), obs).terminated);
}

// ---------------------------------------------------------------- Hopper

HopperEnv MakeHopper(int version) {
  HopperConfig config;
  config.version = version;
  return HopperEnv(config);
}

TEST(HopperTest, HealthUsesStrictBoundsAndUnclippedVelocities) {
  HopperEnv env = MakeHopper(5);
  const Vec qpos0 = V({0.0, 1.25, 0.0, 0.0, 0.0, 0.0}), qvel0 = Vec::Zero(6);
  auto healthy = [&](const Vec& qpos, const Vec& qvel) {
    env.SetState(qpos, qvel);
    return env.IsHealthy();
  };
  EXPECT_TRUE(healthy(qpos0, qvel0));
  Vec q = qpos0;
  q[1] = 0.7;  // z on the bound: unhealthy
  EXPECT_FALSE(healthy(q, qvel0));
  q[1] = 0.7000001;
  EXPECT_TRUE(healthy(q, qvel0));
  q = qpos0;
  q[2] = 0.2;  // angle on the bound
  EXPECT_FALSE(healthy(q, qvel0));
  q[2] = -0.1999;
  EXPECT_TRUE(healthy(q, qvel0));
  q = qpos0;
  q[0] = 500.0;  // x is not checked, z has no upper bound
  q[1] = 150.0;
  EXPECT_TRUE(healthy(q, qvel0));
  Vec v = qvel0;
  v[0] = 100.0;  // velocities are all checked, including rootx and rootz
  EXPECT_FALSE(healthy(qpos0, v));
  v[0] = 99.9;
  EXPECT_TRUE(healthy(qpos0, v));
  v[0] = 0.0;
  v[5] = -100.0;
  EXPECT_FALSE(healthy(qpos0, v));
  // an unclipped velocity of 50 is healthy while the observation shows 10
  v[5] = 50.0;
  EXPECT_TRUE(healthy(qpos0, v));
  Vec obs(11);
  env.Observe(obs);
  EXPECT_EQ(obs[10], 10.0);
  EXPECT_EQ(obs.head(5), qpos0.tail(5));
}

TEST(HopperTest, RewardAndTheTerminatingStep) {
  HopperEnv v4 = MakeHopper(4), v5 = MakeHopper(5);
  Vec obs(11);
  const Vec action = V({0.3, -0.2, 0.9});
  // healthy step from the start pose
  for (HopperEnv* env : {&v4, &v5}) {
    env->SetState(V({0.0, 1.25, 0.0, 0.0, 0.0, 0.0}), V({0.5, 0.0, 0.0, 0.0, 0.0, 0.0}));
    const StepResult r = env->Step(action, obs);
    const double x_velocity = env->GetState()[0] / (0.002 * 4);
    EXPECT_FALSE(r.terminated);
    EXPECT_DOUBLE_EQ(r.reward, (x_velocity + 1.0) - 1e-3 * (0.09 + 0.04 + 0.81));
  }
  // a fallen torso (z = 0.5): terminated; v4 still pays the healthy bonus
  for (HopperEnv* env : {&v4, &v5}) env->SetState(V({0.0, 0.5, 0.0, 0.0, 0.0, 0.0}), Vec::Zero(6));
  const StepResult r4 = v4.Step(action, obs), r5 = v5.Step(action, obs);
  EXPECT_TRUE(r4.terminated);
  EXPECT_TRUE(r5.terminated);
  EXPECT_NEAR(r4.reward - r5.reward, 1.0, 1e-12);
  EXPECT_EQ(InfoValue(v5.info(), "reward_survive"), 0.0);
  EXPECT_EQ(InfoKeys(v4.info()), (std::vector<std::string>{"x_position", "x_velocity"}));
  // without termination the unhealthy step is not terminal, and v4 pays no bonus then
  HopperConfig config;
  config.version = 4;
  config.terminate_when_unhealthy = false;
  HopperEnv lenient(config);
  lenient.SetState(V({0.0, 0.5, 0.0, 0.0, 0.0, 0.0}), Vec::Zero(6));
  const StepResult r = lenient.Step(action, obs);
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward - r4.reward, -1.0, 1e-12);
}

TEST(HopperTest, ResetNoiseAroundTheStartPose) {
  HopperEnv env = MakeHopper(5);
  Vec obs(11);
  double max_dev = 0.0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    env.Reset(seed, obs);
    const Vec s = env.GetState();
    for (int i = 0; i < 12; ++i) {
      const double centre = i == 1 ? 1.25 : 0.0;
      EXPECT_GE(s[i] - centre, -5e-3 - 1e-15);
      EXPECT_LT(s[i] - centre, 5e-3 + 1e-15);
      max_dev = std::max(max_dev, std::abs(s[i] - centre));
    }
    EXPECT_TRUE(env.IsHealthy());
  }
  EXPECT_GT(max_dev, 4.9e-3);
  const Info info = env.info();
  EXPECT_EQ(InfoKeys(info), (std::vector<std::string>{"x_position", "z_distance_from_origin"}));
}

// ---------------------------------------------------------------- v4 against v5

TEST(MujocoVersionsTest, SamePhysicsUnderBothVersions) {
  for (const std::string family : {"InvertedPendulum", "InvertedDoublePendulum", "Swimmer", "Hopper"}) {
    std::unique_ptr<Env> v4 = testing::MujocoRegistry().Make(family + "-v4");
    std::unique_ptr<Env> v5 = testing::MujocoRegistry().Make(family + "-v5");
    Vec o4(v4->obs_dim()), o5(v5->obs_dim());
    v4->Reset(7, o4);
    v5->Reset(7, o5);
    Rng rng(3);
    for (int t = 0; t < 50; ++t) {
      const Vec action = testing::RandomAction(*v4, rng);
      const StepResult r4 = v4->StepRaw(action, o4), r5 = v5->StepRaw(action, o5);
      ASSERT_EQ(v4->GetState(), v5->GetState()) << family << " step " << t;
      EXPECT_EQ(o4.head(o5.size()), o5) << family;
      if (!r4.terminated) {
        EXPECT_EQ(r4.reward, r5.reward) << family;
      }
      EXPECT_EQ(r4.terminated, r5.terminated);
      if (r4.terminated) break;
    }
  }
}

}  // namespace
}  // namespace thor::envs
