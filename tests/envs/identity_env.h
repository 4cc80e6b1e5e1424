// Identity: a toy task with a known optimal return, for learning tests: a learner that works must
// reach it. Each step shows a cue c in {0, ..., n-1} as a one-hot observation; the action
// (Discrete(n)) earns reward 1 when it equals the cue and 0 otherwise; then a new cue is drawn
// uniformly from the env's stream, independent of the action. The cue at reset is drawn the same way.
// Never terminates; the time limit is H.
//
// Optimal return: H (act with the cue); a uniformly random policy expects H / n.
// Defaults: n = 2 cues, H = 10. State: the cue, as one double.
#ifndef THOR_TESTS_ENVS_IDENTITY_ENV_H_
#define THOR_TESTS_ENVS_IDENTITY_ENV_H_

#include <string>

#include "thor/envs/env.h"

namespace thor::testing {

struct IdentityConfig {
  int num_cues = 2;  // n: cues, actions and observation size
  int horizon = 10;  // H: steps per episode (time limit)

  // False (with a message naming the field) unless num_cues >= 2 and horizon >= 1.
  bool Validate(std::string* error) const;
};

class IdentityEnv final : public envs::Env {
 public:
  // Throws thor::Error if `config` does not validate.
  explicit IdentityEnv(const IdentityConfig& config = {});

  // Return of the optimal policy, H, and the expected return of the uniform random policy, H / n.
  double OptimalReturn() const { return config_.horizon; }
  double RandomReturn() const { return double(config_.horizon) / config_.num_cues; }

  int state_dim() const override { return 1; }
  Vec GetState() const override;
  void SetState(const Eigen::Ref<const Vec>& state) override;
  void Observe(Eigen::Ref<Vec> obs) const override;
  int cue() const { return cue_; }

 protected:
  void DoReset(Rng& rng) override;
  envs::StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  IdentityConfig config_;
  int cue_ = 0;
};

}  // namespace thor::testing

#endif  // THOR_TESTS_ENVS_IDENTITY_ENV_H_
