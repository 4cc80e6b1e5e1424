#include "thor/envs/sparse_reward.h"

#include "thor/core/check.h"

namespace thor::envs {

SparseRewardEnv::SparseRewardEnv(EnvSpec spec, std::unique_ptr<Env> base)
    : Env(std::move(spec), base->observation_space(), base->action_space()), base_(std::move(base)) {
  THOR_CHECK(base_ != nullptr);
}

void SparseRewardEnv::DoReset(Rng& rng) {
  dense_reward_ = 0.0;
  // the base task draws from our stream, so a seed gives the same start state in both tasks
  base_->DoReset(rng);
}

StepResult SparseRewardEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  StepResult result = base_->DoStep(action);
  dense_reward_ = result.reward;
  result.reward = 0.0;
  return result;
}

void SparseRewardEnv::AfterTimeLimit(StepResult* result) {
  // success: the horizon is reached and the last step did not fail
  result->reward = (result->truncated && !result->terminated) ? 1.0 : 0.0;
}

Info SparseRewardEnv::info() const {
  Info info = base_->info();
  info.emplace_back("dense_reward", dense_reward_);
  return info;
}

}  // namespace thor::envs
