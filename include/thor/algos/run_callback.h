// Callbacks on a run, in the manner of Stable-Baselines3's (CheckpointCallback, EvalCallback,
// StopTrainingOnRewardThreshold): what a run does between two iterations besides learning. The run's
// own are made from its RunSchedule (state, checkpoints, the reward to stop at) and it always checks
// divergence; a caller adds its own in RunOptions::callbacks. They run on rank 0, after the
// iteration's row is written, in order, until one ends the run; the other ranks follow its decision.
#ifndef THOR_ALGOS_RUN_CALLBACK_H_
#define THOR_ALGOS_RUN_CALLBACK_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "thor/algos/policy_search.h"
#include "thor/core/logger.h"
#include "thor/core/run_dir.h"
#include "thor/envs/registry.h"

namespace thor::algos {

// The run between two iterations, as a callback sees it.
struct RunProgress {
  const PolicySearch& search;               // its policy, filter and critic: the next iteration's start
  const std::vector<IterationStats>& curve;  // every iteration so far, those before a resumption included
  RunDir& dir;                              // the run directory
  Logger& logger;                           // its progress files, synced up to the last row
  int iteration = 0;                        // the iteration just run (0-based)
  bool last = false;                        // it was the last the config plans
};

enum class RunControl {
  kContinue,
  kStop,      // the run ends here, finished, with "stopped_at" in its summary (ignored after the last iteration)
  kDiverged,  // the run ends here, marked diverged
};

class RunCallback {
 public:
  virtual ~RunCallback() = default;
  // Once before the first iteration this process runs: `first` is 0, or where a resumed run continues.
  virtual void AtStart(RunDir& dir, int first) {
    (void)dir;
    (void)first;
  }
  virtual RunControl AfterIteration(const RunProgress& run) = 0;
};

// policy_iterNNNN.bin every `every` iterations (iteration numbers from 1), beside the final policy.bin.
class CheckpointCallback : public RunCallback {
 public:
  explicit CheckpointCallback(int every);
  RunControl AfterIteration(const RunProgress& run) override;

 private:
  int every_;
};

// The run state (state.json) every `every` iterations but after the last, so that an interrupted run
// resumes exactly. The write and its syncs overlap the next iteration on a thread of their own; the
// state on disk is always a whole one and never ahead of the progress rows it counts.
class StateCallback : public RunCallback {
 public:
  explicit StateCallback(int every);
  ~StateCallback() override;  // waits for the last write
  RunControl AfterIteration(const RunProgress& run) override;
  // Waits for the last write; throws thor::Error when it failed.
  void Flush();

 private:
  struct Writer;
  int every_;
  std::unique_ptr<Writer> writer_;
};

// Ends the run as diverged once its parameters or the iteration's reward, KL step or critic loss are not
// finite (numerical trouble: every later number would be meaningless).
class DivergenceCallback : public RunCallback {
 public:
  RunControl AfterIteration(const RunProgress& run) override;
};

// Ends the run once an iteration's mean episode reward reaches `reward` (e.g. a learning check: when is
// the threshold reached?).
class StopAtRewardCallback : public RunCallback {
 public:
  explicit StopAtRewardCallback(double reward);
  RunControl AfterIteration(const RunProgress& run) override;

 private:
  double reward_;
};

// Every `every` iterations (and after the last), `episodes` episodes of the current policy with its
// filter frozen on envs of `make_env` (deterministic: the policy's mode), seeded by `seed` and the
// iteration, one row each in the run directory's eval.csv (iteration, env_steps, eval/return_mean,
// eval/return_std, eval/return_min, eval/return_max, eval/episodes). A resumed run's eval.csv keeps
// its rows before the resumption only, so it ends as that of an uninterrupted run.
class EvalCallback : public RunCallback {
 public:
  EvalCallback(envs::EnvFactory make_env, int every, int episodes, bool deterministic, uint64_t seed);
  void AtStart(RunDir& dir, int first) override;
  RunControl AfterIteration(const RunProgress& run) override;

 private:
  envs::EnvFactory make_env_;
  int every_, episodes_;
  bool deterministic_;
  uint64_t seed_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_RUN_CALLBACK_H_
