#include "thor/algos/evaluate.h"

#include "thor/algos/policy_search.h"
#include "thor/algos/rollout.h"
#include "thor/core/error.h"
#include "thor/core/stats.h"

namespace thor::algos {

EvalResult EvaluatePolicy(const PolicyCheckpoint& checkpoint, const envs::EnvFactory& make_env, int episodes,
                          bool deterministic, uint64_t seed) {
  Require(episodes >= 1, Str("episodes must be >= 1, got ", episodes));
  // one copy, whole episodes, frozen filter
  RolloutCollector collector(make_env, /*num_envs=*/1, /*num_threads=*/1, DeriveSeed(seed, "eval"));
  EvalResult result;
  result.env = make_env()->id();
  Require(collector.obs_dim() == checkpoint.policy.obs_dim(),
          Str("the policy expects observations of dimension ", checkpoint.policy.obs_dim(), ", task '", result.env,
              "' has ", collector.obs_dim()));
  nn::ObsFilter filter = checkpoint.filter;
  Batch batch;
  for (int e = 0; e < episodes; ++e) {
    collector.Collect(checkpoint.policy, &filter, /*filter_update=*/false, /*min_steps=*/1, uint64_t(e),
                      deterministic, &batch);
    result.returns.push_back(batch.episode_returns[0]);
  }
  MeanStd(result.returns, &result.mean, &result.std);
  return result;
}

EvalResult EvaluateRun(const std::string& run_dir, int episodes, bool deterministic, uint64_t seed) {
  const PolicySearchConfig config = ReadRunConfigFile(run_dir + "/config.json").config;
  const PolicyCheckpoint checkpoint = LoadCheckpoint(run_dir + "/policy.bin");
  try {
    return EvaluatePolicy(checkpoint, BuiltinEnvFactory(config), episodes, deterministic, seed);
  } catch (const Error& e) {
    throw Error(Str(run_dir, "/policy.bin: ", e.what()));
  }
}

}  // namespace thor::algos
