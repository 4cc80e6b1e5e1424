// Recording demonstrations from an expert policy (docs/method.md §10, step 3): the *stochastic* expert
// acts on its filtered observations (the filter frozen as saved with the policy) for whole episodes
// until at least `min_steps` steps are recorded; the raw observations s_0 .. s_T, actions, the task's
// own rewards, terminated/truncated and the step index are kept.
//
// Seeds: episode e is reset with DeriveSeed(seed, "demos/reset/<e>") (stored as the episode's seed);
// actions come from one stream DeriveSeed(seed, "demos/actions").
#ifndef THOR_EXP_EXPERT_ROLLOUT_H_
#define THOR_EXP_EXPERT_ROLLOUT_H_

#include <cstdint>
#include <functional>
#include <string>

#include "thor/core/rng.h"
#include "thor/envs/env.h"
#include "thor/data/demonstrations.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"

namespace thor::exp {

struct ExpertRolloutConfig {
  int64_t min_steps = 25000;   // at least this many steps, in whole episodes (10000 for Acrobot)
  uint64_t seed = 0;           // reset and action streams
  bool deterministic = false;  // act with the policy's mode instead of sampling (not the paper's)
};

// Refuses (thor::Error naming `who`, the policy's and the env's sizes) a policy or filter that does not
// fit `env`'s observations and action space.
void RequirePolicyFits(const envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                       const std::string& who);

// One episode of `policy` on `env` from where env stands now: `obs` is the observation there (raw) and
// `t0` its step index (env.elapsed_steps()); the episode runs until it terminates or is truncated, its
// time_steps from t0. Actions are drawn from `action_rng` (unless `deterministic`). With `max_steps` > 0
// the episode is cut after that many steps (neither terminated nor truncated: its value there is left
// to the fit's bootstrap, docs/method.md §9). The caller sets id and seed.
data::Episode RollOutEpisode(envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                             const Eigen::Ref<const Vec>& obs, bool deterministic, Rng& action_rng,
                             int max_steps = 0);

// Rolls out `policy` on `env` (time limit as set on env). info.producer / commit are left to the
// caller except commit, which is set to this binary's. Throws thor::Error if the policy does not fit
// the env's spaces.
data::Demonstrations RollOutExpert(envs::Env& env, const nn::Policy& policy,
                                   const nn::ObsFilter& filter, const ExpertRolloutConfig& config,
                                   const std::function<void(int64_t steps)>& progress = {});

}  // namespace thor::exp

#endif  // THOR_EXP_EXPERT_ROLLOUT_H_
