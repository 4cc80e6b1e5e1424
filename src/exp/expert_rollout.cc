#include "thor/exp/expert_rollout.h"

#include <string>
#include <vector>

#include "thor/core/build_info.h"
#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/rng.h"

namespace thor::exp {

void RequirePolicyFits(const envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                       const std::string& who) {
  const envs::Space& action_space = env.action_space();
  const bool discrete = action_space.is_discrete();
  Require(policy.obs_dim() == env.obs_dim() && filter.dim() == env.obs_dim(),
          Str(who, " takes ", policy.obs_dim(), " observations (filter ", filter.dim(), "), ", env.id(),
              " gives ", env.obs_dim()));
  Require(discrete == (policy.kind() == nn::PolicyKind::kCategorical) &&
              (discrete ? policy.action_size() == action_space.n
                        : policy.action_size() == action_space.dim()),
          Str(who, "'s actions (", policy.action_size(),
              policy.kind() == nn::PolicyKind::kCategorical ? " categorical" : " Gaussian",
              ") do not fit ", env.id(), "'s action space ", action_space.ToString()));
}

data::Episode RollOutEpisode(envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                             const Eigen::Ref<const Vec>& first_obs, bool deterministic, Rng& action_rng,
                             int max_steps) {
  const int d = env.obs_dim();
  Vec obs = first_obs;
  Mat filtered(d, 1);
  Mat action(policy.action_rows(), 1);
  nn::PolicyWorkspace ws;
  data::Episode ep;
  std::vector<double> observations(obs.data(), obs.data() + d);
  std::vector<double> actions, rewards;
  for (int t = env.elapsed_steps();; ++t) {
    ep.time_steps.push_back(t);
    filter.Apply(obs, filtered);
    policy.Forward(filtered, &ws);
    if (deterministic) policy.Mode(ws.dist, action);
    else policy.Sample(ws.dist, action_rng, action);
    actions.insert(actions.end(), action.data(), action.data() + action.size());
    const envs::StepResult step = env.Step(action.col(0), obs);
    observations.insert(observations.end(), obs.data(), obs.data() + d);
    rewards.push_back(step.reward);
    ep.terminations.push_back(step.terminated);
    ep.truncations.push_back(step.truncated);
    if (step.terminated || step.truncated || (max_steps > 0 && int(rewards.size()) >= max_steps)) {
      ep.time_steps.push_back(t + 1);
      break;
    }
  }
  const Index T = static_cast<Index>(rewards.size());
  ep.observations = Eigen::Map<const Mat>(observations.data(), d, T + 1);
  ep.actions = Eigen::Map<const Mat>(actions.data(), policy.action_rows(), T);
  ep.rewards = Eigen::Map<const Vec>(rewards.data(), T);
  return ep;
}

data::Demonstrations RollOutExpert(envs::Env& env, const nn::Policy& policy,
                                   const nn::ObsFilter& filter, const ExpertRolloutConfig& config,
                                   const std::function<void(int64_t steps)>& progress) {
  const bool discrete = env.action_space().is_discrete();
  Require(config.min_steps >= 1, Str("demonstrations: min_steps must be >= 1, got ", config.min_steps));
  RequirePolicyFits(env, policy, filter, "expert policy");

  data::Demonstrations demos;
  demos.info.env_id = env.id();
  demos.info.horizon = env.horizon();
  demos.info.obs_dim = env.obs_dim();
  demos.info.act_dim = env.act_dim();
  demos.info.action_n = discrete ? env.action_space().n : 0;
  demos.info.commit = GitCommit();

  Rng action_rng(DeriveSeed(config.seed, "demos/actions"));
  Vec obs(env.obs_dim());
  int64_t total = 0;
  for (int64_t e = 0; total < config.min_steps; ++e) {
    // one whole episode from a reset
    const uint64_t reset_seed = DeriveSeed(config.seed, Str("demos/reset/", e));
    const int64_t seed = static_cast<int64_t>(reset_seed >> 1);  // HDF5 int64; the reset uses this value
    env.Reset(static_cast<uint64_t>(seed), obs);
    data::Episode ep = RollOutEpisode(env, policy, filter, obs, config.deterministic, action_rng);
    ep.id = e;
    ep.seed = seed;
    total += ep.length();
    demos.episodes.push_back(std::move(ep));
    if (progress) progress(total);
  }
  return demos;
}

}  // namespace thor::exp
