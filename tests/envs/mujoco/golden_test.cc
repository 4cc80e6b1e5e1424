// Golden trajectories of the four MuJoCo tasks, computed with libmujoco 2.2.2 from Gymnasium's own model
// files (gymnasium/envs/mujoco/assets/*.xml) by a program outside the project: mj_resetData, qpos and qvel
// set, mj_forward, then per env step ctrl = the action and frame_skip mj_step calls. The project's models
// are authored independently; these numbers tie their compiled physics to Gymnasium's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "thor/envs/mujoco/hopper.h"
#include "thor/envs/mujoco/inverted_double_pendulum.h"
#include "thor/envs/mujoco/inverted_pendulum.h"
#include "thor/envs/mujoco/swimmer.h"

namespace thor::envs {
namespace {

constexpr double kTol = 1e-12;

Vec V(const std::vector<double>& values) { return Eigen::Map<const Vec>(values.data(), Index(values.size())); }

// The action of the golden program at env step t: scale * high_j * ((7t + 3j) mod 11 - 5) / 5, a
// deterministic in-range sequence that is exact in both programs.
Vec GoldenAction(const Env& env, int t, double scale) {
  Vec action(env.act_dim());
  for (int j = 0; j < env.act_dim(); ++j)
    action[j] = scale * env.action_space().high[j] * double((7 * t + 3 * j) % 11 - 5) / 5.0;
  return action;
}

// Steps `env` from (qpos, qvel) through `steps` golden actions; every step must stay healthy (in range).
Vec RunGolden(MujocoEnv& env, const std::vector<double>& qpos, const std::vector<double>& qvel, int steps,
              double scale) {
  env.SetState(V(qpos), V(qvel));
  Vec obs(env.obs_dim());
  for (int t = 0; t < steps; ++t) {
    const StepResult result = env.StepRaw(GoldenAction(env, t, scale), obs);
    EXPECT_FALSE(result.terminated) << env.id() << " step " << t;
  }
  return env.GetState();
}

void ExpectState(const Vec& actual, const std::vector<double>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), Index(expected.size())) << what;
  for (Index i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], kTol) << what << " [" << i << "]";
}

TEST(MujocoGoldenTest, HopperLandingFromTheDefaultStartWithZeroActions) {
  // the foot first touches the floor in step 12 and lands flat, on both capsule ends; these numbers
  // are sensitive to 1e-16 changes of the model's geometry (see assets/mujoco/hopper.xml)
  HopperEnv env;
  env.SetState(V({0, 1.25, 0, 0, 0, 0}), V({0, 0, 0, 0, 0, 0}));
  Vec obs(env.obs_dim());
  const Vec zero = Vec::Zero(env.act_dim());
  for (int t = 0; t < 11; ++t) env.StepRaw(zero, obs);
  EXPECT_EQ(env.data()->ncon, 0);
  env.StepRaw(zero, obs);
  EXPECT_EQ(env.data()->ncon, 2);
  ExpectState(env.GetState().tail(6),
              {-0.015707748652323678, -0.6384629902221941, -0.0089569037174023567, 0.00081055449262978777,
               0.0030623277361836597, 0.10713901387255323},
              "Hopper qvel after step 12");
}

TEST(MujocoGoldenTest, InvertedPendulum) {
  InvertedPendulumEnv env;
  ExpectState(RunGolden(env, {0.004, -0.007}, {0.006, -0.003}, /*steps=*/15, /*scale=*/0.1),
              {-0.014615246636690952, 0.070073740217326069, -0.014938239652282109, 0.22537274676431501},
              "InvertedPendulum");
}

TEST(MujocoGoldenTest, InvertedDoublePendulum) {
  InvertedDoublePendulumEnv env;
  ExpectState(RunGolden(env, {0.05, -0.03, 0.02}, {0.04, 0.06, -0.05}, /*steps=*/8, /*scale=*/0.1),
              {0.038879204107312236, 0.091288467377785329, -0.20085303638040977, 0.057149983219678277,
               0.58721965404901588, -1.6203400744379368},
              "InvertedDoublePendulum");
}

TEST(MujocoGoldenTest, Swimmer) {
  SwimmerEnv env;
  ExpectState(RunGolden(env, {0.05, -0.03, 0.08, -0.06, 0.02}, {0.07, -0.04, 0.09, 0.01, -0.08}, /*steps=*/40,
                        /*scale=*/1.0),
              {0.13965555146740927, -0.22313784852080815, 0.25983871292106553, -0.44398037391952827,
               0.52407570117724778, -0.0090298659408843841, 0.70820033574852748, -0.73850705602331501,
               1.3353665480478973, -0.95026483093301661},
              "Swimmer");
}

TEST(MujocoGoldenTest, HopperWithContactAndActions) {
  HopperEnv env;
  ExpectState(RunGolden(env, {0.003, 1.253, -0.004, 0.002, -0.005, 0.004},
                        {0.004, -0.003, 0.002, -0.001, 0.005, -0.002}, /*steps=*/40, /*scale=*/0.5),
              {-0.02056932221884774, 1.204656956620225, -0.094225133987957177, -0.037875353253063349,
               -0.093695519598785984, 0.045029825825584978, -0.084326074796163386, -0.020450275981158984,
               -0.099519062551866905, 0.32233757427511717, -0.67025403370841197, 0.16282630292294409},
              "Hopper");
  EXPECT_GT(env.data()->ncon, 0);  // standing on the floor at the end
}

}  // namespace
}  // namespace thor::envs
