#include "thor/exp/coverage_demos.h"

#include <cmath>
#include <utility>

#include "thor/core/error.h"
#include "thor/core/rng.h"
#include "thor/exp/expert_rollout.h"

namespace thor::exp {

bool CoverageConfig::Validate(std::string* error) const {
  if (!CheckConfigRanges(*this, error)) return false;
  if (enabled() && action_noise == 0 && epsilon == 0) {
    *error = Str("coverage: fraction ", fraction,
                 " of the demonstrations from a perturbed expert, but action_noise and epsilon are both 0 "
                 "(the source would be the expert itself)");
    return false;
  }
  return true;
}

namespace {

// A point of a source episode: where the env stood before step t, and what the source saw there.
struct SourcePoint {
  Vec full_state;
  Vec obs;
  int t = 0;
};

}  // namespace

std::vector<data::Episode> RollOutCoverage(envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                                           const CoverageConfig& config, int64_t min_steps, uint64_t seed,
                                           int64_t first_id, CoverageSummary* summary) {
  std::string error;
  if (!config.Validate(&error)) throw Error(error);
  Require(config.enabled(), "coverage demonstrations: fraction is 0");
  Require(min_steps >= 1, Str("coverage demonstrations: min_steps must be >= 1, got ", min_steps));
  RequirePolicyFits(env, policy, filter, "expert policy");
  const envs::Space& space = env.action_space();
  Require(config.action_noise == 0 || !space.is_discrete(),
          Str("coverage: action_noise perturbs Box actions; ", env.id(), "'s are ", space.ToString(),
              " (use epsilon)"));
  if (config.epsilon > 0 && !space.is_discrete())
    for (Index i = 0; i < space.low.size(); ++i)
      Require(std::isfinite(space.low[i]) && std::isfinite(space.high[i]),
              Str("coverage: epsilon draws uniformly random actions, but ", env.id(), "'s action space ",
                  space.ToString(), " is unbounded"));

  Rng source_rng(DeriveSeed(seed, "demos/coverage/source"));
  Rng expert_rng(DeriveSeed(seed, "demos/coverage/expert_actions"));
  const int d = env.obs_dim();
  Vec obs(d);
  Mat filtered(d, 1);
  Mat action(policy.action_rows(), 1);
  nn::PolicyWorkspace ws;
  std::vector<SourcePoint> points;
  std::vector<data::Episode> episodes;
  CoverageSummary s;
  double start_t_sum = 0;
  for (int64_t e = 0; s.steps < min_steps; ++e) {
    // 1. a source episode of the perturbed expert at its own level u
    const int64_t reset_seed = static_cast<int64_t>(DeriveSeed(seed, Str("demos/coverage/reset/", e)) >> 1);
    env.Reset(static_cast<uint64_t>(reset_seed), obs);
    const double u = source_rng.Uniform(0.0, 1.0);
    const double epsilon = u * config.epsilon, noise = u * config.action_noise;
    points.clear();
    for (;;) {
      points.push_back({env.GetFullState(), obs, env.elapsed_steps()});
      if (source_rng.Uniform(0.0, 1.0) < epsilon) {
        for (Index r = 0; r < action.rows(); ++r)
          action(r, 0) = space.is_discrete() ? double(source_rng.UniformInt(uint64_t(space.n)))
                                             : source_rng.Uniform(space.low[r], space.high[r]);
      } else {
        filter.Apply(obs, filtered);
        policy.Forward(filtered, &ws);
        policy.Sample(ws.dist, source_rng, action);
        if (noise > 0)
          for (Index r = 0; r < action.rows(); ++r)
            action(r, 0) += noise * 0.5 * (space.high[r] - space.low[r]) * source_rng.Normal();
      }
      const envs::StepResult step = env.Step(action.col(0), obs);
      ++s.source_steps;
      if (step.terminated || step.truncated) break;
    }
    // 2. one of its steps, uniformly
    const SourcePoint& p = points[size_t(source_rng.UniformInt(uint64_t(points.size())))];
    // 3. the expert from there, in the restored simulator, to the end of the episode
    env.Restore(p.full_state, p.t);
    data::Episode ep =
        RollOutEpisode(env, policy, filter, p.obs, /*deterministic=*/false, expert_rng, config.max_steps);
    ep.id = first_id + int64_t(episodes.size());
    ep.seed = reset_seed;
    s.steps += ep.length();
    s.terminated += ep.terminations.back() != 0;
    s.cut += !ep.Finished(env.horizon());
    start_t_sum += double(p.t);
    episodes.push_back(std::move(ep));
  }
  s.episodes = int(episodes.size());
  s.start_t_mean = start_t_sum / double(s.episodes);
  if (summary != nullptr) *summary = s;
  return episodes;
}

}  // namespace thor::exp
