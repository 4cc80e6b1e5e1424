// The one policy-search loop of THOR-cpp (paper Alg. 1; spec thor.md §2-4). TRPO-GAE, AggreVaTeD and
// THOR are settings of it, not separate code:
//   algo = "thor":       k = horizon_k, oracle V^e from `oracle` (none: V^e = 0), tail none|critic
//   algo = "aggrevated": THOR with k = 1 (an oracle is required)
//   algo = "trpo":       THOR with k >= H and no oracle (TRPO-GAE)
// Per iteration: rollout (whole episodes, >= timesteps_per_batch steps) -> shaped rewards r' (eq. 1)
// -> old critic on (filtered obs, t/H) -> k-step truncated GAE per path -> standardised advantages
// -> critic refit on the truncated shaped return G -> one TRPO step.
//
// Defaults are the TRPO-GAE code base's (spec §4); every one is a config key.
#ifndef THOR_ALGOS_POLICY_SEARCH_H_
#define THOR_ALGOS_POLICY_SEARCH_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thor/algos/oracle.h"
#include "thor/core/json_config.h"
#include "thor/core/types.h"

namespace thor {
class Logger;
}

namespace thor::algos {

struct PolicySearchConfig {
  std::string env = "CartPole-v1";     // task id
  int horizon = 0;                     // time limit H; 0 keeps the task's default
  std::string algo = "trpo";           // trpo | thor | aggrevated
  int horizon_k = 0;                   // THOR's truncation k (0 means k >= H); forced for trpo/aggrevated
  std::string tail = "none";           // none | critic (spec §3)
  std::string oracle;                  // oracle file for thor/aggrevated ("" = V^e = 0)
  uint64_t seed = 0;                   // run seed
  int iterations = 200;                // policy updates
  int timesteps_per_batch = 5000;      // minimum steps per batch
  int num_envs = 1;                    // env copies stepped together; 1 gives the serial batches of
                                       // the TRPO-GAE code (more copies overshoot the batch by more)
  int num_threads = 1;                 // threads stepping the copies (never changes the batch)
  double discount = 0.995;             // gamma
  double gae_lambda = 0.97;            // lambda
  std::vector<int> policy_hidden{64, 64};  // policy MLP hidden sizes
  std::vector<int> critic_hidden{64, 64};  // critic MLP hidden sizes
  std::string activation = "tanh";     // hidden activation of both networks
  std::string precision = "float64";   // arithmetic of both networks: float64 | float32
  double output_scale = 0.1;           // Glorot scale of the output layers
  double init_log_std = 0.0;           // Gaussian policies' initial log-std
  double obs_clip = 5.0;               // observation filter clip
  double max_kl = 0.01;                // TRPO KL bound
  int cg_iters = 10;                   // conjugate-gradient iterations
  double cg_damping = 0.1;             // Fisher damping
  int max_backtracks = 10;             // line-search halvings
  double accept_ratio = 0.1;           // actual / expected improvement to accept
  double critic_mix = 0.1;             // weight of the new target in the critic fit
  double critic_l2 = 1e-3;             // critic weight decay
  int critic_lbfgs_iters = 25;         // L-BFGS iterations per critic fit
  int checkpoint_every = 0;            // extra policy_iterNNNN.bin every N iterations (0: final only)
  double stop_reward = 0.0;            // stop early once ep_reward_mean >= stop_reward (if stop_early)
  bool stop_early = false;             // see stop_reward

  bool Validate(std::string* error) const;
  Json ToJson() const;
  // Reads the keys present in `j` over the defaults; unknown keys are rejected.
  static PolicySearchConfig FromJson(const Json& j, const std::string& where);
  // Applies "key=value" overrides (thor::ApplyOverride) and re-reads; throws thor::Error.
  void ApplyOverrides(const std::vector<std::string>& assignments);
};

// Resolved k for a horizon H (trpo: H; aggrevated: 1; thor: horizon_k or H when 0).
int EffectiveHorizonK(const PolicySearchConfig& config, int horizon);
// runs/<env>__<algo>__k<k>__s<seed> name component ("kH" when k >= H).
std::string RunName(const PolicySearchConfig& config);

// What one iteration did: metrics, work counts (for FLOP accounting) and wall time per phase.
struct IterationReport {
  double ep_reward_mean = 0, ep_reward_std = 0;
  // the batch's worst and best episode: on a sparse task the best shows whether any episode
  // reached the reward at all, which the mean hides
  double ep_reward_min = 0, ep_reward_max = 0;
  int ep_count = 0;
  Index steps = 0;            // steps in the batch
  Index policy_columns = 0;   // columns the policy's forward pass ran on during the rollout
  int critic_evals = 0;       // L-BFGS objective evaluations
  int cg_iterations = 0;
  int line_search_evals = 0;
  double rollout_s = 0, advantage_s = 0, critic_s = 0, policy_s = 0;
};

class PolicySearchImpl;

// The loop's state, one iteration at a time (RunPolicySearch drives it and logs; benchmarks time it).
class PolicySearch {
 public:
  PolicySearch(const PolicySearchConfig& config, const CostToGoOracle* oracle);
  ~PolicySearch();
  // Runs iteration `it`, recording its row into `logger` when non-null.
  IterationReport Iterate(int it, Logger* logger);
  int horizon() const;
  int horizon_k() const;
  int obs_dim() const;
  bool Finite() const;  // policy and critic parameters are finite
  void Save(const std::string& path, const Json& meta) const;
  // Multiply-adds of one forward pass of one sample through the policy / critic network.
  std::vector<int> policy_sizes() const;
  std::vector<int> critic_sizes() const;

 private:
  std::unique_ptr<PolicySearchImpl> impl_;
};

struct IterationStats {
  int iteration = 0;
  double ep_reward_mean = 0;
  double env_steps = 0;
  double ep_reward_max = 0;
};

struct PolicySearchResult {
  std::vector<IterationStats> curve;
  bool diverged = false;
  double wall_s = 0;
};

// Runs the loop, writing `out_dir` (config.json, progress.csv, progress.jsonl, summary.json,
// policy.bin). `oracle` may be null (V^e = 0). `on_iteration` (optional) is called after each row.
// `show_progress`: the terminal progress line.
PolicySearchResult RunPolicySearch(const PolicySearchConfig& config, const CostToGoOracle* oracle,
                                   const std::string& out_dir, const std::string& command_line,
                                   bool show_progress);

}  // namespace thor::algos

#endif  // THOR_ALGOS_POLICY_SEARCH_H_
