// The shared MujocoEnv semantics: state layout and names, SetState from a fresh mjData, frame skip against a
// bare mj_step loop, raw-action control costs with clamped physics.
#include <gtest/gtest.h>

#include <cmath>

#include "mujoco_test_util.h"
#include "thor/core/error.h"
#include "thor/envs/mujoco/hopper.h"
#include "thor/envs/mujoco/inverted_double_pendulum.h"
#include "thor/envs/mujoco/inverted_pendulum.h"
#include "thor/envs/mujoco/swimmer.h"

namespace thor::envs {
namespace {

using testing::MujocoRegistry;
using testing::RandomAction;

MujocoEnv& AsMujoco(Env& env) { return dynamic_cast<MujocoEnv&>(env); }

TEST(MujocoEnvTest, StateIsQposThenQvelWithJointNames) {
  HopperEnv env;
  Vec obs(env.obs_dim());
  env.Reset(3, obs);
  const Vec state = env.GetState();
  ASSERT_EQ(state.size(), 12);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(state[i], env.data()->qpos[i]);
    EXPECT_EQ(state[6 + i], env.data()->qvel[i]);
  }
  const std::vector<std::string> expected = {"rootx",     "rootz",     "rooty",      "thigh_joint",
                                             "leg_joint", "foot_joint", "rootx_dot", "rootz_dot",
                                             "rooty_dot", "thigh_joint_dot", "leg_joint_dot", "foot_joint_dot"};
  EXPECT_EQ(env.state_names(), expected);
  InvertedPendulumEnv ip;
  EXPECT_EQ(ip.state_names(), (std::vector<std::string>{"slider", "hinge", "slider_dot", "hinge_dot"}));
}

TEST(MujocoEnvTest, SetStateStartsFromAFreshDataAndReplaysBitForBit) {
  // Hopper touches the floor, so the solver warm start carries information between steps
  HopperEnv recorded, replayed;
  Vec obs(recorded.obs_dim()), obs2(recorded.obs_dim());
  recorded.Reset(11, obs);
  const Vec start = recorded.GetState();
  Rng rng(5);
  std::vector<Vec> actions, states;
  for (int t = 0; t < 150; ++t) {
    actions.push_back(RandomAction(recorded, rng));
    recorded.StepRaw(actions.back(), obs);
    states.push_back(recorded.GetState());
  }
  ASSERT_GT(recorded.data()->ncon, 0);  // the hopper has landed
  // the replay from the start state reproduces every step exactly
  replayed.SetState(start);
  for (int t = 0; t < 150; ++t) {
    replayed.StepRaw(actions[t], obs2);
    ASSERT_EQ(replayed.GetState(), states[t]) << "step " << t;
  }
  EXPECT_EQ(obs2, obs);
  // SetState forgets the history (warm start, time): a copy with a long past and a fresh copy agree
  HopperEnv fresh;
  recorded.SetState(states[100]);
  fresh.SetState(states[100]);
  EXPECT_EQ(recorded.data()->time, 0.0);
  for (int i = 0; i < recorded.model()->nv; ++i)
    EXPECT_EQ(recorded.data()->qacc_warmstart[i], fresh.data()->qacc_warmstart[i]);
  for (int t = 101; t < 150; ++t) {
    recorded.StepRaw(actions[t], obs);
    fresh.StepRaw(actions[t], obs2);
    ASSERT_EQ(recorded.GetState(), fresh.GetState()) << "step " << t;
  }
}

TEST(MujocoEnvTest, TheFullStateHoldsTimeAndWarmStartAndContinuesATrajectoryExactly) {
  // the hopper on the floor, where the constraint solver (and its warm start) is at work
  HopperEnv recorded;
  Vec obs(recorded.obs_dim());
  recorded.Reset(11, obs);
  Rng rng(5);
  std::vector<Vec> actions;
  for (int t = 0; t < 150; ++t) actions.push_back(RandomAction(recorded, rng));
  for (int t = 0; t < 100; ++t) recorded.StepRaw(actions[size_t(t)], obs);
  ASSERT_GT(recorded.data()->ncon, 0);
  const Vec state = recorded.GetState(), full_state = recorded.GetFullState();
  ASSERT_EQ(full_state.size(), 1 + 6 + 6 + 0 + 6);
  EXPECT_EQ(full_state[0], recorded.data()->time);
  EXPECT_EQ(Vec(full_state.segment(1, 12)), state);
  std::vector<Vec> continuation;
  for (int t = 100; t < 150; ++t) {
    recorded.StepRaw(actions[size_t(t)], obs);
    continuation.push_back(recorded.GetState());
  }
  HopperEnv from_full;
  from_full.SetFullState(full_state);
  EXPECT_EQ(from_full.data()->time, full_state[0]);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(from_full.data()->qacc_warmstart[i], full_state[13 + i]);
  for (int t = 100; t < 150; ++t) {
    from_full.StepRaw(actions[size_t(t)], obs);
    ASSERT_EQ(from_full.GetState(), continuation[size_t(t - 100)]) << "step " << t;
  }
}

TEST(MujocoEnvTest, StepIsFrameSkipBareMjStepsForEveryTask) {
  for (const char* id : {"InvertedPendulum-v5", "InvertedDoublePendulum-v5", "Swimmer-v5", "Hopper-v5"}) {
    std::unique_ptr<Env> env = MujocoRegistry().Make(id);
    MujocoEnv& mj = AsMujoco(*env);
    Vec obs(env->obs_dim());
    env->Reset(2, obs);
    // a bare mjData started the way SetState does
    const mjModel* m = mj.model();
    mjData* d = mj_makeData(m);
    mj_resetData(m, d);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = mj.data()->qpos[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = mj.data()->qvel[i];
    mj_forward(m, d);
    Rng rng(9);
    for (int t = 0; t < 20; ++t) {
      const Vec action = RandomAction(*env, rng);
      env->StepRaw(action, obs);
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
      for (int k = 0; k < mj.frame_skip(); ++k) mj_step(m, d);
    }
    for (int i = 0; i < m->nq; ++i) EXPECT_EQ(mj.data()->qpos[i], d->qpos[i]) << id;
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(mj.data()->qvel[i], d->qvel[i]) << id;
    EXPECT_EQ(mj.data()->time, d->time) << id;
    mj_deleteData(d);
  }
  EXPECT_EQ(InvertedPendulumEnv().frame_skip(), 2);
  EXPECT_EQ(InvertedDoublePendulumEnv().frame_skip(), 5);
  EXPECT_EQ(SwimmerEnv().frame_skip(), 4);
  EXPECT_EQ(HopperEnv().frame_skip(), 4);
  EXPECT_DOUBLE_EQ(HopperEnv().dt(), 0.008);
}

TEST(MujocoEnvTest, ControlCostUsesTheRawActionWhilePhysicsClamps) {
  HopperConfig config;
  HopperEnv raw(config), clamped(config);
  Vec obs(raw.obs_dim());
  raw.Reset(4, obs);
  clamped.Reset(4, obs);
  Vec big(3), inside(3);
  big << 2.0, -3.0, 0.5;
  inside << 1.0, -1.0, 0.5;
  const StepResult r_big = raw.Step(big, obs);
  const StepResult r_in = clamped.Step(inside, obs);
  // same physics
  EXPECT_EQ(raw.GetState(), clamped.GetState());
  EXPECT_EQ(raw.data()->ctrl[0], 2.0);                 // ctrl holds the raw value
  EXPECT_EQ(raw.data()->actuator_force[0], 1.0);       // the actuator saw it clamped
  EXPECT_EQ(raw.data()->actuator_force[1], -1.0);
  EXPECT_EQ(raw.data()->qfrc_actuator[3], 200.0);      // gear 200 on thigh_joint
  // different costs: 1e-3 · (4 + 9 + 0.25) against 1e-3 · (1 + 1 + 0.25)
  EXPECT_DOUBLE_EQ(testing::InfoValue(raw.info(), "reward_ctrl"), -0.01325);
  EXPECT_DOUBLE_EQ(testing::InfoValue(clamped.info(), "reward_ctrl"), -0.00225);
  EXPECT_NEAR(r_in.reward - r_big.reward, 0.011, 1e-12);

  SwimmerEnv swim_raw, swim_clamped;
  swim_raw.Reset(1, obs.head(8));
  swim_clamped.Reset(1, obs.head(8));
  Vec s_big(2), s_in(2);
  s_big << -5.0, 0.25;
  s_in << -1.0, 0.25;
  Vec obs8(8);
  const double rs_big = swim_raw.Step(s_big, obs8).reward;
  const double rs_in = swim_clamped.Step(s_in, obs8).reward;
  EXPECT_EQ(swim_raw.GetState(), swim_clamped.GetState());
  EXPECT_NEAR(rs_in - rs_big, 1e-4 * (25.0 - 1.0), 1e-12);
}

TEST(MujocoEnvTest, PostConstraintForcesAreOptionalAndDoNotChangeTheDynamics) {
  HopperEnv plain, with_forces;
  EXPECT_TRUE(with_forces.post_constraint_forces());  // Gymnasium's default
  plain.set_post_constraint_forces(false);
  Vec obs(plain.obs_dim()), obs2(plain.obs_dim());
  plain.Reset(11, obs);
  with_forces.Reset(11, obs2);
  Rng rng(5);
  for (int t = 0; t < 150; ++t) {
    const Vec action = RandomAction(plain, rng);
    plain.StepRaw(action, obs);
    with_forces.StepRaw(action, obs2);
  }
  EXPECT_EQ(plain.GetState(), with_forces.GetState());
  ASSERT_GT(plain.data()->ncon, 0);
  // the foot's external (contact) force is filled in only with the option on
  const int foot = mj_name2id(plain.model(), mjOBJ_BODY, "foot");
  double with = 0.0, without = 0.0;
  for (int k = 0; k < 6; ++k) {
    with += std::abs(with_forces.data()->cfrc_ext[6 * foot + k]);
    without += std::abs(plain.data()->cfrc_ext[6 * foot + k]);
  }
  EXPECT_GT(with, 0.0);
  EXPECT_EQ(without, 0.0);
}

TEST(MujocoEnvTest, ModelsAreSharedBetweenCopies) {
  HopperEnv a, b;
  EXPECT_EQ(a.model(), b.model());
  EXPECT_NE(a.data(), b.data());
}

TEST(MujocoEnvTest, BadConfigsThrowNamingTheKey) {
  HopperConfig hopper;
  hopper.version = 3;
  EXPECT_THROW(HopperEnv{hopper}, thor::Error);
  SwimmerConfig swimmer;
  swimmer.ctrl_cost_weight = -1;
  try {
    SwimmerEnv env(swimmer);
    ADD_FAILURE();
  } catch (const thor::Error& e) {
    EXPECT_NE(std::string(e.what()).find("ctrl_cost_weight"), std::string::npos) << e.what();
  }
  InvertedDoublePendulumConfig idp;
  idp.reset_noise_scale = std::nan("");
  EXPECT_THROW(InvertedDoublePendulumEnv{idp}, thor::Error);
}

}  // namespace
}  // namespace thor::envs
