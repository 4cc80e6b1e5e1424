// Every task against golden trajectories from an independent Python transcription of Gymnasium
// (scripts/classic_golden.py): states, observations, rewards and flags must match bit for bit.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "thor/envs/acrobot.h"
#include "thor/envs/cartpole.h"
#include "thor/envs/mountain_car.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

struct GoldenOptions {
  bool semi_implicit;
  bool sutton_barto;
  double goal_velocity;
  bool book;
};

struct GoldenRow {
  int action;
  std::vector<double> state;
  std::vector<double> obs;
  double reward;
  bool terminated;
};

struct GoldenCase {
  std::string env;
  std::string note;
  GoldenOptions options;
  std::vector<double> start;
  std::vector<GoldenRow> rows;
};

const std::vector<GoldenCase>& Cases() {
  static const std::vector<GoldenCase> cases = {
#include "envs/classic_golden.inc"
  };
  return cases;
}

std::unique_ptr<Env> MakeGoldenEnv(const GoldenCase& c) {
  const EnvSpec& spec = FindSpec(c.env);
  if (c.env.rfind("CartPole", 0) == 0) {
    return std::make_unique<CartPole>(
        spec, CartPoleConfig{c.options.sutton_barto, c.options.semi_implicit});
  }
  if (c.env.rfind("MountainCar", 0) == 0)
    return std::make_unique<MountainCar>(spec, MountainCarConfig{c.options.goal_velocity});
  return std::make_unique<Acrobot>(
      spec, AcrobotConfig{c.options.book ? AcrobotDynamics::kBook : AcrobotDynamics::kNips});
}

TEST(GoldenTest, HasCasesForEveryTask) {
  int cartpole = 0, mountain_car = 0, acrobot = 0;
  for (const GoldenCase& c : Cases()) {
    cartpole += c.env == "CartPole-v1";
    mountain_car += c.env == "MountainCar-v0";
    acrobot += c.env == "Acrobot-v1";
  }
  EXPECT_GE(cartpole, 5);
  EXPECT_GE(mountain_car, 5);
  EXPECT_GE(acrobot, 6);
}

TEST(GoldenTest, RawStepsMatchBitForBit) {
  for (const GoldenCase& c : Cases()) {
    SCOPED_TRACE(c.env + ": " + c.note);
    std::unique_ptr<Env> env = MakeGoldenEnv(c);
    Vec obs(env->obs_dim());
    env->Reset(/*seed=*/0, obs);
    env->SetState(Eigen::Map<const Vec>(c.start.data(), static_cast<Index>(c.start.size())));
    Vec action(1);
    for (size_t t = 0; t < c.rows.size(); ++t) {
      const GoldenRow& row = c.rows[t];
      action[0] = row.action;
      const StepResult r = env->StepRaw(action, obs);
      const Vec state = env->GetState();
      bool same = r.reward == row.reward && r.terminated == row.terminated && !r.truncated;
      for (Index i = 0; i < state.size(); ++i) same = same && state[i] == row.state[i];
      for (Index i = 0; i < obs.size(); ++i) same = same && obs[i] == row.obs[i];
      ASSERT_TRUE(same) << "step " << t + 1 << ": state " << state.transpose().format(
                               Eigen::IOFormat(17)) << " reward " << r.reward << " terminated "
                        << r.terminated;
    }
  }
}

// With the time limit: the same numbers until the first terminating step.
TEST(GoldenTest, WrappedStepsMatchUntilTermination) {
  for (const GoldenCase& c : Cases()) {
    SCOPED_TRACE(c.env + ": " + c.note);
    std::unique_ptr<Env> env = MakeGoldenEnv(c);
    Vec obs(env->obs_dim());
    env->Reset(/*seed=*/1, obs);
    env->SetState(Eigen::Map<const Vec>(c.start.data(), static_cast<Index>(c.start.size())));
    Vec action(1);
    for (size_t t = 0; t < c.rows.size(); ++t) {
      action[0] = c.rows[t].action;
      const StepResult r = env->Step(action, obs);
      ASSERT_EQ(r.terminated, c.rows[t].terminated);
      ASSERT_EQ(r.reward, c.rows[t].reward);
      ASSERT_EQ(r.truncated, static_cast<int>(t) + 1 >= env->horizon());
      ASSERT_EQ(obs[0], c.rows[t].obs[0]);
      if (r.terminated || r.truncated) break;
    }
  }
}

}  // namespace
}  // namespace thor::envs
