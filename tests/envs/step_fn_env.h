// A task of one state for tests of what a run does around its env's steps: a 1-dimensional
// observation, two discrete actions, 10-step episodes, and each step's result from `step` (which may
// count, sleep, throw or return a NaN reward).
#ifndef THOR_TESTS_ENVS_STEP_FN_ENV_H_
#define THOR_TESTS_ENVS_STEP_FN_ENV_H_

#include <functional>
#include <string>
#include <utility>

#include "thor/envs/env.h"

namespace thor::testing {

class StepFnEnv final : public envs::Env {
 public:
  StepFnEnv(const std::string& id, std::function<envs::StepResult()> step, double obs = 0.0)
      : Env(Spec(id), envs::Space::Box(Vec::Zero(1), Vec::Ones(1)), envs::Space::Discrete(2)),
        step_(std::move(step)), obs_(obs) {}
  int state_dim() const override { return 1; }
  Vec GetState() const override { return Vec::Zero(1); }
  void SetState(const Eigen::Ref<const Vec>&) override {}
  void Observe(Eigen::Ref<Vec> obs) const override { obs[0] = obs_; }

 private:
  static envs::EnvSpec Spec(const std::string& id) {
    envs::EnvSpec spec;
    spec.id = id;
    spec.max_episode_steps = 10;
    return spec;
  }
  void DoReset(Rng&) override {}
  envs::StepResult DoStep(const Eigen::Ref<const Vec>&) override { return step_(); }

  std::function<envs::StepResult()> step_;
  double obs_;
};

}  // namespace thor::testing

#endif  // THOR_TESTS_ENVS_STEP_FN_ENV_H_
