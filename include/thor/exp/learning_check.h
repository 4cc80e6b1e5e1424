// The learning checks of TRPO-GAE (the [trpo] issue): over seeds 0..N-1, does a run reach the task's
// reward threshold within its iterations of 5000 steps? CartPole-v1 475 and InvertedPendulum-v4 950
// must pass on every seed; Acrobot-v1 -100 on at least 80% of them, about the rate measured with the
// reference settings (35 of 40 seeds), since TRPO-GAE there sometimes never finds the goal.
#ifndef THOR_EXP_LEARNING_CHECK_H_
#define THOR_EXP_LEARNING_CHECK_H_

#include <functional>
#include <string>
#include <vector>

#include "thor/algos/policy_search.h"
#include "thor/core/config_fields.h"

namespace thor::exp {

struct CheckTask {
  std::string name;            // cartpole | acrobot | pendulum
  std::string env;             // task id
  double threshold = 0;        // ep_reward_mean to reach
  int iterations = 0;          // within this many iterations
  double required_rate = 1.0;  // share of seeds that must reach it
};

// The checks, in order.
const std::vector<CheckTask>& LearningCheckTasks();

struct CheckSeedResult {
  int seed = 0;
  bool passed = false;
  int first_iteration = 0;  // 1-based iteration that reached the threshold (0: never)
  double env_steps_at = 0;  // env steps when it did
  double best = 0;          // best batch mean
  double best_episode = 0;  // best single episode
  double final_reward = 0;
  std::vector<double> rewards;  // ep_reward_mean per iteration
  double wall_s = 0;
};

struct CheckTaskResult {
  CheckTask task;
  std::vector<CheckSeedResult> seeds;
  int passed = 0;
  int required = 0;  // seeds that must pass: ceil(required_rate * seeds)
  bool ok = false;
  std::vector<int> failed_seeds;
};

struct CheckOptions {
  int seeds = 5;
  std::string out_root = "runs/check";
  int threads = 1;
  ConfigOverrides<algos::PolicySearchConfig> overrides;  // over every run's config
  bool overwrite = false;         // run again over finished runs in out_root (RunOptions::overwrite)
  std::function<void(const CheckTask&, const CheckSeedResult&)> on_seed;
};

// Runs one task's check (TRPO-GAE, stopping at the threshold); throws thor::Error for a task not in
// this build or a bad override.
CheckTaskResult RunLearningCheck(const CheckTask& task, const CheckOptions& options);

}  // namespace thor::exp

#endif  // THOR_EXP_LEARNING_CHECK_H_
