// VectorEnv: equal to N separate envs with same-step autoreset, independent of the thread count; the
// next-step and disabled modes, per-copy resets, and a failure in a worker thread reaching the caller.
#include "thor/envs/vector_env.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "thor/core/error.h"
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

TEST(VectorEnvTest, NextStepResetsOnTheStepAfterTheEnd) {
  VectorEnv venv(Factory("MountainCar-v0", /*horizon=*/3), /*num_envs=*/2, /*num_threads=*/2);
  venv.set_autoreset_mode(AutoresetMode::kNextStep);
  venv.Reset(/*seed=*/9);
  const Mat push = Mat::Ones(1, 2);
  for (int t = 0; t < 3; ++t) venv.Step(push);
  // the ending step returns the last observation, not a new episode's
  EXPECT_EQ(venv.truncated(), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(venv.ended(), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{3, 3}));
  EXPECT_NE(venv.observations()(1, 0), 0.0);
  // the next step resets: reward 0, no flag, MountainCar at rest
  venv.Step(push);
  EXPECT_EQ(venv.rewards(), Vec::Zero(2));
  EXPECT_EQ(venv.truncated(), (std::vector<uint8_t>{0, 0}));
  EXPECT_EQ(venv.ended(), (std::vector<uint8_t>{0, 0}));
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{0, 0}));
  EXPECT_EQ(venv.observations()(1, 0), 0.0);
  EXPECT_EQ(venv.env(0).elapsed_steps(), 0);
}

TEST(VectorEnvTest, ResetCopiesResetsTheMaskedCopiesFromTheirSeeds) {
  VectorEnv venv(Factory("CartPole-v1"), /*num_envs=*/3);
  venv.ResetCopies({5, std::nullopt, 7}, {});
  auto single = MakeEnv("CartPole-v1");
  Vec obs(4);
  single->Reset(/*seed=*/5, obs);
  EXPECT_EQ(Vec(venv.observations().col(0)), obs);
  const Mat before = venv.observations();
  venv.ResetCopies({std::nullopt, 11, std::nullopt}, {0, 1, 0});
  EXPECT_EQ(Vec(venv.observations().col(0)), Vec(before.col(0)));
  EXPECT_EQ(Vec(venv.observations().col(2)), Vec(before.col(2)));
  single->Reset(/*seed=*/11, obs);
  EXPECT_EQ(Vec(venv.observations().col(1)), obs);
}

TEST(VectorEnvTest, DisabledModeLeavesEndedCopiesToTheCaller) {
  VectorEnv venv(Factory("MountainCar-v0", /*horizon=*/2), /*num_envs=*/2);
  venv.set_autoreset_mode(AutoresetMode::kDisabled);
  venv.Reset(/*seed=*/1);
  const Mat push = Mat::Ones(1, 2);
  venv.Step(push);
  venv.Step(push);
  EXPECT_EQ(venv.ended(), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{2, 2}));
  venv.ResetCopies({std::nullopt, std::nullopt}, {1, 1});
  EXPECT_EQ(venv.ended(), (std::vector<uint8_t>{0, 0}));
  venv.Step(push);
  EXPECT_EQ(venv.time_steps(), (std::vector<int>{1, 1}));
}

// An env whose step throws for one copy: the error reaches the caller of Step from any thread.
class ThrowingEnv final : public Env {
 public:
  explicit ThrowingEnv(int copy)
      : Env(Spec(), Space::Box(Vec::Constant(1, -1.0), Vec::Constant(1, 1.0)), Space::Discrete(2)), copy_(copy) {}
  int state_dim() const override { return 0; }
  Vec GetState() const override { return Vec(); }
  void SetState(const Eigen::Ref<const Vec>& /*state*/) override {}
  void Observe(Eigen::Ref<Vec> obs) const override { obs.setZero(); }

 protected:
  void DoReset(Rng& /*rng*/) override {}
  StepResult DoStep(const Eigen::Ref<const Vec>& /*action*/) override {
    if (copy_ == 5) throw Error("copy 5 failed");
    return {};
  }

 private:
  static EnvSpec Spec() {
    EnvSpec spec;
    spec.id = "Throwing-v0";
    spec.max_episode_steps = 10;
    return spec;
  }
  int copy_;
};

TEST(VectorEnvTest, AFailureInAWorkerThreadIsRethrownToTheCaller) {
  for (int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    int made = 0;
    VectorEnv venv([&made] { return std::make_unique<ThrowingEnv>(made++); }, /*num_envs=*/6, threads);
    venv.Reset(/*seed=*/0);
    EXPECT_THROW(venv.Step(Mat::Zero(1, 6)), Error);
    EXPECT_THROW(venv.Step(Mat::Zero(1, 6)), Error);  // the pool survives it
  }
}

}  // namespace
}  // namespace thor::envs
