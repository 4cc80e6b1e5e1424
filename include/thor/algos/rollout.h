// Rollouts over the vectorised runner (docs/method.md §2): whole episodes with the current stochastic
// policy until the batch holds at least `min_steps` steps. A copy starts a new episode only while the
// steps recorded so far are below `min_steps`; episodes in progress are always finished, so the batch
// holds whole episodes only (no truncation by the batch size). The policy acts on all N copies with
// one batched forward pass per step. Each step keeps its raw observation (for the oracle), its filtered
// observation, action, the old policy's distribution, reward and time index t.
//
// The batch depends on the seed and the number of copies only, never on the thread count or the
// number of ranks: copies are stepped in lock step, the filter takes the observations in copy order,
// actions are drawn in copy order from one stream and episodes are ordered by (end step, copy).
//
// Over several ranks (a Comm of size > 1) each rank steps a contiguous block of the copies (CopySum's
// split) and runs the policy on those only; after every step the ranks exchange their copies' new
// observations and ends, so that every rank updates the filter, draws the action stream (skipping
// the other ranks' draws by drawing them too) and applies the batch's stopping rule exactly as one
// rank stepping all copies would. The policy acts on one copy's column at a time, so that an
// action never depends on which other copies share its forward pass.
#ifndef THOR_ALGOS_ROLLOUT_H_
#define THOR_ALGOS_ROLLOUT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "thor/core/comm.h"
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

// One Collect's batch as the ranks hold it: per env copy that this rank steps, that copy's episodes
// (a Batch each, in the order they ended), and what every rank knows of the whole batch.
struct Rollout {
  int num_copies = 0;          // env copies of the whole batch (all ranks)
  int first_copy = 0;          // batch-wide index of copies[0]
  std::vector<Batch> copies;   // this rank's copies, in copy order
  Index num_steps = 0;         // steps of the whole batch
  std::vector<int> episode_copy;  // the copy of every episode of the batch, in order of completion
                                  // (end step, copy): copy c's k-th entry is its k-th path
  Vec episode_returns;         // every episode's undiscounted task reward, in the same order

  int num_paths() const { return static_cast<int>(episode_copy.size()); }
};

class RolloutCollector {
 public:
  // N = num_envs copies made by `factory`; actions are drawn from DeriveSeed(seed, "actions"), each
  // iteration resets the copies from DeriveSeed(seed, "reset") and the iteration number.
  // `comm` (null: one rank) splits the copies over ranks and must outlive the collector; throws
  // thor::Error when there are fewer copies than ranks.
  RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads, uint64_t seed,
                   Comm* comm = nullptr);
  ~RolloutCollector();

  int obs_dim() const;
  int horizon() const;  // time limit H of the copies
  // Columns the policy's forward pass ran on in the last Collect (this rank's copies per step, idle
  // copies included).
  Index last_forward_columns() const;
  // Seconds of the last Collect spent stepping this rank's copies, and exchanging with other ranks.
  double last_env_seconds() const;
  double last_comm_seconds() const;
  // The action stream's state (the only state that carries over between Collects: every Collect
  // resets the copies from the seed and the iteration), for resuming a run.
  std::string SaveRngState() const;
  void RestoreRngState(const std::string& state);

  // Fills `rollout`. If `filter_update`, every observation acted on is added to `filter` first (in
  // copy order, at each step). `deterministic` acts with the policy's mode instead of sampling.
  void Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update, Index min_steps,
               uint64_t iteration, bool deterministic, Rollout* rollout);
  // The same on one rank, as one Batch: the episodes of every copy in order of completion.
  void Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update, Index min_steps,
               uint64_t iteration, bool deterministic, Batch* batch);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_ROLLOUT_H_
