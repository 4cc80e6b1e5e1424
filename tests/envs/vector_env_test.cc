// VectorEnv: equal to N separate envs with same-step autoreset, independent of the thread count.
#include "thor/envs/vector_env.h"

#include <gtest/gtest.h>

#include "thor/core/rng.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

VectorEnv::Factory Factory(const std::string& id, int horizon = 0) {
  return [id, horizon] { return MakeEnv(id, EnvOptions{.horizon = horizon}); };
}

// Random actions for step t, the same for every run of the test.
Mat Actions(int n, int num_actions, int t) {
  Rng rng(DeriveSeed(/*parent=*/77, static_cast<uint64_t>(t)));
  Mat a(1, n);
  for (int i = 0; i < n; ++i) a(0, i) = static_cast<double>(rng.UniformInt(num_actions));
  return a;
}

struct Trace {
  std::vector<Mat> observations, final_observations;
  std::vector<Vec> rewards;
  std::vector<std::vector<uint8_t>> terminated, truncated;
  std::vector<std::vector<int>> time_steps;
  bool operator==(const Trace&) const = default;
};

Trace RunVector(const std::string& id, int horizon, int n, int threads, int steps, int num_actions) {
  VectorEnv venv(Factory(id, horizon), n, threads);
  venv.Reset(/*seed=*/123);
  Trace trace;
  trace.observations.push_back(venv.observations());
  for (int t = 0; t < steps; ++t) {
    venv.Step(Actions(n, num_actions, t));
    trace.observations.push_back(venv.observations());
    trace.final_observations.push_back(venv.final_observations());
    trace.rewards.push_back(venv.rewards());
    trace.terminated.push_back(venv.terminated());
    trace.truncated.push_back(venv.truncated());
    trace.time_steps.push_back(venv.time_steps());
  }
  return trace;
}

// The same run by hand with N separate envs and Gymnasium's same-step autoreset.
Trace RunSeparate(const std::string& id, int horizon, int n, int steps, int num_actions) {
  std::vector<std::unique_ptr<Env>> envs;
  Mat obs(MakeEnv(id)->obs_dim(), n);
  for (int i = 0; i < n; ++i) {
    envs.push_back(MakeEnv(id, EnvOptions{.horizon = horizon}));
    Vec o(obs.rows());
    envs[i]->Reset(DeriveSeed(123, static_cast<uint64_t>(i)), o);
    obs.col(i) = o;
  }
  Trace trace;
  trace.observations.push_back(obs);
  for (int t = 0; t < steps; ++t) {
    const Mat actions = Actions(n, num_actions, t);
    Mat final_obs(obs.rows(), n);
    Vec rewards(n);
    std::vector<uint8_t> term(n), trunc(n);
    std::vector<int> time(n);
    for (int i = 0; i < n; ++i) {
      Vec o(obs.rows());
      const StepResult r = envs[i]->Step(actions.col(i), o);
      final_obs.col(i) = o;
      rewards[i] = r.reward;
      term[i] = r.terminated;
      trunc[i] = r.truncated;
      if (r.terminated || r.truncated) envs[i]->Reset(o);
      obs.col(i) = o;
      time[i] = envs[i]->elapsed_steps();
    }
    trace.observations.push_back(obs);
    trace.final_observations.push_back(final_obs);
    trace.rewards.push_back(rewards);
    trace.terminated.push_back(term);
    trace.truncated.push_back(trunc);
    trace.time_steps.push_back(time);
  }
  return trace;
}

int CountEnds(const Trace& trace, bool truncation) {
  int ends = 0;
  for (const auto& flags : truncation ? trace.truncated : trace.terminated)
    for (uint8_t f : flags) ends += f;
  return ends;
}

TEST(VectorEnvTest, EqualsSeparateEnvs) {
  struct Case {
    const char* id;
    int horizon;
    int num_actions;
  };
  for (const Case& c : {Case{"CartPole-v1", 0, 2}, Case{"MountainCar-v0", 60, 3},
                        Case{"Acrobot-v1", 40, 3}, Case{"SR-CartPole", 15, 2}}) {
    SCOPED_TRACE(c.id);
    const Trace vec = RunVector(c.id, c.horizon, /*n=*/5, /*threads=*/1, /*steps=*/130, c.num_actions);
    const Trace sep = RunSeparate(c.id, c.horizon, /*n=*/5, /*steps=*/130, c.num_actions);
    EXPECT_TRUE(vec == sep);
    // the runs must exercise the autoreset
    EXPECT_GT(CountEnds(vec, /*truncation=*/false) + CountEnds(vec, /*truncation=*/true), 5);
  }
}

TEST(VectorEnvTest, ThreadCountDoesNotMatter) {
  const Trace one = RunVector("CartPole-v1", 0, /*n=*/11, /*threads=*/1, /*steps=*/200, 2);
  for (int threads : {2, 3, 4, 11, 16}) {
    SCOPED_TRACE(threads);
    EXPECT_TRUE(one == RunVector("CartPole-v1", 0, 11, threads, 200, 2));
  }
  const Trace acro = RunVector("Acrobot-v1", 30, /*n=*/6, /*threads=*/1, /*steps=*/70, 3);
  EXPECT_TRUE(acro == RunVector("Acrobot-v1", 30, 6, 3, 70, 3));
}

TEST(VectorEnvTest, AutoresetBookkeeping) {
  VectorEnv venv(Factory("MountainCar-v0", /*horizon=*/3), /*num_envs=*/2, /*num_threads=*/2);
  EXPECT_EQ(venv.num_envs(), 2);
  EXPECT_EQ(venv.obs_dim(), 2);
  EXPECT_EQ(venv.act_dim(), 1);
  venv.Reset(/*seed=*/9);
  EXPECT_NE(venv.observations().col(0), venv.observations().col(1));  // own seeds
  const Mat push = Mat::Ones(1, 2);
  venv.Step(push);
  venv.Step(push);
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{2, 2}));
  EXPECT_EQ(venv.final_observations(), venv.observations());
  const Mat before = venv.observations();
  venv.Step(push);
  EXPECT_EQ(venv.truncated(), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{0, 0}));
  // the final observation is the truncated step's; observations() already holds the new episode
  EXPECT_NE(venv.final_observations(), venv.observations());
  EXPECT_EQ(venv.observations()(1, 0), 0.0);  // MountainCar starts at rest
  EXPECT_NE(venv.final_observations(), before);
  EXPECT_EQ(venv.env(0).elapsed_steps(), 0);
}

}  // namespace
}  // namespace thor::envs
