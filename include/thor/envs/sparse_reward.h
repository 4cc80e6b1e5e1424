// Sparse-reward variant of a task (docs/tasks.md §10; this project's definition, since the paper's authors
// never published theirs): the same dynamics, termination and horizon as the base task, reward 0 on
// every step except +1 on the step that reaches the horizon H without the episode having terminated.
// An episode's return is therefore its success (0 or 1). Used for SR-CartPole, SR-InvertedPendulum
// and SR-InvertedDoublePendulum; the base task is their dense twin, on which experts are trained.
#ifndef THOR_ENVS_SPARSE_REWARD_H_
#define THOR_ENVS_SPARSE_REWARD_H_

#include <memory>

#include "thor/envs/env.h"

namespace thor::envs {

class SparseRewardEnv final : public Env {
 public:
  // `spec` describes the sparse task (its id, horizon and dense_twin); `base` is the dense task.
  SparseRewardEnv(EnvSpec spec, std::unique_ptr<Env> base);

  int state_dim() const override { return base_->state_dim(); }
  Vec GetState() const override { return base_->GetState(); }
  void SetState(const Eigen::Ref<const Vec>& state) override { base_->SetState(state); }
  int full_state_dim() const override { return base_->full_state_dim(); }
  Vec GetFullState() const override { return base_->GetFullState(); }
  void SetFullState(const Eigen::Ref<const Vec>& full_state) override { base_->SetFullState(full_state); }
  void Observe(Eigen::Ref<Vec> obs) const override { base_->Observe(obs); }
  Info info() const override;
  std::vector<std::string> state_names() const override { return base_->state_names(); }

  const Env& base() const { return *base_; }

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;
  void AfterTimeLimit(StepResult* result) override;

 private:
  std::unique_ptr<Env> base_;
  double dense_reward_ = 0.0;  // the base task's reward of the last step, reported in info
};

}  // namespace thor::envs

#endif  // THOR_ENVS_SPARSE_REWARD_H_
