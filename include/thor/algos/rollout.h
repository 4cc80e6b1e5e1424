// Rollouts (docs/method.md §2): whole episodes of the current stochastic policy from N env copies
// until the batch holds at least `min_steps` steps, every copy running alone. Copy i has a step budget
// of its own, its share of min_steps (min_steps split into N nearly equal parts, at least 1): it starts
// a new episode only while its own steps are below its budget, and finishes every episode it starts,
// so the batch holds whole episodes only (no truncation by the batch size). Each step keeps its raw
// observation (for the oracle), its filtered observation, action, the old policy's distribution,
// reward and time index t.
//
// A copy's episodes are a function of the seed, the iteration, the copy's batch-wide index, and the
// policy and observation filter as they were when Collect began: copy i resets from
// DeriveSeed(DeriveSeed(DeriveSeed(seed, "reset"), iteration), i) (later episodes continue its own
// reset stream), draws its actions from its own stream DeriveSeed(DeriveSeed(DeriveSeed(seed,
// "actions"), iteration), i), and acts on observations filtered with the filter as it stood at the
// start. The filter learns from the rollout only after it: each copy's observations form statistics of
// their own, merged into the filter in copy order (CopySum::Fold). So a copy's episodes do not depend
// on which other copies exist, on the thread that ran it or on the rank that holds it; threads and
// ranks run their copies to the end alone and exchange only the rollout's few totals.
#ifndef THOR_ALGOS_ROLLOUT_H_
#define THOR_ALGOS_ROLLOUT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "thor/algos/copy_sum.h"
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

// One Collect's batch as the ranks hold it: per env copy that this rank runs, that copy's episodes
// (a Batch each, in the order it ran them), and the totals of the whole batch that every rank knows.
struct Rollout {
  int num_copies = 0;         // env copies of the whole batch (all ranks)
  int first_copy = 0;         // batch-wide index of copies[0]
  std::vector<Batch> copies;  // this rank's copies, in copy order
  Index num_steps = 0;        // steps of the whole batch
  int num_paths = 0;          // episodes of the whole batch
  // the episodes' undiscounted task rewards over the whole batch: mean, population std, extremes
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;
};

class RolloutCollector {
 public:
  // The run's copies: this rank's share of `copies` (which must outlive the collector), made by
  // `factory` and run over its threads.
  RolloutCollector(const envs::VectorEnv::Factory& factory, CopySum* copies, uint64_t seed);
  // num_envs copies on one rank, over num_threads threads of the collector's own.
  RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads, uint64_t seed);
  ~RolloutCollector();

  int obs_dim() const;
  int horizon() const;  // time limit H of the copies
  // Columns the policy's forward pass ran on in the last Collect (this rank's steps: one per step).
  Index last_forward_columns() const;
  // Seconds of the last Collect spent stepping this rank's copies, summed over the copies (on several
  // threads more than the wall time it took). Its exchanges with other ranks are the CopySum's
  // (CopySum::comm_seconds).
  double last_env_seconds() const;

  // Fills `rollout`. If `filter_update`, every observation acted on is added to `filter` after the
  // rollout (each copy's in its order, the copies in copy order). `deterministic` acts with the
  // policy's mode instead of sampling.
  void Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update, Index min_steps,
               uint64_t iteration, bool deterministic, Rollout* rollout);
  // The same on one rank, as one Batch: the episodes of copy 0, then copy 1's, and so on.
  void Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update, Index min_steps,
               uint64_t iteration, bool deterministic, Batch* batch);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_ROLLOUT_H_
