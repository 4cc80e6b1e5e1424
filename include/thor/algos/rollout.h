// Rollouts over the vectorised runner (spec thor.md §4): whole episodes with the current stochastic
// policy until the batch holds at least `min_steps` steps. A copy starts a new episode only while the
// steps recorded so far are below `min_steps`; episodes in progress are always finished, so the batch
// holds whole episodes only (no truncation by the batch size). The policy acts on all N copies with
// one batched forward pass per step. Each step keeps its raw observation (for the oracle), its filtered
// observation, action, the old policy's distribution, reward and time index t.
//
// The batch depends on the seed and the number of copies only, never on the thread count: copies are
// stepped in lock step, actions are drawn in copy order from one stream and episodes are ordered by
// (end step, copy).
#ifndef THOR_ALGOS_ROLLOUT_H_
#define THOR_ALGOS_ROLLOUT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "thor/core/rng.h"
#include "thor/core/types.h"
#include "thor/envs/vector_env.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"

namespace thor::algos {

struct Batch {
  Mat raw_obs;      // obs_dim x T: observations as the env returned them
  Mat obs;          // obs_dim x T: filtered observations the policy acted on
  Mat actions;      // action_rows x T
  Mat dist;         // dist_rows x T: the acting policy's distribution
  Vec rewards;      // T: the task's rewards
  IVec time_steps;  // T: step index t within the episode
  std::vector<Index> path_start;        // first step of each episode
  std::vector<Index> path_length;       // its length
  std::vector<uint8_t> path_terminated; // 1 if it ended in an absorbing state, 0 if truncated at H
  Vec episode_returns;                  // undiscounted task reward per episode
  Index env_steps = 0;                  // steps recorded (== num_steps())

  Index num_steps() const { return rewards.size(); }
  int num_paths() const { return static_cast<int>(path_start.size()); }
};

class RolloutCollector {
 public:
  // N = num_envs copies made by `factory`; actions are drawn from DeriveSeed(seed, "actions"), each
  // iteration resets the copies from DeriveSeed(seed, "reset") and the iteration number.
  RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads, uint64_t seed);
  ~RolloutCollector();

  int obs_dim() const;
  int horizon() const;  // time limit H of the copies
  // Columns the policy's forward pass ran on in the last Collect (N per step, idle copies included).
  Index last_forward_columns() const;
  // The action stream's state (the only state that carries over between Collects: every Collect
  // resets the copies from the seed and the iteration), for resuming a run.
  std::string SaveRngState() const;
  void RestoreRngState(const std::string& state);

  // Fills `batch`. If `filter_update`, every observation acted on is added to `filter` first (in copy
  // order, at each step). `deterministic` acts with the policy's mode instead of sampling.
  void Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update, Index min_steps,
               uint64_t iteration, bool deterministic, Batch* batch);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_ROLLOUT_H_
