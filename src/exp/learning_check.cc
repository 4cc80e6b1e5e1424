#include "thor/exp/learning_check.h"

#include <algorithm>
#include <cmath>

#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/envs/registry.h"

namespace thor::exp {

const std::vector<CheckTask>& LearningCheckTasks() {
  static const std::vector<CheckTask> tasks = {
      {"cartpole", "CartPole-v1", /*threshold=*/475.0, /*iterations=*/60, /*required_rate=*/1.0},
      {"acrobot", "Acrobot-v1", /*threshold=*/-100.0, /*iterations=*/60, /*required_rate=*/0.8},
      {"pendulum", "InvertedPendulum-v4", /*threshold=*/950.0, /*iterations=*/100, /*required_rate=*/1.0}};
  return tasks;
}

CheckTaskResult RunLearningCheck(const CheckTask& task, const CheckOptions& options) {
  Require(options.seeds >= 1, Str("seeds must be >= 1, got ", options.seeds));
  Require(envs::BuiltinRegistry().Contains(task.env), Str("task '", task.env, "' is not in this build"));
  CheckTaskResult result;
  result.task = task;
  result.required = static_cast<int>(std::ceil(task.required_rate * options.seeds - 1e-9));
  for (int s = 0; s < options.seeds; ++s) {
    algos::PolicySearchConfig c;
    c.env = task.env;
    c.algo = algos::Algo::kTrpo;
    c.seed = uint64_t(s);
    c.iterations = task.iterations;
    c.timesteps_per_batch = 5000;
    options.overrides.ApplyTo(&c, Str("thor check --task ", task.name));
    const algos::PolicySearchConfig resolved = algos::ResolveBuiltin(c);
    algos::RunOptions run;
    run.schedule.num_threads = options.threads;
    run.schedule.stop_early = true;  // stop at the threshold: the check asks when it is reached
    run.schedule.stop_reward = task.threshold;
    run.out_dir = options.out_root + "/" + algos::RunName(resolved);
    run.command_line = "thor check --task " + task.name;
    run.overwrite = options.overwrite;
    const algos::RunResult r = algos::RunPolicySearch(resolved, /*oracle=*/{}, run);

    CheckSeedResult sr;
    sr.seed = s;
    sr.best = sr.best_episode = -std::numeric_limits<double>::infinity();
    for (const algos::IterationStats& st : r.curve) {
      sr.rewards.push_back(st.ep_reward_mean);
      sr.best = std::max(sr.best, st.ep_reward_mean);
      sr.best_episode = std::max(sr.best_episode, st.ep_reward_max);
      if (sr.first_iteration == 0 && st.ep_reward_mean >= task.threshold) {
        sr.first_iteration = st.iteration + 1;
        sr.env_steps_at = st.env_steps;
      }
    }
    sr.passed = sr.first_iteration > 0;
    sr.final_reward = r.curve.empty() ? std::nan("") : r.curve.back().ep_reward_mean;
    sr.wall_s = r.wall_s;
    result.passed += sr.passed;
    if (!sr.passed) result.failed_seeds.push_back(s);
    if (options.on_seed) options.on_seed(task, sr);
    result.seeds.push_back(std::move(sr));
  }
  result.ok = result.passed >= result.required;
  return result;
}

}  // namespace thor::exp
