#include "envs/identity_env.h"

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::testing {
namespace {

envs::EnvSpec MakeSpec(const IdentityConfig& config) {
  std::string error;
  if (!config.Validate(&error)) throw Error("Identity: " + error);
  envs::EnvSpec spec;
  spec.id = "Identity-toy";
  spec.max_episode_steps = config.horizon;
  spec.reward_threshold = config.horizon;
  spec.reference = "tests/testing/identity_env.h (toy task)";
  spec.reward_summary = "1 when the action equals the shown cue, else 0";
  spec.reward_min = 0.0;
  spec.reward_max = 1.0;
  return spec;
}

}  // namespace

bool IdentityConfig::Validate(std::string* error) const {
  if (num_cues < 2) {
    *error = Str("num_cues must be >= 2, got ", num_cues);
    return false;
  }
  if (horizon < 1) {
    *error = Str("horizon must be >= 1, got ", horizon);
    return false;
  }
  return true;
}

IdentityEnv::IdentityEnv(const IdentityConfig& config)
    : Env(MakeSpec(config), envs::Space::Box(Vec::Zero(config.num_cues), Vec::Ones(config.num_cues)),
          envs::Space::Discrete(config.num_cues)),
      config_(config) {}

Vec IdentityEnv::GetState() const { return Vec::Constant(1, cue_); }

void IdentityEnv::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), 1);
  cue_ = int(state[0]);
  THOR_CHECK(cue_ >= 0 && cue_ < config_.num_cues && cue_ == state[0]);
}

void IdentityEnv::Observe(Eigen::Ref<Vec> obs) const {
  // one-hot cue
  obs.setZero();
  obs[cue_] = 1.0;
}

void IdentityEnv::DoReset(Rng& rng) { cue_ = int(rng.UniformInt(uint64_t(config_.num_cues))); }

envs::StepResult IdentityEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  // reward 1 for naming the cue, then the next cue
  envs::StepResult result;
  result.reward = action[0] == cue_ ? 1.0 : 0.0;
  cue_ = int(rng().UniformInt(uint64_t(config_.num_cues)));
  return result;
}

}  // namespace thor::testing
