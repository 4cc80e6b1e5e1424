// A walk on the integers for tests of rollouts: x_0 ~ UniformInt(3), action 1 moves right, 0 left;
// reward -1 per step; terminated when x reaches +4 (and -4 too, when `both_ends`). Its state is x, so
// its full state is too, and an episode is easy to follow by hand.
#ifndef THOR_TESTS_EXP_WALK_ENV_H_
#define THOR_TESTS_EXP_WALK_ENV_H_

#include "thor/core/rng.h"
#include "thor/envs/env.h"

namespace thor::testing {

inline envs::EnvSpec WalkSpec(int horizon) {
  envs::EnvSpec spec;
  spec.id = "Walk-v0";
  spec.max_episode_steps = horizon;
  return spec;
}

class Walk : public envs::Env {
 public:
  explicit Walk(int horizon, bool both_ends = false)
      : Env(WalkSpec(horizon), envs::Space::Box(Vec::Constant(1, -10), Vec::Constant(1, 10)),
            envs::Space::Discrete(2)),
        both_ends_(both_ends) {}
  int state_dim() const override { return 1; }
  Vec GetState() const override { return Vec::Constant(1, x_); }
  void SetState(const Eigen::Ref<const Vec>& s) override { x_ = s(0); }
  void Observe(Eigen::Ref<Vec> obs) const override { obs(0) = x_; }

 protected:
  void DoReset(Rng& rng) override { x_ = double(rng.UniformInt(3)); }
  envs::StepResult DoStep(const Eigen::Ref<const Vec>& a) override {
    x_ += a(0) == 1 ? 1.0 : -1.0;
    return {.reward = -1.0, .terminated = x_ >= 4 || (both_ends_ && x_ <= -4), .truncated = false};
  }

 private:
  bool both_ends_;
  double x_ = 0;
};

}  // namespace thor::testing

#endif  // THOR_TESTS_EXP_WALK_ENV_H_
