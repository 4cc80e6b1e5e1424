// Evaluation of a trained policy: whole episodes with the policy's saved observation filter frozen,
// stochastic or with the policy's mode, on any env (the registry's, for a run directory).
#ifndef THOR_ALGOS_EVALUATE_H_
#define THOR_ALGOS_EVALUATE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "thor/algos/checkpoint.h"
#include "thor/envs/registry.h"

namespace thor::algos {

struct EvalResult {
  std::string env;             // task id
  std::vector<double> returns;  // undiscounted return of each episode, in order
  double mean = 0, std = 0;    // over the episodes (population std)
};

// `episodes` episodes of `checkpoint` on envs made by `make_env`, seeded from `seed`.
// Throws thor::Error when the policy does not fit the env's observations.
EvalResult EvaluatePolicy(const PolicyCheckpoint& checkpoint, const envs::EnvFactory& make_env, int episodes,
                          bool deterministic, uint64_t seed);
// The final policy (policy.bin) of a run directory on the task and horizon of its config.json.
EvalResult EvaluateRun(const std::string& run_dir, int episodes, bool deterministic, uint64_t seed);

}  // namespace thor::algos

#endif  // THOR_ALGOS_EVALUATE_H_
